/* bowling_ball_static: the static phase of the bowling ball (paper section 4 "Bowling"), the SL
 * twin of the native `BowlingBallStatic` (crates/render/src/shading/native/bowling_ball.rs).
 * One channel crosses the boundary: the colour-spline index
 *     index = clamp(0.5 + gain*(turbulence(freq*P, freq*fw, octaves, 2, .5) - .35) + swirl, 0, 1)
 * with swirl = .25*filteredsnoise(.7*freq*P + 5.3, .7*freq*fw), on the reference-pose
 * shader-space P. The filter width is the native one, sqrt(|dPdu*du ^ dPdv*dv|) (at least 1e-6):
 * the texel footprint from the analytic derivatives, not filterwidthp(P) (which differences
 * neighbouring texels of the tile and so differs at tile edges and on curved surfaces). The
 * coordinate clamp to +-1e6 is the native domain clamp (noise lattice indices stay far from
 * overflow). */
shadermap_shader
bowling_ball_static(string shadermap_name;
                    float freq = 14, gain = 2.2,
                          octaves = 6; )
{
    point PP = transform("shader", P);
    PP = point(clamp(xcomp(PP), -1e6, 1e6),
               clamp(ycomp(PP), -1e6, 1e6),
               clamp(zcomp(PP), -1e6, 1e6)) * freq;
    float fw = max(sqrt(length((dPdu * du) ^ (dPdv * dv))), 1e-6) * freq;

    float t = turbulence(PP, fw, octaves, 2, .5);
    float swirl = .25 * filteredsnoise(PP * .7 + point(5.3), fw * .7);
    float index = clamp(.5 + gain * (t - .35) + swirl, 0, 1);

    shadermap_store(shadermap_name, 0, index);
}
