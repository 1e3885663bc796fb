/* constant_static: a uniform colour as a static phase (the bowling gutters), the SL twin of the
 * native `ConstantStatic` (crates/scenes/src/native/checker.rs). Channel layout: 0-2 Cs
 * (constantcolor; the native has no default, the SL one is white). */
shadermap_shader
constant_static(string shadermap_name; color constantcolor = 1)
{
    shadermap_store(shadermap_name, 0, constantcolor);
}
