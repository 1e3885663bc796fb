//! `shadermaps render SCENE.rib`: a RenderMan RIB animation rendered frame by frame, its
//! shadermaps kept across frames by the identity rule (`scenes::rib`).
//!
//! The RIB's `Format` sets the image size unless `--size` is given; `--spp`, `--shading-rate`
//! and the other render flags apply as for built-in scenes (the command line wins over
//! `PixelSamples` and `ShadingRate`, with a warning when they differ). Frames are named from
//! `Display`: a name set inside the frame block is the frame's file name (extension from
//! `--format`), a name set for the whole file gets `_NNNN` (the `FrameBegin` number) added, and
//! without `Display` frames are `frame_NNNN`. `--frames A..B` selects `FrameBegin` numbers (a
//! world outside any `FrameBegin` block by its place in the file, from 0).
//! Shaders are SL, by name (`--shader-path` directories are searched after the RIB's own
//! search path). Warnings (unsupported requests, once per name) go to stderr with their
//! location; errors are one located line and exit code 2; Ctrl-C keeps the frames done (exit
//! 130). `stats.json` is the built-in scenes' schema; `identity.json` counts objects created,
//! kept and replaced.

use crate::config::{
    check_shader_dirs, check_shading_rate, check_spp, check_tile_size, parse_frames, parse_size,
    thread_count, writable_dir, FormatArg, RenderArgs,
};
use crate::render_cmd::Interrupted;
use crate::report::Stats;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use render::image::GrayImage;
use render::image_io;
use render::renderer::Renderer;
use render::shading::MAX_STATIC_CHANNELS;
use scenes::rib::{IdentityStats, RibAnimation, RibFrameInfo};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

/// Whether a render's SCENE names a RIB file rather than a built-in scene.
pub fn is_rib(scene: &str) -> bool {
    Path::new(scene)
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("rib"))
}

/// What a RIB render did.
#[derive(Debug, serde::Serialize)]
pub struct RibRun {
    /// Frames rendered (their `FrameBegin` numbers).
    pub frames: Vec<Option<i32>>,
    /// Files written, in frame order.
    pub files: Vec<PathBuf>,
    /// Objects created, kept and replaced across frames.
    pub identity: Identity,
    /// Whether the render stopped early (Ctrl-C).
    #[serde(skip)]
    pub interrupted: bool,
}

/// [`IdentityStats`] as written to `identity.json`.
#[derive(Debug, serde::Serialize, PartialEq, Eq, Clone, Copy)]
pub struct Identity {
    /// Frames read.
    pub frames_read: u32,
    /// Objects (shadermaps) created.
    pub created: u32,
    /// Primitives that kept their shadermap from the previous frame.
    pub kept: u32,
    /// Primitives whose static inputs changed (a new shadermap).
    pub replaced: u32,
}

impl From<IdentityStats> for Identity {
    fn from(s: IdentityStats) -> Self {
        Identity {
            frames_read: s.frames,
            created: s.created,
            kept: s.kept,
            replaced: s.replaced,
        }
    }
}

/// Set by the first Ctrl-C during a RIB render.
static INTERRUPT: AtomicBool = AtomicBool::new(false);

/// Render a RIB file with the render flags `a`, printing the summary. Ctrl-C finishes the
/// frame in flight, writes `stats.json` and `identity.json` for the frames done and ends with
/// [`Interrupted`] (exit 130); a second Ctrl-C exits at once.
pub fn run(a: RenderArgs) -> Result<()> {
    let _ = ctrlc::set_handler(|| {
        if INTERRUPT.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    let run = render_rib(a, &|| INTERRUPT.load(Ordering::SeqCst), &mut |w| {
        eprintln!("shadermaps: {w}")
    })?;
    if run.interrupted {
        let done = run.frames.len() as u32;
        return Err(Interrupted { done, total: done }.into());
    }
    let id = run.identity;
    crate::out!(
        "rendered {} frames; shadermaps: {} created, {} kept across frames, {} replaced (static inputs changed)\n",
        run.frames.len(),
        id.created,
        id.kept,
        id.replaced
    )?;
    Ok(())
}

/// Flip rows of `width` items left to right (a left-handed RIB camera's image).
fn mirror<T>(items: &mut [T], width: usize) {
    for row in items.chunks_mut(width.max(1)) {
        row.reverse();
    }
}

/// The file stem of a frame.
fn stem(info: &RibFrameInfo) -> String {
    let number = info.number.unwrap_or(0);
    match &info.display {
        Some((name, per_frame)) => {
            let base = Path::new(name)
                .file_stem()
                .map_or_else(|| "frame".into(), |s| s.to_string_lossy().into_owned());
            if *per_frame {
                base
            } else {
                format!("{base}_{number:04}")
            }
        }
        None => format!("frame_{number:04}"),
    }
}

/// Render and write every selected frame, asking `stop` before each; `warn` receives each
/// warning line (`file:line:col: warning: …`).
pub fn render_rib(
    a: RenderArgs,
    stop: &dyn Fn() -> bool,
    warn: &mut dyn FnMut(&str),
) -> Result<RibRun> {
    let path = PathBuf::from(&a.scene);
    let (width, height) = match &a.size {
        Some(s) => parse_size(s)?,
        None => (0, 0),
    };
    let range = match &a.frames {
        Some(s) => Some(parse_frames(s, u32::MAX)?),
        None => None,
    };
    check_spp("--spp", a.spp)?;
    let shading_rate = check_shading_rate(a.shading.shading_rate)?;
    check_tile_size(a.tile_size)?;
    let threads = thread_count(a.threads)?;
    let cache_budget_bytes = match a.cache_mb {
        None => None,
        Some(mb) => {
            // Objects arrive frame by frame, so the budget must hold the largest tile any
            // object may have, per thread.
            let least = 64 * 64 * MAX_STATIC_CHANNELS * 4 * threads;
            if !(mb.is_finite() && mb * 1048576.0 >= least as f64) {
                bail!("bad --cache-mb {mb}: a RIB render needs at least {least} bytes (one 64×64 tile of {MAX_STATIC_CHANNELS} channels per thread)");
            }
            Some((mb * 1048576.0) as usize)
        }
    };
    check_shader_dirs(&a.shader_path)?;
    let binding = a.shading.binding.binding();
    let mut anim = RibAnimation::open(&path, a.shader_path.clone())?;
    let out = a
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(anim.name()));
    writable_dir(&out)?;
    let settings = a.settings((width, height), shading_rate, cache_budget_bytes, binding)?;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .context("cannot start worker threads")?;
    let started = pool.install(|| anim.start(settings));
    flush_warnings(&mut anim, warn);
    let Some((mut renderer, mut info)) = started? else {
        bail!("{}: no frame (no WorldBegin … WorldEnd)", path.display());
    };
    let (spp, rate) = info.samples;
    if spp != a.spp as f32 || rate != shading_rate {
        warn(&format!(
            "{}: warning: PixelSamples ({spp} per pixel) and ShadingRate {rate} are overridden by --spp {} and --shading-rate {shading_rate}",
            path.display(),
            a.spp
        ));
    }
    let bar = ProgressBar::new_spinner();
    bar.set_style(
        ProgressStyle::with_template("{spinner} [{elapsed_precise}] {pos} frames  {per_sec}")
            .expect("the progress template is valid"),
    );
    let mut run = RibRun {
        frames: Vec::new(),
        files: Vec::new(),
        identity: anim.stats().into(),
        interrupted: false,
    };
    let mut rendered = 0u32;
    let mut next_index = 0u32;
    // A frame block's place in the file (0, 1, …): what `--frames` selects in a file whose
    // worlds have no FrameBegin number.
    let mut position = 0i64;
    loop {
        let selected = info.number.map_or(position, i64::from);
        let wanted = range.is_none_or(|(first, end)| {
            selected >= 0 && (i64::from(first)..i64::from(end)).contains(&selected)
        });
        if wanted && stop() {
            run.interrupted = true;
            break;
        }
        if wanted {
            // The engine's frame (its jitter seed and data-age clock) is the FrameBegin
            // number where that counts up, so an exported scene renders as the built-in one.
            let index = match info.number {
                Some(n) if n >= 0 && (n as u32) >= next_index => n as u32,
                _ => next_index,
            };
            next_index = index + 1;
            let frame = pool.install(|| renderer.render_frame(index))?;
            let name = stem(&info);
            let (w, h) = (frame.image.width(), frame.image.height());
            let mut image = frame.image;
            let mut ages = frame.ages;
            if info.mirrored {
                mirror(image.pixels_mut(), w as usize);
                if let Some(a) = &mut ages {
                    mirror(a, w as usize);
                }
            }
            let file = out.join(match a.format {
                FormatArg::Png => format!("{name}.png"),
                FormatArg::Exr => format!("{name}.exr"),
            });
            match a.format {
                FormatArg::Png => image_io::write_png(&file, &image)?,
                FormatArg::Exr => image_io::write_exr(&file, &image)?,
            }
            if let Some(ages) = &ages {
                let img = GrayImage::from_ages(w, h, ages, rendered.max(1) as f32)?;
                image_io::write_png_gray(out.join(format!("age_{name}.png")), &img)?;
            }
            run.frames.push(info.number);
            run.files.push(file);
            rendered += 1;
            bar.inc(1);
        }
        position += 1;
        let next = pool.install(|| anim.advance(&mut renderer));
        flush_warnings(&mut anim, warn);
        match next? {
            Some(i) => info = i,
            None => break,
        }
    }
    bar.finish_and_clear();
    run.identity = anim.stats().into();
    write_stats(&renderer, threads, a.filter.name(), &out, &run)?;
    Ok(run)
}

fn flush_warnings(anim: &mut RibAnimation, warn: &mut dyn FnMut(&str)) {
    for w in anim.take_warnings() {
        warn(&w.to_string());
    }
}

fn write_stats(r: &Renderer, threads: usize, filter: &str, out: &Path, run: &RibRun) -> Result<()> {
    let stats = Stats::collect(r, 0, threads, filter);
    let json = serde_json::to_string_pretty(&stats)? + "\n";
    image_io::write_atomic(out.join("stats.json"), |w| w.write_all(json.as_bytes()))?;
    let json = serde_json::to_string_pretty(run)? + "\n";
    image_io::write_atomic(out.join("identity.json"), |w| w.write_all(json.as_bytes()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;
    use std::cell::Cell;

    #[derive(Parser)]
    struct Flags {
        #[command(flatten)]
        render: RenderArgs,
    }

    #[test]
    fn a_stop_keeps_the_frames_done_and_their_stats() {
        let dir = std::env::temp_dir().join(format!("shadermaps-rib-stop-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let frame = |n: u32| {
            format!("FrameBegin {n}\nTranslate 0 0 4\nWorldBegin\nSurface \"matte\"\nSphere 1 -1 1 360\nWorldEnd\nFrameEnd\n")
        };
        let text = format!(
            "Projection \"perspective\"\n{}{}{}",
            frame(1),
            frame(2),
            frame(3)
        );
        let rib = dir.join("stop.rib");
        std::fs::write(&rib, text).unwrap();
        let out = dir.join("out");
        let flags = Flags::parse_from([
            "t",
            rib.to_str().unwrap(),
            "--size",
            "8x6",
            "--spp",
            "1",
            "--out",
            out.to_str().unwrap(),
        ]);
        let calls = Cell::new(0);
        let stop = || {
            calls.set(calls.get() + 1);
            calls.get() > 2
        };
        let run = render_rib(flags.render, &stop, &mut |_| {}).unwrap();
        assert!(run.interrupted);
        assert_eq!(run.frames, vec![Some(1), Some(2)]);
        assert!(out.join("frame_0002.png").is_file() && !out.join("frame_0003.png").exists());
        assert!(out.join("stats.json").is_file() && out.join("identity.json").is_file());
    }
}
