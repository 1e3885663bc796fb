/* constant.h: the colour of RISpec 3.2's standard surface shader `constant`, shared by
 * constant.sl (the standard shader, surface colour Cs) and constant_dynamic.sl (its dynamic
 * phase, surface colour from a shadermap), as the native `ConstantDynamic`
 * (crates/scenes/src/native/constant.rs): the surface colour itself, unlit. */
#ifndef CONSTANT_H
#define CONSTANT_H

color
constant_colour(color base)
{
    return base;
}

#endif
