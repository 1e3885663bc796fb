//! Shadermap only where it pays: each object's [`Binding`] resolved to a [`BindingDecision`].
//!
//! `Binding::Auto` weighs the paper's shadermap cost per shader evaluation,
//! C = R·A + (G + O)/U (§4.1, Table 3), against the unfactored static cost G + O, in FLOPs:
//! G is the static phase's counted FLOPs per evaluation ([`ShaderBinding::static_flops`]),
//! R a probe's cost per channel in FLOP-equivalents ([`PROBE_FLOPS_PER_CHANNEL`]: the paper
//! estimates 20, we measured 30), A the mean probes per lookup of the object's report group
//! (the paper's object: one decision for the 32 teapot patches, whose silhouette patches alone
//! would read as anisotropic) over the frames since its cold start, and L the group's lookups
//! per shader evaluation (below 1 where a pixel's samples share one lookup,
//! [`super::LookupRate::Pixel`]), so that R·A·L is reconstruction's cost per evaluation. O,
//! the surface evaluation, is paid by both sides in this renderer (direct mode shades the exact
//! surface too). The rule is the one that holds over a whole animation, where the reuse U is
//! large: **shade directly when R·A·L ≥ G** — reconstruction alone costs more than the static
//! phase (constants, the paper's pins). The (G + O)/U term is not judged from the counts so
//! far: early U (shader evaluations over the texels made so far) underestimates the reuse of
//! on-demand tiles, which are produced whole and serve later frames (measured on the spinning
//! teapot: 1.8 in a frame, 12 over the animation), and would send expensive shaders to direct
//! shading for good.
//!
//! Before shading a FELINE-read group directly, `auto` tries [`ProbeSpacing::Minor`]: probes
//! one minor diameter apart, about half as many on the anisotropic footprints that made A
//! large (grazing floors). Its images lie between the two others: below FELINE's own spacing
//! (0.8 dB on the Bowling lane and the teapot read at minor spacing), above direct shading's
//! band-limited static phase on every shot measured (by 0.4 dB on the Bowling shot, 2–3 dB on
//! the approach, 3.3 dB on the spinning teapot; MEASUREMENTS.md). So the order of preference
//! is texel spacing, then minor spacing, then direct, each taken only where the one before
//! does not pay. The trial is judged like the first decision, from the counts since the
//! switch.
//!
//! The decision is first taken after the second frame a group is seen in (the first is the
//! cold start) and revised after every frame while it is read from its shadermap; once it is
//! shaded directly there is nothing left to measure, so that decision stays. Everything it
//! reads is an exact count, so decisions — and images — never depend on thread count, cache
//! budget or timing.
//!
//! [`ShaderBinding::static_flops`]: crate::scene::ShaderBinding::static_flops

use super::{Mode, ObjectCounts};
use crate::scene::Binding;
use shadermap::{Filter, ProbeSpacing};

/// The cost of one trilinear probe per channel, in FLOP-equivalents of the static phases'
/// counted FLOPs. The paper estimates ≈ 20 FLOPs (§4.1); ours is measured: Table 2's R (ns per
/// probe and channel) over the ns per counted FLOP of the same group's static phase gives
/// 25–31 on the hallway's four surfaces and 27–33 on the teapot and its floor (`compare walking`,
/// `compare spinning` at their default sizes; MEASUREMENTS.md). A constant, so decisions stay
/// exact; with the paper's 20 the hallway's tiled floor and plaster ceiling were kept in their
/// shadermaps although reading them cost 1.5× their direct static phase.
pub const PROBE_FLOPS_PER_CHANNEL: f64 = 30.0;

/// How an object's static phase reaches its dynamic phase, and why.
#[derive(Debug, Clone, PartialEq)]
pub struct BindingDecision {
    /// Shaded directly (static phase at every sample) rather than through its shadermap.
    pub direct: bool,
    /// The FELINE probe spacing its lookups use instead of the settings' (`auto`'s step
    /// before direct shading); `None`: the settings'.
    pub spacing: Option<ProbeSpacing>,
    /// One line for the report.
    pub reason: String,
}

impl BindingDecision {
    /// The decision before any frame: `policy` under `mode`.
    pub(super) fn initial(policy: Binding, mode: Mode) -> Self {
        let (direct, reason) = match (mode, policy) {
            (Mode::Direct, _) => (true, "direct mode"),
            (_, Binding::Direct) => (true, "bound direct"),
            (_, Binding::Shadermap) => (false, "bound to its shadermap"),
            (_, Binding::Auto) => (false, "auto: measuring from its shadermap"),
        };
        BindingDecision {
            direct,
            spacing: None,
            reason: reason.into(),
        }
    }

    /// The filter this object's lookups use, given the settings' `filter`.
    pub fn filter(&self, filter: &Filter) -> Filter {
        match (filter, self.spacing) {
            (Filter::Feline(p), Some(spacing)) => Filter::Feline(p.with_spacing(spacing)),
            (f, _) => *f,
        }
    }

    /// The decision of an `Auto` group read from its shadermaps through `filter` with
    /// `counts` (since its cold start, or since the last change of spacing), for a static
    /// phase of `static_flops` FLOPs per evaluation (`None`: unknown) writing `channels`
    /// channels.
    pub(super) fn revise(
        &self,
        static_flops: Option<f64>,
        channels: usize,
        counts: &ObjectCounts,
        filter: &Filter,
    ) -> Self {
        let Some(g) = static_flops else {
            return BindingDecision {
                direct: false,
                spacing: self.spacing,
                reason: "auto: static cost unknown, kept in its shadermap".into(),
            };
        };
        let a = counts.mean_probes();
        let reconstruction =
            PROBE_FLOPS_PER_CHANNEL * channels as f64 * counts.probes_per_evaluation();
        // The spacing A was measured at (FELINE's), if any.
        let measured_at = match self.filter(filter) {
            Filter::Feline(p) => Some(p.spacing()),
            _ => None,
        };
        let pays = reconstruction < g;
        let (direct, spacing, outcome) = match measured_at {
            _ if pays => (false, self.spacing, "through its shadermap"),
            Some(s) if s != ProbeSpacing::Minor => (
                false,
                Some(ProbeSpacing::Minor),
                "trying minor probe spacing before shading it directly",
            ),
            _ => (true, self.spacing, "shaded directly"),
        };
        let at = measured_at.map_or(String::new(), |s| format!(", {} spacing", s.name()));
        let per_eval = counts.lookups_per_evaluation();
        let reason = format!(
            "auto: R·A·L = {reconstruction:.0} {} G = {g:.0} FLOPs per evaluation (A {a:.2}{at}, \
             L {per_eval:.2} lookups per evaluation): {outcome}",
            if pays { "<" } else { "≥" },
        );
        BindingDecision {
            direct,
            spacing,
            reason,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use shadermap::FelineParams;

    fn frame(dynamic_evals: u64, static_evals: u64, probes_per_lookup: u64) -> ObjectCounts {
        ObjectCounts {
            dynamic_evals,
            static_evals,
            tiles_produced: 1,
            lookups: dynamic_evals,
            probes: dynamic_evals * probes_per_lookup,
            ..ObjectCounts::default()
        }
    }

    /// `revise` of an `auto` group still at the settings' spacing.
    fn revise(flops: Option<f64>, channels: usize, counts: &ObjectCounts, f: &Filter) -> bool {
        BindingDecision::initial(Binding::Auto, Mode::Shadermap)
            .revise(flops, channels, counts, f)
            .direct
    }

    #[test]
    fn cheap_static_phases_are_shaded_directly_and_expensive_ones_keep_their_shadermap() {
        let t = Filter::Trilinear;
        // A constant (G ≈ 1 FLOP) never pays for 3 channels × 30 FLOPs × A.
        assert!(revise(Some(1.0), 3, &frame(1000, 10, 2), &t));
        // The floor's oakplank (~1700 FLOPs) pays, whatever one frame's reuse.
        assert!(!revise(Some(1700.0), 4, &frame(1000, 1000, 5), &t));
        // The paper's pin (~200 FLOPs, 3 channels) does not at A = 5.
        assert!(revise(Some(195.0), 3, &frame(1000, 10, 5), &t));
        // The boundary is R·A = G exactly.
        let g = PROBE_FLOPS_PER_CHANNEL * 4.0 * 2.0;
        assert!(revise(Some(g), 4, &frame(1000, 10, 2), &t));
        assert!(!revise(Some(g + 1.0), 4, &frame(1000, 10, 2), &t));
        // Unknown cost: stays.
        assert!(!revise(None, 4, &frame(1000, 1000, 5), &t));
    }

    #[test]
    fn lookups_shared_by_a_pixels_samples_cost_once() {
        let t = Filter::Trilinear;
        // The paper's pin (~200 FLOPs, 3 channels) at A = 5: R·A = 450 per lookup. Looked up
        // at every sample it is shaded directly; with a lookup per four samples, R·A·L = 112.5.
        let per_sample = frame(1000, 10, 5);
        let per_pixel = ObjectCounts {
            lookups: 250,
            probes: 1250,
            ..per_sample
        };
        assert!(revise(Some(195.0), 3, &per_sample, &t));
        assert!(!revise(Some(195.0), 3, &per_pixel, &t));
    }

    #[test]
    fn feline_groups_try_minor_spacing_before_direct_shading() {
        let texel = Filter::Feline(FelineParams::default());
        let g = Some(400.0);
        let auto = BindingDecision::initial(Binding::Auto, Mode::Shadermap);
        // R·A = 30 · 4 · 6 = 720 ≥ 400 at texel spacing: minor spacing next, not direct.
        let trial = auto.revise(g, 4, &frame(1000, 10, 6), &texel);
        assert!(!trial.direct);
        assert_eq!(trial.spacing, Some(ProbeSpacing::Minor));
        match trial.filter(&texel) {
            Filter::Feline(p) => assert_eq!(p.spacing(), ProbeSpacing::Minor),
            f => panic!("{f:?}"),
        }
        // At minor spacing, A 3 pays (360 < 400) and keeps it; A 4 does not (480): direct.
        let kept = trial.revise(g, 4, &frame(1000, 10, 3), &texel);
        assert_eq!(
            (kept.direct, kept.spacing),
            (false, Some(ProbeSpacing::Minor))
        );
        assert!(trial.revise(g, 4, &frame(1000, 10, 4), &texel).direct);
        // A map already read at minor spacing by the settings goes straight to direct.
        let minor = Filter::Feline(FelineParams::default().with_spacing(ProbeSpacing::Minor));
        assert!(auto.revise(g, 4, &frame(1000, 10, 6), &minor).direct);
        // Other filters change nothing but the decision.
        assert_eq!(trial.filter(&Filter::Trilinear), Filter::Trilinear);
    }

    #[test]
    fn direct_mode_and_direct_bindings_start_direct() {
        assert!(BindingDecision::initial(Binding::Shadermap, Mode::Direct).direct);
        assert!(BindingDecision::initial(Binding::Direct, Mode::Shadermap).direct);
        assert!(!BindingDecision::initial(Binding::Auto, Mode::Shadermap).direct);
    }
}
