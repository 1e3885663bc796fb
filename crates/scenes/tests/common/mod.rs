//! Shared by the tests that compare an SL twin's renders with the native ones: rendering a few
//! frames, and the agreement check over a whole image and over the pixels of one object.

use glam::Vec3;
use render::image::Image;
use render::metrics::{psnr, Space};
use render::renderer::{Mode, RenderError, RenderSettings, Renderer};
use render::scene::Scene;
use shadermap::TexelPrecision;

/// `frames` of `scene` at 64×36, 4 spp, in `mode`, with one renderer (tiles carry over), its
/// shadermaps in float whatever the phases' own precision (the native phases store colours as
/// halves, their SL twins in float).
pub fn render(scene: Scene, mode: Mode, frames: &[u32]) -> Result<Vec<Image>, RenderError> {
    let s = RenderSettings {
        texel_precision: Some(TexelPrecision::Float),
        ..RenderSettings::new(64, 36, 4, mode)
    };
    let mut r = Renderer::new(scene, s)?;
    frames
        .iter()
        .map(|&f| r.render_frame(f).map(|o| o.image))
        .collect()
}

/// The largest difference of one channel of one pixel.
pub fn max_channel_diff(a: &Image, b: &Image) -> f32 {
    a.pixels()
        .iter()
        .zip(b.pixels())
        .map(|(x, y)| (*x - *y).abs().max_element())
        .fold(0.0, f32::max)
}

/// The pixels of `img` where `mask` is set, as a 1-row image.
fn masked(img: &Image, mask: &[bool]) -> Image {
    let px: Vec<Vec3> = img
        .pixels()
        .iter()
        .zip(mask)
        .filter(|(_, &m)| m)
        .map(|(p, _)| *p)
        .collect();
    Image::from_pixels(px.len() as u32, 1, px).unwrap()
}

/// Asserts that the `sl` frames agree with the `native` ones (max channel difference below
/// 1e-5, PSNR above 50 dB) over the whole image and over the pixels of `what` — those where
/// the `witness` render (the scene with `what` changed or removed) differs from native, at
/// least `min_px` of them per frame.
pub fn assert_agree(
    native: &[Image],
    sl: &[Image],
    witness: &[Image],
    (frames, mode): (&[u32], Mode),
    what: &str,
    min_px: usize,
) {
    for (k, ((a, b), w)) in native.iter().zip(sl).zip(witness).enumerate() {
        let f = frames[k];
        let mask: Vec<bool> = a
            .pixels()
            .iter()
            .zip(w.pixels())
            .map(|(x, y)| (*x - *y).abs().max_element() > 0.005)
            .collect();
        let px = mask.iter().filter(|&&m| m).count();
        assert!(px >= min_px, "frame {f}: {what} cover {px} pixels");
        let diff = max_channel_diff(a, b);
        let db = psnr(a, b, Space::Linear).unwrap();
        let db_what = psnr(&masked(a, &mask), &masked(b, &mask), Space::Linear).unwrap();
        let m = mode.name();
        println!(
            "{m} frame {f}: {what} {px} px; max channel diff {diff:e}, PSNR {db:.1} dB (image), \
             {db_what:.1} dB ({what} pixels)"
        );
        assert!(diff < 1e-5, "{m} frame {f}: max diff {diff}");
        assert!(db > 50.0, "{m} frame {f}: PSNR {db}");
        assert!(db_what > 50.0, "{m} frame {f}: {what} PSNR {db_what}");
    }
}
