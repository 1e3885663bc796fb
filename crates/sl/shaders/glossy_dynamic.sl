/* glossy_dynamic: the dynamic phase shared by the varnished wood (oakplank_static.sl), the
 * glazed tiles (tiles_static.sl) and the polished stone (marble_static.sl), the SL twin of the
 * native `GlossyDynamic` (crates/scenes/src/native/glossy.rs). Channel layout read:
 * 0-2 Cs (the surface colour), 3 spec (the specular weight). The lighting is glossy.h's. */
#include "glossy.h"

surface
glossy_dynamic(string shadermap_name; GLOSSY_PARAMETERS)
{
    color base = color shadermap(shadermap_name, 0);
    float spec = float shadermap(shadermap_name, 3);
    Ci = glossy_lighting(base, spec, GLOSSY_ARGUMENTS);
}
