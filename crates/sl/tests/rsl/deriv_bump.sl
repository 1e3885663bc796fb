/* deriv_bump.sl -- Deriv of points and colours; a surface that moves P and N (bump). */
surface deriv_bump (float Km = 0.05; float freq = 8;)
{
    float h = Km * noise (P * freq);
    vector dPds = Deriv (P, s);
    color dCds = Deriv (Cs * h, s);
    P += h * normalize (N);
    N = calculatenormal (P);
    normal Nf = faceforward (normalize (N), I);
    Ci = Cs * (diffuse (Nf) + length (dPds) * 0) + dCds * 0;
    Oi = 1;
}
