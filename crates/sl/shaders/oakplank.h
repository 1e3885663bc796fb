/* oakplank.h: the static computation of oakplank, the SL twin of the native `OakplankStatic`
 * (crates/scenes/src/native/oakplank.rs, whose module doc derives every step), shared
 * by the factored static phase (oakplank_static.sl) and the unfactored original (oakplank.sl).
 *
 * oakplank_wood(PP, fw, ...) takes the shader-space position PP and its filter width fw and
 * returns the wood colour Ct (grain, rings, per-plank HSL jitter and grooves included) and
 * the specular weight spec (0 in the grooves): the channels Cs.r, Cs.g, Cs.b, spec of the
 * native shader. Every operation is the native one, with the same stdlib built-in and the
 * same f32 operations in the same order, so the twin is bit-identical to the native shader.
 *
 * OAKPLANK_PARAMETERS declares the instance parameters with the native defaults (a bowling
 * lane / floor oak, shader units are metres); OAKPLANK_ARGUMENTS passes them on in the order
 * oakplank_wood takes them. OAKPLANK_FILTERWIDTH is the native filter width
 * sqrt(|dPdu*du ^ dPdv*dv|) (at least 1e-6): the texel footprint from the analytic
 * derivatives, not filterwidthp(P) (which differences neighbouring texels of the tile). */
#ifndef OAKPLANK_H
#define OAKPLANK_H

#define OAKPLANK_PARAMETERS \
    float plankwidth = .14, planklength = 1.8, groovewidth = .004; \
    color groovecolor = color (.05, .03, .015), \
          lightwood = color (.62, .40, .20), \
          darkwood = color (.30, .16, .06); \
    float ringfreq = 60, trunk_depth = .18, trunk_tilt = .05, trunk_wobble = .01, \
          angular_wobble = .06, ring_unevenness = .35, warp_freq = 3, warp_amp = .012, \
          grain_freq = 500, grain_stretch = 40, grain_amount = .35, \
          hue_var = .03, sat_var = .25, light_var = .25, \
          shine_light = .4, shine_dark = 1, octaves = 6;

#define OAKPLANK_ARGUMENTS \
    plankwidth, planklength, groovewidth, groovecolor, lightwood, darkwood, ringfreq, \
    trunk_depth, trunk_tilt, trunk_wobble, angular_wobble, ring_unevenness, warp_freq, \
    warp_amp, grain_freq, grain_stretch, grain_amount, hue_var, sat_var, light_var, \
    shine_light, shine_dark, octaves

#define OAKPLANK_FILTERWIDTH max(sqrt(length((dPdu * du) ^ (dPdv * dv))), 1e-6)

void oakplank_wood(point PP; float fw;
                   float plankwidth, planklength, groovewidth;
                   color groovecolor, lightwood, darkwood;
                   float ringfreq, trunk_depth, trunk_tilt, trunk_wobble, angular_wobble,
                         ring_unevenness, warp_freq, warp_amp, grain_freq, grain_stretch,
                         grain_amount, hue_var, sat_var, light_var, shine_light, shine_dark,
                         octaves;
                   output color Ct; output float spec)
{
    /* The native domain clamp: noise lattice indices stay far from overflow. */
    float x = clamp(xcomp(PP), -1e6, 1e6);
    float y = clamp(ycomp(PP), -1e6, 1e6);
    float z = clamp(zcomp(PP), -1e6, 1e6);
    float w = max(plankwidth, 1e-4);
    float l = max(planklength, 1e-4);
    float g = groovewidth;

    /* 1. Layout: column, staggered row, position in the plank. */
    float col = floor(y / w);
    float xs = x + l * cellnoise(col, .5);
    float row = floor(xs / l);
    float xx = xs - row * l;
    float yy = y - col * w;

    /* 2. Grooves between planks, box-filtered. */
    float groove = filteredpulsetrain(g, w, y + .5 * g, fw)
                 * filteredpulsetrain(g, l, xs + .5 * g, fw);

    /* 3. Rings around this plank's trunk axis. */
    vector k = vector cellnoise(point(col, row, 0));
    vector q = vector(xx, yy - .5 * w, z);
    vector seed = k * 97;
    float wobble = filteredsnoise(point(xx * 1.3, xcomp(seed), ycomp(seed)), fw * 1.3);
    float y_c = (xcomp(k) - .5) * 1.5 * w + trunk_wobble * wobble;
    float z_c = -trunk_depth * (.5 + ycomp(k)) + trunk_tilt * (xx - .5 * l);
    point pw = point((q + seed) * warp_freq);
    float ww = fw * warp_freq;
    /* The native adds a zero offset to the first component (only signs of zero differ). */
    vector warp = vector(fbm(pw, ww, octaves, 2, .5),
                         fbm(pw + vector(31.416, 17.23, -9.71), ww, octaves, 2, .5),
                         fbm(pw + vector(-23.1, 41.7, 12.9), ww, octaves, 2, .5));
    vector qw = q + warp_amp * warp;
    float dy = ycomp(qw) - y_c;
    float dz = zcomp(qw) - z_c;
    float r = max(sqrt(dy * dy + dz * dz), 1e-6);
    float ca = dy / r;
    float sa = dz / r;
    float angular = filteredsnoise(point(3 * ca, 3 * sa, 2 * xx + zcomp(seed)), 3 * fw / r);
    r = r * (1 + angular_wobble * angular);
    float wr = fw * ringfreq;
    float rr0 = r * ringfreq + 10 * zcomp(k);
    float uneven = filteredsnoise(point(.35 * rr0, xcomp(seed), zcomp(seed)), .35 * wr);
    float rr = rr0 + ring_unevenness * uneven;
    float band = 1 - filteredpulsetrain(.35, 1, rr, wr);
    /* 6.2831855 is the f32 of 2*PI, as the native's 2*PI. */
    float soft = .5 - .5 * cos(6.2831855 * rr) * sincbox(wr);
    float ring = .5 * band + .5 * soft;

    /* 4. Two-octave grain, stretched along the plank. */
    point gp = point(xcomp(q) * grain_freq / max(grain_stretch, 1),
                     ycomp(q) * grain_freq,
                     zcomp(q) * grain_freq) + seed;
    float grain = fbm(gp, fw * grain_freq, 2, 2, .5);

    /* 5. Colour: light/dark mix, per-plank HSL jitter, grooves. */
    float wood = clamp(.15 + .7 * ring + grain_amount * grain, 0, 1);
    color hsl = ctransform("hsl", mix(lightwood, darkwood, wood));
    vector jitter = vector cellnoise(point(col, row, 1)) * 2 - 1;
    float fade = 1 - smoothstep(.2, .75, fw / min(w, l));
    float h = comp(hsl, 0) + .5 * hue_var * xcomp(jitter) * fade;
    h -= floor(h);
    float sat = clamp(comp(hsl, 1) * (1 + sat_var * ycomp(jitter) * fade), 0, 1);
    float li = clamp(comp(hsl, 2) * (1 + light_var * zcomp(jitter) * fade), 0, 1);
    Ct = mix(groovecolor, color "hsl" (h, sat, li), groove);
    spec = (shine_light + (shine_dark - shine_light) * wood) * groove;
}

#endif
