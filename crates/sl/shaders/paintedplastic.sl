/* RISpec 3.2 standard surface shader `paintedplastic`: plastic whose colour is multiplied by
 * a texture map looked up at (s, t). The colour is paintedplastic.h (shared with the static
 * phase paintedplastic_static.sl), read over RSL's derivative-defined region of (s, t); the
 * illumination is plastic.h (shared with plastic.sl and the dynamic phase plastic_dynamic.sl). */
#include "paintedplastic.h"
#include "plastic.h"

surface
paintedplastic(float Ka = 1, Kd = .5, Ks = .5, roughness = .1;
               color specularcolor = 1;
               string texturename = "";)
{
    color Ct = paintedplastic_color(Cs, texturename, s, t,
                                    Du(s) * du, Du(t) * du, Dv(s) * dv, Dv(t) * dv);
    Oi = Os;
    Ci = Os * plastic_illumination(Ct, Ka, Kd, Ks, roughness, specularcolor);
}
