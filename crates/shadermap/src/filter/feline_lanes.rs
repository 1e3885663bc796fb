//! FELINE's plan for four footprints at once: [`ProbeLine::feline`]'s steps on four vector
//! lanes, for the sampler's batches of lookups.
//!
//! A plan is a chain of dependent square roots, divisions and polynomials (the ellipse, the
//! probe count, the level, the direction, the falloff) with little else to do beside it, so
//! one plan at a time waits on its own latency: an isotropic lookup on hot tiles takes about
//! 83 ns planned afresh against 35 ns with a reused plan (`examples/lookup_cost`). Four plans
//! in four lanes wait on that chain once: 67 ns a lookup, batched.
//!
//! Lane `k` does [`ProbeLine::feline`]'s IEEE operations in the same order (f64 where it
//! works in f64, no fused multiply-add, [`approx`](super::approx)'s lane functions), so its plan
//! and weights are the scalar plan's to the bit (tested below). A footprint with non-finite
//! derivatives takes the scalar plan (a single probe at the coarsest level); the probe weights
//! (`⌈n/2⌉` of them, at most four at the default budget) are built lane by lane.

use super::approx::{exp2_lanes, log2_lanes};
use super::feline::{half_weights, FelineParams, ProbeLine, ProbeSpacing, HALF_PROBES};
use super::Footprint;
use crate::pyramid::Pyramid;
use wide::{f32x4, f64x4, i32x4, CmpGe, CmpGt, CmpLt};

impl ProbeLine {
    /// [`ProbeLine::feline`] of each of `fps`, lane `k`'s weights in `halves[k]`.
    #[inline(always)]
    pub(crate) fn feline_lanes(
        pyr: &Pyramid,
        fps: [&Footprint; 4],
        params: &FelineParams,
        halves: &mut [[f32; HALF_PROBES]; 4],
    ) -> [ProbeLine; 4] {
        let (w0, h0) = (pyr.width0() as f32, pyr.height0() as f32);
        let coarsest = pyr.coarsest();
        // 1–2. The ellipse in f64 (lanes with a non-finite entry compute zeros and take the
        // scalar plan below).
        let j = fps.map(|fp| fp.texel_jacobian(w0, h0));
        let finite = j.map(|j| j.iter().all(|x| x.is_finite()));
        let j: [[f32; 4]; 4] = std::array::from_fn(|k| if finite[k] { j[k] } else { [0.0; 4] });
        let entry = |c: usize| f64x4::from(j.map(|j| j[c] as f64));
        let (ux, vx, uy, vy) = (entry(0), entry(1), entry(2), entry(3));
        let p = ((ux + vy) * (ux + vy) + (uy - vx) * (uy - vx)).sqrt();
        let q = ((ux - vy) * (ux - vy) + (uy + vx) * (uy + vx)).sqrt();
        let half = f64x4::splat(0.5);
        let (major, minor) = (half * (p + q), half * (p - q).abs());
        let lambda = major * major;
        let (a, c, b) = (ux * ux + uy * uy, vx * vx + vy * vy, ux * vx + uy * vy);
        let a_ge_c = a.cmp_ge(c);
        let (ex, ey) = (a_ge_c.blend(lambda - c, b), a_ge_c.blend(b, lambda - a));
        let single = |x: f64x4| f32x4::from(x.to_array().map(|x| x as f32));
        let major = single(major);
        let minor = single(minor).min(major);
        // 3. Clamp.
        let (one, two) = (f32x4::ONE, f32x4::splat(2.0));
        let m = minor.max(one);
        let major = major.max(m);
        // 4. Probe count, lengthening the minor axis when clamped.
        let texel = two * major / m - one;
        let max_probes = f32x4::splat(params.max_probes() as f32);
        let sparse = match params.spacing() {
            ProbeSpacing::Texel => f32x4::ZERO,
            ProbeSpacing::Minor => f32x4::from(f32::from_bits(u32::MAX)),
            ProbeSpacing::Adaptive => texel.cmp_gt(max_probes),
        };
        let f = sparse.blend(major / m, texel);
        let n = (f.min(max_probes) + f32x4::splat(0.5))
            .trunc_int()
            .max(i32x4::ONE)
            .round_float();
        let lengthened = sparse.blend(major / n, two * major / (n + one));
        let m = n.cmp_lt(f).blend(lengthened, m);
        // 5. Level.
        let beyond = m.is_nan() | m.cmp_ge(f32x4::splat((1u32 << coarsest) as f32));
        let lod = log2_lanes(m);
        // 6. Positions along the major axis.
        let spacing = two * (major - m) / (n - one);
        let len = (ex * ex + ey * ey).sqrt();
        let axis = len.cmp_gt(f64x4::ZERO);
        let dir_u = single(axis.blend(ex / len, f64x4::ONE));
        let dir_v = single(axis.blend(ey / len, f64x4::ZERO));
        let step_u = spacing * dir_u * f32x4::splat(1.0 / w0);
        let step_v = spacing * dir_v * f32x4::splat(1.0 / h0);
        // 7. Gaussian falloff.
        let c = spacing / major;
        let q = exp2_lanes(f32x4::splat(-params.alpha() * std::f32::consts::LOG2_E) * c * c);
        let q2 = q * q;
        let [beyond, n, lod, spacing, step_u, step_v, q, q2] =
            [beyond, n, lod, spacing, step_u, step_v, q, q2].map(f32x4::to_array);
        let mut lines = [ProbeLine::default(); 4];
        for (k, (line, half)) in lines.iter_mut().zip(halves).enumerate() {
            let fp = fps[k];
            let n = n[k] as u32;
            *line = if !finite[k] {
                ProbeLine::feline(pyr, fp, params, half)
            } else if beyond[k].to_bits() != 0 {
                ProbeLine::single(fp, coarsest as f32, half)
            } else if n == 1 {
                ProbeLine::single(fp, lod[k], half)
            } else {
                let sum = half_weights(n, q[k], q2[k], half);
                ProbeLine {
                    probes: n,
                    lod: lod[k],
                    centre: fp.finite_uv(),
                    step: (step_u[k], step_v[k]),
                    spacing: spacing[k],
                    inv_sum: 1.0 / sum,
                }
            };
        }
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pyramid::Wrap;
    use proptest::prelude::*;

    /// Derivatives of every kind: ordinary, zero, tiny, huge, parallel and non-finite.
    fn derivative() -> impl Strategy<Value = f32> {
        prop_oneof![
            6 => -0.05f32..0.05,
            1 => Just(0.0f32),
            1 => -1e-9f32..1e-9,
            1 => prop_oneof![Just(1e30f32), Just(-3e38f32), Just(f32::MAX)],
            1 => prop_oneof![Just(f32::NAN), Just(f32::INFINITY), Just(f32::NEG_INFINITY)],
        ]
    }

    fn spacing() -> impl Strategy<Value = ProbeSpacing> {
        prop_oneof![
            Just(ProbeSpacing::Texel),
            Just(ProbeSpacing::Minor),
            Just(ProbeSpacing::Adaptive)
        ]
    }

    proptest! {
        #[test]
        fn each_lane_is_the_scalar_plan_to_the_bit(
            d in proptest::collection::vec(derivative(), 16),
            uv in proptest::collection::vec(-2.0f32..2.0, 8),
            max_probes in 1u32..=64,
            alpha in 0.0f32..8.0,
            spacing in spacing(),
            log2_res in (0u32..=12, 0u32..=12),
        ) {
            let pyr = Pyramid::new(1 << log2_res.0, 1 << log2_res.1, 16, Wrap::Periodic, Wrap::Clamp)
                .unwrap();
            let params = FelineParams::new(max_probes, alpha).unwrap().with_spacing(spacing);
            let fps: [Footprint; 4] = std::array::from_fn(|k| {
                Footprint::new(uv[2 * k], uv[2 * k + 1], d[4 * k], d[4 * k + 1], d[4 * k + 2], d[4 * k + 3])
            });
            let mut halves = [[0.0; HALF_PROBES]; 4];
            let lanes = ProbeLine::feline_lanes(&pyr, fps.each_ref(), &params, &mut halves);
            for k in 0..4 {
                let mut half = [0.0; HALF_PROBES];
                let one = ProbeLine::feline(&pyr, &fps[k], &params, &mut half);
                let (a, b) = (lanes[k], one);
                prop_assert_eq!(a.probes, b.probes);
                let bits = |l: &ProbeLine| {
                    [l.lod, l.centre.0, l.centre.1, l.step.0, l.step.1, l.spacing, l.inv_sum]
                        .map(f32::to_bits)
                };
                prop_assert_eq!(bits(&a), bits(&b), "lane {}: {:?}", k, fps[k]);
                let used = b.probes.div_ceil(2) as usize;
                let w = |h: &[f32; HALF_PROBES]| h[..used.min(HALF_PROBES)].iter().map(|w| w.to_bits()).collect::<Vec<_>>();
                prop_assert_eq!(w(&halves[k]), w(&half));
            }
        }
    }
}
