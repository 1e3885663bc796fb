//! `shadermaps render`: the frame loop with a progress bar, image files and `stats.json`.
//!
//! Every file is written under a temporary name and renamed when complete
//! ([`image_io::write_atomic`]), so a final name never holds a partial file. Ctrl-C (SIGINT)
//! sets a flag the frame loop reads before each frame: the frame in flight is finished and
//! written, `stats.json` is written for the frames done, and the command ends with
//! [`Interrupted`] (exit code 130). A second Ctrl-C exits at once (130).
//!
//! Frames are written by a writer thread while the next frame renders (one frame in flight
//! between them), so PNG encoding is off the frame loop's serial path.

use crate::config::{FormatArg, RenderConfig};
use crate::report::Stats;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use render::image::GrayImage;
use render::image_io;
use render::renderer::{FrameOutput, Mode, Renderer};
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

/// The render was interrupted (Ctrl-C); `stats.json` covers the frames done.
#[derive(Debug, thiserror::Error)]
#[error("interrupted after {done} of {total} frames (their images and stats.json are written)")]
pub struct Interrupted {
    /// Frames rendered and written.
    pub done: u32,
    /// Frames asked for.
    pub total: u32,
}

/// Set by the first Ctrl-C.
static INTERRUPT: AtomicBool = AtomicBool::new(false);

/// Run a validated render, stopping cleanly on Ctrl-C.
pub fn run(cfg: RenderConfig) -> Result<()> {
    // Without a handler (it cannot be installed) Ctrl-C still ends the process, less cleanly.
    let _ = ctrlc::set_handler(|| {
        if INTERRUPT.swap(true, Ordering::SeqCst) {
            std::process::exit(130);
        }
    });
    let total = cfg.end - cfg.first;
    let out = cfg.out.clone();
    let done = render_frames(cfg, &|_| INTERRUPT.load(Ordering::SeqCst))?;
    if done.stats.frames < total {
        return Err(Interrupted {
            done: done.stats.frames,
            total,
        }
        .into());
    }
    crate::out!("{}", done.stats.table1())?;
    if let Some(cache) = done.cache {
        crate::out!("{cache}")?;
    }
    let s = &done.stats;
    crate::out!(
        "wall {:.2} s ({:.3} s/frame), shading {:.2} s, raster {:.2} s; wrote {}\n",
        s.wall_s,
        s.wall_s / s.frames.max(1) as f64,
        s.shading_s,
        s.timing.raster_s,
        out.display()
    )?;
    Ok(())
}

/// What a frame loop did.
pub struct Rendered {
    /// The statistics written to `stats.json` (`frames`: how many were rendered).
    pub stats: Stats,
    /// The cache statistics text, shadermap mode.
    pub cache: Option<String>,
}

/// Render and write the frames of `cfg`, asking `stop(frame)` before each: when it says stop,
/// the frames before it are the run. `stats.json` is written for the frames done either way.
pub fn render_frames(cfg: RenderConfig, stop: &dyn Fn(u32) -> bool) -> Result<Rendered> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cfg.threads)
        .build()
        .context("cannot start worker threads")?;
    let mut renderer = Renderer::new(cfg.scene, cfg.settings)?;
    let bar = ProgressBar::new((cfg.end - cfg.first) as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} frames  {per_sec}  ETA {eta}",
        )
        .expect("the progress template is valid"),
    );
    // Frames are written by a second thread while the next one renders (PNG encoding is
    // serial): the writer drains every frame sent before any error, so a failed render
    // loses none of the frames before it, and a failed write stops the render.
    let write = |frame: u32, out: FrameOutput| -> Result<()> {
        let name = |stem: &str, ext: &str| cfg.out.join(format!("{stem}_{frame:04}.{ext}"));
        match cfg.format {
            FormatArg::Png => image_io::write_png(name("frame", "png"), &out.image)?,
            FormatArg::Exr => image_io::write_exr(name("frame", "exr"), &out.image)?,
        }
        if let Some(ages) = &out.ages {
            let max_age = (frame - cfg.first).max(1) as f32;
            let img = GrayImage::from_ages(out.image.width(), out.image.height(), ages, max_age)?;
            image_io::write_png_gray(name("age", "png"), &img)?;
        }
        Ok(())
    };
    std::thread::scope(|scope| -> Result<()> {
        let (frames, received) = std::sync::mpsc::sync_channel::<(u32, FrameOutput)>(1);
        let writer = scope.spawn(move || -> Result<()> {
            for (frame, out) in received {
                write(frame, out)?;
            }
            Ok(())
        });
        let mut rendered = Ok(());
        for frame in cfg.first..cfg.end {
            if stop(frame) {
                break;
            }
            let out = match pool.install(|| renderer.render_frame(frame)) {
                Ok(out) => out,
                Err(e) => {
                    rendered = Err(e.into());
                    break;
                }
            };
            // A send fails only when the writer has stopped on an error (reported below).
            if frames.send((frame, out)).is_err() {
                break;
            }
            bar.inc(1);
        }
        drop(frames);
        let written = writer
            .join()
            .unwrap_or_else(|_| Err(anyhow::anyhow!("the image writer stopped unexpectedly")));
        rendered.and(written)
    })?;
    bar.finish_and_clear();
    let stats = Stats::collect(&renderer, cfg.first, cfg.threads, cfg.filter.name());
    let json = serde_json::to_string_pretty(&stats)? + "\n";
    image_io::write_atomic(cfg.out.join("stats.json"), |w| w.write_all(json.as_bytes()))?;
    let cache =
        (cfg.settings.mode == Mode::Shadermap).then(|| renderer.cache().stats().to_string());
    Ok(Rendered { stats, cache })
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    #[derive(Parser)]
    struct Flags {
        #[command(flatten)]
        render: crate::config::RenderArgs,
    }

    /// A tiny one-thread render of `rings`, frames `frames`, into `dir`.
    fn tiny_render(frames: &str, dir: &std::path::Path) -> RenderConfig {
        let flags = Flags::parse_from([
            "t",
            "rings",
            "--frames",
            frames,
            "--size",
            "16x9",
            "--spp",
            "1",
            "--threads",
            "1",
            "--out",
            dir.to_str().unwrap(),
        ]);
        RenderConfig::from_args(flags.render).unwrap()
    }

    #[test]
    fn a_stop_before_frame_k_leaves_the_frames_before_it_and_their_stats() {
        let dir = std::env::temp_dir().join(format!("shadermaps-stop-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let done = render_frames(tiny_render("3..7", &dir), &|frame| frame >= 5).unwrap();
        assert_eq!(done.stats.frames, 2);
        let mut files: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        files.sort();
        assert_eq!(
            files,
            [
                "age_0003.png",
                "age_0004.png",
                "frame_0003.png",
                "frame_0004.png",
                "stats.json"
            ],
            "the frames done and their stats, no temporary files"
        );
        let stats: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("stats.json")).unwrap())
                .unwrap();
        assert_eq!(stats["frames"], 2);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_failed_write_stops_the_render_and_keeps_the_frames_before_it() {
        let dir = std::env::temp_dir().join(format!("shadermaps-wfail-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        // A directory where frame 4's image goes: its write (a rename onto it) fails.
        std::fs::create_dir_all(dir.join("frame_0004.png")).unwrap();
        let rendered = std::sync::atomic::AtomicU32::new(0);
        let err = render_frames(tiny_render("3..9", &dir), &|frame| {
            rendered.store(frame, Ordering::SeqCst);
            false
        });
        assert!(err.is_err(), "the failed write is the command's error");
        assert!(
            dir.join("frame_0003.png").is_file(),
            "the frame before it is kept"
        );
        assert!(!dir.join("frame_0006.png").exists());
        // The writer lags the renderer by at most one frame in the channel and one in hand.
        assert!(rendered.load(Ordering::SeqCst) <= 7);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
