/* RISpec 3.2 standard surface shader `plastic`: diffuse surface colour plus a white
 * (specularcolor) highlight; the illumination is plastic.h, shared with plastic_dynamic.sl. */
#include "plastic.h"

surface
plastic(float Ka = 1, Kd = .5, Ks = .5, roughness = .1;
        color specularcolor = 1;)
{
    Oi = Os;
    Ci = Os * plastic_illumination(Cs, Ka, Kd, Ks, roughness, specularcolor);
}
