/* A static phase may include a library whose unused functions use lighting. */
#include "lightlib.h"
shadermap_shader
static_with_library(string map = "m")
{
    float r = ring(transform("shader", P));
    shadermap_store(map, 0, r);
}
