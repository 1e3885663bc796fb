/* A static phase must not see the camera, lights or time. */
shadermap_shader
bad_static(string map = "m"; float Kd = .5)
{
    color c = Kd * diffuse(N);
    vector v = I;
    float f = time;
    point e = E;
    illuminance (P) {
        c += Cl;
    }
    color s = color shadermap(map, 0);
    shadermap_store(map, 0, c);
}
