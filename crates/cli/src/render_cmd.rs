//! `shadermaps render`: the frame loop with a progress bar, image files and `stats.json`.

use crate::config::{FormatArg, RenderConfig};
use crate::report::Stats;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use render::image::GrayImage;
use render::image_io;
use render::renderer::Renderer;

/// Run a validated render.
pub fn run(cfg: RenderConfig) -> Result<()> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cfg.threads)
        .build()
        .context("cannot start worker threads")?;
    let mut renderer = Renderer::new(cfg.scene, cfg.settings)?;
    let frames = (cfg.end - cfg.first) as u64;
    let bar = ProgressBar::new(frames);
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} frames  {per_sec}  ETA {eta}",
        )
        .expect("the progress template is valid"),
    );
    for frame in cfg.first..cfg.end {
        let out = pool.install(|| renderer.render_frame(frame))?;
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
        bar.inc(1);
    }
    bar.finish_and_clear();
    let stats = Stats::collect(&renderer, cfg.first, cfg.threads, cfg.filter.name());
    let path = cfg.out.join("stats.json");
    std::fs::write(&path, serde_json::to_string_pretty(&stats)? + "\n")
        .with_context(|| format!("cannot write `{}`", path.display()))?;
    crate::out!("{}", stats.table1())?;
    if cfg.settings.mode == render::renderer::Mode::Shadermap {
        crate::out!("{}", renderer.cache().stats())?;
    }
    crate::out!(
        "wall {:.2} s ({:.3} s/frame), shading {:.2} s, raster {:.2} s; wrote {}\n",
        stats.wall_s,
        stats.wall_s / stats.frames.max(1) as f64,
        stats.shading_s,
        stats.timing.raster_s,
        cfg.out.display()
    )?;
    Ok(())
}
