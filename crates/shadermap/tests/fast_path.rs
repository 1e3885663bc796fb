//! The fast path (`Sampler::lookup`, SIMD) against the scalar reference
//! (`Sampler::lookup_reference`): same values, same data age, same counters, for random
//! footprints, wrap modes, tile sizes, texel precisions and channel counts 1 to 8, across tile
//! edges; and a half map against a float map holding the same values rounded to half.
//!
//! Tolerance: none. For 1 to 8 channels the two paths do the same IEEE operations in the same
//! order per channel (the same plan, the same interior/general split, the same lerps), so they
//! must agree to the bit.

use proptest::prelude::*;
use shadermap::*;

/// A map whose texel (level, i, j, channel) holds a hash of those four, in [0, 1) (24 bits,
/// rounded to half first if `rounded`): any wrong texel, level or channel shows.
fn hashed_cache(
    channels: usize,
    res: (u32, u32),
    tile: u32,
    wrap: (Wrap, Wrap),
    precision: TexelPrecision,
    rounded: bool,
) -> (TileCache, MapId) {
    let mut cache = TileCache::new(CacheConfig::default());
    let names: Vec<String> = (0..channels).map(|c| format!("c{c}")).collect();
    let desc = ShadermapDesc {
        name: "hashed".into(),
        channels: ChannelLayout::new(names).unwrap(),
        pyramid: Pyramid::new(res.0, res.1, tile, wrap.0, wrap.1).unwrap(),
        precision,
    };
    let map = cache
        .register(desc, move |g: &TileGrid, out: &mut [f32]| {
            for (k, texel) in out.chunks_exact_mut(g.channels).enumerate() {
                let (x, y) = (g.i(k as u32 % g.nx), g.j(k as u32 / g.nx));
                for (c, o) in texel.iter_mut().enumerate() {
                    let mut h = (g.level as u64) << 48 ^ (x as u64) << 32 ^ (y as u64) << 8;
                    h = (h ^ c as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
                    h ^= h >> 29;
                    *o = (h >> 40) as f32 / (1u64 << 24) as f32;
                    if rounded {
                        *o = half::f16::from_f32(*o).to_f32();
                    }
                }
            }
            Ok(())
        })
        .unwrap();
    (cache, map)
}

fn precision() -> impl Strategy<Value = TexelPrecision> {
    prop_oneof![Just(TexelPrecision::Float), Just(TexelPrecision::Half)]
}

fn wrap() -> impl Strategy<Value = Wrap> {
    prop_oneof![Just(Wrap::Clamp), Just(Wrap::Periodic)]
}

fn filter() -> impl Strategy<Value = Filter> {
    prop_oneof![
        4 => (1u32..=32, 0.0f32..4.0).prop_map(|(n, a)| Filter::Feline(FelineParams::new(n, a).unwrap())),
        2 => (1u32..=16, 0.0f32..=1.0).prop_map(|(n, b)| Filter::Feline(
            FelineParams::new(n, 2.0).unwrap().with_level_blend(b).unwrap())),
        2 => Just(Filter::Feline(FelineParams::default())),
        2 => Just(Filter::Trilinear),
        1 => Just(Filter::Point),
        1 => Just(Filter::Ewa(EwaParams::default())),
    ]
}

/// A footprint on a `res`-texel map: minor radius 0.3 to 40 texels, anisotropy 1 to 24, any
/// angle, centred anywhere including outside [0, 1] (wrap modes at work).
fn footprint() -> impl Strategy<Value = (f32, f32, f32, f32, f32)> {
    (
        -0.3f32..1.3,
        -0.3f32..1.3,
        0.3f32..40.0,
        1.0f32..24.0,
        0.0f32..std::f32::consts::PI,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn fast_path_equals_the_reference(
        channels in 1usize..=8,
        (lw, lh) in (3u32..9, 3u32..9),
        tile in prop_oneof![Just(8u32), Just(16u32)],
        wrap in (wrap(), wrap()),
        precision in precision(),
        filter in filter(),
        fps in prop::collection::vec(footprint(), 1..12),
    ) {
        let res = (1 << lw, 1 << lh);
        let (cache, map) = hashed_cache(channels, res, tile, wrap, precision, false);
        let (mut fast, mut reference) = (cache.sampler(), cache.sampler());
        for (u, v, minor, aniso, angle) in fps {
            let (c, s) = (angle.cos(), angle.sin());
            let (major, w0, h0) = (minor * aniso, res.0 as f32, res.1 as f32);
            let fp = Footprint::new(u, v, major * c / w0, major * s / h0, -minor * s / w0, minor * c / h0);
            let (mut a, mut b) = ([0.0f32; 8], [0.0f32; 8]);
            let age_a = fast.lookup_with_age(map, &filter, &fp, &mut a[..channels]);
            let age_b = reference.lookup_reference(map, &filter, &fp, &mut b[..channels]);
            prop_assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits), "{:?} {:?}", filter, fp);
            prop_assert_eq!(age_a.to_bits(), age_b.to_bits());
        }
        prop_assert!(fast.take_error().is_none() && reference.take_error().is_none());
        // The same tiles asked for in the same order: the same counters.
        let (sa, sb) = (fast.stats(map).unwrap(), reference.stats(map).unwrap());
        prop_assert_eq!(
            (sa.lookups, sa.probes, sa.micro_hits, sa.cache_hits + sa.misses + sa.waits),
            (sb.lookups, sb.probes, sb.micro_hits, sb.cache_hits + sb.misses + sb.waits)
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A half map is its producer's values rounded once to half: its lookups (fast path and
    /// reference) return, to the bit, what a float map of the rounded values returns, and its
    /// tiles take half the bytes.
    #[test]
    fn a_half_map_reads_its_values_rounded_once(
        channels in 1usize..=8,
        wrap in (wrap(), wrap()),
        filter in filter(),
        fps in prop::collection::vec(footprint(), 1..8),
    ) {
        let res = (64, 32);
        let (half, hmap) = hashed_cache(channels, res, 16, wrap, TexelPrecision::Half, false);
        let (float, fmap) = hashed_cache(channels, res, 16, wrap, TexelPrecision::Float, true);
        let (mut h, mut f) = (half.sampler(), float.sampler());
        for (u, v, minor, aniso, angle) in fps {
            let (c, s) = (angle.cos(), angle.sin());
            let (major, w0, h0) = (minor * aniso, res.0 as f32, res.1 as f32);
            let fp = Footprint::new(u, v, major * c / w0, major * s / h0, -minor * s / w0, minor * c / h0);
            let (mut a, mut b, mut r) = ([0.0f32; 8], [0.0f32; 8], [0.0f32; 8]);
            h.lookup(hmap, &filter, &fp, &mut a[..channels]);
            h.lookup_reference(hmap, &filter, &fp, &mut r[..channels]);
            f.lookup(fmap, &filter, &fp, &mut b[..channels]);
            prop_assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits), "{:?} {:?}", filter, fp);
            prop_assert_eq!(r.map(f32::to_bits), b.map(f32::to_bits));
        }
        drop((h, f));
        let (sh, sf) = (half.stats(), float.stats());
        prop_assert_eq!(sh.resident_tiles, sf.resident_tiles);
        prop_assert_eq!(2 * sh.current_bytes, sf.current_bytes);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A sampler reuses the last FELINE plan for a lookup with the same map, parameters and
    /// derivatives (the samples of one pixel on one triangle): the reuse must return what a
    /// fresh plan returns, to the bit, whatever came in between.
    #[test]
    fn reused_plans_equal_fresh_ones(
        wrap in (wrap(), wrap()),
        filters in prop::collection::vec(filter(), 1..4),
        fps in prop::collection::vec(footprint(), 1..6),
        centres in prop::collection::vec((-0.3f32..1.3, -0.3f32..1.3), 1..5),
    ) {
        let res = (64, 128);
        let (cache, map) = hashed_cache(4, res, 16, wrap, TexelPrecision::Float, false);
        let mut reusing = cache.sampler();
        let (w0, h0) = (res.0 as f32, res.1 as f32);
        for (k, (_, _, minor, aniso, angle)) in fps.into_iter().enumerate() {
            let filter = &filters[k % filters.len()];
            let (c, s) = (angle.cos(), angle.sin());
            let major = minor * aniso;
            let d = [major * c / w0, major * s / h0, -minor * s / w0, minor * c / h0];
            for &(u, v) in &centres {
                let fp = Footprint::new(u, v, d[0], d[1], d[2], d[3]);
                let (mut a, mut b) = ([0.0f32; 4], [0.0f32; 4]);
                let age_a = reusing.lookup_with_age(map, filter, &fp, &mut a);
                // A sampler of its own for every lookup plans every lookup afresh.
                let mut fresh = cache.sampler();
                let age_b = fresh.lookup_with_age(map, filter, &fp, &mut b);
                prop_assert_eq!(a.map(f32::to_bits), b.map(f32::to_bits), "{:?} {:?}", filter, fp);
                prop_assert_eq!(age_a.to_bits(), age_b.to_bits());
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A batch of lookups (`Sampler::lookup_batch_with_age`, a renderer's run of samples)
    /// returns what the same lookups one by one return, to the bit, with the same counters;
    /// the floats between one output and the next are left as they were.
    #[test]
    fn a_batch_equals_its_lookups_one_by_one(
        channels in 1usize..=8,
        extra in 0usize..3,
        wrap in (wrap(), wrap()),
        precision in precision(),
        filter in filter(),
        fps in prop::collection::vec(footprint(), 1..12),
        repeats in 1usize..4,
    ) {
        let res = (128, 64);
        let (cache, map) = hashed_cache(channels, res, 16, wrap, precision, false);
        let (w0, h0) = (res.0 as f32, res.1 as f32);
        // Each footprint `repeats` times at nearby centres: the samples of one pixel.
        let fps: Vec<Footprint> = fps
            .iter()
            .flat_map(|&(u, v, minor, aniso, angle)| {
                let (c, s, major) = (angle.cos(), angle.sin(), minor * aniso);
                (0..repeats).map(move |k| {
                    let du = k as f32 * 0.1 / w0;
                    Footprint::new(u + du, v, major * c / w0, major * s / h0, -minor * s / w0, minor * c / h0)
                })
            })
            .collect();
        let stride = channels + extra;
        let (mut batched, mut single) = (cache.sampler(), cache.sampler());
        let mut out = vec![f32::NAN; fps.len() * stride];
        let mut ages = vec![f32::NAN; fps.len()];
        batched.lookup_batch_with_age(map, &filter, &fps, &mut out, stride, &mut ages);
        for (k, fp) in fps.iter().enumerate() {
            let mut b = [0.0f32; 8];
            let age = single.lookup_with_age(map, &filter, fp, &mut b[..channels]);
            let a = &out[k * stride..(k + 1) * stride];
            prop_assert_eq!(
                a[..channels].iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
                b[..channels].iter().map(|x| x.to_bits()).collect::<Vec<_>>()
            );
            prop_assert!(a[channels..].iter().all(|x| x.is_nan()));
            prop_assert_eq!(ages[k].to_bits(), age.to_bits());
        }
        prop_assert!(batched.take_error().is_none() && single.take_error().is_none());
        let (sa, sb) = (batched.stats(map).unwrap(), single.stats(map).unwrap());
        prop_assert_eq!(
            (sa.lookups, sa.probes, sa.micro_hits, sa.cache_hits + sa.misses + sa.waits),
            (sb.lookups, sb.probes, sb.micro_hits, sb.cache_hits + sb.misses + sb.waits)
        );
    }
}

/// A batch whose buffers do not hold its lookups, or whose stride is narrower than the map's
/// channels, is refused with a typed error and writes nothing but zeros.
#[test]
fn a_batch_that_does_not_fit_its_buffers_is_refused() {
    let (cache, map) = hashed_cache(
        3,
        (64, 64),
        16,
        (Wrap::Periodic, Wrap::Periodic),
        TexelPrecision::Float,
        false,
    );
    let mut s = cache.sampler();
    let fps = [Footprint::new(0.5, 0.5, 0.01, 0.0, 0.0, 0.01); 2];
    let filter = Filter::default();
    let (mut out, mut ages) = (vec![1.0f32; 5], vec![1.0f32; 2]);
    s.lookup_batch_with_age(map, &filter, &fps, &mut out, 3, &mut ages);
    assert!(matches!(
        s.take_error(),
        Some(Error::BatchLayout { footprints: 2, .. })
    ));
    assert!(out.iter().chain(&ages).all(|&x| x == 0.0));
    let mut out = vec![1.0f32; 4];
    s.lookup_batch_with_age(map, &filter, &fps, &mut out, 2, &mut ages);
    assert!(matches!(
        s.take_error(),
        Some(Error::ChannelMismatch {
            expected: 3,
            got: 2,
            ..
        })
    ));
    assert!(out.iter().all(|&x| x == 0.0));
    // A stride whose product with the footprints overflows is refused too, and reported.
    s.lookup_batch_with_age(map, &filter, &fps, &mut out, usize::MAX, &mut ages);
    let e = s.take_error().expect("refused");
    assert!(matches!(e, Error::BatchLayout { .. }) && e.to_string().contains("lookups"));
    assert_eq!(s.stats(map).unwrap().lookups, 0);
}

/// A lookup that fails ends its batch: the lookups before it are written as one by one, the
/// lookups after it write zeros in their channels and ages (not whatever the buffers held),
/// and the floats past each output's channels are left as they were.
#[test]
fn a_failed_lookup_ends_its_batch_with_zeros() {
    let mut cache = TileCache::new(CacheConfig::default());
    let desc = ShadermapDesc {
        name: "half fails".into(),
        channels: ChannelLayout::new(["a", "b"]).unwrap(),
        pyramid: Pyramid::new(64, 64, 16, Wrap::Clamp, Wrap::Clamp).unwrap(),
        precision: TexelPrecision::Float,
    };
    // Tiles on the left half of level 0 produce 0.25; every other tile fails.
    let map = cache
        .register(desc, |g: &TileGrid, out: &mut [f32]| {
            if g.level == 0 && g.x0 < 32 {
                out.fill(0.25);
                Ok(())
            } else {
                Err("no such tile".into())
            }
        })
        .unwrap();
    let good = Footprint::new(0.25, 0.5, 1.0 / 64.0, 0.0, 0.0, 1.0 / 64.0);
    let bad = Footprint::new(0.75, 0.5, 1.0 / 64.0, 0.0, 0.0, 1.0 / 64.0);
    let (stride, filter) = (3, Filter::Feline(FelineParams::new(1, 2.0).unwrap()));
    let fps = [good, bad, good, good];
    let mut out = vec![f32::NAN; fps.len() * stride];
    let mut ages = vec![f32::NAN; fps.len()];
    let mut s = cache.sampler();
    s.lookup_batch_with_age(map, &filter, &fps, &mut out, stride, &mut ages);
    assert!(matches!(s.take_error(), Some(Error::ProducerFailed { .. })));
    assert_eq!(&out[..2], &[0.25, 0.25]);
    assert_eq!(ages[0], 0.0);
    assert!(out[2].is_nan() && out[5].is_nan());
    assert!(out[6..].iter().chain(&ages[2..]).all(|&x| x == 0.0));
    assert_eq!(s.stats(map).unwrap().lookups, 4);
}
