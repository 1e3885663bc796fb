//! Criterion benchmark of the static phase through the SL interpreter against native Rust: the
//! paper's `rings_static` over one 16×16 shadermap tile of the `rings` floor (issue 5).
//! Throughput is in evaluations (texels). Run single-threaded:
//! `cargo bench -p render --bench sl_vs_native`.

use criterion::{criterion_main, Criterion, Throughput};
use render::scenes;
use render::shading::native::RingsStatic;
use render::shading::sl::{ShaderPath, SlStaticPhase};
use render::shading::{StaticInputs, StaticPhase};
use std::hint::black_box;

/// The static inputs of one 16×16 tile of level 0 of the floor's 8192² shadermap, mid-floor.
fn floor_tile() -> Vec<StaticInputs> {
    let scene = scenes::rings::scene();
    let floor = &scene.objects[0];
    let t = &floor.binding.shader_from_object;
    let (n, size) = (16, 8192.0f32);
    (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f32, (k / n) as f32);
            let (u, v) = ((4096.0 + i + 0.5) / size, (4096.0 + j + 0.5) / size);
            let sp = floor.surface.eval(u, v);
            StaticInputs {
                u,
                v,
                p: t.transform_point(sp.p),
                n: t.transform_normal(sp.n).normalize_or_zero(),
                dpdu: t.transform_vector(sp.dpdu),
                dpdv: t.transform_vector(sp.dpdv),
                du: 1.0 / size,
                dv: 1.0 / size,
            }
        })
        .collect()
}

fn static_phase(c: &mut Criterion) {
    let xs = floor_tile();
    let native = RingsStatic::default();
    let sl =
        SlStaticPhase::new(ShaderPath::default().compile("rings_static").unwrap(), &[]).unwrap();
    let mut out = vec![0.0f32; xs.len() * 4];
    let mut g = c.benchmark_group("rings_static_16x16_tile");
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
