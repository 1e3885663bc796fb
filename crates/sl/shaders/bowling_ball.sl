/* bowling_ball: the bowling ball (paper section 4 "Bowling") as one unfactored surface shader,
 * the original that bowling_ball_static.sl + bowling_ball_dynamic.sl factor (twin of the
 * native `BowlingBallStatic` + `BowlingBallDynamic` shaded directly). No shadermap: the
 * spline index (bowling_ball_index of bowling_ball.h) on shader-space P feeds the colour spline
 * and lighting (bowling_ball_shade) at the same point. Same parameters as the two phases. */
#include "bowling_ball.h"

surface
bowling_ball(float freq = 14, gain = 2.2,
                   octaves = 6;
             color knot0 = color (.02, .02, .10),
                   knot1 = color (.02, .03, .18),
                   knot2 = color (.05, .10, .45),
                   knot3 = color (.25, .10, .50),
                   knot4 = color (.70, .65, .90),
                   knot5 = color (.10, .05, .30),
                   knot6 = color (.03, .02, .12);
             float Ka = 1, Kd = .6, Ks = .9, Kr = .25,
                   roughness = .02; )
{
    float index = bowling_ball_index(transform("shader", P),
                                     vtransform("shader", dPdu), vtransform("shader", dPdv),
                                     freq, gain, octaves);

    /* ----- STATIC/DYNAMIC BOUNDARY: the index crosses it ----- */
    Ci = bowling_ball_shade(index, knot0, knot1, knot2, knot3, knot4, knot5, knot6,
                            Ka, Kd, Ks, Kr, roughness);
}
