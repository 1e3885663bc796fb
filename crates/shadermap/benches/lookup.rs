//! Criterion benchmarks of the shadermap core, single thread, 4 channels (issue 2's figures):
//! FELINE lookups on resident tiles at anisotropy 1, 4 and 16 (so ns per extra probe), one by
//! one and as the renderer's batch (`Sampler::lookup_batch_with_age`, on float and on half
//! tiles), the scalar reference path of the same lookups (`Sampler::lookup_reference`), the
//! reference filters, and the cache's overhead per produced tile against the producer alone.

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion, Throughput};
use shadermap::*;

const RES: u32 = 2048;

/// A producer as a plain function.
type ProducerFn = fn(&TileGrid, &mut [f32]) -> Result<(), ProducerError>;

fn constant_producer(_: &TileGrid, out: &mut [f32]) -> Result<(), ProducerError> {
    out.fill(0.5);
    Ok(())
}

/// A minimal "static phase": a value computed from each texel centre.
fn gradient_producer(g: &TileGrid, out: &mut [f32]) -> Result<(), ProducerError> {
    for (t, (u, v)) in out.chunks_exact_mut(4).zip(g.centres()) {
        t.copy_from_slice(&[u, v, u * v, 1.0]);
    }
    Ok(())
}

fn cache_with(tile: u32, producer: ProducerFn, precision: TexelPrecision) -> (TileCache, MapId) {
    let mut cache = TileCache::new(CacheConfig::default());
    let desc = ShadermapDesc {
        name: "bench".into(),
        channels: ChannelLayout::new(["a", "b", "c", "d"]).unwrap(),
        pyramid: Pyramid::new(RES, RES, tile, Wrap::Periodic, Wrap::Periodic).unwrap(),
        precision,
    };
    let map = cache.register(desc, producer).unwrap();
    (cache, map)
}

/// 1024 footprints along a scanline-like path, minor radius 2.5 texels, anisotropy `aniso`,
/// each turned a little (1e-4 rad) from the last, so that no two share derivatives and every
/// lookup plans afresh (the sampler reuses the plan of equal derivatives).
fn footprints(aniso: f32) -> Vec<Footprint> {
    (0..1024)
        .map(|k| {
            let u = 0.25 + (k as f32) * 0.7 / RES as f32;
            let v = 0.5 + ((k / 32) as f32) * 2.0 / RES as f32;
            let a = 0.4 + k as f32 * 1e-4;
            let (m, major) = (2.5 / RES as f32, 2.5 * aniso / RES as f32);
            Footprint::new(
                u,
                v,
                major * a.cos(),
                major * a.sin(),
                -m * a.sin(),
                m * a.cos(),
            )
        })
        .collect()
}

fn lookups(c: &mut Criterion) {
    let (cache, map) = cache_with(16, constant_producer, TexelPrecision::Float);
    let mut s = cache.sampler();
    let (half_cache, half_map) = cache_with(16, constant_producer, TexelPrecision::Half);
    let mut h = half_cache.sampler();
    let mut group = c.benchmark_group("lookup_4ch");
    let filters = [
        ("feline", Filter::Feline(FelineParams::default())),
        ("trilinear", Filter::Trilinear),
        ("ewa", Filter::Ewa(EwaParams::default())),
    ];
    for (name, filter) in filters {
        for aniso in [1.0f32, 4.0, 16.0] {
            if name == "trilinear" && aniso > 1.0 {
                continue;
            }
            let fps = footprints(aniso);
            let mut out = [0.0f32; 4];
            // Warm: every tile these lookups need is resident.
            for fp in &fps {
                s.lookup(map, &filter, fp, &mut out);
            }
            let before = s.stats(map).unwrap().probes;
            for fp in &fps {
                s.lookup(map, &filter, fp, &mut out);
            }
            let probes = (s.stats(map).unwrap().probes - before) as f64 / fps.len() as f64;
            eprintln!("{name} anisotropy {aniso}: {probes:.2} probes per lookup");
            group.throughput(Throughput::Elements(fps.len() as u64));
            group.bench_function(format!("{name}/aniso_{aniso}"), |b| {
                b.iter(|| {
                    for fp in &fps {
                        s.lookup(map, &filter, black_box(fp), &mut out);
                    }
                    black_box(out)
                })
            });
            if name == "feline" {
                // The renderer's call: the footprints as one batch (plans four at a time).
                let (mut rows, mut ages) = (vec![0.0f32; 4 * fps.len()], vec![0.0f32; fps.len()]);
                group.bench_function(format!("feline_batch/aniso_{aniso}"), |b| {
                    b.iter(|| {
                        s.lookup_batch_with_age(
                            map,
                            &filter,
                            black_box(&fps),
                            &mut rows,
                            4,
                            &mut ages,
                        );
                        black_box(rows[0])
                    })
                });
                // The same batch on half tiles (resident after one warm batch).
                h.lookup_batch_with_age(half_map, &filter, &fps, &mut rows, 4, &mut ages);
                group.bench_function(format!("feline_batch_half/aniso_{aniso}"), |b| {
                    b.iter(|| {
                        h.lookup_batch_with_age(
                            half_map,
                            &filter,
                            black_box(&fps),
                            &mut rows,
                            4,
                            &mut ages,
                        );
                        black_box(rows[0])
                    })
                });
                // The scalar reference path, for before/after in one run.
                group.bench_function(format!("feline_reference/aniso_{aniso}"), |b| {
                    b.iter(|| {
                        for fp in &fps {
                            s.lookup_reference(map, &filter, black_box(fp), &mut out);
                        }
                        black_box(out)
                    })
                });
            }
        }
    }
    group.finish();
}

fn production(c: &mut Criterion) {
    // Throughput in texels, so both benches read as time per produced texel.
    let mut group = c.benchmark_group("produce_tile_T16_4ch");
    let producers: [(&str, ProducerFn); 2] = [
        ("constant", constant_producer),
        ("gradient", gradient_producer),
    ];
    for (name, producer) in producers {
        // A 16² tile and its apron, as the cache asks for it.
        let grid = TileGrid {
            level: 0,
            x0: 0,
            y0: 0,
            nx: 17,
            ny: 17,
            apron: (16, 16),
            du: 1.0 / RES as f32,
            dv: 1.0 / RES as f32,
            channels: 4,
        };
        let mut buf = vec![0.0f32; 17 * 17 * 4];
        group.throughput(Throughput::Elements(17 * 17));
        group.bench_function(format!("{name}/producer_alone"), |b| {
            b.iter(|| {
                producer(black_box(&grid), &mut buf).unwrap();
                black_box(&buf);
            })
        });
        // Each lookup hits a tile not produced before: request, allocate, produce, insert.
        let tiles = 128 * 128;
        let centres: Vec<Footprint> = (0..tiles)
            .map(|k| {
                let (tx, ty) = (k % 128, k / 128);
                let (u, v) = (
                    (tx * 16 + 8) as f32 / RES as f32,
                    (ty * 16 + 8) as f32 / RES as f32,
                );
                Footprint::new(u, v, 0.0, 0.0, 0.0, 0.0)
            })
            .collect();
        group.throughput(Throughput::Elements(1024 * 17 * 17));
        group.bench_function(format!("{name}/through_cache"), |b| {
            b.iter_batched(
                || cache_with(16, producer, TexelPrecision::Float),
                |(cache, map)| {
                    let mut s = cache.sampler();
                    let mut out = [0.0f32; 4];
                    for fp in centres.iter().take(1024) {
                        s.lookup(map, &Filter::Point, fp, &mut out);
                    }
                    drop(s);
                    cache
                },
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, lookups, production);
criterion_main!(benches);
