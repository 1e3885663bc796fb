//! The bowling ball in SL: the `bowling-approach` scene (the lane shot these frames were picked
//! for) rendered with the native ball (`BowlingBallStatic` + `BowlingBallDynamic`) and with the
//! interpreted `bowling_ball_static.sl` + `bowling_ball_dynamic.sl` (swapped in by
//! `use_sl_shaders`) agrees in both modes, on frames where the ball is large on screen; and the
//! interpreter's FLOP counts of the two phases, beside the paper's Table 2.
//!
//! Tolerance: both implementations call the same stdlib `turbulence`, `filteredsnoise` and
//! spline (one implementation of every built-in), and the SL computes the native filter width
//! `sqrt(|dPdu·du × dPdv·dv|)` with the same f32 operations in the same order, so the channel,
//! and hence the image, is bit-identical: measured max channel difference 0 and PSNR ∞ in both
//! modes on both frames (and on a tile of the static phase alone). The assertions leave a
//! little room for a future interpreter that reassociates f32 arithmetic: max channel
//! difference below 1e-5 and PSNR above 50 dB, over the whole image and over the ball's pixels
//! alone (the rest of the image is the same native shaders, or their bit-identical SL twins). At 64×36 the ball
//! covers only 13 (frame 0) and 21 (frame 3) pixels; later frames it rolls away and shrinks.

use glam::Vec3;
use render::renderer::Mode;
use render::scene::Scene;
use render::shading::{DynamicInputs, DynamicPhase, StaticInputs, StaticPhase};
use scenes::native::BowlingBallStatic;
use scenes::sl_adapter::{use_sl_shaders, ShaderPath, SlDynamicPhase, SlStaticPhase};
use sl::interp::Value;
use std::sync::Arc;

mod common;
use common::{assert_agree, render};

/// Frames with the ball near the camera (it starts 2.7 m ahead and rolls away from it).
const FRAMES: [u32; 2] = [0, 3];

/// The bowling scene with the ball swapped for the SL pair by `use_sl_shaders`, every other
/// object native again (`sl_scenes.rs` compares the whole SL scene).
fn sl_ball_scene() -> Scene {
    let mut scene = scenes::builtin::bowling::approach();
    use_sl_shaders(&mut scene, &ShaderPath::default()).unwrap();
    let native = scenes::builtin::bowling::approach();
    for (o, n) in scene.objects.iter_mut().zip(native.objects) {
        if o.name != "ball" {
            o.binding.shader = n.binding.shader;
        }
    }
    let ball = scene.objects.iter().find(|o| o.name == "ball").unwrap();
    let shader = &ball.binding.shader;
    assert_eq!(shader.static_phase.name(), "bowling_ball_static");
    assert_eq!(shader.dynamic_phase.name(), "bowling_ball_dynamic");
    // The native phases expose one channel named `index`; the SL adapter's are `f0`, ….
    assert_eq!(shader.static_phase.channels(), ["c0"]);
    assert_eq!(shader.dynamic_phase.static_channels(), 1);
    scene
}

/// The bowling scene with the SL ball in white (all knots 1): shows where the ball is.
fn white_ball_scene() -> Scene {
    let path = ShaderPath::default();
    let mut scene = sl_ball_scene();
    let mut params: Vec<(&str, Value)> = ["knot0", "knot1", "knot2", "knot3"]
        .into_iter()
        .chain(["knot4", "knot5", "knot6"])
        .map(|k| (k, Value::Triple(Vec3::ONE)))
        .collect();
    params.push(("Ks", Value::Float(0.0)));
    let dynamic = SlDynamicPhase::new(path.compile("bowling_ball_dynamic").unwrap(), &params);
    let ball = scene.objects.iter_mut().find(|o| o.name == "ball").unwrap();
    ball.binding.shader.dynamic_phase = Arc::new(dynamic.unwrap());
    scene
}

fn check_agreement(mode: Mode) {
    let native = render(scenes::builtin::bowling::approach(), mode, &FRAMES).unwrap();
    let sl = render(sl_ball_scene(), mode, &FRAMES).unwrap();
    let white = render(white_ball_scene(), mode, &FRAMES).unwrap();
    assert_agree(&native, &sl, &white, (&FRAMES, mode), "ball", 8);
}

#[test]
fn sl_ball_matches_native_ball_in_shadermap_mode() {
    check_agreement(Mode::Shadermap);
}

#[test]
fn sl_ball_matches_native_ball_in_direct_mode() {
    check_agreement(Mode::Direct);
}

#[test]
fn sl_parameters_of_the_native_ball_configure_the_sl_pair() {
    let scene = scenes::builtin::bowling::approach();
    let ball = scene.objects.iter().find(|o| o.name == "ball").unwrap();
    let path = ShaderPath::default();
    let sp = ball.binding.shader.static_phase.sl_parameters();
    let dp = ball.binding.shader.dynamic_phase.sl_parameters();
    assert_eq!(sp.len(), 3);
    assert_eq!(dp.len(), 12);
    SlStaticPhase::new(path.compile("bowling_ball_static").unwrap(), &sp).unwrap();
    SlDynamicPhase::new(path.compile("bowling_ball_dynamic").unwrap(), &dp).unwrap();
    // A knot count the SL shader cannot express fails the swap instead of changing colours.
    let mut native = scenes::native::BowlingBallDynamic::default();
    native.knots.pop();
    let bad = native.sl_parameters();
    assert!(SlDynamicPhase::new(path.compile("bowling_ball_dynamic").unwrap(), &bad).is_err());
}

/// A 16×16 tile of the ball's finest level (1024 × 512 over the sphere of radius 0.108):
/// texel centres near the equator with the sphere's dPdu, dPdv.
fn ball_tile() -> Vec<StaticInputs> {
    let r = scenes::builtin::bowling::BALL_RADIUS;
    let (du, dv) = (1.0 / 1024.0, 1.0 / 512.0);
    (0..16 * 16)
        .map(|k| {
            let (i, j) = ((k % 16) as f32, (k / 16) as f32);
            let (u, v) = ((i + 0.5) * du + 0.3, (j + 0.5) * dv + 0.45);
            let (phi, theta) = (u * std::f32::consts::TAU, v * std::f32::consts::PI);
            let p = r * Vec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            let dpdu = std::f32::consts::TAU * Vec3::new(-p.y, p.x, 0.0);
            let dpdv = std::f32::consts::PI
                * r
                * Vec3::new(
                    theta.cos() * phi.cos(),
                    theta.cos() * phi.sin(),
                    -theta.sin(),
                );
            StaticInputs {
                u,
                v,
                p,
                n: p / r,
                dpdu,
                dpdv,
                du,
                dv,
            }
        })
        .collect()
}

#[test]
fn sl_ball_static_matches_native_on_a_tile() {
    let path = ShaderPath::default();
    let sl_phase = SlStaticPhase::new(path.compile("bowling_ball_static").unwrap(), &[]).unwrap();
    let native = BowlingBallStatic::default();
    let xs = ball_tile();
    let (mut a, mut b) = (vec![0.0; xs.len()], vec![0.0; xs.len()]);
    native.eval_batch(&xs, &mut a);
    sl_phase.run(&xs, &mut b).unwrap();
    let max = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max);
    println!("bowling_ball_static on a tile: max |native − SL| = {max:e}");
    assert!(max < 1e-6, "max diff {max}");
}

/// FLOPs per evaluation the interpreter counts (the paper's Table 2 counts by hand: Ball, 130
/// static FLOPs): the static phase on a finest-level tile (its octave count follows the filter
/// width), the dynamic phase under the scene's lights.
#[test]
fn interpreter_flop_counts_of_the_bowling_ball() {
    let path = ShaderPath::default();
    let st = SlStaticPhase::new(path.compile("bowling_ball_static").unwrap(), &[]).unwrap();
    let xs = ball_tile();
    let mut out = vec![0.0; xs.len()];
    let static_flops = st.run(&xs, &mut out).unwrap().flops_per_evaluation();
    let noise_evals = BowlingBallStatic::default().noise_evals(&xs[0]);

    let dy = SlDynamicPhase::new(path.compile("bowling_ball_dynamic").unwrap(), &[]).unwrap();
    let scene = scenes::builtin::bowling::approach();
    let p = Vec3::new(0.06, 0.5, 0.2);
    let mut lights = Vec::new();
    render::light::sample_lights(&scene.lights, &[p], &mut lights).unwrap();
    let x = DynamicInputs {
        p,
        n: Vec3::new(0.0, -0.6, 0.8),
        ng: Vec3::new(0.0, -0.6, 0.8),
        i: Vec3::new(-0.1, 2.7, -1.0),
        uv: glam::Vec2::new(0.5, 0.5),
        lights: &lights,
        seed: 0,
    };
    let (_, stats) = dy.run(&x, &[0.6]).unwrap();
    let dynamic_flops = stats.flops_per_evaluation();
    println!(
        "FLOPs per evaluation: bowling_ball_static {static_flops} ({noise_evals} noise \
         evaluations at the finest level; paper Table 2: 130), bowling_ball_dynamic \
         {dynamic_flops} ({} lights)",
        lights.len()
    );
    // The interpreter's cost model (`sl::interp`, `Builtin` costs): 6 turbulence octaves at
    // 66 and the swirl's filteredsnoise at 56 are 452 of the static 529. Update these when the
    // cost model changes.
    assert_eq!(noise_evals, 7);
    assert_eq!(static_flops, 529.0);
    assert_eq!(dynamic_flops, 477.0);
}
