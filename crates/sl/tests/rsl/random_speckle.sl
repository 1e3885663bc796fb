/* random_speckle.sl -- random(): reproducible speckles. */
surface random_speckle (float density = 0.3;)
{
    float r = random ();
    color c = color random ();
    Ci = (r < density) ? c : color (0.5, 0.5, 0.5);
    Oi = 1;
}
