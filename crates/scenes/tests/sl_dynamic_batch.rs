//! The batched SL dynamic phase (one interpreter run per batch of samples, issue 5) equals the
//! single-lane path sample by sample: on a set of inputs under the rings scene's lights, and on
//! whole renders of the SL rings scene in both modes against a renderer whose SL dynamic phases
//! are run one sample at a time. Tolerance: max |Δ| ≤ 1e-6 per channel.

use glam::{Vec2, Vec3};
use render::image::Image;
use render::light::sample_lights;
use render::renderer::{Mode, RenderSettings, Renderer};
use render::scene::Scene;
use render::shading::{DynamicInputs, DynamicPhase, ShadingError};
use scenes::sl_adapter::{use_sl_shaders, ShaderPath, SlDynamicPhase};
use std::sync::Arc;

const TOLERANCE: f32 = 1e-6;

/// A dynamic phase that hides another's batch entry point, so the renderer runs it sample by
/// sample (the trait's default `try_shade_batch`).
struct PerSample(Arc<dyn DynamicPhase>);

impl DynamicPhase for PerSample {
    fn name(&self) -> &str {
        self.0.name()
    }

    fn static_channels(&self) -> usize {
        self.0.static_channels()
    }

    fn shade(&self, x: &DynamicInputs, statics: &[f32]) -> Vec3 {
        self.0.shade(x, statics)
    }

    fn try_shade(&self, x: &DynamicInputs, statics: &[f32]) -> Result<Vec3, ShadingError> {
        self.0.try_shade(x, statics)
    }
}

fn sl_rings_scene() -> Scene {
    let mut scene = scenes::builtin::rings::scene();
    use_sl_shaders(&mut scene, &ShaderPath::default()).unwrap();
    scene
}

fn render(scene: Scene, mode: Mode) -> Vec<Image> {
    let mut r = Renderer::new(scene, RenderSettings::new(64, 36, 4, mode)).unwrap();
    [0, 1]
        .iter()
        .map(|&f| r.render_frame(f).unwrap().image)
        .collect()
}

fn max_channel_diff(a: &Image, b: &Image) -> f32 {
    a.pixels()
        .iter()
        .zip(b.pixels())
        .map(|(x, y)| (*x - *y).abs().max_element())
        .fold(0.0, f32::max)
}

#[test]
fn a_batch_equals_its_samples_shaded_one_by_one() {
    let dy =
        SlDynamicPhase::new(ShaderPath::default().compile("rings_dynamic").unwrap(), &[]).unwrap();
    let scene = scenes::builtin::rings::scene();
    let eye = Vec3::new(6.0, -4.0, 3.0);
    let n = 37;
    let points: Vec<Vec3> = (0..n)
        .map(|k| {
            let t = k as f32 / n as f32;
            Vec3::new(4.0 * t - 2.0, (7.0 * t).sin(), 0.3 * t)
        })
        .collect();
    let mut lights = Vec::new();
    sample_lights(&scene.lights, &points, &mut lights).unwrap();
    let nl = scene.lights.len();
    let xs: Vec<DynamicInputs> = points
        .iter()
        .enumerate()
        .map(|(k, &p)| {
            let normal = Vec3::new((3.0 * k as f32).cos() * 0.3, 0.2, 1.0).normalize();
            DynamicInputs {
                p,
                n: normal,
                ng: normal,
                i: p - eye,
                uv: Vec2::new(k as f32 / n as f32, 0.5),
                lights: &lights[k * nl..(k + 1) * nl],
                seed: 0,
            }
        })
        .collect();
    // Rows of 16 floats (the renderer's stride), the 4 rings channels first.
    let row = 16;
    let statics: Vec<f32> = (0..n * row)
        .map(|i| ((i * 7919) % 1000) as f32 / 1000.0)
        .collect();
    let mut batched = vec![Vec3::ZERO; n];
    let stats = dy.run_batch(&xs, &statics, &mut batched).unwrap();
    assert_eq!(stats.evaluations, n as u64, "one run, one lane per sample");
    let mut worst = 0.0f32;
    for (k, x) in xs.iter().enumerate() {
        let single = dy.try_shade(x, &statics[k * row..(k + 1) * row]).unwrap();
        worst = worst.max((single - batched[k]).abs().max_element());
    }
    println!("batch vs single-lane: max |Δ| = {worst:e}");
    assert!(worst <= TOLERANCE, "max |Δ| = {worst}");
    assert!(
        batched.iter().any(|c| c.max_element() > 0.01),
        "lit samples"
    );
}

fn check_renders(mode: Mode) {
    let batched = render(sl_rings_scene(), mode);
    let mut per_sample = sl_rings_scene();
    for o in &mut per_sample.objects {
        let dy = o.binding.shader.dynamic_phase.clone();
        o.binding.shader.dynamic_phase = Arc::new(PerSample(dy));
    }
    let per_sample = render(per_sample, mode);
    for (f, (a, b)) in batched.iter().zip(&per_sample).enumerate() {
        let d = max_channel_diff(a, b);
        println!(
            "{} frame {f}: batched vs per-sample max |Δ| = {d:e}",
            mode.name()
        );
        assert!(d <= TOLERANCE, "{} frame {f}: max |Δ| = {d}", mode.name());
    }
}

#[test]
fn batched_sl_renders_equal_per_sample_renders_in_shadermap_mode() {
    check_renders(Mode::Shadermap);
}

#[test]
fn batched_sl_renders_equal_per_sample_renders_in_direct_mode() {
    check_renders(Mode::Direct);
}
