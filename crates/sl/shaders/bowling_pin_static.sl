/* bowling_pin_static: the static phase of the bowling pin (paper section 4 "Bowling"), the SL
 * twin of the native `BowlingPinStatic` (crates/scenes/src/native/bowling_pin.rs);
 * the colour is computed by bowling_pin.h (regions, label and scratch textures). The dynamic
 * phase is plastic_dynamic.sl.
 * Channel layout: channel 0, the colour Cs (three floats Cs.r, Cs.g, Cs.b).
 * The static phase's P, dPdu, dPdv are already in shader space. Texture names resolve on the
 * scene's texture search path (the pin's are in crates/render/data/textures). */
#include "bowling_pin.h"

shadermap_shader
bowling_pin_static(string shadermap_name;
                   float height = .381;
                   color body = color (.85, .85, .82),
                         crown = color (.88, .84, .72),
                         base = color (.45, .45, .43),
                         stripe = color (.70, .03, .03);
                   float label_half_angle = .55, label_bottom = .30,
                         label_height = .16, scratch_amount = .35;
                   string labelmap = "pin_label.png",
                          scratchmap = "pin_scratches.png"; )
{
    shadermap_store(shadermap_name, 0,
                    bowling_pin_color(P, dPdu, dPdv, height, body, crown, base, stripe,
                                      label_half_angle, label_bottom, label_height,
                                      scratch_amount, labelmap, scratchmap));
}
