/* RISpec 3.2 standard surface shader `matte`: ambient plus Lambertian diffuse; the illumination
 * is matte.h, shared with matte_dynamic.sl. */
#include "matte.h"

surface
matte(float Ka = 1, Kd = 1;)
{
    Oi = Os;
    Ci = matte_illumination(Os * Cs, Ka, Kd);
}
