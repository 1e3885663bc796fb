/* rotate_stripes.sl -- rotate(point, angle, P0, P1). */
surface rotate_stripes (float angle = 30; float freq = 10;)
{
    point PP = transform ("shader", P);
    point Q = rotate (PP, radians (angle), point (0, 0, 0), point (0, 0, 1));
    float stripe = step (0.5, mod (xcomp (Q) * freq, 1));
    Ci = mix (color (1, 1, 1), color (0.1, 0.1, 0.1), stripe);
    Oi = 1;
}
