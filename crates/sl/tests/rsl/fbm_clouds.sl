/* fbm_clouds.sl -- fBm with uniform parameters, called under a varying condition. */
#include "rsllib.h"
#include "rsllib.h"

surface fbm_clouds (float Kd = .8; color skycolor = color (.2, .3, .9);
                    color cloudcolor = color (1, 1, 1); uniform float octaves = 6;)
{
    point PP = transform ("shader", P);
    float f = 0;
    if (t > 0.5)
        f = fBm (PP, octaves, 2.17, 0.5);
    Ci = blend (skycolor, cloudcolor, smoothstep (-.2, .6, f));
    Oi = Os;
}
