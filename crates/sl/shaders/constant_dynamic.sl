/* constant_dynamic: RISpec 3.2's standard `constant` as a dynamic phase (the filter torture
 * test), the SL twin of the native `ConstantDynamic`
 * (crates/scenes/src/native/constant.rs): the surface colour Cs is read from the
 * shadermap instead of the Cs attribute, opacity is 1, and the colour is the standard shader's
 * own (constant.h).
 * Channel layout read: channel 0, the colour Cs (three floats). */
#include "constant.h"

surface
constant_dynamic(string shadermap_name;)
{
    Oi = 1;
    Ci = constant_colour(color shadermap(shadermap_name, 0));
}
