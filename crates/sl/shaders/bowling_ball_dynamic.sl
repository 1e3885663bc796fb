/* bowling_ball_dynamic: the dynamic phase of the bowling ball (paper section 4 "Bowling"), the SL
 * twin of the native `BowlingBallDynamic`: the spline index from the shadermap through a
 * Catmull-Rom colour spline (deep blue and violet swirls with pale streaks), then glossy plastic
 * with a sharp and a broad specular lobe, like a polished coat:
 *     Ci = Cs*(Ka*ambient() + Kd*diffuse(Nf)) + Ks*specular(Nf, V, roughness)
 *        + Kr*specular(Nf, V, 4*roughness).
 * SL has no array parameters, so the seven knots are the parameters knot0 ... knot6 (knot0 and
 * knot6 only shape the end tangents). */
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
    float index = float shadermap(shadermap_name, 0);
    color Cs = spline(index, knot0, knot1, knot2, knot3, knot4, knot5, knot6);

    normal Nf = faceforward(normalize(N), I);
    vector V = -normalize(I);
    Ci = Cs * (Ka * ambient() + Kd * diffuse(Nf))
       + Ks * specular(Nf, V, roughness)
       + Kr * specular(Nf, V, 4 * roughness);
}
