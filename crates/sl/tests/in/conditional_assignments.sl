/* Both operands of ?:, && and || are evaluated, so assignments there are rejected. */
surface
conditional_assignments()
{
    float a = 0, b = 0;
    float c = (s > 0.5) ? (a = 1) : 2;
    if (s > 0 && (b = 1) > 0)
        a = 2;
    float ok = (s > 0.5) ? a : b;
}
