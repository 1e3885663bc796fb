/* latin1_marble.sl -- comments written in Latin-1: "crème brûlée", © 1999. */
surface latin1_marble (float Kd = .8; color veining = color (.6, .1, .1);)
{
    /* « veines » */
    float v = abs (snoise (transform ("shader", P) * 4));
    Ci = Kd * mix (Cs, veining, smoothstep (0.0, 0.2, v));
    Oi = 1;
}
