/* glossy.h: the lighting of glossy, the SL twin of the native `GlossyDynamic`
 * (crates/scenes/src/native/glossy.rs): RISpec plastic whose specular strength is
 * weighted by a static channel,
 *     Ci = base*(Ka*ambient() + Kd*diffuse(Nf)) + spec*Ks*specularcolor*specular(Nf, V, roughness)
 * with Nf = faceforward(normalize(N), I) and V = -normalize(I), in the native operation order.
 * Shared by the dynamic phase (glossy_dynamic.sl) and the unfactored originals (oakplank.sl,
 * marble.sl, tiles.sl). GLOSSY_PARAMETERS declares the parameters with the native defaults,
 * GLOSSY_ARGUMENTS passes them on in the order glossy_lighting takes them. */
#ifndef GLOSSY_H
#define GLOSSY_H

#define GLOSSY_PARAMETERS \
    float Ka = 1, Kd = .7, Ks = .4, roughness = .08; \
    color specularcolor = 1;

#define GLOSSY_ARGUMENTS Ka, Kd, Ks, roughness, specularcolor

color glossy_lighting(color base; float spec; float Ka, Kd, Ks, roughness; color specularcolor)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    return base * (Ka * ambient() + Kd * diffuse(Nf))
         + spec * Ks * specularcolor * specular(Nf, V, roughness);
}

#endif
