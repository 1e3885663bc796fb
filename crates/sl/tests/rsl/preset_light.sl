/* preset_light.sl -- a light that sets L before illuminate. */
light preset_light (float intensity = 1; color lightcolor = 1;
                    point from = point "shader" (0, 0, 0);)
{
    L = 0;
    Cl = 0;
    illuminate (from) {
        Cl = intensity * lightcolor / (L . L);
    }
}
