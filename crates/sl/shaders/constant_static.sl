/* constant_static: a constant surface colour as a static phase, the SL twin of the native
 * `ConstantStatic` (crates/render/src/shading/native/checker.rs; the bowling lane's gutters,
 * lit by plastic_dynamic.sl).
 * Channel layout: channel 0, the colour Cs (three floats). */
shadermap_shader
constant_static(string shadermap_name; color surfacecolor = 1;)
{
    shadermap_store(shadermap_name, 0, surfacecolor);
}
