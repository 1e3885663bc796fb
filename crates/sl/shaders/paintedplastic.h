/* paintedplastic.h: the surface colour of RISpec 3.2's standard surface shader
 * `paintedplastic`, shared by paintedplastic.sl (the standard shader) and
 * paintedplastic_static.sl (its static phase, the SL twin of the native `PaintedStatic`,
 * crates/scenes/src/native/painted.rs), in the native's operation order:
 *     base * texture(texturename) at (ss, tt), or base alone when texturename is "",
 * read with texture()'s explicit-footprint form, the region's axes (ds_u, dt_u) and
 * (ds_v, dt_v) the change of (ss, tt) over one du and one dv step. */
#ifndef PAINTEDPLASTIC_H
#define PAINTEDPLASTIC_H

color
paintedplastic_color(color base; string texturename;
                     float ss, tt, ds_u, dt_u, ds_v, dt_v)
{
    color ct = base;
    if (texturename != "")
        ct *= color texture(texturename, ss, tt, ds_u, dt_u, ds_v, dt_v);
    return ct;
}

#endif
