/* plastic_dynamic: RISpec 3.2's standard `plastic` as a dynamic phase, the SL twin of the native
 * `PlasticDynamic` (crates/scenes/src/native/plastic.rs): the surface colour Cs is read
 * from the shadermap instead of the Cs attribute, opacity is 1, and the illumination is the
 * standard shader's own (plastic.h).
 * Channel layout read: channel 0, the colour Cs (three floats). */
#include "plastic.h"

surface
plastic_dynamic(string shadermap_name;
                float Ka = 1, Kd = .5, Ks = .5, roughness = .1;
                color specularcolor = 1;)
{
    Oi = 1;
    Ci = plastic_illumination(color shadermap(shadermap_name, 0),
                              Ka, Kd, Ks, roughness, specularcolor);
}
