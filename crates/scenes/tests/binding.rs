//! Shadermap only where it pays (issue "Shadermaps must accelerate", part 4): an object bound
//! `Auto` whose static phase costs less than its reconstruction is shaded directly after its
//! first frames (and a trial frame at minor probe spacing), one that costs more keeps its
//! shadermap, and the decisions — and so the
//! images — do not depend on the thread count.

use render::image::Image;
use render::renderer::{Mode, RenderSettings, Renderer};
use render::scene::Binding;

/// The rings scene with every object `Auto`: the floor's static phase declared cheaper than
/// any reconstruction, the others far dearer.
fn scene() -> render::scene::Scene {
    let mut scene = scenes::builtin::rings::scene();
    for o in &mut scene.objects {
        o.binding.binding = Binding::Auto;
        o.binding.static_flops = Some(if o.name == "floor" { 1.0 } else { 1e6 });
    }
    scene
}

fn render(threads: usize) -> (Vec<Image>, Renderer) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let mut r = Renderer::new(scene(), RenderSettings::new(64, 36, 4, Mode::Shadermap)).unwrap();
    let images = (0..4)
        .map(|f| pool.install(|| r.render_frame(f)).unwrap().image)
        .collect();
    (images, r)
}

#[test]
fn cheap_static_phases_go_direct_dear_ones_keep_their_shadermaps() {
    let (_, r) = render(1);
    let report = r.report();
    for o in &report.objects {
        assert_eq!(
            o.decision.direct,
            o.name == "floor",
            "{}: {}",
            o.name,
            o.decision.reason
        );
    }
    // The floor was read from its shadermap for its first two frames, then for one more at
    // minor probe spacing (auto's trial before direct shading), then shaded directly: it has
    // both texels and direct evaluations, and its decision was taken at minor spacing.
    let floor = report.objects.iter().find(|o| o.name == "floor").unwrap();
    let c = floor.tally.counts;
    assert!(c.tiles_produced > 0 && c.static_evals > c.tiles_produced);
    assert_eq!(floor.decision.spacing, Some(shadermap::ProbeSpacing::Minor));
    assert!(
        floor.decision.reason.contains("minor spacing"),
        "{}",
        floor.decision.reason
    );
}

#[test]
fn decisions_and_images_do_not_depend_on_threads() {
    let (one, _) = render(1);
    let (three, _) = render(3);
    for (a, b) in one.iter().zip(&three) {
        assert_eq!(a.pixels(), b.pixels());
    }
}
