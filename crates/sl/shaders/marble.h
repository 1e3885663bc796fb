/* marble.h: the static computation of marble (veined stone, plaster, china), the SL twin of the
 * native `MarbleStatic` (crates/scenes/src/native/marble.rs, whose module doc derives
 * it): the vein index index = clamp(1/2 - 1/2*cos(2*PI*x)*sincbox(wx), 0, 1) of the
 * turbulence-bent vein phase x, through a Catmull-Rom colour spline. Shared by marble_static.sl,
 * marble_colour_static.sl and the unfactored marble.sl; the native operation order, so the
 * twins are bit-identical.
 *
 * SL has no array parameters: the native knot list is knot0 ... knot7 with nknots (4 to 8)
 * saying how many are used; MARBLE_COLOUR_PARAMETERS has the native default's eight knots
 * (white marble with grey-green veins), MARBLE_PARAMETERS adds the polish (the specular weight
 * the glossy phases store beside the colour). The filter width is the native one,
 * MARBLE_FILTERWIDTH = sqrt(|dPdu*du ^ dPdv*dv|) (at least 1e-6). */
#ifndef MARBLE_H
#define MARBLE_H

#define MARBLE_COLOUR_PARAMETERS \
    float freq = .9; \
    vector vein_dir = vector (1, .3, .6); \
    float vein_scale = .5, distortion = 3, nknots = 8; \
    color knot0 = color (.82, .81, .78), knot1 = color (.82, .81, .78), \
          knot2 = color (.80, .80, .77), knot3 = color (.78, .78, .75), \
          knot4 = color (.74, .75, .72), knot5 = color (.62, .65, .62), \
          knot6 = color (.30, .34, .32), knot7 = color (.30, .34, .32); \
    float octaves = 6;

#define MARBLE_PARAMETERS MARBLE_COLOUR_PARAMETERS float polish = .6;

#define MARBLE_ARGUMENTS \
    freq, vein_dir, vein_scale, distortion, nknots, \
    knot0, knot1, knot2, knot3, knot4, knot5, knot6, knot7, octaves

#define MARBLE_FILTERWIDTH max(sqrt(length((dPdu * du) ^ (dPdv * dv))), 1e-6)

void marble_stone(point PP; float fw0;
                  float freq; vector vein_dir; float vein_scale, distortion, nknots;
                  color knot0, knot1, knot2, knot3, knot4, knot5, knot6, knot7;
                  float octaves;
                  output color Ct)
{
    float fw = fw0 * freq;
    /* The native domain clamp: noise lattice indices stay far from overflow. */
    point q = point(clamp(xcomp(PP), -1e6, 1e6),
                    clamp(ycomp(PP), -1e6, 1e6),
                    clamp(zcomp(PP), -1e6, 1e6)) * freq;
    float tu = turbulence(q, fw, octaves, 2, .5);
    float x = (normalize(vein_dir) . q) * vein_scale + distortion * tu;
    float wx = fw * (vein_scale + distortion);
    /* 6.2831855 is the f32 of 2*PI, as the native's TAU. */
    float index = clamp(.5 - .5 * cos(6.2831855 * x) * sincbox(wx), 0, 1);
    if (nknots == 4)
        Ct = spline(index, knot0, knot1, knot2, knot3);
    else if (nknots == 5)
        Ct = spline(index, knot0, knot1, knot2, knot3, knot4);
    else if (nknots == 6)
        Ct = spline(index, knot0, knot1, knot2, knot3, knot4, knot5);
    else if (nknots == 7)
        Ct = spline(index, knot0, knot1, knot2, knot3, knot4, knot5, knot6);
    else
        Ct = spline(index, knot0, knot1, knot2, knot3, knot4, knot5, knot6, knot7);
}

#endif
