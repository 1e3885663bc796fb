/* marble: the unfactored original of marble, marble_static.sl and glossy_dynamic.sl in one
 * surface shader (the native pair is `MarbleStatic` + `GlossyDynamic`). No channels: the
 * stone colour and polish of marble.h go straight into glossy.h's lighting. */
#include "marble.h"
#include "glossy.h"

surface
marble(MARBLE_PARAMETERS GLOSSY_PARAMETERS)
{
    color Ct;
    marble_stone(transform("shader", P), MARBLE_FILTERWIDTH, MARBLE_ARGUMENTS, Ct);
    Ci = glossy_lighting(Ct, polish, GLOSSY_ARGUMENTS);
}
