//! `shadermaps compare SCENE`: the paper's measurements for one animation, in one run.
//!
//! Renders the animation in direct mode and in shadermap mode with the same samples, then again
//! in shadermap mode with every tile already resident (warm: the floor on-demand production
//! approaches), a high-spp direct reference on a few frames, and the studies the paper left open
//! (tile size, static-phase complexity, baking). Writes `summary.json` and a self-contained
//! `report.html` with its images beside it.

mod html;
mod svg;

use crate::config::{CompareConfig, FelineArgs, SpacingArg};
use anyhow::{Context, Result};
use render::complexity::Replicated;
use render::image::{GrayImage, Image};
use render::image_io;
use render::metrics::{difference_image, flip, psnr, ssim, Space};
use render::renderer::{LookupRate, Mode, RenderSettings, Renderer, RunReport, Tally};
use render::scene::{Binding, Scene};
use scenes::sl_adapter::{static_phase_flops, ShaderPath};
use serde::Serialize;
use shadermap::{FelineParams, Filter, TexelPrecision};
use std::io::Write;
use std::sync::Arc;

/// One run of the animation.
pub struct Run {
    /// Seconds per frame.
    pub frame_s: Vec<f64>,
    /// What the run measured (per object, per group, in total).
    pub report: RunReport,
}

/// A frame kept from a run: its image and, in shadermap mode, per-pixel data age.
type KeptFrame = (u32, Image, Option<Vec<f32>>);

fn settings(base: &RenderSettings, mode: Mode, spp: u32, tile: Option<u32>) -> RenderSettings {
    RenderSettings {
        mode,
        spp,
        tile_size: tile.or(base.tile_size),
        ..*base
    }
}

/// Render `frames` with a fresh renderer; `keep` says which frames' images (and ages) to return.
fn run_animation(
    pool: &rayon::ThreadPool,
    scene: &Scene,
    s: RenderSettings,
    frames: &[u32],
    keep: &dyn Fn(u32) -> bool,
) -> Result<(Run, Vec<KeptFrame>, Renderer)> {
    let mut r = Renderer::new(scene.clone(), s)?;
    let mut kept = Vec::new();
    let mut frame_s = Vec::new();
    for &f in frames {
        let before = r.timing().wall_s;
        let out = pool.install(|| r.render_frame(f))?;
        frame_s.push(r.timing().wall_s - before);
        if keep(f) {
            kept.push((f, out.image, out.ages));
        }
    }
    let run = Run {
        frame_s,
        report: r.report(),
    };
    Ok((run, kept, r))
}

/// Quality of one reference frame.
#[derive(Debug, Serialize)]
pub struct FrameQuality {
    /// Frame number.
    pub frame: u32,
    /// PSNR of shadermap mode against the reference (dB, sRGB).
    pub psnr_shadermap_db: f64,
    /// PSNR of direct mode at the same spp.
    pub psnr_direct_db: f64,
    /// SSIM of shadermap mode.
    pub ssim_shadermap: f64,
    /// SSIM of direct mode.
    pub ssim_direct: f64,
    /// Mean FLIP of shadermap mode.
    pub flip_shadermap: f64,
    /// Mean FLIP of direct mode.
    pub flip_direct: f64,
}

/// One tile size of the tile-size study.
#[derive(Debug, Serialize)]
pub struct TileStudy {
    /// Tile side.
    pub tile_size: u32,
    /// Static evaluations.
    pub static_evals: u64,
    /// Tiles produced.
    pub tiles: u64,
    /// Peak shadermap memory in bytes.
    pub peak_bytes: usize,
    /// Wall seconds for the animation.
    pub wall_s: f64,
}

/// One point of the complexity study.
#[derive(Debug, Serialize)]
pub struct ComplexityStudy {
    /// Copies of every static phase ([`Replicated`]): the work multiplier.
    pub layers: u32,
    /// Direct seconds per frame.
    pub direct_s_per_frame: f64,
    /// Shadermap seconds per frame.
    pub shadermap_s_per_frame: f64,
}

/// One probe budget of the probe-budget study (FELINE's `max_probes` and probe spacing).
#[derive(Debug, Serialize)]
pub struct ProbeStudy {
    /// Probe spacing rule: `texel` (2M/m − 1 probes), `minor` (M/m) or `adaptive`.
    pub spacing: &'static str,
    /// Most probes per lookup.
    pub max_probes: u32,
    /// Mean probes per lookup measured (A).
    pub mean_probes: f64,
    /// Reconstruction nanoseconds per lookup (R·A, summed over threads).
    pub ns_per_lookup: f64,
    /// Mean PSNR against the reference frames (dB, sRGB).
    pub psnr_db: f64,
    /// Mean FLIP against the reference frames.
    pub flip: f64,
}

/// One lookup rate of the lookup-rate study.
#[derive(Debug, Serialize)]
pub struct LookupRateStudy {
    /// `pixel` (a lookup per pixel and stretch of surface, shared by its samples) or `sample`.
    pub lookup_rate: &'static str,
    /// Lookups per shader evaluation (L).
    pub lookups_per_sample: f64,
    /// Reconstruction nanoseconds per shader evaluation (R·A·L, summed over threads).
    pub ns_per_sample: f64,
    /// Mean PSNR against the reference frames (dB, sRGB).
    pub psnr_db: f64,
    /// Mean FLIP against the reference frames.
    pub flip: f64,
}

/// One point of the texel-precision study.
#[derive(Debug, Serialize)]
pub struct PrecisionStudy {
    /// `float` or `half`: every map's.
    pub texel_precision: &'static str,
    /// Reconstruction nanoseconds per shader evaluation (R·A·L, summed over threads).
    pub ns_per_sample: f64,
    /// Peak resident shadermap bytes.
    pub peak_bytes: usize,
    /// Mean PSNR against the reference frames (dB, sRGB).
    pub psnr_db: f64,
    /// Mean FLIP against the reference frames.
    pub flip: f64,
}

/// Baking every tile of every level down to the finest level used, against on demand.
#[derive(Debug, Serialize)]
pub struct Baking {
    /// Texels baked (static evaluations).
    pub static_evals: u64,
    /// Bytes baked.
    pub bytes: u64,
    /// Seconds to bake, from the measured static cost per texel (G + O).
    pub estimated_s: f64,
    /// On-demand static evaluations, for comparison.
    pub on_demand_static_evals: u64,
    /// On-demand peak bytes.
    pub on_demand_bytes: usize,
}

/// Everything `compare` measured.
pub struct Comparison {
    /// Scene name.
    pub scene: String,
    /// Frames rendered.
    pub frames: Vec<u32>,
    /// Image size.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel.
    pub spp: u32,
    /// Shading rate of both modes.
    pub shading_rate: f32,
    /// How often the shadermap runs' lookups run.
    pub lookup_rate: LookupRate,
    /// How the shadermap runs' tiles store their texels (`None`: each static phase's own).
    pub texel_precision: Option<TexelPrecision>,
    /// Reference spp.
    pub reference_spp: u32,
    /// Worker threads of every run.
    pub threads: usize,
    /// Direct run.
    pub direct: Run,
    /// Shadermap run, cold (tiles produced on demand).
    pub shadermap: Run,
    /// Shadermap run again with every tile resident.
    pub warm_frame_s: Vec<f64>,
    /// Timed runs of each mode; `direct`, `shadermap` and `warm_frame_s` are the fastest.
    pub repeat: u32,
    /// Every timed run's total seconds.
    pub runs_s: RunTotals,
    /// Quality per reference frame.
    pub quality: Vec<FrameQuality>,
    /// Tile-size study.
    pub tiles: Vec<TileStudy>,
    /// Complexity study.
    pub complexity: Vec<ComplexityStudy>,
    /// Probe-budget study.
    pub probes: Vec<ProbeStudy>,
    /// Lookup-rate study.
    pub lookup_rates: Vec<LookupRateStudy>,
    /// Texel-precision study.
    pub precisions: Vec<PrecisionStudy>,
    /// Baking.
    pub baking: Option<Baking>,
    /// Images written, relative to the report.
    pub figures: Vec<(u32, String, String, String, String)>,
    /// Data-age images.
    pub ages: Vec<(u32, String)>,
    /// Animated preview.
    pub preview: String,
    /// Per report group: FLOPs per level-0 evaluation of its static phase, counted by the SL
    /// interpreter running the phase's `.sl` twin (`None`: no twin).
    pub static_flops: Vec<(String, Option<f64>)>,
}

fn sum(v: &[f64]) -> f64 {
    v.iter().sum()
}

/// Total seconds of every timed run of each mode, in the order they ran (`--repeat`).
#[derive(Debug, Default, Serialize)]
pub struct RunTotals {
    /// Direct runs.
    pub direct: Vec<f64>,
    /// Shadermap runs, cold.
    pub shadermap: Vec<f64>,
    /// Shadermap runs again, every tile resident.
    pub warm: Vec<f64>,
}

/// Keep `new` in `best` if its seconds per frame (`frame_s`) sum to less (or it is the first).
fn keep_faster<T>(best: &mut Option<T>, new: T, frame_s: impl Fn(&T) -> &[f64]) {
    if best
        .as_ref()
        .is_none_or(|b| sum(frame_s(&new)) < sum(frame_s(b)))
    {
        *best = Some(new);
    }
}

/// Run the comparison.
pub fn run(a: CompareConfig) -> Result<()> {
    let CompareConfig {
        scene,
        width,
        height,
        first,
        end,
        threads,
        out,
        ..
    } = &a;
    let (scene, width, height, first, out) = (scene, *width, *height, *first, out.as_path());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(*threads)
        .build()
        .context("cannot start worker threads")?;
    let frames: Vec<u32> = (first..*end).collect();
    // The scene's figure frames where it names them (and they are rendered), else frames
    // spread over the animation.
    let n_ref = a.reference_frames.min(frames.len() as u32) as usize;
    let named: Vec<u32> = scenes::find(&scene.name)
        .map_or(&[][..], |b| b.figure_frames)
        .iter()
        .copied()
        .filter(|f| frames.contains(f))
        .take(n_ref)
        .collect();
    let reference_frames: Vec<u32> = if named.is_empty() {
        (0..n_ref)
            .map(|k| frames[k * (frames.len() - 1) / (n_ref - 1).max(1)])
            .collect()
    } else {
        named
    };
    let base = RenderSettings {
        filter: a.filter,
        shading_rate: a.shading_rate,
        lookup_rate: a.lookup_rate,
        texel_precision: a.texel_precision,
        binding: Some(a.binding),
        ..RenderSettings::new(width, height, a.spp, Mode::Shadermap)
    };
    let is_ref = |f: u32| reference_frames.contains(&f);
    let step = (frames.len() / 48).max(1) as u32;
    let in_preview = |f: u32| (f - first) % step == 0;

    eprintln!(
        "compare {}: {width}x{height}, {} frames, {} spp",
        scene.name,
        frames.len(),
        a.spp
    );
    // The modes take turns, so a slow spell of the machine does not fall on one mode alone;
    // each keeps its fastest run (the runs are deterministic: images and counts agree).
    let (mut direct, mut shadermap, mut warm_frame_s) = (None, None, None);
    let mut runs_s = RunTotals::default();
    for k in 1..=a.repeat {
        let of = |k: u32| match a.repeat {
            1 => String::new(),
            n => format!(" ({k} of {n})"),
        };
        eprintln!("  direct{}…", of(k));
        let d = run_animation(
            &pool,
            scene,
            settings(&base, Mode::Direct, a.spp, None),
            &frames,
            &is_ref,
        )?;
        runs_s.direct.push(sum(&d.0.frame_s));
        keep_faster(&mut direct, (d.0, d.1), |(r, _)| &r.frame_s);
        eprintln!("  shadermap, cold then warm{}…", of(k));
        let (run, imgs, mut warm) = run_animation(
            &pool,
            scene,
            settings(&base, Mode::Shadermap, a.spp, None),
            &frames,
            &|f| is_ref(f) || in_preview(f),
        )?;
        let mut warm_s = Vec::new();
        for &f in &frames {
            let before = warm.timing().wall_s;
            pool.install(|| warm.render_frame(f))?;
            warm_s.push(warm.timing().wall_s - before);
        }
        runs_s.shadermap.push(sum(&run.frame_s));
        runs_s.warm.push(sum(&warm_s));
        keep_faster(&mut shadermap, (run, imgs), |(r, _)| &r.frame_s);
        keep_faster(&mut warm_frame_s, warm_s, |w| w);
    }
    // `repeat` is at least 1 (checked), so every mode ran.
    let ((direct, direct_imgs), (shadermap, sm_imgs), warm_frame_s) = (
        direct.context("no direct run")?,
        shadermap.context("no shadermap run")?,
        warm_frame_s.context("no warm run")?,
    );
    eprintln!(
        "  reference ({} spp on {} frames)…",
        a.reference_spp,
        reference_frames.len()
    );
    let (_, ref_imgs, _) = run_animation(
        &pool,
        scene,
        // The ground truth of the pixel: each sample band-limited to its own footprint.
        RenderSettings {
            shading_rate: 1.0 / a.reference_spp as f32,
            ..settings(&base, Mode::Direct, a.reference_spp, None)
        },
        &reference_frames,
        &|_| true,
    )?;

    // Quality and Figure 2.
    let mut quality = Vec::new();
    let mut figures = Vec::new();
    for (f, reference, _) in &ref_imgs {
        let find = |v: &[KeptFrame]| v.iter().find(|(g, _, _)| g == f).map(|(_, i, _)| i.clone());
        let (Some(sm), Some(di)) = (find(&sm_imgs), find(&direct_imgs)) else {
            continue;
        };
        quality.push(FrameQuality {
            frame: *f,
            psnr_shadermap_db: psnr(&sm, reference, Space::Srgb)?,
            psnr_direct_db: psnr(&di, reference, Space::Srgb)?,
            ssim_shadermap: ssim(&sm, reference)?,
            ssim_direct: ssim(&di, reference)?,
            flip_shadermap: flip(reference, &sm)?,
            flip_direct: flip(reference, &di)?,
        });
        let name = |kind: &str| format!("{kind}_{f:04}.png");
        image_io::write_png(out.join(name("shadermap")), &sm)?;
        image_io::write_png(out.join(name("direct")), &di)?;
        image_io::write_png(out.join(name("reference")), reference)?;
        image_io::write_png(out.join(name("diff8x")), &difference_image(&sm, &di, 8.0)?)?;
        figures.push((
            *f,
            name("shadermap"),
            name("direct"),
            name("diff8x"),
            name("reference"),
        ));
    }
    let mut ages = Vec::new();
    let mut preview = Vec::new();
    for (f, img, age) in &sm_imgs {
        if let (true, Some(age)) = (is_ref(*f), age) {
            let g = GrayImage::from_ages(width, height, age, (f - first).max(1) as f32)?;
            let name = format!("age_{f:04}.png");
            image_io::write_png_gray(out.join(&name), &g)?;
            ages.push((*f, name));
        }
        if in_preview(*f) {
            preview.push(img.clone());
        }
    }
    image_io::write_apng(
        out.join("preview.png"),
        &preview,
        (scene.fps / step as f32).round() as u16,
    )?;

    let (mut tiles, mut complexity, mut probes, mut lookup_rates, mut precisions, mut baking) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        None,
    );
    if !a.no_studies {
        eprintln!("  tile-size study…");
        for t in [8, 16, 32, 64] {
            let (run, _, _) = run_animation(
                &pool,
                scene,
                settings(&base, Mode::Shadermap, a.spp, Some(t)),
                &frames,
                &|_| false,
            )?;
            let total = run.report.total().counts;
            tiles.push(TileStudy {
                tile_size: t,
                static_evals: total.static_evals,
                tiles: total.tiles_produced,
                peak_bytes: run.report.cache.peak_bytes,
                wall_s: sum(&run.frame_s),
            });
        }
        complexity = complexity_study(&pool, scene, &base, &frames, a.repeat)?;
        probes = probe_study(&pool, scene, &base, &ref_imgs)?;
        lookup_rates = lookup_rate_study(&pool, scene, &base, &ref_imgs)?;
        precisions = texel_precision_study(&pool, scene, &base, &ref_imgs)?;
        baking = Some(bake_estimate(&shadermap));
    }

    let shader_path = ShaderPath::default();
    let static_flops = scene
        .groups()
        .into_iter()
        .map(|g| {
            let first = scene.objects.iter().find(|o| o.group == g);
            let flops = match first {
                Some(o) => static_phase_flops(o, &scene.texture_path, &shader_path)?,
                None => None,
            };
            Ok((g, flops))
        })
        .collect::<Result<Vec<_>>>()?;
    let cmp = Comparison {
        static_flops,
        scene: scene.name.clone(),
        frames,
        width,
        height,
        spp: a.spp,
        shading_rate: a.shading_rate,
        lookup_rate: a.lookup_rate,
        texel_precision: a.texel_precision,
        reference_spp: a.reference_spp,
        threads: *threads,
        direct,
        shadermap,
        warm_frame_s,
        repeat: a.repeat,
        runs_s,
        quality,
        tiles,
        complexity,
        probes,
        lookup_rates,
        precisions,
        baking,
        figures,
        ages,
        preview: "preview.png".into(),
    };
    let summary = html::summary_json(&cmp);
    let json = serde_json::to_string_pretty(&summary)? + "\n";
    image_io::write_atomic(out.join("summary.json"), |w| w.write_all(json.as_bytes()))?;
    let report = html::report(&cmp);
    image_io::write_atomic(out.join("report.html"), |w| w.write_all(report.as_bytes()))?;
    crate::out!("{}\n", html::text_summary(&cmp))?;
    crate::out!("report: {}\n", out.join("report.html").display())?;
    Ok(())
}

/// Direct and shadermap seconds per frame as the static phases' work grows (every object's
/// static phase [`Replicated`] 1 to 8 times, its FLOPs with it), over all of the comparison's
/// `frames` (the paper's claim is about an animation: over its first 24 frames, mostly the cold
/// start where every tile is new, the hallway's shadermap time grew 1.59× at ×8 work).
fn complexity_study(
    pool: &rayon::ThreadPool,
    scene: &Scene,
    base: &RenderSettings,
    frames: &[u32],
    repeat: u32,
) -> Result<Vec<ComplexityStudy>> {
    let mut out = Vec::new();
    for layers in [1, 2, 4, 8] {
        let mut s = scene.clone();
        for o in &mut s.objects {
            let b = &mut o.binding;
            let phase = b.shader.static_phase.clone();
            b.shader.static_phase = Arc::new(Replicated::new(phase, layers));
            b.static_flops = b.static_flops.map(|g| g * f64::from(layers));
        }
        eprintln!("  complexity study: static work ×{layers}…");
        let per_frame = |mode| -> Result<f64> {
            let (run, _, _) = run_animation(
                pool,
                &s,
                settings(base, mode, base.spp, None),
                frames,
                &|_| false,
            )?;
            Ok(sum(&run.frame_s) / frames.len() as f64)
        };
        // The fastest of `repeat` turns of each mode, as in the main comparison.
        let (mut direct, mut shadermap) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..repeat {
            direct = direct.min(per_frame(Mode::Direct)?);
            shadermap = shadermap.min(per_frame(Mode::Shadermap)?);
        }
        out.push(ComplexityStudy {
            layers,
            direct_s_per_frame: direct,
            shadermap_s_per_frame: shadermap,
        });
    }
    Ok(out)
}

/// Quality and reconstruction cost as FELINE's probe budget grows: the reference frames
/// rendered in shadermap mode (every object through its shadermap) at max probes 1 to 16, with
/// FELINE's `2M/m − 1` probes, with one probe per `M/m` (at one probe the two agree), and with
/// the adaptive rule (the first where the budget holds it, the second beyond) at 4 and 8.
fn probe_study(
    pool: &rayon::ThreadPool,
    scene: &Scene,
    base: &RenderSettings,
    references: &[KeptFrame],
) -> Result<Vec<ProbeStudy>> {
    let level_blend = match &base.filter {
        Filter::Feline(p) => p.level_blend(),
        _ => FelineParams::default().level_blend(),
    };
    let mut out = Vec::new();
    let budgets = [1, 2, 4, 8, 16].map(|n| (SpacingArg::Texel, n));
    let sparse = [2, 4, 8, 16].map(|n| (SpacingArg::Minor, n));
    let adaptive = [4, 8].map(|n| (SpacingArg::Adaptive, n));
    for (spacing, max_probes) in budgets.into_iter().chain(sparse).chain(adaptive) {
        eprintln!(
            "  probe-budget study: {max_probes} probes, {} spacing…",
            spacing.name()
        );
        let s = RenderSettings {
            filter: Filter::Feline(
                FelineArgs {
                    max_probes,
                    probe_spacing: spacing,
                    level_blend,
                }
                .params()?,
            ),
            ..*base
        };
        let (report, psnr_db, flip) = study_run(pool, scene, s, references)?;
        let total = report.total();
        out.push(ProbeStudy {
            spacing: spacing.name(),
            max_probes,
            mean_probes: total.counts.mean_probes(),
            ns_per_lookup: total.seconds.reconstruct_s * 1e9 / total.counts.lookups.max(1) as f64,
            psnr_db,
            flip,
        });
    }
    Ok(out)
}

/// Quality and reconstruction cost of a lookup per pixel and stretch of surface against one per
/// sample: the reference frames in shadermap mode (every object through its shadermap, the
/// comparison's filter) at both rates.
fn lookup_rate_study(
    pool: &rayon::ThreadPool,
    scene: &Scene,
    base: &RenderSettings,
    references: &[KeptFrame],
) -> Result<Vec<LookupRateStudy>> {
    let mut out = Vec::new();
    for lookup_rate in [LookupRate::Pixel, LookupRate::Sample] {
        eprintln!("  lookup-rate study: per {}…", lookup_rate.name());
        let s = RenderSettings {
            lookup_rate,
            ..*base
        };
        let (report, psnr_db, flip) = study_run(pool, scene, s, references)?;
        let total = report.total();
        out.push(LookupRateStudy {
            lookup_rate: lookup_rate.name(),
            lookups_per_sample: total.counts.lookups_per_evaluation(),
            ns_per_sample: reconstruct_ns_per_sample(&total),
            psnr_db,
            flip,
        });
    }
    Ok(out)
}

/// Quality, reconstruction cost and memory of half tiles against float: the reference frames in
/// shadermap mode (every object through its shadermap, every map in that precision).
fn texel_precision_study(
    pool: &rayon::ThreadPool,
    scene: &Scene,
    base: &RenderSettings,
    references: &[KeptFrame],
) -> Result<Vec<PrecisionStudy>> {
    let mut out = Vec::new();
    for precision in [TexelPrecision::Float, TexelPrecision::Half] {
        eprintln!("  texel-precision study: {}…", precision.name());
        let s = RenderSettings {
            texel_precision: Some(precision),
            ..*base
        };
        let (report, psnr_db, flip) = study_run(pool, scene, s, references)?;
        out.push(PrecisionStudy {
            texel_precision: precision.name(),
            ns_per_sample: reconstruct_ns_per_sample(&report.total()),
            peak_bytes: report.cache.peak_bytes,
            psnr_db,
            flip,
        });
    }
    Ok(out)
}

/// Reconstruction nanoseconds per shader evaluation of a study's run (summed over threads).
fn reconstruct_ns_per_sample(total: &Tally) -> f64 {
    total.seconds.reconstruct_s * 1e9 / total.counts.dynamic_evals.max(1) as f64
}

/// The reference frames rendered in shadermap mode at `s` with every object through its
/// shadermap (a study's point): the run's totals and its mean PSNR (dB, sRGB) and FLIP
/// against `references`.
fn study_run(
    pool: &rayon::ThreadPool,
    scene: &Scene,
    s: RenderSettings,
    references: &[KeptFrame],
) -> Result<(RunReport, f64, f64)> {
    let frames: Vec<u32> = references.iter().map(|(f, _, _)| *f).collect();
    let s = RenderSettings {
        binding: Some(Binding::Shadermap),
        ..settings(&s, Mode::Shadermap, s.spp, None)
    };
    let (run, images, _) = run_animation(pool, scene, s, &frames, &|_| true)?;
    let (mut psnr_sum, mut flip_sum) = (0.0, 0.0);
    for ((_, img, _), (_, reference, _)) in images.iter().zip(references) {
        psnr_sum += psnr(img, reference, Space::Srgb)?;
        flip_sum += flip(reference, img)?;
    }
    let n = images.len().max(1) as f64;
    Ok((run.report, psnr_sum / n, flip_sum / n))
}

/// What baking every tile down to the finest level each map used would cost.
fn bake_estimate(sm: &Run) -> Baking {
    let (mut texels, mut bytes) = (0u64, 0u64);
    for o in &sm.report.objects {
        let Some(finest) = o.finest_level else {
            continue;
        };
        let pyr = &o.pyramid;
        for level in finest..pyr.levels() {
            let (tx, ty) = pyr.tiles(level);
            let (ex, ey) = pyr.tile_extent(level);
            let n = tx as u64 * ty as u64 * ex as u64 * ey as u64;
            texels += n;
            bytes += n * o.channels as u64 * 4;
        }
    }
    let total = sm.report.total();
    let s = &total.seconds;
    let per_texel = (s.static_s + s.overhead_s) / total.counts.static_evals.max(1) as f64;
    Baking {
        static_evals: texels,
        bytes,
        estimated_s: texels as f64 * per_texel,
        on_demand_static_evals: total.counts.static_evals,
        on_demand_bytes: sm.report.cache.peak_bytes,
    }
}
