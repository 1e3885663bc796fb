/* bowling_ball_static: the static phase of the bowling ball (paper section 4 "Bowling"), the SL
 * twin of the native `BowlingBallStatic` (crates/scenes/src/native/bowling_ball.rs);
 * the index is bowling_ball_index of bowling_ball.h, on the reference-pose shader-space P.
 * Channel layout: channel 0, the colour-spline index (one float). */
#include "bowling_ball.h"

shadermap_shader
bowling_ball_static(string shadermap_name;
                    float freq = 14, gain = 2.2,
                          octaves = 6; )
{
    shadermap_store(shadermap_name, 0,
                    bowling_ball_index(transform("shader", P), dPdu, dPdv,
                                       freq, gain, octaves));
}
