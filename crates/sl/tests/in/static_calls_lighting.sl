/* ...but calling a library function that lights is an error inside that function. */
#include "lightlib.h"
shadermap_shader
static_calls_lighting(string map = "m")
{
    Ci = shade(color(1, 1, 1), N);
    shadermap_store(map, 0, Ci);
}
