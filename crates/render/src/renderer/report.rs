//! The report of a run: exact counts and measured times per object, per report group and in
//! total — what `stats.json`, the paper's Tables 1–3 and the compare report all read, so every
//! sum is taken once, here.
//!
//! Counts are exact. Times are summed over threads; per object they are timed per run of
//! consecutive samples on that object (one clock read per run, never per sample).

use super::{BindingDecision, Mode};
use crate::scene::Binding;
use shadermap::{Pyramid, TexelPrecision};

/// Exact counts for one object (or a group, or a run) over the frames rendered so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ObjectCounts {
    /// Dynamic-phase evaluations (shaded samples): the paper's "shader evaluations".
    pub dynamic_evals: u64,
    /// Static-phase evaluations: texels produced (shadermap) or shaded samples (direct).
    pub static_evals: u64,
    /// Shadermap tiles produced.
    pub tiles_produced: u64,
    /// Shadermap lookups.
    pub lookups: u64,
    /// Trilinear probes over all lookups (mean anisotropy A = probes / lookups).
    pub probes: u64,
    /// Static-phase evaluations (texels or samples) with a non-finite channel.
    pub static_nonfinite: u64,
    /// Dynamic-phase evaluations with a non-finite colour (the film shows them black).
    pub dynamic_nonfinite: u64,
}

impl ObjectCounts {
    /// Reuse ratio U = dynamic / static evaluations (0 without static evaluations).
    pub fn ratio(&self) -> f64 {
        ratio(self.dynamic_evals as f64, self.static_evals)
    }

    /// Mean probes per lookup (A).
    pub fn mean_probes(&self) -> f64 {
        ratio(self.probes as f64, self.lookups)
    }

    /// Lookups per shader evaluation (below 1 where lookups run once per pixel and several
    /// samples share them).
    pub fn lookups_per_evaluation(&self) -> f64 {
        ratio(self.lookups as f64, self.dynamic_evals)
    }

    /// Probes per shader evaluation: A times the lookups per evaluation.
    pub fn probes_per_evaluation(&self) -> f64 {
        ratio(self.probes as f64, self.dynamic_evals)
    }

    /// The counts added since `before` (an earlier snapshot of the same object).
    pub fn since(&self, before: &ObjectCounts) -> ObjectCounts {
        ObjectCounts {
            dynamic_evals: self.dynamic_evals - before.dynamic_evals,
            static_evals: self.static_evals - before.static_evals,
            tiles_produced: self.tiles_produced - before.tiles_produced,
            lookups: self.lookups - before.lookups,
            probes: self.probes - before.probes,
            static_nonfinite: self.static_nonfinite - before.static_nonfinite,
            dynamic_nonfinite: self.dynamic_nonfinite - before.dynamic_nonfinite,
        }
    }

    /// Add another object's counts.
    pub fn merge(&mut self, o: &ObjectCounts) {
        self.dynamic_evals += o.dynamic_evals;
        self.static_evals += o.static_evals;
        self.tiles_produced += o.tiles_produced;
        self.lookups += o.lookups;
        self.probes += o.probes;
        self.static_nonfinite += o.static_nonfinite;
        self.dynamic_nonfinite += o.dynamic_nonfinite;
    }
}

/// `x / n`, 0 when `n` is 0.
fn ratio(x: f64, n: u64) -> f64 {
    if n == 0 {
        0.0
    } else {
        x / n as f64
    }
}

/// Seconds spent in each shading phase (summed over threads).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PhaseSeconds {
    /// Static phase: direct evaluation at samples, or tile production (G).
    pub static_s: f64,
    /// Factoring overhead: surface evaluation at texel centres (O), shadermap mode only.
    pub overhead_s: f64,
    /// Reconstruction: shadermap lookups, production excluded (R·A).
    pub reconstruct_s: f64,
    /// Dynamic phase.
    pub dynamic_s: f64,
}

impl PhaseSeconds {
    /// Add another's seconds.
    pub fn merge(&mut self, o: &PhaseSeconds) {
        self.static_s += o.static_s;
        self.overhead_s += o.overhead_s;
        self.reconstruct_s += o.reconstruct_s;
        self.dynamic_s += o.dynamic_s;
    }

    /// Every shading phase together.
    pub fn shading_s(&self) -> f64 {
        self.static_s + self.overhead_s + self.reconstruct_s + self.dynamic_s
    }
}

/// The paper's cost terms (Tables 2 and 3), measured: nanoseconds per evaluation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Costs {
    /// G: static phase per static evaluation.
    pub g_ns: f64,
    /// O: factoring overhead per static evaluation.
    pub o_ns: f64,
    /// R: one isotropic (trilinear) reconstruction, i.e. per probe.
    pub r_ns: f64,
    /// A: mean probes per lookup.
    pub a: f64,
    /// L: lookups per shader evaluation (1 where every sample looks up; below 1 where a
    /// pixel's samples share a lookup).
    pub l: f64,
    /// U: reuse ratio.
    pub u: f64,
    /// Static phase + reconstruction actually spent per shader evaluation.
    pub measured_ns: f64,
}

impl Costs {
    /// The paper's predicted shadermap cost per shader evaluation, C = R·A + (G + O)/U, its
    /// reconstruction paid L times per evaluation: C = R·A·L + (G + O)/U.
    pub fn predicted_ns(&self) -> f64 {
        let amortized = if self.u > 0.0 {
            (self.g_ns + self.o_ns) / self.u
        } else {
            0.0
        };
        self.r_ns * self.a * self.l + amortized
    }
}

/// Counts and times of something rendered: an object, a group, or everything.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Tally {
    /// Exact counts.
    pub counts: ObjectCounts,
    /// Measured seconds.
    pub seconds: PhaseSeconds,
    /// Sum over shadermap lookups of the age, in frames, of the data each read (paper Fig. 3).
    pub age_frames: f64,
}

impl Tally {
    /// Add another tally.
    pub fn merge(&mut self, o: &Tally) {
        self.counts.merge(&o.counts);
        self.seconds.merge(&o.seconds);
        self.age_frames += o.age_frames;
    }

    /// Mean age in frames of the shadermap data read (0 without lookups): low where the object
    /// shows surface it has not shown before, frame after frame, which is what keeps U low.
    pub fn mean_age(&self) -> f64 {
        ratio(self.age_frames, self.counts.lookups)
    }

    /// The paper's cost terms from these counts and times.
    pub fn costs(&self) -> Costs {
        let (c, s) = (&self.counts, &self.seconds);
        let ns = |seconds: f64, n: u64| ratio(seconds * 1e9, n);
        Costs {
            g_ns: ns(s.static_s, c.static_evals),
            o_ns: ns(s.overhead_s, c.static_evals),
            r_ns: ns(s.reconstruct_s, c.probes),
            a: c.mean_probes(),
            l: c.lookups_per_evaluation(),
            u: c.ratio(),
            measured_ns: ns(s.static_s + s.overhead_s + s.reconstruct_s, c.dynamic_evals),
        }
    }
}

/// One object of the run.
#[derive(Debug, Clone)]
pub struct ObjectReport {
    /// Object name (also its shadermap's name).
    pub name: String,
    /// Report group (Table 1 row).
    pub group: String,
    /// Static phase name.
    pub static_phase: String,
    /// Dynamic phase name.
    pub dynamic_phase: String,
    /// Static channels between the phases.
    pub channels: usize,
    /// The object's shadermap geometry.
    pub pyramid: Pyramid,
    /// How its shadermap's tiles store their texels.
    pub precision: TexelPrecision,
    /// Finest shadermap level produced (`None`: no tile produced).
    pub finest_level: Option<u32>,
    /// Its binding policy.
    pub binding: Binding,
    /// Where its static phase is read from now, and why.
    pub decision: BindingDecision,
    /// Counts and times.
    pub tally: Tally,
}

/// One report group (Table 1 row): the objects of that group added up.
#[derive(Debug, Clone)]
pub struct GroupReport {
    /// Group name.
    pub name: String,
    /// Static phase of the group's first object.
    pub static_phase: String,
    /// Its channels.
    pub channels: usize,
    /// How the first object's shadermap stores its texels.
    pub precision: TexelPrecision,
    /// Objects in the group.
    pub objects: usize,
    /// Of them, shaded directly at the end of the run.
    pub direct_objects: usize,
    /// The binding decision of the group's first object, for the report.
    pub decision: String,
    /// Counts and times, summed over the group's objects.
    pub tally: Tally,
}

/// Wall and raster time of the run (the shading phases are in [`Tally::seconds`]).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timing {
    /// Frame setup and rasterization (summed over threads for the tile part).
    pub raster_s: f64,
    /// Wall-clock time of whole frames.
    pub wall_s: f64,
}

/// Shadermap cache figures of the run.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct CacheSummary {
    /// Peak resident bytes.
    pub peak_bytes: usize,
    /// Resident bytes at the end.
    pub current_bytes: usize,
    /// Evictions.
    pub evictions: u64,
    /// Re-productions after eviction.
    pub reproductions: u64,
    /// Micro-cache hit rate over tile requests.
    pub micro_hit_rate: f64,
    /// Tile requests that waited for another thread's production.
    pub waits: u64,
    /// Wall time those requests waited, summed over threads, in seconds.
    pub wait_s: f64,
    /// Texels of produced tiles copied instead of produced (not static evaluations;
    /// `shadermap::Stats::texels_shared`).
    pub texels_shared: u64,
    /// Finite static channels that half tiles stored as ±∞ (`shadermap::Stats::half_overflows`).
    pub half_overflows: u64,
}

/// Everything a run measured, per object, per group and in total.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// Scene name.
    pub scene: String,
    /// Render mode.
    pub mode: Mode,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Shading rate (footprint area in pixels).
    pub shading_rate: f32,
    /// Frames rendered.
    pub frames: u32,
    /// Per object, in scene order.
    pub objects: Vec<ObjectReport>,
    /// Per report group, in first-appearance order.
    pub groups: Vec<GroupReport>,
    /// Raster and wall time.
    pub timing: Timing,
    /// Cache figures.
    pub cache: CacheSummary,
}

/// Non-finite results of one shader (phase) over every object it shades.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NonfiniteResults {
    /// The phase's name.
    pub shader: String,
    /// `static` or `dynamic`.
    pub phase: &'static str,
    /// Evaluations with a non-finite result.
    pub results: u64,
}

impl RunReport {
    /// Every shader with non-finite results (a division by zero, `sqrt(-1)`), in
    /// first-appearance order, static phase before dynamic phase per object; none when clean.
    pub fn nonfinite(&self) -> Vec<NonfiniteResults> {
        let mut out: Vec<NonfiniteResults> = Vec::new();
        for o in &self.objects {
            let c = &o.tally.counts;
            for (shader, phase, results) in [
                (&o.static_phase, "static", c.static_nonfinite),
                (&o.dynamic_phase, "dynamic", c.dynamic_nonfinite),
            ] {
                if results == 0 {
                    continue;
                }
                match out
                    .iter_mut()
                    .find(|n| &n.shader == shader && n.phase == phase)
                {
                    Some(n) => n.results += results,
                    None => out.push(NonfiniteResults {
                        shader: shader.clone(),
                        phase,
                        results,
                    }),
                }
            }
        }
        out
    }

    /// Groups `objects` by report group, in first-appearance order.
    pub(super) fn group(objects: &[ObjectReport]) -> Vec<GroupReport> {
        let mut groups: Vec<GroupReport> = Vec::new();
        for o in objects {
            let g = match groups.iter_mut().find(|g| g.name == o.group) {
                Some(g) => g,
                None => {
                    groups.push(GroupReport {
                        name: o.group.clone(),
                        static_phase: o.static_phase.clone(),
                        channels: o.channels,
                        precision: o.precision,
                        objects: 0,
                        direct_objects: 0,
                        decision: o.decision.reason.clone(),
                        tally: Tally::default(),
                    });
                    groups.last_mut().expect("just pushed")
                }
            };
            g.objects += 1;
            g.direct_objects += usize::from(o.decision.direct);
            g.tally.merge(&o.tally);
        }
        groups
    }

    /// Counts and times over every object.
    pub fn total(&self) -> Tally {
        let mut t = Tally::default();
        self.objects.iter().for_each(|o| t.merge(&o.tally));
        t
    }

    /// The group called `name`.
    pub fn group_named(&self, name: &str) -> Option<&GroupReport> {
        self.groups.iter().find(|g| g.name == name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_lookups_are_paid_once_per_lookup_in_the_predicted_cost() {
        // 1000 samples, 400 lookups of 3 probes, 100 texels: 2 s static, 0.5 s overhead,
        // 1.2 s reconstruction.
        let t = Tally {
            counts: ObjectCounts {
                dynamic_evals: 1000,
                static_evals: 100,
                lookups: 400,
                probes: 1200,
                ..ObjectCounts::default()
            },
            seconds: PhaseSeconds {
                static_s: 2e-6,
                overhead_s: 0.5e-6,
                reconstruct_s: 1.2e-6,
                dynamic_s: 0.0,
            },
            age_frames: 0.0,
        };
        let k = t.costs();
        assert_eq!((k.a, k.l, k.u), (3.0, 0.4, 10.0));
        // R = 1 ns per probe; C = R·A·L + (G + O)/U = 1.2 + 25 / 10.
        assert!((k.r_ns - 1.0).abs() < 1e-9);
        assert!(
            (k.predicted_ns() - 3.7).abs() < 1e-9,
            "{}",
            k.predicted_ns()
        );
        // What was spent per sample is what was predicted: every term is measured.
        assert!((k.measured_ns - k.predicted_ns()).abs() < 1e-9);
    }
}
