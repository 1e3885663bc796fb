/* rings_static: the static phase of rings (Appendix A of Jones, Perry & Callahan 2001).
 * The page layout of the paper splits this listing; this is the listing rejoined. Its output
 * (dist, Ci) is stored in the shadermap named by shadermap_name at the implicit (u,v). */
shadermap_shader
rings_static(string shadermap_name;
              color lightwood = color (.69, .44, .25),
              darkwood = color (.35, .22, .08); )
{
    point PP;
    float dist;

    PP = transform("shader", P);
    dist = sqrt(xcomp(PP)*xcomp(PP) +
               ycomp(PP)*ycomp(PP));
    dist -= floor(dist);

    Ci = mix(lightwood, darkwood, dist);

    /* Store intermediate results in the shadermap. */
    /* The (u,v) location to store the data at is an */
    /* implicit argument. */
    shadermap_store(shadermap_name, 0, dist);
    shadermap_store(shadermap_name, 1, Ci);
}
