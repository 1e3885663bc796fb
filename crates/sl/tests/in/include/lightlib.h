/* A library mixing static and dynamic helpers. */
color shade(color base; normal Nn) {
    return base * diffuse(faceforward(normalize(Nn), I));
}
float ring(point p) {
    float d = sqrt(xcomp(p) * xcomp(p) + ycomp(p) * ycomp(p));
    return d - floor(d);
}
