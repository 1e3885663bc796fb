/* granite_speckle.sl -- turbulence plus random colour flecks, angles in PI units. */
#include "rsllib.h"

surface granite_speckle (float Ks = .3, roughness = .2; uniform float octaves = 4;)
{
    point PP = transform ("shader", P) * 6;
    float g = fBm (PP, octaves, 2, 0.5);
    color fleck = color random ();
    float a = atan (ycomp (PP), xcomp (PP)) / (2 * PI);
    normal Nf = faceforward (normalize (N), I);
    color base = mix (Cs, fleck, step (0.8, abs (g) + 0.1 * a));
    Ci = base * diffuse (Nf) + Ks * specular (Nf, -normalize (I), roughness);
    Oi = 1;
}
