/* oakplank: the unfactored original of the varnished plank floor, oakplank_static.sl and
 * glossy_dynamic.sl in one surface shader (the native pair is `OakplankStatic` +
 * `GlossyDynamic`). No channels: the wood colour and specular weight of oakplank.h go straight
 * into glossy.h's lighting. The filter width is taken from dPdu, dPdv in current space, so
 * it equals the factored static phase's where current space is shader space up to a rotation. */
#include "oakplank.h"
#include "glossy.h"

surface
oakplank(OAKPLANK_PARAMETERS GLOSSY_PARAMETERS)
{
    color Ct;
    float spec;
    oakplank_wood(transform("shader", P), OAKPLANK_FILTERWIDTH, OAKPLANK_ARGUMENTS, Ct, spec);
    Ci = glossy_lighting(Ct, spec, GLOSSY_ARGUMENTS);
}
