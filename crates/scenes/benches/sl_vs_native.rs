//! Criterion benchmark of shading through the SL interpreter against native Rust (issue 5): the
//! static phases of the rings floor, the bowling ball and the bowling lane (`oakplank_static`,
//! the floor shader) over the 16×16 tile at the middle of level 0 of their shadermaps,
//! each against its native twin; on that tile of the rings floor, the
//! scene's lights (native `StandardLight`s, and the RISpec light shaders in one run per light)
//! and `rings_dynamic` over 256 samples there, the SL dynamic phase both one single-lane run per
//! sample (as before batching) and one batched run (what the renderer does).
//! Throughput is in evaluations (texels, samples). Run single-threaded:
//! `cargo bench -p render --bench sl_vs_native`.

use criterion::{criterion_main, Criterion, Throughput};
use glam::Vec3;
use render::light::sample_lights;
use render::scene::Object;
use render::shading::{DynamicInputs, DynamicPhase, StaticPhase};
use scenes::native::{RingsDynamic, RingsStatic};
use scenes::sl_adapter::library::static_twin;
use scenes::sl_adapter::{use_sl_lights, ShaderPath, SlDynamicPhase};
use std::hint::black_box;
use std::path::PathBuf;

/// Static phases benchmarked, as (scene, object): the paper's `rings_static` on the rings
/// floor, the ball's `bowling_ball_static` and the lane's `oakplank_static` (the issue's
/// "floor shader").
const STATIC_CASES: [(&str, &str); 3] =
    [("rings", "floor"), ("bowling", "ball"), ("bowling", "lane")];

/// An object of a built-in scene, and the scene's texture path.
fn object(scene: &str, name: &str) -> (Object, Vec<PathBuf>) {
    let scene = (scenes::find(scene).expect("built-in scene").build)();
    let obj = scene
        .objects
        .into_iter()
        .find(|o| o.name == name)
        .expect("object of the scene");
    (obj, scene.texture_path)
}

fn static_phase(c: &mut Criterion) {
    let path = ShaderPath::default();
    for (scene, name) in STATIC_CASES {
        let (obj, texture_path) = object(scene, name);
        let xs = obj.level0_tile(16);
        let native = &obj.binding.shader.static_phase;
        let sl = static_twin(&**native, &texture_path, &path)
            .unwrap()
            .expect("an SL twin");
        let mut out = vec![0.0f32; xs.len() * native.channels().len()];
        let mut g = c.benchmark_group(format!("{}_16x16_tile", native.name()));
        g.throughput(Throughput::Elements(xs.len() as u64));
        g.bench_function("native", |b| {
            b.iter(|| native.eval_batch(black_box(&xs), black_box(&mut out)))
        });
        g.bench_function("sl_interpreter", |b| {
            b.iter(|| {
                sl.try_eval_batch(black_box(&xs), black_box(&mut out))
                    .unwrap()
            })
        });
        g.finish();
    }
}

fn lights_and_dynamic_phase(c: &mut Criterion) {
    let tile = object("rings", "floor").0.level0_tile(16);
    let points: Vec<Vec3> = tile.iter().map(|x| x.p).collect();
    let mut statics = vec![0.0f32; tile.len() * 4];
    RingsStatic::default().eval_batch(&tile, &mut statics);
    let path = ShaderPath::default();
    let native_scene = scenes::builtin::rings::scene();
    let mut sl_scene = scenes::builtin::rings::scene();
    use_sl_lights(&mut sl_scene, &path).unwrap();
    let mut lights = Vec::new();

    let mut g = c.benchmark_group("rings_lights_256_points");
    g.throughput(Throughput::Elements(points.len() as u64));
    for (name, scene) in [("native", &native_scene), ("sl_interpreter", &sl_scene)] {
        g.bench_function(name, |b| {
            b.iter(|| sample_lights(&scene.lights, black_box(&points), &mut lights).unwrap())
        });
    }
    g.finish();

    sample_lights(&native_scene.lights, &points, &mut lights).unwrap();
    let nl = native_scene.lights.len();
    let eye = Vec3::new(6.0, -4.0, 3.0);
    let xs: Vec<DynamicInputs> = points
        .iter()
        .enumerate()
        .map(|(k, &p)| DynamicInputs {
            p,
            n: Vec3::Z,
            ng: Vec3::Z,
            i: p - eye,
            uv: glam::Vec2::new(tile[k].u, tile[k].v),
            lights: &lights[k * nl..(k + 1) * nl],
            seed: 0,
        })
        .collect();
    let native = RingsDynamic::default();
    let sl = SlDynamicPhase::new(path.compile("rings_dynamic").unwrap(), &[]).unwrap();
    let mut out = vec![Vec3::ZERO; xs.len()];
    let mut g = c.benchmark_group("rings_dynamic_256_samples");
    g.throughput(Throughput::Elements(xs.len() as u64));
    g.bench_function("native", |b| {
        b.iter(|| native.try_shade_batch(black_box(&xs), &statics, &mut out))
    });
    g.bench_function("sl_single_lane_runs", |b| {
        b.iter(|| {
            for (k, (x, o)) in xs.iter().zip(&mut out).enumerate() {
                *o = sl
                    .try_shade(black_box(x), &statics[4 * k..4 * k + 4])
                    .unwrap();
            }
        })
    });
    g.bench_function("sl_one_batched_run", |b| {
        b.iter(|| {
            sl.try_shade_batch(black_box(&xs), &statics, &mut out)
                .unwrap()
        })
    });
    g.finish();
}

// The macro-generated group function carries no doc comment.
#[allow(missing_docs)]
mod group {
    use criterion::Criterion;
    use std::time::Duration;
    criterion::criterion_group! {
        name = benches;
        config = Criterion::default()
            .sample_size(20)
            .warm_up_time(Duration::from_millis(500))
            .measurement_time(Duration::from_secs(2));
        targets = super::static_phase, super::lights_and_dynamic_phase
    }
}
use group::benches;
criterion_main!(benches);
