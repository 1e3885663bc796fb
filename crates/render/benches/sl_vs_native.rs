//! Criterion benchmark of shading through the SL interpreter against native Rust (issue 5). Static
//! phases over one 16×16 level-0 shadermap tile: the paper's `rings_static` on the `rings` floor,
//! and `oakplank_static` on the `bowling` lane with the lane's parameters (the floor, the shader
//! whose interpreter speed the paper's Table 2 measures). On the rings floor tile also the
//! scene's lights (native `StandardLight`s, and the RISpec light shaders in one run per light)
//! and `rings_dynamic` over 256 samples there, the SL dynamic phase both one single-lane run per
//! sample (as before batching) and one batched run (what the renderer does).
//! Throughput is in evaluations (texels, samples). Run single-threaded:
//! `cargo bench -p render --bench sl_vs_native`.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_main, Criterion, Throughput};
use glam::Vec3;
use render::light::sample_lights;
use render::scene::Object;
use render::scenes;
use render::shading::native::{RingsDynamic, RingsStatic};
use render::shading::sl::{use_sl_lights, ShaderPath, SlDynamicPhase, SlStaticPhase};
use render::shading::{DynamicInputs, DynamicPhase, StaticInputs, StaticPhase};
use std::hint::black_box;

/// The static inputs of one 16×16 tile of level 0 of the rings floor's 8192² shadermap,
/// mid-floor.
fn floor_tile() -> Vec<StaticInputs> {
    let scene = scenes::rings::scene();
    common::tile_inputs(&scene.objects[0], 0, (4096, 4096), 16)
}

/// Native against SL on one 16×16 tile of `obj` at level-0 texel (`i0`, `j0`); the SL twin
/// `sl_name` gets the native phase's parameters.
fn compare(c: &mut Criterion, group: &str, obj: &Object, sl_name: &str, origin: (u32, u32)) {
    let xs = common::tile_inputs(obj, 0, origin, 16);
    let native = &obj.binding.shader.static_phase;
    let sl = SlStaticPhase::new(
        ShaderPath::default().compile(sl_name).unwrap(),
        &native.sl_parameters(),
    )
    .unwrap();
    let mut out = vec![0.0f32; xs.len() * native.channels().len()];
    let mut g = c.benchmark_group(group);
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

fn static_phase(c: &mut Criterion) {
    // Mid-floor of the rings floor's 8192² map.
    let rings = scenes::rings::scene();
    compare(
        c,
        "rings_static_16x16_tile",
        &rings.objects[0],
        "rings_static",
        (4096, 4096),
    );
    // Mid-lane (2048 × 32768 map), a tile across a groove.
    let bowling = scenes::bowling::scene();
    let lane = bowling.objects.iter().find(|o| o.name == "lane").unwrap();
    compare(
        c,
        "oakplank_static_16x16_tile",
        lane,
        "oakplank_static",
        (1000, 16000),
    );
}

fn lights_and_dynamic_phase(c: &mut Criterion) {
    let tile = floor_tile();
    let points: Vec<Vec3> = tile.iter().map(|x| x.p).collect();
    let mut statics = vec![0.0f32; tile.len() * 4];
    RingsStatic::default().eval_batch(&tile, &mut statics);
    let path = ShaderPath::default();
    let native_scene = scenes::rings::scene();
    let mut sl_scene = scenes::rings::scene();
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
