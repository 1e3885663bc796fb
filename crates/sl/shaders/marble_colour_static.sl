/* marble_colour_static: the static phase of marble without a polish (the hallway's plaster
 * ceiling, the bowling backdrop), the SL twin of the native `MarbleStatic` with `polish: None`
 * (crates/scenes/src/native/marble.rs). Channel layout: 0-2 Cs (the stone colour from
 * the vein spline) only; the dynamic phase is matte_dynamic.sl. The computation is marble.h's,
 * shared with marble_static.sl and marble.sl. */
#include "marble.h"

shadermap_shader
marble_colour_static(string shadermap_name; MARBLE_COLOUR_PARAMETERS)
{
    color Ct;
    marble_stone(transform("shader", P), MARBLE_FILTERWIDTH, MARBLE_ARGUMENTS, Ct);
    shadermap_store(shadermap_name, 0, Ct);
}
