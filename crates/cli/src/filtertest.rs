//! `shadermaps filtertest`: the torture scene (a checker plane to the horizon and a tilted one)
//! rendered through each reconstruction filter at 1 spp, compared with a 64-spp point-sampled
//! ground truth of the exact checker; prints PSNR and SSIM and writes every image. With
//! `--shaders sl` every image (the truth too) is shaded by the SL twins (`checker_static.sl`,
//! `constant_dynamic.sl`).

use crate::config::{writable_dir, FilterArg, ShadersArg};
use anyhow::{bail, Result};
use clap::Args;
use render::image::Image;
use render::image_io;
use render::metrics::{psnr, ssim, Space};
use render::renderer::{Mode, RenderSettings, Renderer};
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
    /// Shader implementation: native Rust, or the SL twins.
    #[arg(long, value_enum, default_value_t = ShadersArg::Native)]
    pub shaders: ShadersArg,
    /// Extra SL shader directories, searched before `SHADERMAPS_SHADER_PATH` and the standard
    /// shaders (repeatable).
    #[arg(long)]
    pub shader_path: Vec<PathBuf>,
}

impl FiltertestArgs {
    /// One image of the torture scene.
    fn render(&self, filtered: bool, mode: Mode, spp: u32, filter: FilterArg) -> Result<Image> {
        let settings = RenderSettings {
            filter: filter.filter(),
            ..RenderSettings::new(self.size, self.size, spp, mode)
        };
        let mut scene = scenes::builtin::filtertest::scene(self.size, filtered);
        self.shaders.apply(&mut scene, &self.shader_path)?;
        let mut r = Renderer::new(scene, settings)?;
        Ok(r.render_frame(0)?.image)
    }
}

/// Run the filter test.
pub fn run(a: FiltertestArgs) -> Result<()> {
    if !(16..=4096).contains(&a.size) {
        bail!("bad --size {}: must be between 16 and 4096", a.size);
    }
    writable_dir(&a.out)?;
    let truth = a.render(false, Mode::Direct, 64, FilterArg::Point)?;
    image_io::write_png(a.out.join("truth.png"), &truth)?;
    crate::out!(
        "filter test {0}x{0}, 1 spp, against a 64-spp point-sampled ground truth\n",
        a.size
    )?;
    crate::out!("{:<22} {:>10} {:>8}\n", "filter", "PSNR dB", "SSIM")?;
    let report = |name: &str, img: &Image| -> Result<()> {
        image_io::write_png(a.out.join(format!("{name}.png")), img)?;
        crate::out!(
            "{:<22} {:>10.2} {:>8.4}\n",
            name,
            psnr(img, &truth, Space::Srgb)?,
            ssim(img, &truth)?
        )?;
        Ok(())
    };
    for f in [
        FilterArg::Point,
        FilterArg::Trilinear,
        FilterArg::Feline,
        FilterArg::Ewa,
    ] {
        let img = a.render(true, Mode::Shadermap, 1, f)?;
        report(&format!("shadermap-{}", f.name()), &img)?;
    }
    let direct = a.render(true, Mode::Direct, 1, FilterArg::Point)?;
    report("direct-boxfiltered", &direct)?;
    let aliased = a.render(false, Mode::Direct, 1, FilterArg::Point)?;
    report("direct-unfiltered", &aliased)?;
    crate::out!("images in {}\n", a.out.display())?;
    Ok(())
}
