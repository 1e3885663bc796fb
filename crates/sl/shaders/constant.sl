/* RISpec 3.2 standard surface shader `constant`: the surface colour, unlit; the colour is
 * constant.h, shared with constant_dynamic.sl. */
#include "constant.h"

surface
constant()
{
    Oi = Os;
    Ci = Os * constant_colour(Cs);
}
