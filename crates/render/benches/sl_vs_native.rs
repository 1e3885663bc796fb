//! Criterion benchmark of static phases through the SL interpreter against native Rust, over
//! one 16×16 level-0 shadermap tile (issue 5): the paper's `rings_static` on the `rings` floor,
//! and `oakplank_static` on the `bowling` lane with the lane's parameters (the floor, the shader
//! whose interpreter speed the paper's Table 2 measures). Throughput is in evaluations (texels).
//! Run single-threaded: `cargo bench -p render --bench sl_vs_native`.

#[path = "../tests/common/mod.rs"]
mod common;

use criterion::{criterion_main, Criterion, Throughput};
use render::scene::Object;
use render::scenes;
use render::shading::sl::{ShaderPath, SlStaticPhase};
use render::shading::StaticPhase;
use std::hint::black_box;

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
    // Mid-floor of the floor's 8192² map.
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
        targets = super::static_phase
    }
}
use group::benches;
criterion_main!(benches);
