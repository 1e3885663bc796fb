//! The lighting of the plastic family (`plastic`, `glossy`, `rings`): a [`Lit`] dynamic
//! phase turns its channels and the lights' `diffuse(Nf)` and `specular(Nf, V, roughness)` sums
//! into `Ci`; [`shade_one`] lights one sample, [`shade_batch`] a batch four samples at a time
//! (`sl::stdlib::diffuse_specular_samples`, lanes being samples), the rest one by one, and
//! [`lit_shading!`] writes both into a phase's `impl DynamicPhase`.
//!
//! Each sample gets exactly the bits `diffuse_specular` gives it alone, so a phase's batch and
//! its per-sample `shade` agree to the bit whatever the batch (tested below), and the native
//! phases stay bit-identical to their SL twins.

use glam::Vec3;
use render::shading::DynamicInputs;
use sl::stdlib::{diffuse_specular, diffuse_specular_samples, faceforward};

/// A dynamic phase of the plastic family.
pub trait Lit {
    /// The specular roughness.
    fn roughness(&self) -> f32;
    /// `Ci` at sample `x` from its channels `s` and the lights' diffuse and specular sums.
    fn lit(&self, x: &DynamicInputs, s: &[f32], diffuse: Vec3, specular: Vec3) -> Vec3;
}

/// The `shade` and `try_shade_batch` of a [`Lit`] phase, for its `impl DynamicPhase`.
macro_rules! lit_shading {
    () => {
        #[inline]
        fn shade(&self, x: &DynamicInputs, s: &[f32]) -> Vec3 {
            super::highlights::shade_one(self, x, s)
        }

        /// Four samples at a time ([`super::highlights::shade_batch`]), bit for bit `shade`.
        fn try_shade_batch(
            &self,
            xs: &[DynamicInputs],
            statics: &[f32],
            out: &mut [Vec3],
        ) -> Result<(), render::shading::ShadingError> {
            super::highlights::shade_batch(self, xs, statics, out);
            Ok(())
        }
    };
}
pub(crate) use lit_shading;

/// The forward-facing normal `Nf = faceforward(normalize(N), I)` and view `V = −normalize(I)`
/// of a sample: what the plastic family lights with.
#[inline]
fn facing(x: &DynamicInputs) -> (Vec3, Vec3) {
    (
        faceforward(x.n.normalize_or_zero(), x.i, x.ng),
        -x.i.normalize_or_zero(),
    )
}

/// `Ci` of one sample.
#[inline]
pub fn shade_one(phase: &(impl Lit + ?Sized), x: &DynamicInputs, s: &[f32]) -> Vec3 {
    let (nf, v) = facing(x);
    let (d, sp) = diffuse_specular(x.lights, nf, v, phase.roughness());
    phase.lit(x, s, d, sp)
}

/// `Ci` of every sample of a batch into `out`, row k of `statics` being sample k's channels.
pub fn shade_batch(
    phase: &(impl Lit + ?Sized),
    xs: &[DynamicInputs],
    statics: &[f32],
    out: &mut [Vec3],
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
            phase.roughness(),
        );
        for (k, (d, s)) in lit.into_iter().enumerate() {
            let i = 4 * c + k;
            out[i] = phase.lit(&xs[i], rows(i), d, s);
        }
    }
    for i in four..xs.len() {
        out[i] = shade_one(phase, &xs[i], rows(i));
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
