/* metal_dynamic: RISpec 3.2's standard `metal` as a dynamic phase (the bowling gutters), the SL
 * twin of the native `MetalDynamic` (crates/scenes/src/native/metal.rs): the surface
 * colour Cs is read from the shadermap instead of the Cs attribute, opacity is 1, and the
 * illumination is the standard shader's own (metal.h).
 * Channel layout read: channel 0, the colour Cs (three floats). */
#include "metal.h"

surface
metal_dynamic(string shadermap_name; float Ka = 1, Ks = 1, roughness = .1;)
{
    Oi = 1;
    Ci = metal_illumination(color shadermap(shadermap_name, 0), Ka, Ks, roughness);
}
