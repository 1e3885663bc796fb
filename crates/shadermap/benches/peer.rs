//! The peer benchmark: OpenImageIO `testtex`'s workload on our sampler, one thread, resident
//! tiles, so ns per lookup compare with testtex's figures on the same machine.
//!
//! - Texture: a 1024² 4-channel shadermap, 64² tiles (as `maketx` writes them), periodic wrap,
//!   whose producer writes a deterministic pattern (a gradient, a checker, a ring, alpha 1).
//! - Footprints, "warped plane" (like testtex `--warp`): a 256² screen looking at a plane in
//!   perspective. Screen (sx, sy) ∈ [0, 1)² maps to u = 0.5 + su·(sx − 0.5)·q,
//!   v = (su/t)·(q − 1) with q = 1/(1 − t·sy), t = 15/16, su = 1/2, and the derivatives are the
//!   exact ones of that map (du/dx = su·q/256, du/dy = su·(sx − 0.5)·t·q²/256,
//!   dv/dy = su·q²/256, dv/dx = 0). The minor axis is q texels of level 0 and the anisotropy
//!   is ≈ q, from 1 (near edge) to 16 (far edge); FELINE clamps at 16 probes.
//! - Filters: FELINE (default parameters) on the fast path and on the scalar reference, and
//!   trilinear. The bench prints mean probes per FELINE lookup.
//!
//! `cargo bench -p shadermap --bench peer -- --warm-up-time 1 --measurement-time 3`

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use shadermap::*;

#[path = "common/peer_workload.rs"]
mod peer_workload;

use peer_workload::{peer_cache, warped_plane};

fn peer(c: &mut Criterion) {
    let (cache, map) = peer_cache();
    let fps = warped_plane();
    let mut s = cache.sampler();
    let mut out = [0.0f32; 4];
    let feline = Filter::Feline(FelineParams::default());
    for fp in &fps {
        s.lookup(map, &feline, fp, &mut out);
        s.lookup(map, &Filter::Trilinear, fp, &mut out);
    }
    let before = s.stats(map).unwrap().probes;
    for fp in &fps {
        s.lookup(map, &feline, fp, &mut out);
    }
    let st = s.stats(map).unwrap();
    let probes = (st.probes - before) as f64 / fps.len() as f64;
    eprintln!("warped plane: {probes:.2} FELINE probes per lookup");
    let mut group = c.benchmark_group("peer_testtex_warp_1024_4ch");
    group.throughput(Throughput::Elements(fps.len() as u64));
    group.bench_function("feline", |b| {
        b.iter(|| {
            for fp in &fps {
                s.lookup(map, &feline, black_box(fp), &mut out);
            }
            black_box(out)
        })
    });
    // The renderer's call: the footprints as one batch (plans four at a time).
    let (mut rows, mut ages) = (vec![0.0f32; 4 * fps.len()], vec![0.0f32; fps.len()]);
    group.bench_function("feline_batch", |b| {
        b.iter(|| {
            s.lookup_batch_with_age(map, &feline, black_box(&fps), &mut rows, 4, &mut ages);
            black_box(rows[0])
        })
    });
    group.bench_function("feline_reference", |b| {
        b.iter(|| {
            for fp in &fps {
                s.lookup_reference(map, &feline, black_box(fp), &mut out);
            }
            black_box(out)
        })
    });
    group.bench_function("trilinear", |b| {
        b.iter(|| {
            for fp in &fps {
                s.lookup(map, &Filter::Trilinear, black_box(fp), &mut out);
            }
            black_box(out)
        })
    });
    group.finish();
}

criterion_group!(benches, peer);
criterion_main!(benches);
