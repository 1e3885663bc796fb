//! The complexity study's cost knob (issue 14): a static phase replicated `k` times.
//!
//! [`Replicated`] evaluates its phase at `k` far-apart offsets of the shader-space position and
//! averages them, so a static phase costs exactly `k` times its work at any footprint — every
//! noise, spline, pulse train and texture read of it, not only its noise (a knob on octaves is
//! mostly removed by frequency clamping, and a knob on a shader's noise alone leaves the rest
//! of its work, and every shader without noise, unscaled). The copies are independent patterns,
//! so their mean is a different but equally band-limited look. One copy is the phase itself,
//! bit for bit.

use crate::shading::{ShadingError, StaticInputs, StaticPhase, MAX_STATIC_CHANNELS};
use glam::Vec3;
use shadermap::TexelPrecision;
use sl::interp::Value;
use std::sync::Arc;

/// The shader-space offset between consecutive copies (far beyond any noise lattice or cell
/// correlation of the built-in shaders).
const COPY_OFFSET: Vec3 = Vec3::new(113.7, -71.3, 59.9);

/// Most copies (the study goes to 8).
pub const MAX_COPIES: u32 = 64;

/// `phase` evaluated `copies` times at offset positions, averaged.
pub struct Replicated {
    phase: Arc<dyn StaticPhase>,
    copies: u32,
}

impl Replicated {
    /// `phase` at `copies` (1 to [`MAX_COPIES`], clamped into that range) times its work.
    pub fn new(phase: Arc<dyn StaticPhase>, copies: u32) -> Self {
        Replicated {
            phase,
            copies: copies.clamp(1, MAX_COPIES),
        }
    }

    /// The inputs of copy `c`: the position moved by `c` offsets, everything else as it is.
    fn shifted(x: &StaticInputs, c: u32) -> StaticInputs {
        StaticInputs {
            p: x.p + COPY_OFFSET * c as f32,
            ..*x
        }
    }

    /// `out` (copy 0, already evaluated) ← the mean of every copy: copies 1.. are evaluated by
    /// `copy(c, one)` into the cleared scratch `one` (a channel left unwritten stays zero, as
    /// the renderer clears a batch) and summed into `sum`, which starts zeroed.
    fn mean_of_copies<E>(
        &self,
        out: &mut [f32],
        sum: &mut [f32],
        one: &mut [f32],
        mut copy: impl FnMut(u32, &mut [f32]) -> Result<(), E>,
    ) -> Result<(), E> {
        for c in 1..self.copies {
            one.fill(0.0);
            copy(c, one)?;
            for (s, v) in sum.iter_mut().zip(&*one) {
                *s += v;
            }
        }
        let k = self.copies as f32;
        for (o, s) in out.iter_mut().zip(&*sum) {
            *o = (*o + s) / k;
        }
        Ok(())
    }
}

impl StaticPhase for Replicated {
    fn name(&self) -> &str {
        self.phase.name()
    }

    fn channels(&self) -> &[&'static str] {
        self.phase.channels()
    }

    /// Its phase's: each copy reads the point's own inputs, shifted.
    fn pointwise(&self) -> bool {
        self.phase.pointwise()
    }

    /// Its phase's: the copies' mean lies within their range.
    fn texel_precision(&self) -> TexelPrecision {
        self.phase.texel_precision()
    }

    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        self.phase.eval(x, out);
        if self.copies == 1 {
            return;
        }
        let n = out.len().min(MAX_STATIC_CHANNELS);
        let (mut sum, mut one) = ([0.0f32; MAX_STATIC_CHANNELS], [0.0f32; MAX_STATIC_CHANNELS]);
        let copy = |c, one: &mut [f32]| {
            self.phase.eval(&Self::shifted(x, c), one);
            Ok::<(), std::convert::Infallible>(())
        };
        let _ = self.mean_of_copies(out, &mut sum[..n], &mut one[..n], copy);
    }

    fn try_eval_batch(&self, xs: &[StaticInputs], out: &mut [f32]) -> Result<(), ShadingError> {
        self.phase.try_eval_batch(xs, out)?;
        if self.copies == 1 {
            return Ok(());
        }
        let (mut sum, mut one) = (vec![0.0f32; out.len()], vec![0.0f32; out.len()]);
        let mut shifted = xs.to_vec();
        let copy = |c, one: &mut [f32]| {
            for (s, x) in shifted.iter_mut().zip(xs) {
                *s = Self::shifted(x, c);
            }
            self.phase.try_eval_batch(&shifted, one)
        };
        self.mean_of_copies(out, &mut sum, &mut one, copy)
    }

    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        self.phase.sl_parameters()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU32, Ordering};

    /// A phase of two channels that counts its evaluations.
    struct Counting(AtomicU32);

    impl StaticPhase for Counting {
        fn name(&self) -> &str {
            "counting"
        }
        fn channels(&self) -> &[&'static str] {
            &["a", "b"]
        }
        fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
            self.0.fetch_add(1, Ordering::Relaxed);
            out[0] = (x.p.x * 1.7).sin() + x.u;
            out[1] = x.p.y.cos();
        }
    }

    fn inputs() -> Vec<StaticInputs> {
        (0..5)
            .map(|i| StaticInputs {
                u: i as f32 * 0.1,
                p: Vec3::new(i as f32 * 0.3, -0.2, 0.9),
                ..StaticInputs::default()
            })
            .collect()
    }

    #[test]
    fn one_copy_is_the_phase_and_k_copies_do_k_times_its_work() {
        let xs = inputs();
        let phase = Arc::new(Counting(AtomicU32::new(0)));
        let mut alone = vec![0.0; 10];
        phase.try_eval_batch(&xs, &mut alone).unwrap();
        let mut once = vec![0.0; 10];
        Replicated::new(phase.clone(), 1)
            .try_eval_batch(&xs, &mut once)
            .unwrap();
        assert_eq!(bits(&once), bits(&alone));
        phase.0.store(0, Ordering::Relaxed);
        let eight = Replicated::new(phase.clone(), 8);
        let mut out = vec![0.0; 10];
        eight.try_eval_batch(&xs, &mut out).unwrap();
        assert_eq!(phase.0.load(Ordering::Relaxed), 8 * 5);
        // The mean of the copies, each the phase at its offset position; one point alone
        // gives what the batch gave.
        for (x, o) in xs.iter().zip(out.chunks_exact(2)) {
            let mut mean = [0.0f32; 2];
            for c in 0..8 {
                let mut one = [0.0; 2];
                phase.eval(&Replicated::shifted(x, c), &mut one);
                mean[0] += one[0] / 8.0;
                mean[1] += one[1] / 8.0;
            }
            assert!((o[0] - mean[0]).abs() < 1e-5 && (o[1] - mean[1]).abs() < 1e-5);
            let mut single = [0.0; 2];
            eight.eval(x, &mut single);
            assert_eq!(single.map(f32::to_bits), [o[0], o[1]].map(f32::to_bits));
        }
    }

    fn bits(v: &[f32]) -> Vec<u32> {
        v.iter().map(|x| x.to_bits()).collect()
    }
}
