//! The paper's animations and the filter torture test through their SL twins: each of
//! `bowling`, `spinning`, `walking` and `filtertest`, after `use_sl_shaders` (every native phase with an SL twin swapped for it, the same
//! parameters, and the scene's standard lights for the RISpec light shaders), renders like the
//! native scene in direct and in shadermap mode, at 64×36 and 4 spp on one frame.
//!
//! Tolerance: every twin computes its channels and its lighting with the same stdlib built-ins
//! in the same f32 operation order as the native phase (and these scenes' point, distant and
//! ambient light shaders give the native light samples bit for bit), so the images are
//! bit-identical:
//! measured max channel difference 0 (PSNR ∞) for all four scenes in both modes. The
//! assertions leave room for a future interpreter that reassociates f32 arithmetic: max channel
//! difference below 1e-4 and PSNR above 60 dB. Each test also checks which phases were swapped
//! (so a renamed native phase cannot silently leave a scene native).

use render::image::Image;
use render::metrics::{psnr, Space};
use render::renderer::{Mode, RenderSettings, Renderer};
use render::scene::Scene;
use scenes::sl_adapter::{use_sl_shaders, ShaderPath};
use shadermap::TexelPrecision;

/// Frame `frame` of `scene`, its shadermaps in float whatever the phases' own precision (the
/// native phases store colours as halves, their SL twins in float).
fn render(scene: Scene, mode: Mode, frame: u32) -> Image {
    let s = RenderSettings {
        texel_precision: Some(TexelPrecision::Float),
        ..RenderSettings::new(64, 36, 4, mode)
    };
    let mut r = Renderer::new(scene, s).unwrap();
    r.render_frame(frame).unwrap().image
}

/// `scene` with its SL twins swapped in; asserts that `phases` phases were.
fn sl_scene(mut scene: Scene, phases: usize) -> Scene {
    let replaced = use_sl_shaders(&mut scene, &ShaderPath::default()).unwrap();
    assert_eq!(replaced, phases, "{}: phases swapped", scene.name);
    scene
}

fn check(make: fn() -> Scene, phases: usize, frame: u32) {
    for mode in [Mode::Shadermap, Mode::Direct] {
        let native = render(make(), mode, frame);
        let sl = render(sl_scene(make(), phases), mode, frame);
        let diff = native
            .pixels()
            .iter()
            .zip(sl.pixels())
            .map(|(a, b)| (*a - *b).abs().max_element())
            .fold(0.0, f32::max);
        let lit = sl
            .pixels()
            .iter()
            .filter(|p| p.max_element() > 0.05)
            .count();
        assert!(
            lit > sl.pixels().len() / 4,
            "{} {}: mostly black",
            make().name,
            mode.name()
        );
        let db = psnr(&native, &sl, Space::Linear).unwrap();
        let name = make().name;
        println!(
            "{name} {} frame {frame}: max channel diff {diff:e}, PSNR {db:.1} dB",
            mode.name()
        );
        assert!(diff < 1e-4, "{name} {}: max diff {diff}", mode.name());
        assert!(db > 60.0, "{name} {}: PSNR {db}", mode.name());
    }
}

#[test]
fn bowling_through_sl_twins_matches_native() {
    // Every phase of all 17 objects, static and dynamic each: lane and two side floors
    // (oakplank + glossy), two gutters (constant + metal), backdrop (plaster's
    // marble_colour_static + matte), ball, and ten pins (+ plastic).
    check(scenes::builtin::bowling::scene, 34, 10);
}

#[test]
fn spinning_through_sl_twins_matches_native() {
    // 32 teapot patches and the floor, both phases each.
    check(scenes::builtin::spinning::scene, 66, 5);
}

#[test]
fn walking_through_sl_twins_matches_native() {
    // Floor (tiles + glossy), ceiling (marble_colour_static + matte), two wainscots, two side
    // walls, the end wall (marble + glossy), the painting (paintedplastic_static + plastic),
    // both phases each.
    check(scenes::builtin::walking::scene, 16, 20);
}

#[test]
fn filtertest_through_sl_twins_matches_native() {
    // Both planes: checker + constant.
    check(|| scenes::builtin::filtertest::scene(64, true), 4, 0);
}
