/* plastic.h: the illumination of RISpec 3.2's standard surface shader `plastic`, shared by
 * plastic.sl (the standard shader, surface colour Cs) and plastic_dynamic.sl (its dynamic
 * phase, surface colour from a shadermap):
 *     base*(Ka*ambient() + Kd*diffuse(Nf)) + specularcolor*Ks*specular(Nf, V, roughness)
 * with Nf = faceforward(normalize(N), I) and V = -normalize(I). */
color
plastic_illumination(color base; float Ka, Kd, Ks, roughness; color specularcolor)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    return base * (Ka * ambient() + Kd * diffuse(Nf)) +
           specularcolor * Ks * specular(Nf, V, roughness);
}
