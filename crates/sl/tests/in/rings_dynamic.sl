/* rings_dynamic: the dynamic phase of rings (Appendix A of Jones, Perry & Callahan 2001). */
surface
rings_dynamic(string shadermap_name;
              float Ks = .6, Kd = .6,
              roughness = .1;
              color specularcolor = 1;)
{
    normal Nf;
    float dist;

    /* Reconstruct the intermediate results from the */
    /* shadermap. As in the texture function, (u,v) for */
    /* the current point is an implicit argument to the */
    /* shadermap function. shadermap is responsible */
    /* for performing the anisotropic filter of the */
    /* shadermap data as well as handling the on-demand */
    /* generation of that data. */
    dist = float shadermap(shadermap_name, 0);
    Ci = color shadermap(shadermap_name, 1);

    /* Complete the shader computation */
    Nf = faceforward(normalize(N),I);
    Ci *= Kd*diffuse(Nf);
    Ci += dist * specularcolor * Ks *
            specular(Nf,-normalize(I),roughness);
}
