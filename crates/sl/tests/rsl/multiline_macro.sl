/* multiline_macro.sl -- macro arguments spread over several lines. */
#define LAYER(base, top, mask) \
    mix (base, top, mask)

surface multiline_macro (color a = color (1, 0, 0), b = color (0, 0, 1);)
{
    float m = smoothstep (0.2, 0.8,
                          s);
    Ci = LAYER (a,
                b,
                m);
    Oi = 1;
}
