/* A displacement shader moving P along N and recomputing N from the displaced grid. */
void nudge(output point q; float amount) {
    q += amount * normalize(N);
}

displacement
displace(float Km = .1)
{
    point p = P;
    nudge(p, Km * noise(P * 4));
    P = p;
    N = calculatenormal(P);
}
