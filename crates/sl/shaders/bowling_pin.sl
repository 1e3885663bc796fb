/* bowling_pin: the bowling pin (paper section 4 "Bowling") as one unfactored surface shader,
 * the original that bowling_pin_static.sl + plastic_dynamic.sl factor (twin of the native
 * `BowlingPinStatic` + `PlasticDynamic` shaded directly). No shadermap: the surface colour
 * (bowling_pin_color of bowling_pin.h, with the label and scratch textures) on shader-space P
 * is lit at the same point by RISpec plastic's illumination (plastic.h). Same parameters as the
 * two phases. */
#include "bowling_pin.h"
#include "plastic.h"

surface
bowling_pin(float height = .381;
            color body = color (.85, .85, .82),
                  crown = color (.88, .84, .72),
                  base = color (.45, .45, .43),
                  stripe = color (.70, .03, .03);
            float label_half_angle = .55, label_bottom = .30,
                  label_height = .16, scratch_amount = .35;
            string labelmap = "pin_label.png",
                   scratchmap = "pin_scratches.png";
            float Ka = 1, Kd = .5, Ks = .5, roughness = .1;
            color specularcolor = 1; )
{
    color pin = bowling_pin_color(transform("shader", P),
                                  vtransform("shader", dPdu), vtransform("shader", dPdv),
                                  height, body, crown, base, stripe,
                                  label_half_angle, label_bottom, label_height,
                                  scratch_amount, labelmap, scratchmap);

    /* ----- STATIC/DYNAMIC BOUNDARY: the surface colour crosses it ----- */
    Oi = 1;
    Ci = plastic_illumination(pin, Ka, Kd, Ks, roughness, specularcolor);
}
