/* metal.h: the illumination of RISpec 3.2's standard surface shader `metal`, shared by metal.sl
 * (the standard shader, surface colour Os*Cs) and metal_dynamic.sl (its dynamic phase, surface
 * colour from a shadermap), in the operation order of the native `MetalDynamic`
 * (crates/scenes/src/native/metal.rs):
 *     base*(Ka*ambient() + Ks*specular(Nf, V, roughness))
 * with Nf = faceforward(normalize(N), I) and V = -normalize(I): no diffuse term, and the
 * highlight tinted by the surface colour. */
#ifndef METAL_H
#define METAL_H

color
metal_illumination(color base; float Ka, Ks, roughness)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    return base * (Ka * ambient() + Ks * specular(Nf, V, roughness));
}

#endif
