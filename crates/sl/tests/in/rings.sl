/* The rings shader of Appendix A of Jones, Perry & Callahan (2001), with the printed
 * declaration `normal NF;` corrected to `normal Nf;`. */
surface
rings(float Ks = .6, Kd = .6,
       roughness = .1;
       color lightwood = color (.69, .44, .25),
       darkwood = color (.35, .22, .08),
       specularcolor = 1; )
{
    point PP;
    float dist;
    normal Nf;

    /* Transform position P to local shader space.          */
    PP = transform("shader", P);

    /* Find the distance from PP to the line z = 0.          */
    dist = sqrt(xcomp(PP)*xcomp(PP) +
               ycomp(PP)*ycomp(PP));

    /* Make rings from fractional part of dist...          */
    dist -= floor(dist);
    /* ...and use it to linearly blend wood colors.        */
    Ci = mix(lightwood, darkwood, dist);

    /* ----- STATIC/DYNAMIC BOUNDARY -----          */

    /* Multiply this color by the diffuse lighting.          */
    Nf = faceforward (normalize(N), I);
    Ci *= Kd*diffuse(Nf);

    /* Add the specular highlight, attenuated by ring      */
    /* position. Darker areas have brighter specular      */
    /* highlights.                                          */
    Ci += dist * specularcolor * Ks *
           specular(Nf, -normalize(I), roughness);
}
