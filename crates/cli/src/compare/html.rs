//! The comparison's outputs: `summary.json`, the self-contained `report.html` (tables, figures,
//! inline SVG plots; images beside it), and the short text printed at the end.
//!
//! Every figure comes from the runs' [`RunReport`](render::renderer::RunReport)s: Table 2's R is
//! the measured reconstruction time per trilinear probe of each group (an isotropic lookup is one
//! probe), G and O per static evaluation from its producers' clocks, Table 3's unfactored cost the
//! direct run's static phase per sample of the same group.

use super::svg::{line_chart, Series};
use super::{Comparison, Run};
use crate::paper;
use render::renderer::settings::texel_precision_name;
use render::renderer::Costs;
use serde_json::{json, Value};
use std::fmt::Write;

fn sum(v: &[f64]) -> f64 {
    v.iter().sum()
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    if n == 0 {
        f64::NAN
    } else {
        s / n as f64
    }
}

/// Table 2 and 3 figures of one report group.
struct CostRow {
    group: String,
    shader: String,
    channels: usize,
    /// FLOPs per level-0 evaluation, counted by the SL interpreter (`None`: no SL twin).
    flops: Option<f64>,
    /// Measured in the shadermap run.
    costs: Costs,
    /// The direct run's static phase per sample of the group (ns): the unfactored cost.
    unfactored_ns: f64,
}

/// Per group: measured G, O, R (ns), A, U, the predicted and measured C, the unfactored cost.
fn cost_rows(c: &Comparison) -> Vec<CostRow> {
    c.shadermap
        .report
        .groups
        .iter()
        .map(|g| CostRow {
            group: g.name.clone(),
            shader: g.static_phase.clone(),
            channels: g.channels,
            flops: c
                .static_flops
                .iter()
                .find(|(name, _)| *name == g.name)
                .and_then(|(_, f)| *f),
            costs: g.tally.costs(),
            unfactored_ns: c
                .direct
                .report
                .group_named(&g.name)
                .map_or(f64::NAN, |d| d.tally.costs().g_ns),
        })
        .collect()
}

/// `summary.json`.
pub fn summary_json(c: &Comparison) -> Value {
    let sm_total = c.shadermap.report.total().counts;
    let (direct_s, sm_s, warm_s) = (
        sum(&c.direct.frame_s),
        sum(&c.shadermap.frame_s),
        sum(&c.warm_frame_s),
    );
    let objects: Vec<Value> = c
        .shadermap
        .report
        .groups
        .iter()
        .map(|g| {
            let k = &g.tally.counts;
            json!({
                "name": g.name,
                "dynamic_evals": k.dynamic_evals,
                "static_evals": k.static_evals,
                "ratio": k.ratio(),
                "tiles_produced": k.tiles_produced,
                "texel_precision": g.precision.name(),
                "mean_probes": k.mean_probes(),
                "share": k.dynamic_evals as f64 / sm_total.dynamic_evals.max(1) as f64,
                "paper_object": paper::row_of(&c.scene, &g.name).map(|r| r.object),
                "paper_share": paper::row_of(&c.scene, &g.name).and_then(paper::share),
                "paper_ratio": paper::row_of(&c.scene, &g.name).map(|r| r.ratio),
                "mean_data_age_frames": g.tally.mean_age(),
            })
        })
        .collect();
    let q = |f: fn(&super::FrameQuality) -> f64| mean(c.quality.iter().map(f));
    let ceiling = ceiling(&c.direct, c.threads);
    json!({
        "scene": c.scene,
        "frames": c.frames.len(),
        "first_frame": c.frames.first(),
        "width": c.width,
        "height": c.height,
        "spp": c.spp,
        "shading_rate": c.shading_rate,
        "lookup_rate": c.lookup_rate.name(),
        "texel_precision": texel_precision_name(c.texel_precision),
        "reference_spp": c.reference_spp,
        "objects": objects,
        "totals": {
            "dynamic_evals": sm_total.dynamic_evals,
            "static_evals": sm_total.static_evals,
            "ratio": sm_total.ratio(),
            "tiles_produced": sm_total.tiles_produced,
            "mean_probes": sm_total.mean_probes(),
        },
        "time": {
            "direct_s": direct_s,
            "shadermap_s": sm_s,
            "warm_s": warm_s,
            "speedup": direct_s / sm_s,
            "ceiling": ceiling,
            "threads": c.threads,
            "share_of_ceiling": direct_s / sm_s / ceiling,
            "cold_over_warm": sm_s / warm_s,
            "repeat": c.repeat,
            "runs_s": c.runs_s,
            "direct_per_frame_s": c.direct.frame_s,
            "shadermap_per_frame_s": c.shadermap.frame_s,
            "warm_per_frame_s": c.warm_frame_s,
            "direct_breakdown": timing_json(&c.direct),
            "shadermap_breakdown": timing_json(&c.shadermap),
        },
        "quality": {
            "psnr_shadermap_db": q(|f| f.psnr_shadermap_db),
            "psnr_direct_db": q(|f| f.psnr_direct_db),
            "ssim_shadermap": q(|f| f.ssim_shadermap),
            "ssim_direct": q(|f| f.ssim_direct),
            "flip_shadermap": q(|f| f.flip_shadermap),
            "flip_direct": q(|f| f.flip_direct),
            "per_frame": c.quality,
        },
        "costs_ns": cost_rows(c).iter().map(|r| json!({
            "group": r.group, "static_phase": r.shader, "channels": r.channels, "G_flops": r.flops,
            "G": r.costs.g_ns, "O": r.costs.o_ns, "R": r.costs.r_ns, "A": r.costs.a, "L": r.costs.l, "U": r.costs.u,
            "C_predicted": r.costs.predicted_ns(), "C_measured": r.costs.measured_ns,
            "unfactored": r.unfactored_ns,
        })).collect::<Vec<_>>(),
        "tile_size_study": c.tiles,
        "complexity_study": c.complexity,
        "probe_budget_study": c.probes,
        "lookup_rate_study": c.lookup_rates,
        "texel_precision_study": c.precisions,
        "baking": c.baking,
    })
}

/// The animation's speedup ceiling: the speedup of a shadermap mode whose own costs (production,
/// overhead, reconstruction) were free. Every other cost — frame setup, raster, the dynamic
/// phase, the film — is the same in both modes (issue 14), so that mode would take direct
/// mode's wall time less its static phase. The static phase is summed over the `threads` that
/// run it in the parallel tile loop, so it takes `static_s / threads` of the wall. (Rounds 2–8
/// took the phases' sum over raster + dynamic, leaving setup, the film and idle threads out of
/// the denominator, so that even a free shadermap fell short of it.)
fn ceiling(direct: &Run, threads: usize) -> f64 {
    let wall = sum(&direct.frame_s);
    let static_wall = direct.report.total().seconds.static_s / threads.max(1) as f64;
    let removable = (static_wall / wall).clamp(0.0, 0.999);
    1.0 / (1.0 - removable)
}

fn timing_json(r: &Run) -> Value {
    let t = &r.report.timing;
    let p = r.report.total().seconds;
    json!({
        "raster_s": t.raster_s, "static_s": p.static_s, "overhead_s": p.overhead_s,
        "reconstruct_s": p.reconstruct_s, "dynamic_s": p.dynamic_s, "wall_s": t.wall_s,
    })
}

/// A few lines for the terminal.
pub fn text_summary(c: &Comparison) -> String {
    let (d, s, w) = (
        sum(&c.direct.frame_s),
        sum(&c.shadermap.frame_s),
        sum(&c.warm_frame_s),
    );
    let top = ceiling(&c.direct, c.threads);
    let mut o = format!(
        "{}: {} frames {}x{} {} spp — direct {:.2} s, shadermap {:.2} s (speedup {:.2}x of a ceiling {:.2}x: {:.0}%), warm {:.2} s (cold/warm {:.2}){}\n",
        c.scene, c.frames.len(), c.width, c.height, c.spp, d, s, d / s,
        top, 100.0 * d / s / top, w, s / w, best_of(c)
    );
    for group in &c.shadermap.report.groups {
        let (g, k) = (&group.name, &group.tally.counts);
        let _ = writeln!(
            o,
            "  {g:<10} shader evals {:>12} static evals {:>12} ratio {:>6.1}:1 (paper {})  A {:.2}",
            k.dynamic_evals,
            k.static_evals,
            k.ratio(),
            paper::row_of(&c.scene, g).map_or("—".into(), |r| format!("{}:1", r.ratio)),
            k.mean_probes()
        );
    }
    for q in &c.quality {
        let _ = writeln!(
            o,
            "  frame {:4}: PSNR shadermap {:.2} dB, direct {:.2} dB; FLIP shadermap {:.4}, direct {:.4}",
            q.frame, q.psnr_shadermap_db, q.psnr_direct_db, q.flip_shadermap, q.flip_direct
        );
    }
    o
}

/// How the times were taken, when each is the fastest of several runs: every run's seconds.
fn best_of(c: &Comparison) -> String {
    if c.repeat < 2 {
        return String::new();
    }
    let list = |v: &[f64]| {
        v.iter()
            .map(|s| format!("{s:.2}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let r = &c.runs_s;
    format!(
        " Fastest of {} runs each, taking turns: direct {}; shadermap {}; warm {}.",
        c.repeat,
        list(&r.direct),
        list(&r.shadermap),
        list(&r.warm)
    )
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// `report.html`.
pub fn report(c: &Comparison) -> String {
    let mut h = String::new();
    let (d, s, w) = (
        sum(&c.direct.frame_s),
        sum(&c.shadermap.frame_s),
        sum(&c.warm_frame_s),
    );
    let top = ceiling(&c.direct, c.threads);
    let _ = write!(
        h,
        "<!doctype html><html><head><meta charset=\"utf-8\"><title>shadermaps — {0}</title><style>\
body{{font-family:sans-serif;max-width:1100px;margin:2em auto;color:#222}}table{{border-collapse:collapse;margin:1em 0}}\
td,th{{border:1px solid #ccc;padding:4px 8px;text-align:right}}th{{background:#f3f3f3}}td:first-child{{text-align:left}}\
img{{image-rendering:pixelated;max-width:100%}}figure{{display:inline-block;margin:4px}}figcaption{{font-size:12px;text-align:center}}\
.note{{color:#666;font-size:13px}}</style></head><body><h1>shadermaps — {0}</h1>\
<p>{1} frames at {2}×{3}, {4} spp, shading rate {14}, lookups per {15}, texel precision {16}; reference {5} spp. Direct {6:.2} s, shadermap {7:.2} s (<b>{8:.2}× faster</b>), \
warm {9:.2} s (cold/warm {10:.2}). Ceiling {11:.2}× (direct time over direct time less its static phase: the speedup of a \
shadermap mode whose own costs were free): {12:.0}% of it reached.{13}</p>",
        esc(&c.scene), c.frames.len(), c.width, c.height, c.spp, c.reference_spp, d, s, d / s, w, s / w,
        top, 100.0 * d / s / top, best_of(c), c.shading_rate, c.lookup_rate.name(),
        texel_precision_name(c.texel_precision)
    );

    // Table 1.
    let total = c.shadermap.report.total().counts;
    let pct = |x: f64| format!("{:.0}%", 100.0 * x);
    h += "<h2>Table 1 — shader and static-phase evaluations</h2><table><tr><th>object</th><th>shader evaluations</th><th>share</th><th>paper share</th><th>static evaluations</th><th>ratio U</th><th>paper U</th><th>tiles</th><th>texels</th><th>mean probes A</th><th>binding</th></tr>";
    for group in &c.shadermap.report.groups {
        let (g, k) = (&group.name, &group.tally.counts);
        let paper = paper::row_of(&c.scene, g);
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{:.3e}</td><td>{}</td><td>{}</td><td>{:.3e}</td><td>{:.1}:1</td><td>{}</td><td>{}</td><td>{}</td><td>{:.2}</td><td>{}</td></tr>",
            esc(g), k.dynamic_evals as f64,
            pct(k.dynamic_evals as f64 / total.dynamic_evals.max(1) as f64),
            paper.map_or("—".into(), |r| format!("{} {}", r.object, paper::share(r).map_or("—".into(), pct))),
            k.static_evals as f64, k.ratio(),
            paper.map_or("—".into(), |r| format!("{}:1", r.ratio)), k.tiles_produced,
            group.precision.name(), k.mean_probes(), esc(&group.decision)
        );
    }
    let _ = write!(
        h,
        "<tr><td><b>total</b></td><td>{:.3e}</td><td>100%</td><td></td><td>{:.3e}</td><td>{:.1}:1</td><td></td><td>{}</td><td></td><td>{:.2}{}</td><td></td></tr></table>",
        total.dynamic_evals as f64, total.static_evals as f64, total.ratio(), total.tiles_produced, total.mean_probes(),
        paper::mean_probes(&c.scene).map_or(String::new(), |a| format!(" (paper {a})"))
    );
    let paper_rows: Vec<_> = paper::rows(&c.scene).collect();
    if !paper_rows.is_empty() {
        h += "<h3>The paper's Table 1 columns, ours beside theirs</h3><table><tr><th>object</th><th>shader evaluations</th><th>paper</th><th>static evaluations</th><th>paper</th><th>ratio</th><th>paper</th><th>mean data age (frames)</th><th>where U falls short of half the paper's</th></tr>";
        for r in paper_rows {
            let mut ours = render::renderer::Tally::default();
            for g in c
                .shadermap
                .report
                .groups
                .iter()
                .filter(|g| r.groups.contains(&g.name.as_str()))
            {
                ours.merge(&g.tally);
            }
            let k = &ours.counts;
            let (age, frames) = (ours.mean_age(), c.frames.len());
            let why = if k.lookups == 0 {
                "shaded directly (its binding): no shadermap to reuse".to_string()
            } else if k.ratio() < r.ratio / 2.0 {
                format!(
                    "its data is {age:.1} frames old on average over {frames} frames (Figure 3 \
                     shows it young): surface newly in view frame after frame, which no cache can reuse"
                )
            } else {
                String::new()
            };
            let _ = write!(
                h,
                "<tr><td>{} ({})</td><td>{:.2e}</td><td>{:.1e}</td><td>{:.2e}</td><td>{:.1e}</td><td>{:.1}:1</td><td>{}:1</td><td>{:.1}</td><td>{}</td></tr>",
                r.object, esc(&r.groups.join(" + ")), k.dynamic_evals as f64, r.shader_evals,
                k.static_evals as f64, r.static_evals, k.ratio(), r.ratio, age, esc(&why)
            );
        }
        let _ = write!(
            h,
            "</table><p class=\"note\">Why the counts differ: resolution ({}×{} here against the paper's ≈ 2 Mpixels), \
samples ({} spp with one shader evaluation per sample), the shot (our camera path and timing after the paper's description), \
and the shader (ours, after the paper's description; reuse depends on the view and the parameterization, not the shader). \
Shares of shader evaluations and reuse ratios are the comparable figures; where U falls short, the data-age pictures \
(Figure 3) show which parts are new each frame.</p>",
            c.width, c.height, c.spp
        );
    }

    // Tables 2 and 3.
    let rows = cost_rows(c);
    h += "<h2>Table 2 — measured costs (ns)</h2><p class=\"note\">G: static phase per texel; O: factoring overhead (surface evaluation) per texel; R: reconstruction per trilinear probe (an isotropic lookup), measured over the run. G FLOPs: executed floating-point operations per level-0 evaluation of the static phase, counted by the SL interpreter running its <code>.sl</code> twin (— where it has none). Paper (FLOPs G/O/channels/R): Floor 280/0/3/60, Pins 20/50/3/60, Ball 130/40/1/20.</p><table><tr><th>object</th><th>static phase</th><th>G FLOPs</th><th>G</th><th>O</th><th>channels</th><th>R</th></tr>";
    for r in &rows {
        let flops = r.flops.map_or("—".to_string(), |f| format!("{f:.0}"));
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{:.1}</td><td>{:.1}</td><td>{}</td><td>{:.1}</td></tr>",
            esc(&r.group),
            esc(&r.shader),
            flops,
            r.costs.g_ns,
            r.costs.o_ns,
            r.channels,
            r.costs.r_ns
        );
    }
    h += "</table>";
    let direct = c.direct.report.total().costs();
    let sm = c.shadermap.report.total().costs();
    h += "<h2>Table 3 — unfactored static cost vs C = R·A·L + (G+O)/U (ns per shader evaluation)</h2><p class=\"note\">unfactored: the direct run's static phase per sample; C measured: the shadermap run's static phase, overhead and reconstruction per sample; L: lookups per shader evaluation (the paper's C = R·A + (G+O)/U has L = 1: a lookup at every sample; here a pixel's samples on one stretch of surface share one).</p><table><tr><th>object</th><th>unfactored</th><th>A</th><th>L</th><th>U</th><th>C predicted</th><th>C measured</th><th>C / unfactored</th></tr>";
    let table3 = rows
        .iter()
        .map(|r| (esc(&r.group), r.unfactored_ns, r.costs))
        .chain([("<b>all objects</b>".to_string(), direct.g_ns, sm)]);
    for (group, unfactored, k) in table3 {
        let _ = write!(
            h,
            "<tr><td>{}</td><td>{:.1}</td><td>{:.2}</td><td>{:.2}</td><td>{:.1}</td><td>{:.1}</td><td>{:.1}</td><td>{:.2}</td></tr>",
            group,
            unfactored,
            k.a,
            k.l,
            k.u,
            k.predicted_ns(),
            k.measured_ns,
            k.measured_ns / unfactored
        );
    }
    h += "</table>";

    // Figure 2.
    h += "<h2>Figure 2 — with shadermaps, without, magnified difference (×8), reference</h2>";
    for (f, sm, di, diff, rf) in &c.figures {
        let _ = write!(h, "<div><b>frame {f}</b><br>");
        for (img, cap) in [
            (sm, "shadermap"),
            (di, "direct"),
            (diff, "|shadermap − direct| × 8"),
            (rf, "reference"),
        ] {
            let _ = write!(
                h,
                "<figure><img src=\"{img}\"><figcaption>{cap}</figcaption></figure>"
            );
        }
        h += "</div>";
    }
    // Figure 3.
    h += "<h2>Figure 3 — data age (brighter = younger) and the animation</h2>";
    for (f, img) in &c.ages {
        let _ = write!(
            h,
            "<figure><img src=\"{img}\"><figcaption>age, frame {f}</figcaption></figure>"
        );
    }
    let _ = write!(
        h,
        "<figure><img src=\"{}\"><figcaption>animated preview (APNG)</figcaption></figure>",
        c.preview
    );

    // Quality.
    h += "<h2>Quality against the reference</h2><table><tr><th>frame</th><th>PSNR shadermap</th><th>PSNR direct</th><th>SSIM shadermap</th><th>SSIM direct</th><th>FLIP shadermap</th><th>FLIP direct</th></tr>";
    for q in &c.quality {
        let _ = write!(h, "<tr><td>{}</td><td>{:.2}</td><td>{:.2}</td><td>{:.4}</td><td>{:.4}</td><td>{:.4}</td><td>{:.4}</td></tr>",
            q.frame, q.psnr_shadermap_db, q.psnr_direct_db, q.ssim_shadermap, q.ssim_direct, q.flip_shadermap, q.flip_direct);
    }
    h += "</table>";

    // Time per frame.
    let series = |name, color, v: &[f64]| Series {
        name,
        color,
        points: c
            .frames
            .iter()
            .zip(v)
            .map(|(&f, &t)| (f as f64, t))
            .collect(),
    };
    h += &line_chart(
        "time per frame",
        "frame",
        "seconds",
        &[
            series("direct", "#c0392b", &c.direct.frame_s),
            series("shadermap", "#2471a3", &c.shadermap.frame_s),
            series("warm (limit)", "#27ae60", &c.warm_frame_s),
        ],
    );

    // Studies.
    if !c.tiles.is_empty() {
        h += "<h2>Tile-size study</h2><table><tr><th>tile</th><th>static evaluations</th><th>tiles</th><th>peak MiB</th><th>wall s</th></tr>";
        for t in &c.tiles {
            let _ = write!(
                h,
                "<tr><td>{}</td><td>{:.3e}</td><td>{}</td><td>{:.1}</td><td>{:.2}</td></tr>",
                t.tile_size,
                t.static_evals as f64,
                t.tiles,
                t.peak_bytes as f64 / 1048576.0,
                t.wall_s
            );
        }
        h += "</table>";
        let pts = |f: fn(&super::TileStudy) -> f64| {
            c.tiles.iter().map(|t| (t.tile_size as f64, f(t))).collect()
        };
        h += &line_chart(
            "tile size: wall time",
            "tile size",
            "seconds",
            &[Series {
                name: "shadermap",
                color: "#2471a3",
                points: pts(|t| t.wall_s),
            }],
        );
        h += &line_chart(
            "tile size: static evaluations",
            "tile size",
            "evaluations",
            &[Series {
                name: "static",
                color: "#8e44ad",
                points: pts(|t| t.static_evals as f64),
            }],
        );
    }
    if !c.complexity.is_empty() {
        h += "<h2>Complexity study — every static phase replicated (work ×1 to ×8)</h2><p class=\"note\">Each object's static phase evaluated 1, 2, 4 and 8 times at far-apart offsets of its position and averaged: its whole work multiplied, at any footprint.</p>";
        let pts = |f: fn(&super::ComplexityStudy) -> f64| {
            c.complexity
                .iter()
                .map(|k| (k.layers as f64, f(k)))
                .collect()
        };
        h += &line_chart(
            "seconds per frame vs static work",
            "copies",
            "s / frame",
            &[
                Series {
                    name: "direct",
                    color: "#c0392b",
                    points: pts(|k| k.direct_s_per_frame),
                },
                Series {
                    name: "shadermap",
                    color: "#2471a3",
                    points: pts(|k| k.shadermap_s_per_frame),
                },
            ],
        );
    }
    if !c.probes.is_empty() {
        h += "<h2>Probe-budget study — FELINE's most probes per lookup</h2><p class=\"note\">The reference frames in shadermap mode, every object through its shadermap, against the reference; reconstruction time per lookup summed over threads. Spacing <i>texel</i>: FELINE's 2M/m − 1 probes one texel apart; <i>minor</i>: one probe per M/m, two texels apart; <i>adaptive</i>: texel where the budget holds its probes, minor where texel would lengthen the minor axis.</p><table><tr><th>spacing</th><th>max probes</th><th>mean probes A</th><th>ns per lookup</th><th>PSNR dB</th><th>FLIP</th></tr>";
        for p in &c.probes {
            let _ = write!(
                h,
                "<tr><td>{}</td><td>{}</td><td>{:.2}</td><td>{:.0}</td><td>{:.2}</td><td>{:.4}</td></tr>",
                p.spacing, p.max_probes, p.mean_probes, p.ns_per_lookup, p.psnr_db, p.flip
            );
        }
        h += "</table>";
    }
    if !c.lookup_rates.is_empty() {
        h += "<h2>Lookup-rate study — a lookup per pixel, or per sample</h2><p class=\"note\">The reference frames in shadermap mode, every object through its shadermap, against the reference. <i>pixel</i>: a pixel's samples on one stretch of surface (one triangle, or neighbouring triangles within the footprint in (u, v)) share one lookup at the centroid of their (u, v) (their footprint is the pixel's anyway); <i>sample</i>: a lookup at every sample (the paper's). Reconstruction time per shader evaluation summed over threads.</p><table><tr><th>lookups per</th><th>lookups per sample L</th><th>ns per sample</th><th>PSNR dB</th><th>FLIP</th></tr>";
        for r in &c.lookup_rates {
            let _ = write!(
                h,
                "<tr><td>{}</td><td>{:.2}</td><td>{:.0}</td><td>{:.2}</td><td>{:.4}</td></tr>",
                r.lookup_rate, r.lookups_per_sample, r.ns_per_sample, r.psnr_db, r.flip
            );
        }
        h += "</table>";
    }
    if !c.precisions.is_empty() {
        h += "<h2>Texel-precision study — float or half tiles</h2><p class=\"note\">The reference frames in shadermap mode, every object through its shadermap and every map in the precision named, against the reference. Half tiles round each static channel once to 11 significant bits and take half the memory (a budget holds twice the tiles) and half the bytes per read. Reconstruction time per shader evaluation summed over threads.</p><table><tr><th>texels</th><th>ns per sample</th><th>peak MiB</th><th>PSNR dB</th><th>FLIP</th></tr>";
        for p in &c.precisions {
            let _ = write!(
                h,
                "<tr><td>{}</td><td>{:.0}</td><td>{:.1}</td><td>{:.2}</td><td>{:.4}</td></tr>",
                p.texel_precision,
                p.ns_per_sample,
                p.peak_bytes as f64 / 1048576.0,
                p.psnr_db,
                p.flip
            );
        }
        h += "</table>";
    }
    if let Some(b) = &c.baking {
        let _ = write!(h, "<h2>Baking every level down to the finest used, vs on demand</h2><table><tr><th></th><th>static evaluations</th><th>memory MiB</th></tr>\
<tr><td>baked (time estimated from measured G+O: {:.1} s)</td><td>{:.3e}</td><td>{:.1}</td></tr><tr><td>on demand</td><td>{:.3e}</td><td>{:.1} (peak)</td></tr></table>",
            b.estimated_s, b.static_evals as f64, b.bytes as f64 / 1048576.0, b.on_demand_static_evals as f64, b.on_demand_bytes as f64 / 1048576.0);
    }
    h += "</body></html>\n";
    h
}
