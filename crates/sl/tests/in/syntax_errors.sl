/* Syntax errors are recovered from at statement boundaries. */
surface
syntax_errors()
{
    float x = ;
    float y = (1, 2);
    Ci = color (1, 0, 0)
    Oi = 1;
}
