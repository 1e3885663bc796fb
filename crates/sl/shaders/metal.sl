/* RISpec 3.2 standard surface shader `metal`: ambient plus specular tinted by the surface; the
 * illumination is metal.h, shared with metal_dynamic.sl. */
#include "metal.h"

surface
metal(float Ka = 1, Ks = 1, roughness = .1;)
{
    Oi = Os;
    Ci = metal_illumination(Os * Cs, Ka, Ks, roughness);
}
