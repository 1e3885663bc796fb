/* pi_waves.sl -- PI is predefined in RSL. */
surface pi_waves (float freq = 4; color c1 = 1, c2 = 0;)
{
    float w = 0.5 + 0.5 * sin (2 * PI * freq * s) * cos (PI * freq * t);
    Ci = mix (c1, c2, w);
    Oi = 1;
}
