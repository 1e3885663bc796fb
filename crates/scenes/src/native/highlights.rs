//! The lighting of the plastic family (`plastic`, `glossy`, `rings`, the bowling ball) over a
//! batch of samples: `diffuse(Nf)` and `specular(Nf, V, roughness)` four samples at a time
//! (`sl::stdlib::diffuse_specular_samples`, lanes being samples), the rest one by one.
//!
//! Each sample gets exactly the bits `diffuse_specular` gives it alone, so a phase's batch and
//! its per-sample `shade` agree to the bit whatever the batch (tested below), and the native
//! phases stay bit-identical to their SL twins.

use glam::Vec3;
use render::shading::DynamicInputs;
use sl::stdlib::{diffuse_specular, diffuse_specular_samples, faceforward};

/// The forward-facing normal `Nf = faceforward(normalize(N), I)` and view `V = −normalize(I)`
/// of a sample: what the plastic family lights with.
#[inline]
pub fn facing(x: &DynamicInputs) -> (Vec3, Vec3) {
    (
        faceforward(x.n.normalize_or_zero(), x.i, x.ng),
        -x.i.normalize_or_zero(),
    )
}

/// `out[k] = shade(xs[k], row k of statics, diffuse, specular)` for every sample of a batch,
/// the diffuse and specular sums at its `facing` normal and view with `roughness`.
pub fn shade_lit_batch(
    xs: &[DynamicInputs],
    statics: &[f32],
    out: &mut [Vec3],
    roughness: f32,
    shade: impl Fn(&DynamicInputs, &[f32], Vec3, Vec3) -> Vec3,
) {
    let row = statics.len().checked_div(xs.len()).unwrap_or(0);
    let rows = |k: usize| &statics[k * row..(k + 1) * row];
    let four = xs.len() / 4 * 4;
    for (c, chunk) in xs[..four].chunks_exact(4).enumerate() {
        let faced: [(Vec3, Vec3); 4] = std::array::from_fn(|k| facing(&chunk[k]));
        let lit = diffuse_specular_samples(
            std::array::from_fn(|k| chunk[k].lights),
            faced.map(|f| f.0),
            faced.map(|f| f.1),
            roughness,
        );
        for (k, (d, s)) in lit.into_iter().enumerate() {
            let i = 4 * c + k;
            out[i] = shade(&xs[i], rows(i), d, s);
        }
    }
    for i in four..xs.len() {
        let (nf, v) = facing(&xs[i]);
        let (d, s) = diffuse_specular(xs[i].lights, nf, v, roughness);
        out[i] = shade(&xs[i], rows(i), d, s);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::native::{GlossyDynamic, PlasticDynamic, RingsDynamic};
    use glam::Vec2;
    use render::shading::DynamicPhase;
    use sl::stdlib::LightSample;

    /// Batches of 0 to 9 samples with scattered normals, views and lights: the batch equals
    /// the per-sample `shade` of every phase that uses it, to the bit.
    #[test]
    fn batches_equal_sample_by_sample_shading() {
        let lights: Vec<LightSample> = (0..5)
            .map(|j| LightSample {
                cl: Vec3::new(1.0, 0.9, 0.8) * (j as f32 + 0.5),
                l: Vec3::new(j as f32 - 2.0, 1.5 - j as f32 * 0.7, 3.0),
                ambient: j == 0,
            })
            .collect();
        let phases: Vec<Box<dyn DynamicPhase>> = vec![
            Box::new(GlossyDynamic::default()),
            Box::new(PlasticDynamic::default()),
            Box::new(RingsDynamic::default()),
        ];
        for n in 0..10 {
            let xs: Vec<DynamicInputs> = (0..n)
                .map(|k| {
                    let t = k as f32 * 0.37;
                    DynamicInputs {
                        p: Vec3::new(t, 1.0 - t, 0.2),
                        n: Vec3::new(t.sin(), t.cos(), 0.5 + t).normalize(),
                        ng: Vec3::Z,
                        i: Vec3::new(0.3 - t, -1.0, -2.0 + t),
                        uv: Vec2::new(t, 1.0 - t),
                        lights: &lights,
                        seed: 0,
                    }
                })
                .collect();
            let statics: Vec<f32> = (0..n * 4).map(|k| (k % 7) as f32 / 7.0).collect();
            for phase in &phases {
                let mut out = vec![Vec3::NAN; n];
                phase.try_shade_batch(&xs, &statics, &mut out).unwrap();
                for (k, x) in xs.iter().enumerate() {
                    assert_eq!(
                        out[k],
                        phase.shade(x, &statics[4 * k..4 * k + 4]),
                        "{} sample {k} of {n}",
                        phase.name()
                    );
                }
            }
        }
    }
}
