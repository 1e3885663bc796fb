/* Several independent errors are reported in one run. */
surface
type_errors(float Kd = .5; string name = "x")
{
    color c = 1;
    point p = P;
    float f = c;
    c = p;
    f = name + 1;
    f = p . c;
    undefinedfn(1);
    f = sqrt(1, 2);
    I = p;
    uniform float u = s;
    if (s > 0) {
        Kd = 1;
    }
    f = nosuchvar;
}
