/* paintedplastic_static: the static phase of RISpec 3.2's standard `paintedplastic` (the
 * hallway's painting), the SL twin of the native `PaintedStatic`
 * (crates/scenes/src/native/painted.rs): the surface colour basecolor (Cs) times the
 * texture at (s, t) = (u, v), computed by paintedplastic.h, shared with the standard
 * paintedplastic.sl. The texel's footprint is its (du, dv) box, given explicitly (the
 * native's, which also holds in direct mode where a batch is no grid). The dynamic phase is
 * plastic_dynamic.sl. Texture names resolve on the scene's texture search path.
 * Channel layout: channel 0, the colour Cs (three floats Cs.r, Cs.g, Cs.b). */
#include "paintedplastic.h"

shadermap_shader
paintedplastic_static(string shadermap_name;
                      color basecolor = 1;
                      string texturename = "";)
{
    shadermap_store(shadermap_name, 0,
                    paintedplastic_color(basecolor, texturename, u, v, du, 0, 0, dv));
}
