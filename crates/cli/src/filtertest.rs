//! `shadermaps filtertest`: the torture scene (a checker plane to the horizon and a tilted one)
//! rendered through each reconstruction filter at 1 spp, compared with a 64-spp point-sampled
//! ground truth of the exact checker; prints PSNR and SSIM and writes every image.

use crate::config::{writable_dir, FilterArg};
use anyhow::{bail, Result};
use clap::Args;
use render::image::Image;
use render::metrics::{psnr, ssim, Space};
use render::renderer::{Mode, RenderSettings, Renderer};
use render::{image_io, scenes};
use std::path::PathBuf;

/// `shadermaps filtertest` flags.
#[derive(Args, Debug, Clone)]
pub struct FiltertestArgs {
    /// Image side in pixels.
    #[arg(long, default_value_t = 256)]
    pub size: u32,
    /// Output directory.
    #[arg(long, default_value = "out/filtertest")]
    pub out: PathBuf,
}

fn render_one(size: u32, filtered: bool, mode: Mode, spp: u32, filter: FilterArg) -> Result<Image> {
    let settings = RenderSettings {
        filter: filter.filter(),
        ..RenderSettings::new(size, size, spp, mode)
    };
    let mut r = Renderer::new(scenes::filtertest::scene(size, filtered), settings)?;
    Ok(r.render_frame(0)?.image)
}

/// Run the filter test.
pub fn run(a: FiltertestArgs) -> Result<()> {
    if !(16..=4096).contains(&a.size) {
        bail!("bad --size {}: must be between 16 and 4096", a.size);
    }
    writable_dir(&a.out)?;
    let truth = render_one(a.size, false, Mode::Direct, 64, FilterArg::Point)?;
    image_io::write_png(a.out.join("truth.png"), &truth)?;
    println!(
        "filter test {0}x{0}, 1 spp, against a 64-spp point-sampled ground truth",
        a.size
    );
    println!("{:<22} {:>10} {:>8}", "filter", "PSNR dB", "SSIM");
    let report = |name: &str, img: &Image| -> Result<()> {
        image_io::write_png(a.out.join(format!("{name}.png")), img)?;
        println!(
            "{:<22} {:>10.2} {:>8.4}",
            name,
            psnr(img, &truth, Space::Srgb)?,
            ssim(img, &truth)?
        );
        Ok(())
    };
    for f in [
        FilterArg::Point,
        FilterArg::Trilinear,
        FilterArg::Feline,
        FilterArg::Ewa,
    ] {
        let img = render_one(a.size, true, Mode::Shadermap, 1, f)?;
        report(&format!("shadermap-{}", f.name()), &img)?;
    }
    let direct = render_one(a.size, true, Mode::Direct, 1, FilterArg::Point)?;
    report("direct-boxfiltered", &direct)?;
    let aliased = render_one(a.size, false, Mode::Direct, 1, FilterArg::Point)?;
    report("direct-unfiltered", &aliased)?;
    println!("images in {}", a.out.display());
    Ok(())
}
