//! `--shaders sl-auto` against `--shaders sl`: every built-in scene with each unfactored SL
//! original factored automatically (`use_auto_factored_shaders`) renders like the same scene
//! with the hand-factored twins (`use_sl_shaders`), in shadermap and in direct mode, at 32×18
//! and 1 spp on one frame: max channel difference at most 1e-5. The automatic splits store the
//! same values as the hand splits, computed by the same built-ins in the same order, so the
//! images agree to rounding (measured: 0 everywhere but `spinning` and `walking` in shadermap
//! mode, 1.2e-7, one f32 ulp at 1, where an automatic layout differs from the hand one — the
//! marble's uniform `polish` is read from its parameter instead of a fourth channel — and the
//! filtered reconstruction rounds differently); each test also checks how
//! many objects were factored automatically, so a renamed native phase cannot silently fall
//! back to the twins.

use render::image::Image;
use render::renderer::{Mode, RenderSettings, Renderer};
use render::scene::Scene;
use scenes::sl_adapter::{use_auto_factored_shaders, use_sl_shaders, ShaderPath};

fn render(scene: Scene, mode: Mode, frame: u32) -> Image {
    let mut r = Renderer::new(scene, RenderSettings::new(32, 18, 1, mode)).unwrap();
    r.render_frame(frame).unwrap().image
}

fn check(make: fn() -> Scene, factored: usize, frame: u32) {
    let path = ShaderPath::default();
    for mode in [Mode::Shadermap, Mode::Direct] {
        let mut twins = make();
        use_sl_shaders(&mut twins, &path).unwrap();
        let mut auto = make();
        let done = use_auto_factored_shaders(&mut auto, &path).unwrap();
        assert_eq!(done.factored, factored, "{}: objects factored", auto.name);
        let name = auto.name.clone();
        let a = render(twins, mode, frame);
        let b = render(auto, mode, frame);
        let diff = a
            .pixels()
            .iter()
            .zip(b.pixels())
            .map(|(x, y)| (*x - *y).abs().max_element())
            .fold(0.0, f32::max);
        let lit = b.pixels().iter().filter(|p| p.max_element() > 0.05).count();
        println!("{name} {}: max channel diff {diff:e}", mode.name());
        assert!(
            lit > b.pixels().len() / 4,
            "{name} {}: mostly black",
            mode.name()
        );
        assert!(diff <= 1e-5, "{name} {}: max diff {diff}", mode.name());
    }
}

#[test]
fn rings_auto_factored_matches_the_hand_split() {
    check(scenes::builtin::rings::scene, 3, 0);
}

#[test]
fn bowling_auto_factored_matches_the_hand_split() {
    // Lane and two side floors (oakplank), the ball and ten pins; gutters (metal) and the
    // backdrop (marble colour + matte) keep their twins.
    check(scenes::builtin::bowling::scene, 14, 10);
}

#[test]
fn bowling_approach_auto_factored_matches_the_hand_split() {
    check(scenes::builtin::bowling::approach, 14, 40);
}

#[test]
fn spinning_auto_factored_matches_the_hand_split() {
    check(scenes::builtin::spinning::scene, 33, 5);
}

#[test]
fn walking_auto_factored_matches_the_hand_split() {
    check(scenes::builtin::walking::scene, 6, 3);
}

#[test]
fn filtertest_auto_factored_matches_the_hand_split() {
    check(|| scenes::builtin::filtertest::scene(64, true), 0, 0);
}
