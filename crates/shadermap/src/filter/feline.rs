//! FELINE: Fast Elliptical Lines (McCormack, Perry, Farkas, Jouppi 1999), exactly as DESIGN.md §5.
//!
//! Steps, in level-0 texels:
//! 1. non-finite derivatives → one trilinear probe at the coarsest level;
//! 2. the footprint ellipse ([`Ellipse`](super::Ellipse)): major radius `M`, minor `m`, major direction;
//! 3. clamp `m = max(m, 1)`, `M = max(M, m)`;
//! 4. probes `f = 2M/m − 1`, `n = clamp(round(f), 1, max_probes)`; if `n < f`, lengthen the
//!    minor axis `m = 2M/(n+1)` (trading aliasing for blur). With [`ProbeSpacing::Minor`]
//!    (not the paper's; studied by `shadermaps compare`) `f = M/m` and `m = M/n`, so the
//!    probes sit one minor diameter apart: half as many;
//! 5. level `LOD = log2(m)`; at or beyond the coarsest level, use it with `n = 1`;
//! 6. probe `k` at `t = k − (n−1)/2` along the major axis, spacing `2(M−m)/(n−1)`, so the end
//!    probes sit at `±(M−m)` and the spacing is one texel at `LOD` (two with `Minor`);
//! 7. weights `exp(−α·d²)`, `d` = distance from the centre over `M`, normalized (the exp and
//!    the log2 of step 5 are the crate's polynomial approximations, within 5e-7 relative and
//!    2e-5 absolute);
//! 8. each probe is trilinear at `LOD` (done by the sampler).

use super::ellipse::Axes;
use super::{approx, Footprint};
use crate::error::Error;
use crate::pyramid::Pyramid;

/// Largest `max_probes` a FELINE filter accepts.
pub const MAX_PROBES: usize = 64;

/// How densely FELINE's probes cover the footprint's major axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ProbeSpacing {
    /// FELINE's `2M/m − 1` probes, one texel apart at the level used: neighbouring trilinear
    /// probes overlap by half, so their sum weighs the line evenly (the paper's).
    #[default]
    Texel,
    /// `M/m` probes, one minor diameter (two texels at the level) apart: about half the probes;
    /// neighbouring probes' supports only touch, so texels between probes weigh less.
    Minor,
    /// `Texel` where the budget holds its `2M/m − 1` probes, `Minor` where `Texel` would have
    /// to lengthen the minor axis (grazing footprints), which keeps a finer level there.
    Adaptive,
}

impl ProbeSpacing {
    /// Lower-case name: `texel` or `minor`.
    pub fn name(self) -> &'static str {
        match self {
            ProbeSpacing::Texel => "texel",
            ProbeSpacing::Minor => "minor",
            ProbeSpacing::Adaptive => "adaptive",
        }
    }
}

/// The default [`FelineParams::level_blend`].
const DEFAULT_LEVEL_BLEND: f32 = 0.5;

/// FELINE's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FelineParams {
    max_probes: u32,
    alpha: f32,
    spacing: ProbeSpacing,
    level_blend: f32,
}

impl Default for FelineParams {
    /// 8 probes at most (the knee of the probe-budget study: on the paper's Bowling shot 8
    /// probes are 0.04 dB below 16, 4 probes 0.35 dB; see the renderer's ARCHITECTURE.md),
    /// Gaussian falloff α = 2, levels blended over the middle half of each level interval
    /// (within 0.21 dB of trilinear probes on the paper's shots for 19–22% fewer static
    /// evaluations; ARCHITECTURE.md).
    fn default() -> Self {
        FelineParams {
            max_probes: 8,
            alpha: 2.0,
            spacing: ProbeSpacing::Texel,
            level_blend: DEFAULT_LEVEL_BLEND,
        }
    }
}

impl FelineParams {
    /// Parameters with at most `max_probes` probes (1 to [`MAX_PROBES`]) and Gaussian falloff
    /// `alpha` (finite, ≥ 0), the default spacing and level blend.
    pub fn new(max_probes: u32, alpha: f32) -> Result<Self, Error> {
        if max_probes == 0 || max_probes as usize > MAX_PROBES {
            return Err(Error::InvalidFilter(format!(
                "FELINE max probes {max_probes} outside 1..={MAX_PROBES}"
            )));
        }
        if !(alpha.is_finite() && alpha >= 0.0) {
            return Err(Error::InvalidFilter(format!("FELINE alpha {alpha}")));
        }
        Ok(FelineParams {
            max_probes,
            alpha,
            spacing: ProbeSpacing::default(),
            level_blend: DEFAULT_LEVEL_BLEND,
        })
    }

    /// The same parameters with probes blending two levels over the fraction `blend` of each
    /// level-of-detail interval (see [`FelineParams::level_blend`]): 1 is the paper's
    /// trilinear probe, 0 reads the nearest level alone. In [0, 1].
    pub fn with_level_blend(self, blend: f32) -> Result<Self, Error> {
        if !(0.0..=1.0).contains(&blend) {
            return Err(Error::InvalidFilter(format!(
                "FELINE level blend {blend} outside 0..=1"
            )));
        }
        Ok(FelineParams {
            level_blend: blend,
            ..self
        })
    }

    /// The same parameters with probes spaced by `spacing`.
    pub fn with_spacing(self, spacing: ProbeSpacing) -> Self {
        FelineParams { spacing, ..self }
    }

    /// How densely the probes cover the major axis.
    pub fn spacing(&self) -> ProbeSpacing {
        self.spacing
    }

    /// Most probes per lookup.
    pub fn max_probes(&self) -> u32 {
        self.max_probes
    }

    /// Gaussian falloff α.
    pub fn alpha(&self) -> f32 {
        self.alpha
    }

    /// The fraction of each level-of-detail interval over which a probe blends its two levels
    /// (GPUs' "brilinear" filtering): at fractional level `f`, the coarser level's weight is
    /// `clamp((f − (1 − b)/2) / b, 0, 1)`, so near either level a probe reads that level alone.
    /// 1 is the paper's trilinear probe; smaller reads fewer texels and produces fewer tiles of
    /// the level it skips, a little sharper below the band and a little blurrier above it.
    /// Default 0.5.
    pub fn level_blend(&self) -> f32 {
        self.level_blend
    }
}

/// Half of [`MAX_PROBES`]: how many distinct weights a symmetric plan has at most.
pub(crate) const HALF_PROBES: usize = MAX_PROBES / 2;

/// Where FELINE's probes go and how much each weighs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FelinePlan {
    /// Number of probes `n`.
    pub probes: u32,
    /// Level of detail `log2(m)` (clamped to the coarsest level).
    pub lod: f32,
    /// (u, v) of the ellipse centre.
    pub centre: (f32, f32),
    /// (u, v) offset from one probe to the next.
    pub step: (f32, f32),
    /// Probe spacing in level-0 texels (`2(M−m)/(n−1)`, 0 for one probe).
    pub spacing: f32,
    /// Normalized weights; only the first `probes` are meaningful.
    pub weights: [f32; MAX_PROBES],
}

impl FelinePlan {
    /// Plan the probes of one lookup: the sampler's plan with its weights normalized.
    pub fn new(pyr: &Pyramid, fp: &Footprint, params: &FelineParams) -> FelinePlan {
        let mut half = [0.0; HALF_PROBES];
        let line = ProbeLine::feline(pyr, fp, params, &mut half);
        let mut weights = [0.0; MAX_PROBES];
        for (k, w) in weights[..line.probes as usize].iter_mut().enumerate() {
            *w = line.weight(&half, k as u32) * line.inv_sum;
        }
        FelinePlan {
            probes: line.probes,
            lod: line.lod,
            centre: line.centre,
            step: line.step,
            spacing: line.spacing,
            weights,
        }
    }

    /// (u, v) of probe `k`.
    #[inline(always)]
    pub fn position(&self, k: u32) -> (f32, f32) {
        position(self.centre, self.step, self.probes, k)
    }
}

/// (u, v) of probe `k` of `n` along `step` from `centre`.
#[inline(always)]
fn position(centre: (f32, f32), step: (f32, f32), n: u32, k: u32) -> (f32, f32) {
    let t = k as f32 - 0.5 * (n - 1) as f32;
    (centre.0 + t * step.0, centre.1 + t * step.1)
}

/// The plan the sampler executes: FELINE's (or trilinear's single) probes with *unnormalized*
/// weights, stored once per distance from the centre (`half[j]`, the weight of the probes
/// `j` or `j + ½` steps from the centre, `half[0] = 1`), and the factor `inv_sum` that
/// normalizes them, applied once to the lookup's sum. Computed in place (the weights go into
/// the caller's array and only the `⌈n/2⌉` used are written), with [`approx`](super::approx)'s
/// `log2` and `exp2` instead of libm.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct ProbeLine {
    pub(crate) probes: u32,
    pub(crate) lod: f32,
    pub(crate) centre: (f32, f32),
    pub(crate) step: (f32, f32),
    pub(crate) spacing: f32,
    /// 1 / (sum of the `probes` weights).
    pub(crate) inv_sum: f32,
}

impl ProbeLine {
    /// One probe at `lod` at the footprint's centre.
    #[inline(always)]
    pub(crate) fn single(fp: &Footprint, lod: f32, half: &mut [f32; HALF_PROBES]) -> ProbeLine {
        half[0] = 1.0;
        ProbeLine {
            probes: 1,
            lod,
            centre: fp.finite_uv(),
            step: (0.0, 0.0),
            spacing: 0.0,
            inv_sum: 1.0,
        }
    }

    /// A trilinear lookup: one probe at log2 of the major radius (the coarsest level for
    /// non-finite derivatives).
    #[inline(always)]
    pub(crate) fn trilinear(
        pyr: &Pyramid,
        fp: &Footprint,
        half: &mut [f32; HALF_PROBES],
    ) -> ProbeLine {
        let (w0, h0) = (pyr.width0() as f32, pyr.height0() as f32);
        let coarsest = pyr.coarsest();
        let lod = match Axes::from_jacobian(fp.texel_jacobian(w0, h0)) {
            Some(e) if e.major.max(1.0) < (1u32 << coarsest) as f32 => {
                approx::log2(e.major.max(1.0))
            }
            _ => coarsest as f32,
        };
        Self::single(fp, lod, half)
    }

    /// FELINE's probes, exactly as the module's steps.
    #[inline(always)]
    pub(crate) fn feline(
        pyr: &Pyramid,
        fp: &Footprint,
        params: &FelineParams,
        half: &mut [f32; HALF_PROBES],
    ) -> ProbeLine {
        let (w0, h0) = (pyr.width0() as f32, pyr.height0() as f32);
        let coarsest = pyr.coarsest();
        // 1–2. Ellipse, or the coarsest level for non-finite derivatives.
        let Some(e) = Axes::from_jacobian(fp.texel_jacobian(w0, h0)) else {
            return Self::single(fp, coarsest as f32, half);
        };
        // 3. Clamp.
        let mut m = e.minor.max(1.0);
        let major = e.major.max(m);
        // 4. Probe count, lengthening the minor axis when clamped.
        let texel = 2.0 * major / m - 1.0;
        let minor = match params.spacing {
            ProbeSpacing::Texel => false,
            ProbeSpacing::Minor => true,
            ProbeSpacing::Adaptive => texel > params.max_probes as f32,
        };
        let f = if minor { major / m } else { texel };
        // round(min(f, max)) without a libm call: f ≥ 1 (M ≥ m) and at most 64 after the min,
        // where f + 0.5 truncates exactly to round-half-up (the only rounding of the sum is
        // across a power of two, which it cannot carry past an integer). NaN (infinite M)
        // takes max_probes, and step 5 sends it to the coarsest level.
        let n = (((f.min(params.max_probes as f32)) + 0.5) as u32).max(1) as f32;
        if n < f {
            m = if minor {
                major / n
            } else {
                2.0 * major / (n + 1.0)
            };
        }
        // 5. Level: log2(m) < coarsest exactly when m < 2^coarsest.
        if m.is_nan() || m >= (1u32 << coarsest) as f32 {
            return Self::single(fp, coarsest as f32, half);
        }
        let lod = approx::log2(m);
        let n = n as u32;
        if n == 1 {
            return Self::single(fp, lod, half);
        }
        // 6. Positions along the major axis.
        let spacing = 2.0 * (major - m) / (n - 1) as f32;
        let dir = e.dir();
        // W0 and H0 are powers of two, so multiplying by their reciprocals is dividing, exactly.
        let step = (spacing * dir[0] * (1.0 / w0), spacing * dir[1] * (1.0 / h0));
        // 7. Gaussian weights on distance over M, relative to the central probe(s): probe
        // `j` (odd n) or `j + ½` (even n) steps out weighs q^(j²) or q^(j² + j), with
        // q = exp(−α·(spacing/M)²), by the recurrence w(j+1) = w(j)·r(j), r(j+1) = r(j)·q²
        // (r(0) = q for odd n, q² for even). Every factor is at most 1, so nothing overflows,
        // the largest weight is 1 and the sum is at least 1.
        let c = spacing / major;
        let q = approx::exp2(-params.alpha * std::f32::consts::LOG2_E * c * c);
        let sum = half_weights(n, q, q * q, half);
        ProbeLine {
            probes: n,
            lod,
            centre: fp.finite_uv(),
            step,
            spacing,
            inv_sum: 1.0 / sum,
        }
    }

    /// Index in `half` of probe `k`'s weight: its distance from the centre in steps, rounded
    /// down.
    #[inline(always)]
    pub(crate) fn weight_index(&self, k: u32) -> usize {
        ((2 * k as i32 - (self.probes as i32 - 1)).unsigned_abs() >> 1) as usize & (HALF_PROBES - 1)
    }

    /// Unnormalized weight of probe `k`.
    #[inline(always)]
    pub(crate) fn weight(&self, half: &[f32; HALF_PROBES], k: u32) -> f32 {
        half[self.weight_index(k)]
    }
}

/// The distinct weights of `n` probes with falloff `q` (`q2 = q²`) into `half` (step 7's
/// recurrence); returns the sum of all `n` weights.
#[inline(always)]
pub(crate) fn half_weights(n: u32, q: f32, q2: f32, half: &mut [f32; HALF_PROBES]) -> f32 {
    let distinct = n.div_ceil(2) as usize;
    let (mut w, mut r) = (1.0f32, if n % 2 == 1 { q } else { q2 });
    let mut sum = 0.0f32;
    for h in &mut half[..distinct.min(HALF_PROBES)] {
        *h = w;
        sum += w;
        w *= r;
        r *= q2;
    }
    // Every distinct weight stands for two probes except the centre of an odd run.
    2.0 * sum - if n % 2 == 1 { 1.0 } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::Ellipse;
    use crate::pyramid::Wrap;
    use proptest::prelude::*;

    fn pyr() -> Pyramid {
        Pyramid::new(1024, 512, 16, Wrap::Periodic, Wrap::Clamp).unwrap()
    }

    fn jacobian() -> impl Strategy<Value = [f32; 4]> {
        prop::array::uniform4(-0.05f32..0.05)
    }

    #[test]
    fn long_runs_of_nearly_flat_weights_stay_symmetric() {
        // Found by the property below: the recurrence alone drifted by more than 1e-6 over 41
        // probes of an almost flat Gaussian.
        let fp = Footprint::new(0.3, 0.6, 0.032_187_93, 0.000_162_939_67, 0.006_133_896, 0.0);
        let plan = FelinePlan::new(&pyr(), &fp, &FelineParams::new(41, 0.006_685_171).unwrap());
        let w = &plan.weights[..plan.probes as usize];
        assert!(w.len() > 16, "{}", w.len());
        assert!(w.iter().zip(w.iter().rev()).all(|(a, b)| a == b));
    }

    proptest! {
        #[test]
        fn weights_non_negative_normalized_symmetric(j in jacobian(), probes in 1u32..=64, alpha in 0.0f32..8.0) {
            let fp = Footprint::new(0.3, 0.6, j[0], j[1], j[2], j[3]);
            let plan = FelinePlan::new(&pyr(), &fp, &FelineParams::new(probes, alpha).unwrap());
            let n = plan.probes as usize;
            prop_assert!(n >= 1 && n <= probes as usize);
            let w = &plan.weights[..n];
            prop_assert!(w.iter().all(|&w| w >= 0.0 && w.is_finite()));
            prop_assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-5);
            for k in 0..n {
                prop_assert_eq!(w[k], w[n - 1 - k]);
            }
            // Probes are symmetric about the centre.
            let (a, b) = (plan.position(0), plan.position(plan.probes - 1));
            prop_assert!(((a.0 + b.0) * 0.5 - 0.3).abs() < 1e-5 && ((a.1 + b.1) * 0.5 - 0.6).abs() < 1e-5);
        }

        #[test]
        fn probe_spacing_is_one_texel_at_the_chosen_level(j in jacobian()) {
            let fp = Footprint::new(0.5, 0.5, j[0], j[1], j[2], j[3]);
            let plan = FelinePlan::new(&pyr(), &fp, &FelineParams::default());
            prop_assume!(plan.probes > 1);
            let texel = plan.lod.exp2();
            // Exact when n ≥ f was lengthened to n < f (minor axis grown to 2M/(n+1)); when f
            // was rounded up to n, the spacing shrinks by the ratio (f−1)/(n−1).
            let e = Ellipse::from_jacobian(fp.texel_jacobian(1024.0, 512.0)).unwrap();
            let m = e.minor.max(1.0);
            let f = 2.0 * e.major.max(m) / m - 1.0;
            let n = plan.probes as f32;
            let expect = if n < f { texel } else { texel * (f - 1.0) / (n - 1.0) };
            // The level comes from the approximate log2 (within 2e-5), so `texel` is within
            // 1.4e-5 relative of 2^log2(m).
            prop_assert!((plan.spacing - expect).abs() < 1e-3 * texel, "{} vs {}", plan.spacing, expect);
            prop_assert!(plan.spacing <= texel * (1.0 + 3e-5) && plan.spacing >= 0.5 * texel);
        }

        #[test]
        fn adaptive_spacing_is_texel_within_the_budget_and_minor_beyond(j in jacobian(), budget in 1u32..=16) {
            let fp = Footprint::new(0.5, 0.5, j[0], j[1], j[2], j[3]);
            let p = FelineParams::new(budget, 2.0).unwrap();
            let plan = |s| FelinePlan::new(&pyr(), &fp, &p.with_spacing(s));
            let (texel, minor, adaptive) =
                (plan(ProbeSpacing::Texel), plan(ProbeSpacing::Minor), plan(ProbeSpacing::Adaptive));
            let e = Ellipse::from_jacobian(fp.texel_jacobian(1024.0, 512.0)).unwrap();
            let m = e.minor.max(1.0);
            let wanted = 2.0 * e.major.max(m) / m - 1.0;
            let expect = if wanted > budget as f32 { &minor } else { &texel };
            prop_assert_eq!((adaptive.probes, adaptive.lod.to_bits()), (expect.probes, expect.lod.to_bits()));
        }

        #[test]
        fn minor_spacing_puts_probes_at_most_two_texels_apart_and_halves_them(j in jacobian()) {
            let fp = Footprint::new(0.5, 0.5, j[0], j[1], j[2], j[3]);
            let texel_rule = FelineParams::new(16, 2.0).unwrap();
            let minor_rule = texel_rule.with_spacing(ProbeSpacing::Minor);
            let dense = FelinePlan::new(&pyr(), &fp, &texel_rule);
            let sparse = FelinePlan::new(&pyr(), &fp, &minor_rule);
            // Never more probes, and about half unless the budget caps both (round-off allowed).
            prop_assert!(sparse.probes <= dense.probes);
            prop_assert!(2 * sparse.probes <= dense.probes + 2 || dense.probes == 16,
                "{} vs {}", sparse.probes, dense.probes);
            if sparse.probes > 1 {
                let texel = sparse.lod.exp2();
                prop_assert!(sparse.spacing <= 2.0 * texel * (1.0 + 3e-5), "{} vs {}", sparse.spacing, texel);
                prop_assert!(sparse.spacing >= texel);
            }
        }
    }

    #[test]
    fn isotropic_footprint_is_one_probe_at_log2_radius() {
        let fp = Footprint::new(0.5, 0.5, 4.0 / 1024.0, 0.0, 0.0, 4.0 / 512.0);
        let plan = FelinePlan::new(&pyr(), &fp, &FelineParams::default());
        assert_eq!(plan.probes, 1);
        assert!((plan.lod - 2.0).abs() < 1e-6);
    }

    #[test]
    fn anisotropy_sets_probe_count() {
        // M = 16, m = 2 level-0 texels: f = 15 probes, LOD 1.
        let fp = Footprint::new(0.5, 0.5, 16.0 / 1024.0, 0.0, 0.0, 2.0 / 512.0);
        let plan = FelinePlan::new(&pyr(), &fp, &FelineParams::new(16, 2.0).unwrap());
        assert_eq!(plan.probes, 15);
        assert!((plan.lod - 1.0).abs() < 1e-6);
        assert!((plan.spacing - 2.0).abs() < 1e-5);
        // Along u only.
        assert!(plan.step.1.abs() < 1e-9 && plan.step.0 > 0.0);
        // Clamped to 4 probes: the minor axis grows to 2M/5 = 6.4 texels.
        let plan = FelinePlan::new(&pyr(), &fp, &FelineParams::new(4, 2.0).unwrap());
        assert_eq!(plan.probes, 4);
        assert!((plan.lod - 6.4f32.log2()).abs() < 2e-5);
    }

    #[test]
    fn steep_falloff_keeps_weights_finite() {
        // Weights are built outward from the centre with factors ≤ 1: a huge α underflows the
        // outer weights to 0 instead of overflowing the ratios.
        let fp = Footprint::new(0.5, 0.5, 16.0 / 1024.0, 0.0, 0.0, 2.0 / 512.0);
        for (n, alpha) in [(15, 1e6), (16, 1e30), (64, f32::MAX)] {
            let plan = FelinePlan::new(&pyr(), &fp, &FelineParams::new(n, alpha).unwrap());
            let w = &plan.weights[..plan.probes as usize];
            assert!(w.iter().all(|w| w.is_finite() && *w >= 0.0), "{w:?}");
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6, "{w:?}");
        }
    }

    #[test]
    fn degenerate_derivatives_plan_finite_probes() {
        let p = pyr();
        for d in [
            [0.0; 4],
            [f32::NAN, 0.0, 0.0, 0.0],
            [f32::INFINITY, 1.0, 0.0, 0.0],
            [1e30, 1e30, -1e30, 1e30],
            [0.01, 0.02, 0.02, 0.04], // parallel
            [f32::MAX, f32::MAX, f32::MAX, f32::MAX],
        ] {
            let fp = Footprint::new(0.5, f32::NAN, d[0], d[1], d[2], d[3]);
            let plan = FelinePlan::new(&p, &fp, &FelineParams::default());
            assert!(plan.lod.is_finite() && plan.lod >= 0.0, "{d:?}: {plan:?}");
            for k in 0..plan.probes {
                let (u, v) = plan.position(k);
                assert!(u.is_finite() && v.is_finite(), "{d:?}");
            }
        }
    }
}
