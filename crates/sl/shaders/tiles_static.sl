/* tiles_static: the static phase of the glazed tiles (the hallway floor, the teapot's floor),
 * the SL twin of the native `TilesStatic` (crates/scenes/src/native/tiles.rs). Channel
 * layout: 0-2 Cs (the tile or grout colour), 3 spec (the glaze's specular weight, 0 in the
 * grout); the dynamic phase is glossy_dynamic.sl. The computation is tiles.h's, shared with the
 * unfactored tiles.sl. */
#include "tiles.h"

shadermap_shader
tiles_static(string shadermap_name; TILES_PARAMETERS)
{
    color Ct;
    float spec;
    tiles_glaze(transform("shader", P), TILES_FILTERWIDTH, TILES_ARGUMENTS, Ct, spec);
    shadermap_store(shadermap_name, 0, Ct);
    shadermap_store(shadermap_name, 3, spec);
}
