/* Shared helpers for the include snapshot test. */
#ifndef WOODLIB_H
#define WOODLIB_H
#define RINGSCALE 4
#define SQR(x) ((x)*(x))
float ringdist(point p) {
    return sqrt(SQR(xcomp(p)) + SQR(ycomp(p)));
}
#endif
