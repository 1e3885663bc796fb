/* checker_static: a checkerboard of checks_u x checks_v squares over (u, v) in [0, 1]^2 (the
 * filter torture test), the SL twin of the native `CheckerStatic`
 * (crates/scenes/src/native/checker.rs, whose module doc derives the filter): with
 * filtered != 0 the box filter over (du, dv) of the exclusive or fa + fb - 2*fa*fb of two square
 * waves of period two squares (filteredpulsetrain), else the exact pattern (the ground truth);
 * the native built-ins in the native operation order, so the twin is bit-identical.
 * Channel layout: 0-2 Cs = mix(a, b, checker) (a on the (0, 0) square). */
shadermap_shader
checker_static(string shadermap_name;
               float checks_u = 8, checks_v = 8;
               color a = 0, b = 1;
               float filtered = 1;)
{
    float t;
    if (filtered != 0) {
        float wu = filteredpulsetrain(1, 2, u * checks_u, du * checks_u);
        float wv = filteredpulsetrain(1, 2, v * checks_v, dv * checks_v);
        t = wu + wv - 2 * wu * wv;
    } else {
        t = mod(floor(u * checks_u) + floor(v * checks_v), 2);
    }
    shadermap_store(shadermap_name, 0, mix(a, b, t));
}
