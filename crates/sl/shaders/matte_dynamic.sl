/* matte_dynamic: RISpec 3.2's standard `matte` as a dynamic phase (the bowling backdrop, the
 * hallway ceiling), the SL twin of the native `MatteDynamic`
 * (crates/scenes/src/native/matte.rs): the surface colour Cs is read from the shadermap
 * instead of the Cs attribute, opacity is 1, and the illumination is the standard shader's own
 * (matte.h).
 * Channel layout read: channel 0, the colour Cs (three floats). */
#include "matte.h"

surface
matte_dynamic(string shadermap_name; float Ka = 1, Kd = 1;)
{
    Oi = 1;
    Ci = matte_illumination(color shadermap(shadermap_name, 0), Ka, Kd);
}
