//! Shadermap only where it pays: each object's [`Binding`] resolved to a [`BindingDecision`].
//!
//! `Binding::Auto` weighs the paper's shadermap cost per shader evaluation,
//! C = R·A + (G + O)/U (§4.1, Table 3), against the unfactored static cost G + O, in FLOPs:
//! G is the static phase's counted FLOPs per evaluation ([`ShaderBinding::static_flops`]),
//! R a probe's cost per channel in FLOP-equivalents ([`PROBE_FLOPS_PER_CHANNEL`]: the paper
//! estimates 20, we measured 30), A the mean probes per lookup of the object's report group
//! (the paper's object: one decision for the 32 teapot patches, whose silhouette patches alone
//! would read as anisotropic) over the frames since its cold start. O, the surface evaluation,
//! is paid by both sides in this renderer (direct mode shades the exact surface too). The rule
//! is the one that holds over a whole animation, where the reuse U is large: **shade directly
//! when R·A ≥ G** — reconstruction alone costs more than the static phase (constants, the
//! paper's pins). The (G + O)/U term is not judged from the counts so far: early U (shader
//! evaluations over the texels made so far) underestimates the reuse of on-demand tiles, which
//! are produced whole and serve later frames (measured on the spinning teapot: 1.8 in a frame,
//! 12 over the animation), and would send expensive shaders to direct shading for good. The decision is first taken after the second
//! frame a group is seen in (the first is the cold start) and revised after every frame while
//! it is read from its shadermap; once it is shaded directly there is nothing left to
//! measure, so that decision stays. Everything it reads is an exact count, so decisions — and
//! images — never depend on thread count, cache budget or timing.
//!
//! [`ShaderBinding::static_flops`]: crate::scene::ShaderBinding::static_flops

use super::{Mode, ObjectCounts};
use crate::scene::Binding;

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
            reason: reason.into(),
        }
    }

    /// The decision of an `Auto` group read from its shadermaps with `counts` (since its
    /// cold start), for a static phase of `static_flops` FLOPs per evaluation (`None`:
    /// unknown) writing `channels` channels.
    pub(super) fn revise(
        static_flops: Option<f64>,
        channels: usize,
        counts: &ObjectCounts,
    ) -> Self {
        let Some(g) = static_flops else {
            return BindingDecision {
                direct: false,
                reason: "auto: static cost unknown, kept in its shadermap".into(),
            };
        };
        let a = counts.mean_probes();
        let reconstruction = PROBE_FLOPS_PER_CHANNEL * channels as f64 * a;
        let direct = reconstruction >= g;
        let reason = format!(
            "auto: R·A = {reconstruction:.0} {} G = {g:.0} FLOPs per evaluation (A {a:.2}): {}",
            if direct { "≥" } else { "<" },
            if direct {
                "shaded directly"
            } else {
                "through its shadermap"
            }
        );
        BindingDecision { direct, reason }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn cheap_static_phases_are_shaded_directly_and_expensive_ones_keep_their_shadermap() {
        // A constant (G ≈ 1 FLOP) never pays for 3 channels × 30 FLOPs × A.
        assert!(BindingDecision::revise(Some(1.0), 3, &frame(1000, 10, 2)).direct);
        // The floor's oakplank (~1700 FLOPs) pays, whatever one frame's reuse.
        assert!(!BindingDecision::revise(Some(1700.0), 4, &frame(1000, 1000, 5)).direct);
        // The paper's pin (~200 FLOPs, 3 channels) does not at A = 5.
        assert!(BindingDecision::revise(Some(195.0), 3, &frame(1000, 10, 5)).direct);
        // The boundary is R·A = G exactly.
        let g = PROBE_FLOPS_PER_CHANNEL * 4.0 * 2.0;
        assert!(BindingDecision::revise(Some(g), 4, &frame(1000, 10, 2)).direct);
        assert!(!BindingDecision::revise(Some(g + 1.0), 4, &frame(1000, 10, 2)).direct);
        // Unknown cost: stays.
        assert!(!BindingDecision::revise(None, 4, &frame(1000, 1000, 5)).direct);
    }

    #[test]
    fn direct_mode_and_direct_bindings_start_direct() {
        assert!(BindingDecision::initial(Binding::Shadermap, Mode::Direct).direct);
        assert!(BindingDecision::initial(Binding::Direct, Mode::Shadermap).direct);
        assert!(!BindingDecision::initial(Binding::Auto, Mode::Shadermap).direct);
    }
}
