/* bowling_ball_dynamic: the dynamic phase of the bowling ball (paper section 4 "Bowling"), the SL
 * twin of the native `BowlingBallDynamic`: bowling_ball_shade of bowling_ball.h (colour spline,
 * then glossy plastic with two specular lobes).
 * Channel layout read: channel 0, the colour-spline index (one float).
 * SL has no array parameters, so the seven knots are the parameters knot0 ... knot6 (knot0 and
 * knot6 only shape the end tangents). */
#include "bowling_ball.h"

surface
bowling_ball_dynamic(string shadermap_name;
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
    Ci = bowling_ball_shade(float shadermap(shadermap_name, 0),
                            knot0, knot1, knot2, knot3, knot4, knot5, knot6,
                            Ka, Kd, Ks, Kr, roughness);
}
