/* surface_writes_p.sl -- a surface shader that offsets P and recomputes N. */
surface surface_writes_p (float amp = 0.1;)
{
    P = P + amp * N * noise (P);
    N = normalize (calculatenormal (P));
    Ci = Cs * max (0, N . normalize (-I));
    Oi = 1;
}
