/* bowling_pin.h: the bowling pin's surface colour (paper section 4 "Bowling"), shared by the
 * static phase bowling_pin_static.sl and the unfactored bowling_pin.sl. The SL twin of
 * `BowlingPinStatic` (crates/scenes/src/native/bowling_pin.rs) with the same f32
 * operations in the same order:
 * - regions by the height fraction h = PP.z/height, edges box-filtered with
 *   filterstep(edge, h, fh), fh = sqrt(|dPPdu*du ^ dPPdv*dv|)/height: body, crown (h > .88),
 *   two red neck stripes, grey base (h < .035);
 * - a label on the front (azimuth around -pi/2, facing -y) at
 *   (s, t) = (wrap(phi + pi/2)/(2*label_half_angle) + 1/2, (PP.z - label_bottom*height)/
 *   (label_height*height)), image rows top-down so read at (s, 1 - t), its box mask filtered
 *   like the regions; the label colour multiplies the body;
 * - scratches: the grey `scratchmap` tiled 3x around and 2x up (periodic), darkening by
 *   scratch_amount*value.
 * Both textures are read with texture()'s explicit-footprint form: the texel's (du, dv) box
 * carried into texture space by the analytic chain rule (ds/du = grad(phi).dPPdu/(2*half
 * angle), ...), the native footprint, which also holds in direct mode where a batch of
 * samples is no grid. PP, dPPdu, dPPdv are in shader space; u, du, dv are the globals. */
color
bowling_pin_color(point PP; vector dPPdu, dPPdv;
                  float height; color body, crown, base, stripe;
                  float label_half_angle, label_bottom, label_height, scratch_amount;
                  string labelmap, scratchmap)
{
    float pi = 3.14159265358979;
    float hgt = max(height, 1e-6);
    float h = zcomp(PP) / hgt;
    float fh = max(sqrt(length((dPPdu * du) ^ (dPPdv * dv))), 1e-6) / hgt;

    /* Regions from the height. */
    color cs = mix(body, crown, filterstep(.88, h, fh));
    float stripes = clamp((filterstep(.575, h, fh) - filterstep(.605, h, fh))
                          + (filterstep(.635, h, fh) - filterstep(.665, h, fh)), 0, 1);
    cs = mix(cs, stripe, stripes);
    cs = mix(cs, base, 1 - filterstep(.035, h, fh));

    /* Label: azimuth and height to (ss, tt), with the chain-rule footprint. */
    float x = xcomp(PP), y = ycomp(PP);
    float r2 = x * x + y * y;
    vector gphi = 0;
    if (r2 > 1e-12)
        gphi = vector(-y, x, 0) / r2;
    float dphi = atan(y, x) + pi / 2;
    if (dphi > pi)
        dphi -= 2 * pi;
    float sw = 2 * max(label_half_angle, 1e-3);
    float th = max(label_height, 1e-3) * hgt;
    float ss = dphi / sw + .5;
    float tt = (zcomp(PP) - label_bottom * hgt) / th;
    float ds_du = (gphi . dPPdu) / sw, ds_dv = (gphi . dPPdv) / sw;
    float dt_du = zcomp(dPPdu) / th, dt_dv = zcomp(dPPdv) / th;
    float fs = abs(ds_du * du) + abs(ds_dv * dv);
    float ft = abs(dt_du * du) + abs(dt_dv * dv);
    float mask = filterstep(0, ss, fs) * (1 - filterstep(1, ss, fs))
               * (filterstep(0, tt, ft) * (1 - filterstep(1, tt, ft)));
    if (mask > 0) {
        color label = color texture(labelmap, ss, 1 - tt,
                                    ds_du * du, -dt_du * du, ds_dv * dv, -dt_dv * dv);
        cs *= mix(color(1, 1, 1), label, mask);
    }

    /* Scratches: tiled 3x around, 2x up. */
    float scratch = float texture(scratchmap, 3 * u, 2 * h,
                                  3 * du, 2 * zcomp(dPPdu) / hgt * du,
                                  0, 2 * zcomp(dPPdv) / hgt * dv,
                                  "wrap", "periodic");
    cs *= 1 - scratch_amount * clamp(scratch, 0, 1);
    return cs;
}
