//! The tile cache under threads, budgets, failures and frames (DESIGN.md §6).

mod common;

use common::*;
use shadermap::*;
use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Barrier, Mutex};

const RES: u32 = 256;

/// Producer calls per tile, keyed by (level, x0, y0).
type CallCounts = Arc<Mutex<HashMap<(u32, u32, u32), u32>>>;

/// A "frame" of lookups over the map: a grid of footprints of varied anisotropy and angle.
fn footprints() -> Vec<Footprint> {
    let mut rng = Rng(99);
    (0..48 * 48)
        .map(|k| {
            let (x, y) = ((k % 48) as f32 / 48.0, (k / 48) as f32 / 48.0);
            footprint(
                x,
                y,
                rng.range(0.3, 6.0),
                [1.0, 2.0, 4.0, 16.0][k % 4],
                rng.range(0.0, 3.2),
                RES as f64,
            )
        })
        .collect()
}

fn render(
    cache: &TileCache,
    map: MapId,
    filter: &Filter,
    fps: &[Footprint],
    threads: usize,
) -> Vec<f32> {
    let mut out = vec![0.0f32; fps.len()];
    let chunk = fps.len().div_ceil(threads);
    std::thread::scope(|s| {
        for (fps, out) in fps.chunks(chunk).zip(out.chunks_mut(chunk)) {
            s.spawn(move || {
                let mut sampler = cache.sampler();
                for (fp, o) in fps.iter().zip(out) {
                    let mut v = [0.0f32];
                    sampler.lookup(map, filter, fp, &mut v);
                    *o = v[0];
                }
                assert!(sampler.take_error().is_none());
            });
        }
    });
    out
}

#[test]
fn results_are_bit_identical_for_any_thread_count_and_budget() {
    let waves = Waves::new(3, 6, RES as f64);
    let fps = footprints();
    // A 16² tile of one channel and its apron.
    let tile_bytes = 17 * 17 * 4;
    for filter in [
        Filter::Feline(FelineParams::default()),
        Filter::Ewa(EwaParams::default()),
        Filter::Trilinear,
    ] {
        let (cache, map) = waves_cache(&waves, RES, 16, None);
        let reference = render(&cache, map, &filter, &fps, 1);
        let (cache4, map4) = waves_cache(&waves, RES, 16, None);
        assert_eq!(
            render(&cache4, map4, &filter, &fps, 4),
            reference,
            "{filter:?}, 4 threads"
        );
        // A budget of 12 tiles: constant eviction and re-production.
        let (tiny, tmap) = waves_cache(&waves, RES, 16, Some(12 * tile_bytes));
        assert_eq!(
            render(&tiny, tmap, &filter, &fps, 3),
            reference,
            "{filter:?}, tiny cache"
        );
        let st = tiny.stats();
        assert!(st.total.evictions > 0 && st.total.reproductions > 0, "{st}");
        // Same lookups, same probes, whatever the cache did.
        let full = cache.stats();
        assert_eq!(st.total.lookups, full.total.lookups);
        assert_eq!(st.total.probes, full.total.probes);
        assert_eq!(full.total.reproductions, 0);
    }
}

/// The waves pattern as a pointwise producer: texels it is not asked for are copied by the cache
/// from resident neighbours.
struct PointwiseWaves(Waves);

impl PointwiseWaves {
    fn texel(&self, g: &TileGrid, t: u32) -> f32 {
        let (u, v) = (g.u(t % g.nx), g.v(t / g.nx));
        self.0.at_level(u as f64, v as f64, 1.0 / g.du as f64) as f32
    }
}

impl Producer for PointwiseWaves {
    fn produce(&self, g: &TileGrid, out: &mut [f32]) -> Result<(), ProducerError> {
        for (t, o) in out.iter_mut().enumerate() {
            *o = self.texel(g, t as u32);
        }
        Ok(())
    }

    fn pointwise(&self) -> bool {
        true
    }

    fn produce_texels(
        &self,
        g: &TileGrid,
        texels: &[u32],
        out: &mut [f32],
    ) -> Result<(), ProducerError> {
        for (&t, o) in texels.iter().zip(out) {
            *o = self.texel(g, t);
        }
        Ok(())
    }
}

#[test]
fn shared_texels_are_the_texels_a_producer_would_write() {
    let waves = Waves::new(3, 6, RES as f64);
    let fps = footprints();
    // Frame 0 reads the left part of the map, frame 1 all of it: frame 1's tiles have
    // neighbours from frame 0 to copy from.
    let frames = |cache: &TileCache, map, threads| {
        let left: Vec<Footprint> = fps.iter().filter(|fp| fp.u < 0.4).copied().collect();
        cache.set_frame(0);
        let mut out = render(cache, map, &filter(), &left, threads);
        cache.set_frame(1);
        out.extend(render(cache, map, &filter(), &fps, threads));
        out
    };
    fn filter() -> Filter {
        Filter::Feline(FelineParams::default())
    }
    let (cache, map) = waves_cache(&waves, RES, 16, None);
    for precision in [TexelPrecision::Float, TexelPrecision::Half] {
        // The reference: every texel produced (half tiles: rounded once, as copies are).
        let desc = ShadermapDesc {
            precision,
            ..cache.desc(map).unwrap().clone()
        };
        let mut plain = TileCache::new(CacheConfig::default());
        let pmap = plain
            .register(desc.clone(), Produced(PointwiseWaves(waves.clone())))
            .unwrap();
        let reference = frames(&plain, pmap, 1);
        let full = plain.stats().total;
        let mut counts = Vec::new();
        for (threads, budget) in [(1, None), (4, None), (3, Some(12 * 17 * 17 * 4))] {
            let mut shared = TileCache::new(CacheConfig {
                budget_bytes: budget,
            });
            let smap = shared
                .register(desc.clone(), PointwiseWaves(waves.clone()))
                .unwrap();
            assert_eq!(
                frames(&shared, smap, threads),
                reference,
                "{precision:?}, {threads} threads, budget {budget:?}"
            );
            let st = shared.stats().total;
            assert!(st.texels_shared > 0, "{st:?}");
            if budget.is_none() {
                // The same tiles, each of its texels either produced or copied, whatever the
                // threads' order.
                assert_eq!(st.tiles(), full.tiles());
                assert_eq!(st.texels() + st.texels_shared, full.texels());
                counts.push((st.texels(), st.texels_shared));
            }
        }
        assert_eq!(counts[0], counts[1]);
    }
}

/// A producer whose every texel is produced (it does not say it is pointwise).
struct Produced(PointwiseWaves);

impl Producer for Produced {
    fn produce(&self, g: &TileGrid, out: &mut [f32]) -> Result<(), ProducerError> {
        self.0.produce(g, out)
    }
}

#[test]
fn no_tile_is_produced_twice_while_resident_under_contention() {
    let calls: CallCounts = Arc::default();
    let mut cache = TileCache::new(CacheConfig::default());
    let pyramid = Pyramid::new(128, 128, 8, Wrap::Clamp, Wrap::Clamp).unwrap();
    let c = calls.clone();
    let map = cache
        .register(
            ShadermapDesc {
                name: "slow".into(),
                channels: ChannelLayout::new(["x"]).unwrap(),
                pyramid,
                precision: TexelPrecision::Float,
            },
            move |g: &TileGrid, out: &mut [f32]| {
                *c.lock().unwrap().entry((g.level, g.x0, g.y0)).or_default() += 1;
                std::thread::sleep(std::time::Duration::from_millis(2));
                out.fill(g.level as f32);
                Ok(())
            },
        )
        .unwrap();
    let threads = 8;
    let barrier = Barrier::new(threads);
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                let mut sampler = cache.sampler();
                barrier.wait();
                // Every thread walks the same tiles in the same order.
                for k in 0..256 {
                    let fp = footprint(
                        (k % 16) as f32 / 16.0,
                        (k / 16) as f32 / 16.0,
                        1.0 + (k % 3) as f64,
                        1.0,
                        0.0,
                        128.0,
                    );
                    let mut v = [0.0f32];
                    sampler.lookup(map, &Filter::default(), &fp, &mut v);
                }
                assert!(sampler.take_error().is_none());
            });
        }
    });
    let calls = calls.lock().unwrap();
    assert!(calls.values().all(|&n| n == 1), "{calls:?}");
    let st = cache.stats();
    assert_eq!(st.total.misses, calls.len() as u64);
    assert_eq!(st.total.tiles(), calls.len() as u64);
    assert!(st.total.waits > 0, "the test did not contend: {st}");
    // A waiter waits for a producer that sleeps 2 ms, so the waits add up to real time.
    assert!(st.total.wait_ns > 0, "{st}");
    assert_eq!(st.total.lookups, 256 * threads as u64);
}

#[test]
fn budget_is_respected_within_one_tile() {
    let waves = Waves::new(5, 4, RES as f64);
    // A 16² tile of one channel and its apron.
    let tile_bytes = 17 * 17 * 4;
    let budget = 10 * tile_bytes;
    let (cache, map) = waves_cache(&waves, RES, 16, Some(budget));
    let mut s = cache.sampler();
    // Up to 16 probes, so the long footprints read enough fine tiles to overflow the budget.
    let filter = Filter::Feline(FelineParams::new(16, 2.0).unwrap());
    for fp in footprints() {
        let mut v = [0.0f32];
        s.lookup(map, &filter, &fp, &mut v);
        assert!(cache.current_bytes() <= budget + tile_bytes);
    }
    drop(s);
    let st = cache.stats();
    assert!(st.peak_bytes <= budget + tile_bytes, "{st}");
    assert!(st.total.evictions > 0);
    assert_eq!(st.current_bytes, st.resident_tiles * tile_bytes);
}

#[test]
fn a_panicking_producer_poisons_only_its_tile() {
    let produced = Arc::new(AtomicUsize::new(0));
    let mut cache = TileCache::new(CacheConfig::default());
    let pyramid = Pyramid::new(64, 64, 8, Wrap::Clamp, Wrap::Clamp).unwrap();
    let p = produced.clone();
    let map = cache
        .register(
            ShadermapDesc {
                name: "fragile".into(),
                channels: ChannelLayout::new(["x"]).unwrap(),
                pyramid,
                precision: TexelPrecision::Float,
            },
            move |g: &TileGrid, out: &mut [f32]| {
                if g.level == 0 && (g.x0, g.y0) == (8, 8) {
                    panic!("static phase blew up");
                }
                if g.level == 0 && (g.x0, g.y0) == (16, 16) {
                    return Err("shader ran out of fuel".into());
                }
                p.fetch_add(1, Ordering::Relaxed);
                out.fill(1.0);
                Ok(())
            },
        )
        .unwrap();
    let point = |u: f32, v: f32| Footprint::new(u, v, 1.0 / 64.0, 0.0, 0.0, 1.0 / 64.0);
    let mut s = cache.sampler();
    let mut v = [0.0f32];
    s.lookup(map, &Filter::Point, &point(0.05, 0.05), &mut v);
    assert_eq!((v[0], s.take_error()), (1.0, None));
    for attempt in 0..2 {
        s.lookup(
            map,
            &Filter::Point,
            &point(12.5 / 64.0, 12.5 / 64.0),
            &mut v,
        );
        match s.take_error() {
            Some(Error::ProducerFailed { map, tile, message }) => {
                assert_eq!(map, "fragile");
                assert_eq!((tile.level, tile.tx, tile.ty), (0, 1, 1));
                assert!(message.contains("blew up"), "{message}");
            }
            e => panic!("attempt {attempt}: expected a producer failure, got {e:?}"),
        }
        assert_eq!(v[0], 0.0);
    }
    s.lookup(
        map,
        &Filter::Point,
        &point(20.5 / 64.0, 20.5 / 64.0),
        &mut v,
    );
    assert!(
        matches!(s.take_error(), Some(Error::ProducerFailed { message, .. }) if message.contains("fuel"))
    );
    // The rest of the cache is unharmed.
    s.lookup(map, &Filter::Point, &point(0.9, 0.9), &mut v);
    assert_eq!((v[0], s.take_error()), (1.0, None));
    drop(s);
    // The panicking tile was asked for twice and produced once.
    assert_eq!(cache.stats().total.producer_failures, 2);
    assert_eq!(produced.load(Ordering::Relaxed), 2);
}

/// Hardening issue: a failed tile fails once. A producer that always fails (an SL static phase
/// spinning to fuel exhaustion) is called once per tile, however many lookups and probes touch
/// the tile, from however many threads; every lookup still reports the failure.
#[test]
fn failed_tiles_fail_once() {
    let calls: CallCounts = Arc::default();
    let mut cache = TileCache::new(CacheConfig::default());
    let pyramid = Pyramid::new(64, 64, 8, Wrap::Periodic, Wrap::Clamp).unwrap();
    let c = calls.clone();
    let map = cache
        .register(
            ShadermapDesc {
                name: "spins".into(),
                channels: ChannelLayout::new(["x", "y", "z", "w"]).unwrap(),
                pyramid,
                precision: TexelPrecision::Float,
            },
            move |g: &TileGrid, _: &mut [f32]| {
                *c.lock().unwrap().entry((g.level, g.x0, g.y0)).or_default() += 1;
                Err("fuel exhausted".into())
            },
        )
        .unwrap();
    let fps: Vec<Footprint> = (0..200)
        .map(|k| {
            footprint(
                (k % 20) as f32 / 20.0,
                (k / 20) as f32 / 10.0,
                1.5,
                8.0,
                0.3 * k as f64,
                64.0,
            )
        })
        .collect();
    std::thread::scope(|s| {
        for _ in 0..4 {
            s.spawn(|| {
                let mut sampler = cache.sampler();
                for _ in 0..3 {
                    for fp in &fps {
                        let mut v = [1.0f32; 4];
                        sampler.lookup(map, &Filter::default(), fp, &mut v);
                        assert_eq!(v, [0.0; 4]);
                        assert!(matches!(
                            sampler.take_error(),
                            Some(Error::ProducerFailed { message, .. }) if message.contains("fuel")
                        ));
                    }
                }
            });
        }
    });
    let calls = calls.lock().unwrap();
    assert!(
        calls.len() > 8,
        "the lookups touched only {} tiles",
        calls.len()
    );
    assert!(calls.values().all(|&n| n == 1), "{calls:?}");
    let st = cache.stats();
    assert_eq!(st.total.producer_failures, calls.len() as u64);
    assert!(st.total.probes > 4 * calls.len() as u64, "{st}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let waves = Waves::new(1, 2, 64.0);
    let (mut cache, map) = waves_cache(&waves, 64, 8, None);
    assert_eq!(cache.map_id("nope"), Err(Error::UnknownMap("nope".into())));
    assert_eq!(cache.map_id("waves"), Ok(map));
    let desc = cache.desc(map).unwrap().clone();
    let dup = cache.register(desc, |_: &TileGrid, _: &mut [f32]| Ok(()));
    assert_eq!(dup, Err(Error::DuplicateMap("waves".into())));
    let mut s = cache.sampler();
    let mut three = [1.0f32; 3];
    s.lookup(map, &Filter::default(), &Footprint::default(), &mut three);
    assert_eq!(three, [0.0; 3]);
    assert!(matches!(
        s.take_error(),
        Some(Error::ChannelMismatch {
            expected: 1,
            got: 3,
            ..
        })
    ));
    assert!(FelineParams::new(0, 2.0).is_err());
    assert!(FelineParams::new(65, 2.0).is_err());
    assert!(FelineParams::new(8, f32::NAN).is_err());
    assert!(EwaParams::new(2.0, 0.5).is_err());
}

#[test]
fn tiles_record_their_frame_and_lookups_report_data_age() {
    let waves = Waves::new(2, 3, 64.0);
    let (cache, map) = waves_cache(&waves, 64, 8, None);
    let fp_a = Footprint::new(0.1, 0.1, 1.0 / 64.0, 0.0, 0.0, 1.0 / 64.0);
    let fp_b = Footprint::new(0.8, 0.8, 1.0 / 64.0, 0.0, 0.0, 1.0 / 64.0);
    let mut s = cache.sampler();
    let mut v = [0.0f32];
    cache.set_frame(2);
    assert_eq!(
        s.lookup_with_age(map, &Filter::default(), &fp_a, &mut v),
        0.0
    );
    cache.set_frame(7);
    let age_a = s.lookup_with_age(map, &Filter::default(), &fp_a, &mut v);
    assert!((age_a - 5.0).abs() < 1e-4, "{age_a}");
    assert_eq!(
        s.lookup_with_age(map, &Filter::default(), &fp_b, &mut v),
        0.0
    );
    drop(s);
    // A static view: the second frame produces nothing new.
    let before = cache.stats().total.tiles();
    let mut s = cache.sampler();
    s.lookup(map, &Filter::default(), &fp_a, &mut v);
    s.lookup(map, &Filter::default(), &fp_b, &mut v);
    drop(s);
    let st = cache.stats();
    assert_eq!(st.total.tiles(), before);
    assert_eq!(st.total.lookups, 5);
    let text = st.to_string();
    assert!(
        text.contains("Lookups: 5") && text.contains("waves"),
        "{text}"
    );
}

#[test]
fn half_tiles_count_the_values_beyond_their_range() {
    let mut cache = TileCache::new(CacheConfig::default());
    let desc = ShadermapDesc {
        name: "large".into(),
        channels: ChannelLayout::new(["large", "small"]).unwrap(),
        pyramid: Pyramid::new(64, 64, 16, Wrap::Clamp, Wrap::Clamp).unwrap(),
        precision: TexelPrecision::Half,
    };
    let map = cache
        .register(desc, |_: &TileGrid, out: &mut [f32]| {
            for texel in out.chunks_exact_mut(2) {
                texel.copy_from_slice(&[1e5, 0.5]);
            }
            Ok(())
        })
        .unwrap();
    let mut s = cache.sampler();
    let mut out = [0.0f32; 2];
    s.lookup(
        map,
        &Filter::Point,
        &Footprint::new(0.1, 0.1, 0.0, 0.0, 0.0, 0.0),
        &mut out,
    );
    assert!(s.take_error().is_none());
    drop(s);
    // One 16² tile and its apron: 17² values of the first channel beyond ±65504.
    assert!(out[0].is_infinite() && out[1] == 0.5, "{out:?}");
    let st = cache.stats();
    assert_eq!((st.total.tiles(), st.total.half_overflows), (1, 17 * 17));
    assert!(
        st.to_string().contains("289 channel values beyond ±65504"),
        "{st}"
    );
}
