/* concat_names.sl -- string concatenation of constants. */
surface concat_names (float Kd = 1;)
{
    string space = concat ("sha", "der");
    point PP = transform (space, P);
    Ci = Kd * color (noise (PP));
    Oi = 1;
}
