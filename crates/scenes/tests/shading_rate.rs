//! The shading rate (issue "Shadermaps must accelerate", part 1): the footprint is the pixel's
//! scaled by √(shading rate), never the sample's, so at rate 1 the static work of a shadermap
//! render does not grow with spp, and a larger rate reads coarser levels (fewer texels).

use render::renderer::{Mode, RenderSettings, Renderer};

/// Static evaluations (texels produced) over `frames` of the rings scene at 64×36.
fn static_evals(spp: u32, shading_rate: f32) -> u64 {
    let s = RenderSettings {
        shading_rate,
        ..RenderSettings::new(64, 36, spp, Mode::Shadermap)
    };
    let mut r = Renderer::new(scenes::builtin::rings::scene(), s).unwrap();
    for f in [0, 1, 2] {
        r.render_frame(f).unwrap();
    }
    r.report().total().counts.static_evals
}

#[test]
fn static_work_does_not_grow_with_spp_at_shading_rate_one() {
    let (one, sixteen) = (static_evals(1, 1.0), static_evals(16, 1.0));
    let growth = sixteen as f64 / one as f64;
    assert!(
        (0.95..1.05).contains(&growth),
        "1 spp: {one} texels, 16 spp: {sixteen} ({growth:.3}×)"
    );
}

#[test]
fn a_larger_shading_rate_reads_coarser_levels() {
    let (fine, coarse) = (static_evals(4, 1.0), static_evals(4, 4.0));
    assert!(coarse < fine / 2, "rate 1: {fine} texels, rate 4: {coarse}");
}
