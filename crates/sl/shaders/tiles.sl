/* tiles: the unfactored original of the glazed tiles, tiles_static.sl and glossy_dynamic.sl in
 * one surface shader (the native pair is `TilesStatic` + `GlossyDynamic`). No channels: the
 * colour and specular weight of tiles.h go straight into glossy.h's lighting. */
#include "tiles.h"
#include "glossy.h"

surface
tiles(TILES_PARAMETERS GLOSSY_PARAMETERS)
{
    color Ct;
    float spec;
    tiles_glaze(transform("shader", P), TILES_FILTERWIDTH, TILES_ARGUMENTS, Ct, spec);
    Ci = glossy_lighting(Ct, spec, GLOSSY_ARGUMENTS);
}
