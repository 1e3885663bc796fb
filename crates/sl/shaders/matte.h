/* matte.h: the illumination of RISpec 3.2's standard surface shader `matte`, shared by matte.sl
 * (the standard shader, surface colour Os*Cs) and matte_dynamic.sl (its dynamic phase, surface
 * colour from a shadermap), in the operation order of the native `MatteDynamic`
 * (crates/scenes/src/native/matte.rs):
 *     base*(Ka*ambient() + Kd*diffuse(Nf))
 * with Nf = faceforward(normalize(N), I). */
#ifndef MATTE_H
#define MATTE_H

color
matte_illumination(color base; float Ka, Kd)
{
    normal Nf = faceforward(normalize(N), I);
    return base * (Ka * ambient() + Kd * diffuse(Nf));
}

#endif
