/* bowling_ball.h: the bowling ball's computation (paper section 4 "Bowling"), shared by the
 * factored phases bowling_ball_static.sl / bowling_ball_dynamic.sl and the unfactored
 * bowling_ball.sl; the SL twin of the native `BowlingBallStatic` / `BowlingBallDynamic`
 * (crates/scenes/src/native/bowling_ball.rs), the same f32 operations in the same order.
 *
 * bowling_ball_index: the colour-spline index from shader-space PP and its derivatives,
 *     index = clamp(0.5 + gain*(turbulence(freq*P, freq*fw, octaves, 2, .5) - .35) + swirl, 0, 1)
 * with swirl = .25*filteredsnoise(.7*freq*P + 5.3, .7*freq*fw). The filter width is the native
 * one, sqrt(|dPPdu*du ^ dPPdv*dv|) (at least 1e-6): the footprint from the analytic
 * derivatives, not filterwidthp(P) (which differences neighbouring points of the grid and so
 * differs at tile edges, on curved surfaces and without a grid). The coordinate clamp to
 * +-1e6 is the native domain clamp (noise lattice indices stay far from overflow).
 *
 * bowling_ball_shade: the index through a Catmull-Rom colour spline (deep blue and violet
 * swirls with pale streaks), then glossy plastic with a sharp and a broad specular lobe:
 *     Ci = Cs*(Ka*ambient() + Kd*diffuse(Nf)) + Ks*specular(Nf, V, roughness)
 *        + Kr*specular(Nf, V, 4*roughness). */
float
bowling_ball_index(point PP; vector dPPdu, dPPdv; float freq, gain, octaves)
{
    point Q = point(clamp(xcomp(PP), -1e6, 1e6),
                    clamp(ycomp(PP), -1e6, 1e6),
                    clamp(zcomp(PP), -1e6, 1e6)) * freq;
    float fw = max(sqrt(length((dPPdu * du) ^ (dPPdv * dv))), 1e-6) * freq;

    float t = turbulence(Q, fw, octaves, 2, .5);
    float swirl = .25 * filteredsnoise(Q * .7 + point(5.3), fw * .7);
    return clamp(.5 + gain * (t - .35) + swirl, 0, 1);
}

color
bowling_ball_shade(float index;
                   color knot0, knot1, knot2, knot3, knot4, knot5, knot6;
                   float Ka, Kd, Ks, Kr, roughness)
{
    color Cs = spline(index, knot0, knot1, knot2, knot3, knot4, knot5, knot6);

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    return Cs * (Ka * ambient() + Kd * diffuse(Nf))
         + Ks * specular(Nf, V, roughness)
         + Kr * specular(Nf, V, 4 * roughness);
}
