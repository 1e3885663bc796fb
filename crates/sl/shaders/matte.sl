/* RISpec 3.2 standard surface shader `matte`: ambient plus Lambertian diffuse. */
surface
matte(float Ka = 1, Kd = 1;)
{
    normal Nf = faceforward(normalize(N), I);
    Oi = Os;
    Ci = Os * Cs * (Ka * ambient() + Kd * diffuse(Nf));
}
