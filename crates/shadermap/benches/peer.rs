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

const RES: u32 = 1024;
const SCREEN: usize = 256;

fn pattern(g: &TileGrid, out: &mut [f32]) -> Result<(), ProducerError> {
    for (t, (u, v)) in out.chunks_exact_mut(4).zip(g.centres()) {
        let checker = ((u * 16.0) as i32 + (v * 16.0) as i32) & 1;
        let ring = (40.0 * ((u - 0.5).powi(2) + (v - 0.5).powi(2)).sqrt()).sin();
        t.copy_from_slice(&[u, checker as f32, 0.5 + 0.5 * ring, 1.0]);
    }
    Ok(())
}

/// The warped plane's footprints, row by row.
fn warped_plane() -> Vec<Footprint> {
    let (t, su, px) = (15.0 / 16.0, 0.5f32, 1.0 / SCREEN as f32);
    (0..SCREEN * SCREEN)
        .map(|k| {
            let sx = ((k % SCREEN) as f32 + 0.5) * px;
            let sy = ((k / SCREEN) as f32 + 0.5) * px;
            let q = 1.0 / (1.0 - t * sy);
            let (u, v) = (0.5 + su * (sx - 0.5) * q, su / t * (q - 1.0));
            let (dudx, dudy, dvdy) = (
                su * q * px,
                su * (sx - 0.5) * t * q * q * px,
                su * q * q * px,
            );
            Footprint::new(u, v, dudx, 0.0, dudy, dvdy)
        })
        .collect()
}

fn peer(c: &mut Criterion) {
    let mut cache = TileCache::new(CacheConfig::default());
    let desc = ShadermapDesc {
        name: "testtex".into(),
        channels: ChannelLayout::new(["r", "g", "b", "a"]).unwrap(),
        pyramid: Pyramid::new(RES, RES, 64, Wrap::Periodic, Wrap::Periodic).unwrap(),
    };
    let map = cache.register(desc, pattern).unwrap();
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
