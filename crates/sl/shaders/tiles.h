/* tiles.h: the static computation of tiles, the SL twin of the native `TilesStatic`
 * (crates/scenes/src/native/tiles.rs, whose module doc derives it): glazed square tiles
 * of side S with box-filtered grout, two alternating colours faded to their mean at coarse
 * levels, per-tile lightness and a frequency-clamped fBm mottle. Shared by tiles_static.sl and
 * the unfactored tiles.sl. tiles_glaze(PP, fw, ...) returns the colour and the specular weight
 * (0 in the grout) in the native operation order, so the twin is bit-identical. The filter
 * width is the native one, TILES_FILTERWIDTH = sqrt(|dPdu*du ^ dPdv*dv|) (at least 1e-6). */
#ifndef TILES_H
#define TILES_H

#define TILES_PARAMETERS \
    float size = .3, groutwidth = .006; \
    color groutcolor = color (.25, .24, .22), \
          tile_a = color (.75, .70, .60), \
          tile_b = color (.55, .22, .12); \
    float variation = .08, mottle = .15, freq = 6, octaves = 5, glaze = .8;

#define TILES_ARGUMENTS \
    size, groutwidth, groutcolor, tile_a, tile_b, variation, mottle, freq, octaves, glaze

#define TILES_FILTERWIDTH max(sqrt(length((dPdu * du) ^ (dPdv * dv))), 1e-6)

void tiles_glaze(point PP; float fw;
                 float size, groutwidth; color groutcolor, tile_a, tile_b;
                 float variation, mottle, freq, octaves, glaze;
                 output color Ct; output float spec)
{
    /* The native domain clamp: noise lattice indices stay far from overflow. */
    point q = point(clamp(xcomp(PP), -1e6, 1e6),
                    clamp(ycomp(PP), -1e6, 1e6),
                    clamp(zcomp(PP), -1e6, 1e6));
    float side = max(size, 1e-4);
    float g = groutwidth;
    float grout = filteredpulsetrain(g, side, xcomp(q) + .5 * g, fw)
                * filteredpulsetrain(g, side, ycomp(q) + .5 * g, fw);
    float i = floor(xcomp(q) / side);
    float j = floor(ycomp(q) / side);
    float fade = 1 - smoothstep(.2, .75, fw / side);
    color tile = mix(.5 * (tile_a + tile_b), mix(tile_a, tile_b, mod(i + j, 2)), fade);
    tile *= 1 + variation * (2 * cellnoise(i, j) - 1) * fade;
    tile *= 1 + mottle * fbm(q * freq, fw * freq, octaves, 2, .5);
    Ct = mix(groutcolor, max(tile, color 0), grout);
    spec = glaze * grout;
}

#endif
