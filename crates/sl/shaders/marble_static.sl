/* marble_static: the static phase of marble (the hallway's marble walls and plaster ceiling,
 * the bowling backdrop, the teapot's china), the SL twin of the native `MarbleStatic`
 * (crates/scenes/src/native/marble.rs). Channel layout: 0-2 Cs (the stone colour from
 * the vein spline), 3 spec (polish, uniform); the dynamic phase is glossy_dynamic.sl. The
 * computation is marble.h's, shared with the unfactored marble.sl. */
#include "marble.h"

shadermap_shader
marble_static(string shadermap_name; MARBLE_PARAMETERS)
{
    color Ct;
    marble_stone(transform("shader", P), MARBLE_FILTERWIDTH, MARBLE_ARGUMENTS, Ct);
    shadermap_store(shadermap_name, 0, Ct);
    shadermap_store(shadermap_name, 3, polish);
}
