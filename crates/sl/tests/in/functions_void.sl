/* Void functions are statements, not values; displacement shaders write P and N. */
void nudge(output point q; float amount) {
    q += amount * normalize(N);
}

displacement
functions_void(float Km = .1)
{
    point p = P;
    nudge(p, Km * noise(P * 4));
    float bad = nudge(p, 1) + 1;
    P = p;
    N = calculatenormal(P);
}
