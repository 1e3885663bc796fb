/* rsllib.h -- small helpers in the style of public RSL libraries. */
#ifndef RSLLIB_H
#define RSLLIB_H 1

#define MINFILTWIDTH 1.0e-6
#define filterwidth_point(p) (max(sqrt(area(p)), MINFILTWIDTH))
#define blend(a, b, x) ((a) * (1 - (x)) + (b) * (x))

/* Fractional Brownian motion with a uniform octave count. */
float fBm (point p; uniform float octaves, lacunarity, gain)
{
    varying float sum = 0, amp = 1;
    varying point pp = p;
    uniform float i;
    for (i = 0; i < octaves; i += 1) {
        sum += amp * snoise(pp);
        amp *= gain;
        pp *= lacunarity;
    }
    return sum;
}
#endif
