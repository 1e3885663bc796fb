//! Run statistics: `stats.json` and the paper's Table 1 printed at the end of a run.

use crate::paper;
use render::renderer::settings::texel_precision_name;
use render::renderer::{ObjectCounts, Renderer, Tally};
use serde::Serialize;
use shadermap::Filter;

/// One row of Table 1 (a report group: an object, or all patches of the teapot).
#[derive(Debug, Serialize)]
pub struct ObjectRow {
    /// Group name.
    pub name: String,
    /// Dynamic-phase ("shader") evaluations.
    pub dynamic_evals: u64,
    /// Static-phase evaluations.
    pub static_evals: u64,
    /// dynamic / static.
    pub ratio: f64,
    /// Shadermap tiles produced.
    pub tiles_produced: u64,
    /// Mean probes per lookup (A).
    pub mean_probes: f64,
    /// Objects of the row shaded directly (the others through their shadermaps).
    pub direct_objects: usize,
    /// Why (the binding decision of the row's first object).
    pub binding: String,
    /// How the row's first object's shadermap stores its texels (`float`, `half`; none for
    /// the totals).
    pub texel_precision: Option<&'static str>,
    /// Share of the run's shader evaluations.
    pub share: f64,
    /// Static-phase evaluations with a non-finite channel.
    pub static_nonfinite: u64,
    /// Dynamic-phase evaluations with a non-finite colour.
    pub dynamic_nonfinite: u64,
    /// The paper's object this row belongs to (Table 1), where it lists one.
    pub paper_object: Option<&'static str>,
    /// The paper's share of its animation's shader evaluations for that object.
    pub paper_share: Option<f64>,
    /// The paper's ratio U for that object.
    pub paper_ratio: Option<f64>,
    /// Mean age in frames of the shadermap data the row read (Figure 3, per row).
    pub mean_data_age_frames: f64,
}

impl ObjectRow {
    fn new(
        scene: &str,
        name: String,
        t: &Tally,
        total: &ObjectCounts,
        direct_objects: usize,
        binding: String,
        texel_precision: Option<&'static str>,
    ) -> Self {
        let paper = paper::row_of(scene, &name);
        let c = &t.counts;
        ObjectRow {
            mean_data_age_frames: t.mean_age(),
            direct_objects,
            binding,
            texel_precision,
            share: c.dynamic_evals as f64 / total.dynamic_evals.max(1) as f64,
            paper_object: paper.map(|r| r.object),
            paper_share: paper.and_then(paper::share),
            paper_ratio: paper.map(|r| r.ratio),
            name,
            dynamic_evals: c.dynamic_evals,
            static_evals: c.static_evals,
            ratio: c.ratio(),
            tiles_produced: c.tiles_produced,
            mean_probes: c.mean_probes(),
            static_nonfinite: c.static_nonfinite,
            dynamic_nonfinite: c.dynamic_nonfinite,
        }
    }
}

/// Where the time went (seconds; shading parts summed over threads).
#[derive(Debug, Serialize)]
pub struct TimingJson {
    /// Frame setup and rasterization.
    pub raster_s: f64,
    /// Static phase (G).
    pub static_s: f64,
    /// Factoring overhead (O).
    pub overhead_s: f64,
    /// Reconstruction (R·A).
    pub reconstruct_s: f64,
    /// Dynamic phase.
    pub dynamic_s: f64,
}

/// Shadermap cache figures.
#[derive(Debug, Serialize)]
pub struct CacheJson {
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
    /// Texels of produced tiles copied instead of produced (`shadermap::Stats::texels_shared`).
    pub texels_shared: u64,
    /// Finite static channels half tiles stored as ±∞ (`shadermap::Stats::half_overflows`).
    pub half_overflows: u64,
}

/// `stats.json`.
#[derive(Debug, Serialize)]
pub struct Stats {
    /// Scene name.
    pub scene: String,
    /// `shadermap` or `direct`.
    pub mode: String,
    /// Filter name.
    pub filter: String,
    /// FELINE's most probes per lookup (FELINE only).
    pub max_probes: Option<u32>,
    /// FELINE's probe spacing, `texel` or `minor` (FELINE only).
    pub probe_spacing: Option<&'static str>,
    /// FELINE's level blend, 1 trilinear (FELINE only).
    pub level_blend: Option<f32>,
    /// Frames rendered.
    pub frames: u32,
    /// First frame.
    pub first_frame: u32,
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Shading rate (footprint area in pixels).
    pub shading_rate: f32,
    /// How often shadermap lookups run: `pixel` (per pixel and stretch of surface) or `sample`.
    pub lookup_rate: &'static str,
    /// How shadermap tiles store their texels: `auto` (each static phase's own, per row),
    /// `float` or `half`.
    pub texel_precision: &'static str,
    /// Worker threads.
    pub threads: usize,
    /// Wall-clock seconds for all frames.
    pub wall_s: f64,
    /// Shading seconds (static + overhead + reconstruction + dynamic, summed over threads).
    pub shading_s: f64,
    /// Breakdown.
    pub timing: TimingJson,
    /// Table 1, per object (report group).
    pub objects: Vec<ObjectRow>,
    /// Table 1 totals.
    pub totals: ObjectRow,
    /// The paper's mean anisotropy A for this animation (Bowling: 2.5), where it gives one.
    pub paper_mean_probes: Option<f64>,
    /// Cache figures.
    pub cache: CacheJson,
    /// Shaders with non-finite results (division by zero, `sqrt(-1)`); empty when clean.
    pub nonfinite: Vec<NonfiniteJson>,
}

/// One shader's non-finite results.
#[derive(Debug, Serialize)]
pub struct NonfiniteJson {
    /// Phase name.
    pub shader: String,
    /// `static` or `dynamic`.
    pub phase: &'static str,
    /// Evaluations with a non-finite result.
    pub results: u64,
}

impl Stats {
    /// Collect the statistics of a finished run.
    pub fn collect(r: &Renderer, first_frame: u32, threads: usize, filter: &str) -> Self {
        let report = r.report();
        let total = report.total();
        let (t, p, cache) = (&report.timing, &total.seconds, &report.cache);
        let feline = match r.settings().filter {
            Filter::Feline(p) => Some(p),
            _ => None,
        };
        Stats {
            scene: report.scene.clone(),
            mode: report.mode.name().into(),
            filter: filter.into(),
            max_probes: feline.map(|p| p.max_probes()),
            probe_spacing: feline.map(|p| p.spacing().name()),
            level_blend: feline.map(|p| p.level_blend()),
            frames: report.frames,
            first_frame,
            width: report.width,
            height: report.height,
            spp: report.spp,
            shading_rate: report.shading_rate,
            lookup_rate: r.settings().lookup_rate.name(),
            texel_precision: texel_precision_name(r.settings().texel_precision),
            threads,
            wall_s: t.wall_s,
            shading_s: p.shading_s(),
            timing: TimingJson {
                raster_s: t.raster_s,
                static_s: p.static_s,
                overhead_s: p.overhead_s,
                reconstruct_s: p.reconstruct_s,
                dynamic_s: p.dynamic_s,
            },
            objects: report
                .groups
                .iter()
                .map(|g| {
                    ObjectRow::new(
                        &report.scene,
                        g.name.clone(),
                        &g.tally,
                        &total.counts,
                        g.direct_objects,
                        g.decision.clone(),
                        Some(g.precision.name()),
                    )
                })
                .collect(),
            totals: ObjectRow::new(
                &report.scene,
                "total".into(),
                &total,
                &total.counts,
                report.groups.iter().map(|g| g.direct_objects).sum(),
                String::new(),
                None,
            ),
            paper_mean_probes: paper::mean_probes(&report.scene),
            cache: CacheJson {
                peak_bytes: cache.peak_bytes,
                current_bytes: cache.current_bytes,
                evictions: cache.evictions,
                reproductions: cache.reproductions,
                micro_hit_rate: cache.micro_hit_rate,
                waits: cache.waits,
                wait_s: cache.wait_s,
                texels_shared: cache.texels_shared,
                half_overflows: cache.half_overflows,
            },
            nonfinite: report
                .nonfinite()
                .into_iter()
                .map(|n| NonfiniteJson {
                    shader: n.shader,
                    phase: n.phase,
                    results: n.results,
                })
                .collect(),
        }
    }

    /// The paper's Table 1 for this run, as text, with each row's share of the shader
    /// evaluations and the paper's share, ratio and (Bowling) mean anisotropy beside ours.
    pub fn table1(&self) -> String {
        let mut s = format!(
            "Table 1 — {} ({} mode, {} frames, {}x{}, {} spp, shading rate {})\n{:<12} {:>12} {:>12} {:>8} {:>7} {:>7} {:>6} {:>9}\n",
            self.scene,
            self.mode,
            self.frames,
            self.width,
            self.height,
            self.spp,
            self.shading_rate,
            "Object",
            "Shader ev.",
            "Static ev.",
            "Ratio",
            "A",
            "Share",
            "Paper",
            "Paper U"
        );
        let pct = |x: Option<f64>| x.map_or("—".to_string(), |x| format!("{:.0}%", 100.0 * x));
        for row in self.objects.iter().chain(std::iter::once(&self.totals)) {
            s += &format!(
                "{:<12} {:>12.3e} {:>12.3e} {:>6.1}:1 {:>7.2} {:>7} {:>6} {:>9}\n",
                row.name,
                row.dynamic_evals as f64,
                row.static_evals as f64,
                row.ratio,
                row.mean_probes,
                pct(Some(row.share)),
                pct(row.paper_share),
                row.paper_ratio
                    .map_or("—".to_string(), |u| format!("{u}:1")),
            );
        }
        if let Some(a) = self.paper_mean_probes {
            s += &format!("Paper: mean anisotropy A = {a}\n");
        }
        for row in &self.objects {
            s += &format!("  {}: {}\n", row.name, row.binding);
        }
        s
    }
}
