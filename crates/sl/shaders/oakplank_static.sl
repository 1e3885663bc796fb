/* oakplank_static: the static phase of oakplank (the varnished plank floor of the Bowling scene,
 * the hallway's wall panelling), the SL twin of the native `OakplankStatic`
 * (crates/scenes/src/native/oakplank.rs). Channel layout: 0-2 Cs (the wood colour,
 * grooves included), 3 spec (the specular weight, 0 in the grooves); the dynamic phase is
 * glossy_dynamic.sl. The computation is oakplank.h's, shared with the unfactored oakplank.sl. */
#include "oakplank.h"

shadermap_shader
oakplank_static(string shadermap_name; OAKPLANK_PARAMETERS)
{
    color Ct;
    float spec;
    oakplank_wood(transform("shader", P), OAKPLANK_FILTERWIDTH, OAKPLANK_ARGUMENTS, Ct, spec);
    shadermap_store(shadermap_name, 0, Ct);
    shadermap_store(shadermap_name, 3, spec);
}
