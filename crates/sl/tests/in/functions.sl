/* User functions (overloads, output parameters, nested functions with extern), loops with
 * break/continue, ternaries, arrays and includes. */
#include "woodlib.h"

float accumulate(float n; output float count) {
    float total = 0;
    float i;
    for (i = 0; i < n; i += 1) {
        if (i == 2)
            continue;
        if (i > 5)
            break;
        total += i;
        count += 1;
    }
    return total;
}

surface
functions(float Ks = .5; color tint = color "hsv" (0.1, 0.5, 1))
{
    float count = 0;
    float weights[3] = {0.25, 0.5, 0.25};
    float d = ringdist(transform("shader", P)) * RINGSCALE;
    float scale = 2;
    float twice(float x) {
        extern float scale;
        return x * scale;
    }
    float t = accumulate(floor(s * 10), count);
    float w = weights[1] + twice(t);
    color base = mix(tint, color(1, 1, 1), mod(d, 1));
    base *= (w > 1) ? 1 : 0.5;
    Ci = base * spline(s, 0, 0, 1, 0, 0) + count * Ks;
    Oi = Os;
}
