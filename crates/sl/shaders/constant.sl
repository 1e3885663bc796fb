/* RISpec 3.2 standard surface shader `constant`: the surface colour, unlit. */
surface
constant()
{
    Oi = Os;
    Ci = Os * Cs;
}
