//! The lookup rate: at `LookupRate::Pixel` a pixel's samples on one stretch of surface share
//! one shadermap lookup at their (u, v) centroid. With one sample per pixel that is the lookup per
//! sample, to the bit; with four, lookups fall below the shaded samples, the texels produced
//! stay those of the per-sample lookups (within a few percent: the same footprints, at
//! centroids instead of samples), and the image stays close to the per-sample one.

use render::image::Image;
use render::metrics::{psnr, Space};
use render::renderer::{LookupRate, Mode, RenderSettings, Renderer};
use render::scene::Binding;

/// Frames 0–2 of the rings scene at 64×36 through every object's shadermap.
fn render(spp: u32, lookup_rate: LookupRate) -> (Vec<Image>, Renderer) {
    let s = RenderSettings {
        lookup_rate,
        binding: Some(Binding::Shadermap),
        ..RenderSettings::new(64, 36, spp, Mode::Shadermap)
    };
    let mut r = Renderer::new(scenes::builtin::rings::scene(), s).unwrap();
    let images = (0..3).map(|f| r.render_frame(f).unwrap().image).collect();
    (images, r)
}

#[test]
fn at_one_sample_per_pixel_pixel_lookups_are_sample_lookups() {
    let (pixel, _) = render(1, LookupRate::Pixel);
    let (sample, _) = render(1, LookupRate::Sample);
    assert!(pixel == sample, "1 spp images differ between lookup rates");
}

#[test]
fn pixel_lookups_are_fewer_than_samples_and_read_the_same_texels() {
    let (pixel, rp) = render(4, LookupRate::Pixel);
    let (sample, rs) = render(4, LookupRate::Sample);
    let (p, s) = (rp.report().total().counts, rs.report().total().counts);
    assert_eq!(p.dynamic_evals, s.dynamic_evals);
    assert_eq!(s.lookups, s.dynamic_evals);
    // At most one lookup per pixel and triangle: well under one per sample at 4 spp.
    assert!(
        p.lookups * 2 < p.dynamic_evals,
        "{} lookups for {} samples",
        p.lookups,
        p.dynamic_evals
    );
    let texels = p.static_evals as f64 / s.static_evals as f64;
    assert!(
        (0.95..1.05).contains(&texels),
        "texels {texels:.3}× per-sample"
    );
    for (a, b) in pixel.iter().zip(&sample) {
        let db = psnr(a, b, Space::Linear).unwrap();
        assert!(db > 35.0, "pixel against sample lookups: {db:.1} dB");
    }
}
