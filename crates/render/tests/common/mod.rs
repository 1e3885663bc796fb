//! Shared by the SL-twin tests and the `sl_vs_native` bench: the static inputs of one tile of an
//! object's shadermap, as the renderer's producer computes them (the surface in its reference
//! pose at each texel centre, in shader space, with the level's texel spacing).

use render::scene::Object;
use render::shading::StaticInputs;

/// The texel centres of the `n`×`n` tile whose first texel is (`i0`, `j0`) of level `level` of
/// `obj`'s shadermap, row-major (rows of equal v, as a producer's tile).
pub fn tile_inputs(obj: &Object, level: u32, (i0, j0): (u32, u32), n: u32) -> Vec<StaticInputs> {
    let map = &obj.binding.shadermap;
    let (w, h) = ((map.width >> level).max(1), (map.height >> level).max(1));
    let (du, dv) = (1.0 / w as f32, 1.0 / h as f32);
    let t = &obj.binding.shader_from_object;
    (0..n * n)
        .map(|k| {
            let (i, j) = (i0 + k % n, j0 + k / n);
            let (u, v) = ((i as f32 + 0.5) * du, (j as f32 + 0.5) * dv);
            let sp = obj.surface.eval(u, v);
            StaticInputs {
                u,
                v,
                p: t.transform_point(sp.p),
                n: t.transform_normal(sp.n).normalize_or_zero(),
                dpdu: t.transform_vector(sp.dpdu),
                dpdv: t.transform_vector(sp.dpdv),
                du,
                dv,
            }
        })
        .collect()
}
