//! Filter properties (DESIGN.md §5) and filter quality against an analytic ground truth.

mod common;

use common::*;
use proptest::prelude::*;
use shadermap::*;

const CONSTANT: [f32; 4] = [0.25, -3.0, 7.0, 1000.0];

fn constant_cache(w: u32, h: u32, tile: u32) -> (TileCache, MapId) {
    let mut cache = TileCache::new(CacheConfig::default());
    let pyramid = Pyramid::new(w, h, tile, Wrap::Clamp, Wrap::Periodic).unwrap();
    let desc = ShadermapDesc {
        name: "constant".into(),
        channels: ChannelLayout::new(["a", "b", "c", "d"]).unwrap(),
        pyramid,
        precision: TexelPrecision::Float,
    };
    let map = cache
        .register(desc, |_: &TileGrid, out: &mut [f32]| {
            out.chunks_mut(4).for_each(|t| t.copy_from_slice(&CONSTANT));
            Ok(())
        })
        .unwrap();
    (cache, map)
}

fn filters() -> [Filter; 5] {
    [
        Filter::Point,
        Filter::Trilinear,
        Filter::Feline(FelineParams::default()),
        Filter::Feline(FelineParams::new(3, 0.5).unwrap()),
        Filter::Ewa(EwaParams::new(2.0, 16.0).unwrap()),
    ]
}

fn derivative() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -0.02f32..0.02,
        1 => -2.0f32..2.0,
        1 => Just(0.0f32),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn constant_map_returns_the_constant(
        u in -1.5f32..2.5, v in -1.5f32..2.5,
        d in prop::array::uniform4(derivative()),
    ) {
        let (cache, map) = constant_cache(256, 64, 16);
        let mut s = cache.sampler();
        for filter in filters() {
            let mut out = [0.0f32; 4];
            s.lookup(map, &filter, &Footprint::new(u, v, d[0], d[1], d[2], d[3]), &mut out);
            for (o, c) in out.iter().zip(CONSTANT) {
                prop_assert!((o - c).abs() <= 1e-4 * c.abs(), "{filter:?}: {out:?}");
            }
        }
        prop_assert!(s.take_error().is_none());
    }
}

#[test]
fn degenerate_derivatives_give_finite_values() {
    let waves = Waves::new(7, 6, 256.0);
    let (cache, map) = waves_cache(&waves, 256, 16, None);
    let mut s = cache.sampler();
    let cases = [
        [0.0; 4],
        [0.01, 0.02, 0.02, 0.04], // parallel
        [1e30, -1e30, 1e30, 1e30],
        [f32::MAX, f32::MAX, -f32::MAX, f32::MAX],
        [f32::NAN, 0.01, 0.0, 0.01],
        [f32::INFINITY, 0.0, 0.0, f32::NEG_INFINITY],
        [1e-30, 0.0, 0.0, 1e-30],
    ];
    for d in cases {
        for (u, v) in [(0.3, 0.7), (f32::NAN, 0.5), (1e20, -1e20)] {
            for filter in filters() {
                let mut out = [f32::NAN];
                let fp = Footprint::new(u, v, d[0], d[1], d[2], d[3]);
                let age = s.lookup_with_age(map, &filter, &fp, &mut out);
                assert!(
                    out[0].is_finite() && out[0].abs() <= 1.0 && age.is_finite(),
                    "{filter:?} {d:?} ({u},{v}) → {out:?}"
                );
            }
        }
    }
    assert!(s.take_error().is_none());
}

/// Random footprints of one anisotropy with their ground truth.
fn cases(waves: &Waves, aniso: f64, seed: u64) -> Vec<(Footprint, f64)> {
    let mut rng = Rng(seed);
    (0..80)
        .map(|_| {
            let fp = footprint(
                rng.range(0.0, 1.0) as f32,
                rng.range(0.0, 1.0) as f32,
                rng.range(2.0, 5.0),
                aniso,
                rng.range(0.0, std::f64::consts::PI),
                256.0,
            );
            (fp, waves.ground_truth(&fp, 2.0))
        })
        .collect()
}

/// RMS error of `filter` against the ground truth.
fn rms_error(cache: &TileCache, map: MapId, filter: &Filter, cases: &[(Footprint, f64)]) -> f64 {
    let mut s = cache.sampler();
    let mut sum = 0.0;
    for (fp, truth) in cases {
        let mut out = [0.0f32];
        s.lookup(map, filter, fp, &mut out);
        sum += (out[0] as f64 - truth).powi(2);
    }
    assert!(s.take_error().is_none());
    (sum / cases.len() as f64).sqrt()
}

#[test]
fn feline_is_close_to_ewa_and_far_better_than_point() {
    let waves = Waves::new(11, 8, 256.0);
    let (cache, map) = waves_cache(&waves, 256, 16, None);
    let feline = Filter::Feline(FelineParams::new(32, 2.0).unwrap());
    let ewa = Filter::Ewa(EwaParams::default());
    for aniso in [1.0, 4.0, 16.0] {
        let cases = cases(&waves, aniso, 1000 + aniso as u64);
        let e_feline = rms_error(&cache, map, &feline, &cases);
        let e_ewa = rms_error(&cache, map, &ewa, &cases);
        let e_point = rms_error(&cache, map, &Filter::Point, &cases);
        let e_tri = rms_error(&cache, map, &Filter::Trilinear, &cases);
        eprintln!(
            "anisotropy {aniso:4}: rms feline {e_feline:.4}  ewa {e_ewa:.4}  trilinear {e_tri:.4}  point {e_point:.4}"
        );
        // FELINE samples the ellipse along one line at a coarser level than EWA reads: within
        // twice EWA's error (measured: 1.7×, 1.7×, 1.1× at A = 1, 4, 16).
        assert!(
            e_feline <= 2.0 * e_ewa,
            "A={aniso}: FELINE {e_feline} vs EWA {e_ewa}"
        );
        assert!(
            e_point >= 3.0 * e_feline,
            "A={aniso}: point {e_point} vs FELINE {e_feline}"
        );
    }
}

/// A map whose texels of level L all hold L: a lookup returns the mix of its levels' weights.
fn level_cache(res: u32) -> (TileCache, MapId) {
    let mut cache = TileCache::new(CacheConfig::default());
    let desc = ShadermapDesc {
        name: "levels".into(),
        channels: ChannelLayout::new(["level"]).unwrap(),
        pyramid: Pyramid::new(res, res, 16, Wrap::Clamp, Wrap::Clamp).unwrap(),
        precision: TexelPrecision::Float,
    };
    let map = cache
        .register(desc, |g: &TileGrid, out: &mut [f32]| {
            out.fill(g.level as f32);
            Ok(())
        })
        .unwrap();
    (cache, map)
}

#[test]
fn level_blend_reads_one_level_near_each_level() {
    let (cache, map) = level_cache(256);
    let mut s = cache.sampler();
    let trilinear = Filter::Feline(FelineParams::default().with_level_blend(1.0).unwrap());
    for blend in [0.0f32, 0.25, 0.5, 0.8, 1.0] {
        let filter = Filter::Feline(FelineParams::default().with_level_blend(blend).unwrap());
        for k in 0..60 {
            let d = 0.001 * 1.1f32.powi(k);
            let fp = Footprint::new(0.5, 0.5, d, 0.0, 0.0, d);
            // The trilinear probe returns its level of detail: level + fraction.
            let mut t = [0.0];
            s.lookup(map, &trilinear, &fp, &mut t);
            let (level, f) = (t[0].floor(), t[0].fract());
            let start = 0.5 * (1.0 - blend);
            let coarser = match blend {
                0.0 if f >= 0.5 => 1.0,
                0.0 => 0.0,
                b => ((f - start) / b).clamp(0.0, 1.0),
            };
            let mut v = [0.0];
            s.lookup(map, &filter, &fp, &mut v);
            assert!(
                (v[0] - (level + coarser)).abs() < 1e-3,
                "blend {blend}, lod {}: {} instead of {}",
                t[0],
                v[0],
                level + coarser
            );
        }
    }
    assert!(FelineParams::default().with_level_blend(1.5).is_err());
    assert!(FelineParams::default().with_level_blend(f32::NAN).is_err());
}
