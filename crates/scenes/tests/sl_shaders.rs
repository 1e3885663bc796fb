//! The SL adapter in the renderer (issue 5): the `rings` scene rendered with the native rings and
//! with the interpreted `rings_static.sl` + `rings_dynamic.sl` agrees in both modes (shadermap:
//! tiles produced by the interpreter; direct: the static phase at every sample), and an SL static
//! phase that never terminates fails the render with a typed error instead of hanging.

use render::image::Image;
use render::metrics::{psnr, Space};
use render::renderer::{Mode, RenderError, RenderSettings, Renderer};
use render::scene::Scene;
use render::shading::{FactoredShader, StaticInputs, StaticPhase};
use scenes::sl_adapter::{use_sl_shaders, ShaderPath, SlDynamicPhase, SlStaticPhase};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

fn settings(mode: Mode) -> RenderSettings {
    RenderSettings::new(64, 36, 4, mode)
}

fn render(scene: Scene, mode: Mode, frames: &[u32]) -> Result<Vec<Image>, RenderError> {
    let mut r = Renderer::new(scene, settings(mode))?;
    frames
        .iter()
        .map(|&f| r.render_frame(f).map(|o| o.image))
        .collect()
}

fn sl_rings_scene() -> Scene {
    let mut scene = scenes::builtin::rings::scene();
    let replaced = use_sl_shaders(&mut scene, &ShaderPath::default()).unwrap();
    assert_eq!(
        replaced,
        2 * scene.objects.len(),
        "both phases of every rings object are swapped"
    );
    scene
}

fn max_channel_diff(a: &Image, b: &Image) -> f32 {
    a.pixels()
        .iter()
        .zip(b.pixels())
        .map(|(x, y)| (*x - *y).abs().max_element())
        .fold(0.0, f32::max)
}

/// Native and SL images agree: max channel difference below 1e-3 and PSNR above 50 dB.
fn check_agreement(mode: Mode) {
    let frames = [0, 1];
    let native = render(scenes::builtin::rings::scene(), mode, &frames).unwrap();
    let sl = render(sl_rings_scene(), mode, &frames).unwrap();
    for (f, (a, b)) in native.iter().zip(&sl).enumerate() {
        let diff = max_channel_diff(a, b);
        let db = psnr(a, b, Space::Linear).unwrap();
        println!(
            "{} frame {f}: max channel diff {diff:e}, PSNR {db:.1} dB",
            mode.name()
        );
        assert!(diff < 1e-3, "{} frame {f}: max diff {diff}", mode.name());
        assert!(db > 50.0, "{} frame {f}: PSNR {db}", mode.name());
    }
}

#[test]
fn sl_rings_match_native_rings_in_shadermap_mode() {
    check_agreement(Mode::Shadermap);
}

#[test]
fn sl_rings_match_native_rings_in_direct_mode() {
    check_agreement(Mode::Direct);
}

const RUNAWAY: &str = "shadermap_shader runaway(string shadermap_name;) {
    float x = 0;
    while (1) { x += 1; }
    shadermap_store(shadermap_name, 0, x);
    shadermap_store(shadermap_name, 1, color(x));
}";

fn runaway_static() -> SlStaticPhase {
    let shader = sl::compile(
        sl::Input::Source {
            name: "runaway.sl",
            text: RUNAWAY,
        },
        &[],
    )
    .unwrap();
    SlStaticPhase::new(Arc::new(shader), &[])
        .unwrap()
        .with_fuel(20_000)
}

/// The rings scene with every static phase replaced by the runaway loop.
fn runaway_scene() -> Scene {
    let path = ShaderPath::default();
    let dynamic =
        Arc::new(SlDynamicPhase::new(path.compile("rings_dynamic").unwrap(), &[]).unwrap());
    let static_phase: Arc<dyn StaticPhase> = Arc::new(runaway_static());
    let mut scene = scenes::builtin::rings::scene();
    for o in &mut scene.objects {
        o.binding.shader = FactoredShader {
            static_phase: static_phase.clone(),
            dynamic_phase: dynamic.clone(),
        };
    }
    scene
}

#[test]
fn runaway_static_phase_fails_the_render_with_a_typed_error() {
    match render(runaway_scene(), Mode::Shadermap, &[0]) {
        Err(RenderError::Shadermap(shadermap::Error::ProducerFailed { message, .. })) => {
            assert!(message.contains("out of fuel"), "{message}");
        }
        other => panic!("expected a failed tile, got {:?}", other.map(|_| ())),
    }
    match render(runaway_scene(), Mode::Direct, &[0]) {
        Err(RenderError::Shading { shader, source, .. }) => {
            assert_eq!(shader, "runaway");
            assert!(source.to_string().contains("out of fuel"), "{source}");
        }
        other => panic!("expected a shading error, got {:?}", other.map(|_| ())),
    }
}

/// A static phase that counts its batches (each a tile in shadermap mode) and delegates.
struct Counting {
    inner: SlStaticPhase,
    batches: AtomicU64,
}

impl StaticPhase for Counting {
    fn name(&self) -> &str {
        self.inner.name()
    }
    fn channels(&self) -> &[&'static str] {
        self.inner.channels()
    }
    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        self.inner.eval(x, out)
    }
    fn try_eval_batch(
        &self,
        xs: &[StaticInputs],
        out: &mut [f32],
    ) -> Result<(), render::shading::ShadingError> {
        self.batches.fetch_add(1, Ordering::Relaxed);
        self.inner.try_eval_batch(xs, out)
    }
}

#[test]
fn runaway_static_phase_in_shadermap_mode_fails_each_tile_once_and_stops_soon() {
    const THREADS: usize = 2;
    let counting = Arc::new(Counting {
        inner: runaway_static(),
        batches: AtomicU64::new(0),
    });
    let mut scene = runaway_scene();
    for o in &mut scene.objects {
        o.binding.shader.static_phase = counting.clone();
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(THREADS)
        .build()
        .unwrap();
    let start = std::time::Instant::now();
    let mut r = Renderer::new(scene, settings(Mode::Shadermap)).unwrap();
    let calls = || counting.batches.load(Ordering::Relaxed);
    let mut before = 0;
    for (k, frame) in [0, 0, 1, 2].into_iter().enumerate() {
        match pool.install(|| r.render_frame(frame)) {
            Err(RenderError::Shadermap(shadermap::Error::ProducerFailed { message, .. })) => {
                assert!(message.contains("out of fuel"), "{message}");
            }
            other => panic!(
                "frame {frame}: expected a failed tile, got {:?}",
                other.map(|_| ())
            ),
        }
        // Each worker stops its screen tile at its first failed lookup, later screen tiles are
        // skipped, and one lookup reads at most 8 tiles (two levels × a 2×2 tile corner).
        let new = calls() - before;
        assert!(
            new <= 8 * THREADS as u64,
            "frame {frame}: {new} producer calls"
        );
        if k == 1 {
            assert_eq!(
                new, 0,
                "frame 0 again: a failed tile fails once, without its producer"
            );
        }
        before = calls();
    }
    assert!(calls() >= 1);
    assert_eq!(r.cache().stats().total.producer_failures, calls());
    assert!(
        start.elapsed() < std::time::Duration::from_secs(20),
        "four frames took {:?}",
        start.elapsed()
    );
}

#[test]
fn infallible_eval_writes_zeros_and_keeps_the_error() {
    let phase = runaway_static();
    let mut out = [1.0f32; 4];
    phase.eval(&StaticInputs::default(), &mut out);
    assert_eq!(out, [0.0; 4]);
    let e = phase.take_error().expect("the error is kept");
    assert!(e.to_string().contains("runaway.sl"), "{e}");
    assert!(phase.take_error().is_none(), "taking clears it");
}

#[test]
fn sl_static_phase_writes_the_native_channels_on_a_tile() {
    let path = ShaderPath::default();
    let sl_phase = SlStaticPhase::new(path.compile("rings_static").unwrap(), &[]).unwrap();
    let native = scenes::native::RingsStatic::default();
    assert_eq!(sl_phase.channels().len(), native.channels().len());
    let xs: Vec<StaticInputs> = (0..16 * 16)
        .map(|k| {
            let (i, j) = ((k % 16) as f32, (k / 16) as f32);
            StaticInputs {
                u: (i + 0.5) / 16.0,
                v: (j + 0.5) / 16.0,
                p: glam::Vec3::new(i * 0.37 - 3.0, j * 0.21 - 1.5, 0.5),
                du: 1.0 / 16.0,
                dv: 1.0 / 16.0,
                ..StaticInputs::default()
            }
        })
        .collect();
    let (mut a, mut b) = (vec![0.0; xs.len() * 4], vec![0.0; xs.len() * 4]);
    native.eval_batch(&xs, &mut a);
    let stats = sl_phase.run(&xs, &mut b).unwrap();
    assert_eq!(stats.evaluations, 256);
    for (x, y) in a.iter().zip(&b) {
        assert!((x - y).abs() < 1e-6, "{x} vs {y}");
    }
}

/// FLOPs per evaluation the interpreter counts for the paper's factored rings (the paper's
/// Table 2 counts by hand): the static phase on a tile, the dynamic phase under the scene's
/// three lights (ambient, distant, point).
#[test]
fn interpreter_flop_counts_of_the_factored_rings() {
    let path = ShaderPath::default();
    let st = SlStaticPhase::new(path.compile("rings_static").unwrap(), &[]).unwrap();
    let xs: Vec<StaticInputs> = (0..16 * 16)
        .map(|k| StaticInputs {
            u: ((k % 16) as f32 + 0.5) / 16.0,
            v: ((k / 16) as f32 + 0.5) / 16.0,
            p: glam::Vec3::new(k as f32 * 0.01, 1.0, 0.0),
            ..StaticInputs::default()
        })
        .collect();
    let mut out = vec![0.0; xs.len() * 4];
    let static_flops = st.run(&xs, &mut out).unwrap().flops_per_evaluation();

    let dy = SlDynamicPhase::new(path.compile("rings_dynamic").unwrap(), &[]).unwrap();
    let scene = scenes::builtin::rings::scene();
    let p = glam::Vec3::new(0.5, 0.5, 0.0);
    let mut lights = Vec::new();
    render::light::sample_lights(&scene.lights, &[p], &mut lights).unwrap();
    let x = render::shading::DynamicInputs {
        p,
        n: glam::Vec3::Z,
        ng: glam::Vec3::Z,
        i: glam::Vec3::new(0.3, 0.2, -1.0),
        uv: glam::Vec2::new(0.5, 0.5),
        lights: &lights,
        seed: 0,
    };
    let (_, stats) = dy.run(&x, &[0.25, 0.6, 0.4, 0.2]).unwrap();
    let dynamic_flops = stats.flops_per_evaluation();
    println!("FLOPs per evaluation: rings_static {static_flops}, rings_dynamic {dynamic_flops} (3 lights)");
    // The interpreter's cost model (`sl::interp`): update these when it changes.
    assert_eq!(static_flops, 39.0);
    assert_eq!(dynamic_flops, 130.0);
}
