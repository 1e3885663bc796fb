/* RISpec 3.2 standard light `ambientlight`: non-directional light. */
light
ambientlight(float intensity = 1;
             color lightcolor = 1;)
{
    Cl = intensity * lightcolor;
}
