//! Lattice noise: Perlin's *Improved Noise* (2002), its periodic variant, vector/colour noise and
//! cellular (per-cell constant) noise.
//!
//! Semantics follow `shared/reference/shading-stdlib.md`:
//! - signed noise `snoise*` is Perlin's improved noise with the classic 256-entry permutation
//!   table, fade `6t⁵−15t⁴+10t³`, the 12 cube-edge gradients padded to 16, and hash order
//!   `p[p[p[X]+Y]+Z]`. It is exactly 0 at integer lattice points, lies in roughly [−1, 1] and has
//!   period 256 on every axis. Lattice cells use `floor`, so negative coordinates are continuous.
//! - `noise*` is RSL `noise`: `0.5·(1 + snoise)`.
//! - `pnoise*` wraps lattice indices with an integer period per axis (periods below 1 mean 1).
//! - `cellnoise*` is uniform in [0, 1) and constant on each integer cell (an integer hash of
//!   `floor(p)`), independent of the Perlin table.
//!
//! Invariants: every function is pure, allocation-free and total (NaN in gives NaN or a defined
//! value out, never a panic). The core evaluates in f64 so that the reference value
//! `snoise(3.14, 42, 7) = 0.13691995878400012` is reproduced exactly; the public API is f32.

use glam::Vec3;

/// Ken Perlin's permutation table (the 256 entries of the reference implementation).
pub(crate) const PERMUTATION: [u8; 256] = [
    151, 160, 137, 91, 90, 15, 131, 13, 201, 95, 96, 53, 194, 233, 7, 225, 140, 36, 103, 30, 69,
    142, 8, 99, 37, 240, 21, 10, 23, 190, 6, 148, 247, 120, 234, 75, 0, 26, 197, 62, 94, 252, 219,
    203, 117, 35, 11, 32, 57, 177, 33, 88, 237, 149, 56, 87, 174, 20, 125, 136, 171, 168, 68, 175,
    74, 165, 71, 134, 139, 48, 27, 166, 77, 146, 158, 231, 83, 111, 229, 122, 60, 211, 133, 230,
    220, 105, 92, 41, 55, 46, 245, 40, 244, 102, 143, 54, 65, 25, 63, 161, 1, 216, 80, 73, 209, 76,
    132, 187, 208, 89, 18, 169, 200, 196, 135, 130, 116, 188, 159, 86, 164, 100, 109, 198, 173,
    186, 3, 64, 52, 217, 226, 250, 124, 123, 5, 202, 38, 147, 118, 126, 255, 82, 85, 212, 207, 206,
    59, 227, 47, 16, 58, 17, 182, 189, 28, 42, 223, 183, 170, 213, 119, 248, 152, 2, 44, 154, 163,
    70, 221, 153, 101, 155, 167, 43, 172, 9, 129, 22, 39, 253, 19, 98, 108, 110, 79, 113, 224, 232,
    178, 185, 112, 104, 218, 246, 97, 228, 251, 34, 242, 193, 238, 210, 144, 12, 191, 179, 162,
    241, 81, 51, 145, 235, 249, 14, 239, 107, 49, 192, 214, 31, 181, 199, 106, 157, 184, 84, 204,
    176, 115, 121, 50, 45, 127, 4, 150, 254, 138, 236, 205, 93, 222, 114, 67, 29, 24, 72, 243, 141,
    128, 195, 78, 66, 215, 61, 156, 180,
];

/// Offsets at which the extra channels of vector/colour noise are evaluated. They are far from
/// each other and from lattice-aligned values so the channels are decorrelated.
pub const VNOISE_OFFSETS: [Vec3; 3] = [
    Vec3::new(0.0, 0.0, 0.0),
    Vec3::new(31.416, 17.231, 5.713),
    Vec3::new(-23.917, 47.113, -13.377),
];

/// The doubled table lookup `p[i]` of the reference code (indices are masked, so any `i` works).
#[inline]
fn perm(i: i64) -> i64 {
    i64::from(PERMUTATION[(i & 255) as usize])
}

/// Hash of an integer lattice point, `p[p[p[X]+Y]+Z]` as in the reference.
#[inline]
fn hash3(x: i64, y: i64, z: i64) -> i64 {
    // Wrapping adds keep the low 8 bits the table reads, and cannot overflow for huge inputs.
    perm(perm(perm(x).wrapping_add(y)).wrapping_add(z))
}

#[inline]
fn fade(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

#[inline]
fn lerp(t: f64, a: f64, b: f64) -> f64 {
    a + t * (b - a)
}

/// Dot product with one of the 12 cube-edge gradients (padded to 16), Perlin's bit trick:
/// `u` is x for h < 8, else y; `v` is y for h < 4, x for h = 12 or 14, else z; bits 0 and 1
/// negate them. Chosen by table and sign bit rather than by branches (the hash is random, so
/// branches here are mispredicted about a third of the time); the same bits as the branches.
#[inline]
fn grad(hash: i64, x: f64, y: f64, z: f64) -> f64 {
    /// Where `v` comes from in [x, y, z], by h.
    const V: [usize; 16] = [1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 2, 2, 0, 2, 0, 2];
    let h = (hash & 15) as usize;
    let xyz = [x, y, z];
    // Negation is a flip of the sign bit, so this is `-a` exactly when `bit` is 1.
    let negate_if = |a: f64, bit: usize| f64::from_bits(a.to_bits() ^ ((bit as u64) << 63));
    negate_if(xyz[h >> 3], h & 1) + negate_if(xyz[V[h]], (h >> 1) & 1)
}

/// Integer cell of a coordinate and the offset inside it. Saturates for huge values.
///
/// Exactly `(⌊x⌋, x − ⌊x⌋)`; below 2^52 by truncation and one compare, because without SSE4.1
/// (the x86-64 baseline) `f64::floor` is a libm call, ~7% of a noise-heavy static phase.
#[inline]
fn cell(x: f64) -> (i64, f64) {
    const EXACT: f64 = 4_503_599_627_370_496.0; // 2^52: every f64 beyond is an integer
    if x.abs() < EXACT {
        let t = x as i64;
        let i = if (t as f64) > x { t - 1 } else { t };
        // `+ 0.0` turns the offset of −0 into +0, as `x − ⌊x⌋` gives.
        (i, (x - i as f64) + 0.0)
    } else {
        let f = x.floor();
        (f as i64, x - f)
    }
}

/// Wraps a lattice index by `period` (`None`: the table's own period of 256).
#[inline]
fn wrap(i: i64, period: Option<i64>) -> i64 {
    match period {
        Some(per) => i.rem_euclid(per),
        None => i,
    }
}

/// Improved noise with optional per-axis integer periods; the one implementation behind every
/// signed noise variant.
fn improved_noise(x: f64, y: f64, z: f64, period: [Option<i64>; 3]) -> f64 {
    let (xi, xf) = cell(x);
    let (yi, yf) = cell(y);
    let (zi, zf) = cell(z);
    let (x0, x1) = (wrap(xi, period[0]), wrap(xi.wrapping_add(1), period[0]));
    let (y0, y1) = (wrap(yi, period[1]), wrap(yi.wrapping_add(1), period[1]));
    let (z0, z1) = (wrap(zi, period[2]), wrap(zi.wrapping_add(1), period[2]));
    let (u, v, w) = (fade(xf), fade(yf), fade(zf));

    lerp(
        w,
        lerp(
            v,
            lerp(
                u,
                grad(hash3(x0, y0, z0), xf, yf, zf),
                grad(hash3(x1, y0, z0), xf - 1.0, yf, zf),
            ),
            lerp(
                u,
                grad(hash3(x0, y1, z0), xf, yf - 1.0, zf),
                grad(hash3(x1, y1, z0), xf - 1.0, yf - 1.0, zf),
            ),
        ),
        lerp(
            v,
            lerp(
                u,
                grad(hash3(x0, y0, z1), xf, yf, zf - 1.0),
                grad(hash3(x1, y0, z1), xf - 1.0, yf, zf - 1.0),
            ),
            lerp(
                u,
                grad(hash3(x0, y1, z1), xf, yf - 1.0, zf - 1.0),
                grad(hash3(x1, y1, z1), xf - 1.0, yf - 1.0, zf - 1.0),
            ),
        ),
    )
}

/// A hash of `key` and `seed` in [0, 1) (`random()`): the same inputs give the same value on
/// every run, machine and thread.
pub fn hash_unit(key: &[u32], seed: u32) -> f32 {
    let mut h: u64 = 0x9e37_79b9_7f4a_7c15 ^ u64::from(seed);
    for &k in key {
        h = (h ^ u64::from(k)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        h ^= h >> 31;
    }
    h = h.wrapping_mul(0x94d0_49bb_1331_11eb);
    h ^= h >> 29;
    (h >> 40) as f32 / (1u64 << 24) as f32
}

/// Signed improved noise in f64, the reference path (Perlin's Java `noise(x, y, z)`).
#[inline]
pub fn snoise3_f64(x: f64, y: f64, z: f64) -> f64 {
    improved_noise(x, y, z, [None; 3])
}

/// Signed 3-D noise, roughly in [−1, 1], 0 at lattice points.
#[inline]
pub fn snoise3(p: Vec3) -> f32 {
    snoise3_f64(f64::from(p.x), f64::from(p.y), f64::from(p.z)) as f32
}

/// Signed 2-D noise: `snoise3(x, y, 0)`.
#[inline]
pub fn snoise2(x: f32, y: f32) -> f32 {
    snoise3(Vec3::new(x, y, 0.0))
}

/// Signed 1-D noise: `snoise3(x, 0, 0)`.
#[inline]
pub fn snoise1(x: f32) -> f32 {
    snoise3(Vec3::new(x, 0.0, 0.0))
}

/// RSL `noise(point)`: `0.5·(1 + snoise3(p))`, roughly in [0, 1].
#[inline]
pub fn noise3(p: Vec3) -> f32 {
    0.5 * (1.0 + snoise3(p))
}

/// RSL `noise(float, float)`.
#[inline]
pub fn noise2(x: f32, y: f32) -> f32 {
    0.5 * (1.0 + snoise2(x, y))
}

/// RSL `noise(float)`.
#[inline]
pub fn noise1(x: f32) -> f32 {
    0.5 * (1.0 + snoise1(x))
}

/// Signed vector noise: channel `i` is `snoise3(p + VNOISE_OFFSETS[i])`.
#[inline]
pub fn vsnoise3(p: Vec3) -> Vec3 {
    Vec3::new(
        snoise3(p + VNOISE_OFFSETS[0]),
        snoise3(p + VNOISE_OFFSETS[1]),
        snoise3(p + VNOISE_OFFSETS[2]),
    )
}

/// RSL vector/colour `noise(point)`: `0.5·(1 + vsnoise3(p))` per channel.
#[inline]
pub fn vnoise3(p: Vec3) -> Vec3 {
    (Vec3::ONE + vsnoise3(p)) * 0.5
}

/// Converts a float period to the integer lattice period used by `pnoise` (at least 1).
#[inline]
fn lattice_period(period: f32) -> i64 {
    let r = period.round();
    if r >= 1.0 {
        r.min(1.0e9) as i64
    } else {
        1
    }
}

/// Signed periodic noise: lattice indices wrap with the (rounded, at least 1) period per axis, so
/// `psnoise3(p + period, period) == psnoise3(p, period)` for integer periods.
#[inline]
pub fn psnoise3(p: Vec3, period: Vec3) -> f32 {
    improved_noise(
        f64::from(p.x),
        f64::from(p.y),
        f64::from(p.z),
        [
            Some(lattice_period(period.x)),
            Some(lattice_period(period.y)),
            Some(lattice_period(period.z)),
        ],
    ) as f32
}

/// RSL `pnoise(point, point)`: `0.5·(1 + psnoise3)`.
#[inline]
pub fn pnoise3(p: Vec3, period: Vec3) -> f32 {
    0.5 * (1.0 + psnoise3(p, period))
}

/// RSL `pnoise(float, float, float, float)` (2-D, periods per axis).
#[inline]
pub fn pnoise2(x: f32, y: f32, px: f32, py: f32) -> f32 {
    pnoise3(Vec3::new(x, y, 0.0), Vec3::new(px, py, 1.0))
}

/// RSL `pnoise(float, float)` (1-D).
#[inline]
pub fn pnoise1(x: f32, period: f32) -> f32 {
    pnoise3(Vec3::new(x, 0.0, 0.0), Vec3::new(period, 1.0, 1.0))
}

/// A 64-bit integer finaliser (SplitMix64's mixer): every input bit affects every output bit.
#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Hash of an integer cell with a per-dimension seed, mapped to [0, 1) with 24 bits.
#[inline]
fn cell_value(coords: [i64; 3], seed: u64) -> f32 {
    let mut h = mix64(seed);
    for c in coords {
        h = mix64(h ^ (c as u64));
    }
    // 24 high bits: exactly representable in f32, so the result is < 1.
    (h >> 40) as f32 * (1.0 / 16_777_216.0)
}

/// Integer cell index of an f32 coordinate (saturating for huge values; NaN maps to cell 0).
#[inline]
fn cell_index(x: f32) -> i64 {
    x.floor() as i64
}

/// RSL `cellnoise(point)`: uniform in [0, 1), constant on each integer cell.
#[inline]
pub fn cellnoise3(p: Vec3) -> f32 {
    cell_value([cell_index(p.x), cell_index(p.y), cell_index(p.z)], 3)
}

/// RSL `cellnoise(float, float)`.
#[inline]
pub fn cellnoise2(x: f32, y: f32) -> f32 {
    cell_value([cell_index(x), cell_index(y), 0], 2)
}

/// RSL `cellnoise(float)`.
#[inline]
pub fn cellnoise1(x: f32) -> f32 {
    cell_value([cell_index(x), 0, 0], 1)
}

/// Vector/colour `cellnoise(point)`: three independent per-cell values.
#[inline]
pub fn vcellnoise3(p: Vec3) -> Vec3 {
    let c = [cell_index(p.x), cell_index(p.y), cell_index(p.z)];
    Vec3::new(cell_value(c, 11), cell_value(c, 12), cell_value(c, 13))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn permutation_is_a_permutation() {
        let mut seen = [false; 256];
        for &v in &PERMUTATION {
            assert!(!seen[v as usize], "duplicate {v}");
            seen[v as usize] = true;
        }
        assert_eq!(&PERMUTATION[..6], &[151, 160, 137, 91, 90, 15]);
    }

    #[test]
    fn gradients_are_perlins_branches_to_the_bit() {
        // Perlin's reference form, with the branches.
        let perlin = |h: i64, x: f64, y: f64, z: f64| {
            let h = h & 15;
            let u = if h < 8 { x } else { y };
            let v = if h < 4 {
                y
            } else if h == 12 || h == 14 {
                x
            } else {
                z
            };
            (if h & 1 == 0 { u } else { -u }) + (if h & 2 == 0 { v } else { -v })
        };
        let values = [0.0, -0.0, 0.25, -0.75, 1.0, -1.0, 0.3, f64::NAN];
        for h in -20..300 {
            for &x in &values {
                for &y in &values {
                    for &z in &values {
                        let (ours, theirs) = (grad(h, x, y, z), perlin(h, x, y, z));
                        // A NaN's sign and payload after arithmetic are not specified (the
                        // optimizer may differ), so NaN must meet NaN; every other result,
                        // ±0 included, the same bits.
                        if theirs.is_nan() {
                            assert!(ours.is_nan(), "h {h} ({x}, {y}, {z}): {ours}");
                        } else {
                            assert_eq!(ours.to_bits(), theirs.to_bits(), "h {h} ({x}, {y}, {z})");
                        }
                    }
                }
            }
        }
    }

    #[test]
    #[allow(clippy::approx_constant)] // 3.14 is the reference input, not π.
    fn reference_value() {
        assert_eq!(snoise3_f64(3.14, 42.0, 7.0), 0.136_919_958_784_000_12);
        let f = snoise3(Vec3::new(3.14, 42.0, 7.0));
        assert!((f - 0.136_919_96).abs() < 1e-5, "{f}");
        assert!((noise3(Vec3::new(3.14, 42.0, 7.0)) - 0.568_46).abs() < 1e-5);
    }

    #[test]
    fn zero_on_lattice_and_periodic_256() {
        for (x, y, z) in [(0.0, 0.0, 0.0), (-3.0, 7.0, 12.0), (100.0, -55.0, 1.0)] {
            assert_eq!(snoise3_f64(x, y, z), 0.0);
        }
        let p = Vec3::new(1.3, -2.7, 0.45);
        assert!((snoise3(p) - snoise3(p + Vec3::new(256.0, 0.0, 0.0))).abs() < 1e-4);
        assert!((snoise3(p) - snoise3(p + Vec3::new(0.0, 256.0, 256.0))).abs() < 1e-4);
    }

    #[test]
    fn pnoise_wraps_with_its_period() {
        let p = Vec3::new(0.3, 1.7, -2.2);
        let per = Vec3::new(3.0, 5.0, 4.0);
        let a = psnoise3(p, per);
        let b = psnoise3(p + per, per);
        assert!((a - b).abs() < 1e-5, "{a} {b}");
        assert!((pnoise1(0.4, 2.0) - pnoise1(2.4, 2.0)).abs() < 1e-5);
        // Degenerate periods fall back to 1 instead of dividing by zero.
        assert!(psnoise3(p, Vec3::ZERO).is_finite());
    }

    #[test]
    fn vector_channels_differ() {
        let v = vsnoise3(Vec3::new(0.37, 0.91, 0.12));
        assert!(v.x != v.y && v.y != v.z);
    }

    #[test]
    fn cell_is_floor_at_the_edges() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            -0.5,
            0.5,
            -1e-300,
            4.5e15,
            -4.5e15,
            4_503_599_627_370_495.5,
            -4_503_599_627_370_495.5,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ] {
            let f = x.floor();
            let (i, r) = cell(x);
            assert_eq!(i, f as i64, "{x}");
            assert!(r == x - f || (r.is_nan() && (x - f).is_nan()), "{x}");
        }
    }

    proptest! {
        #[test]
        fn cell_is_floor(x in proptest::num::f64::ANY) {
            let f = x.floor();
            let (i, r) = cell(x);
            prop_assert_eq!(i, f as i64);
            prop_assert!(r.to_bits() == (x - f).to_bits() || (r.is_nan() && (x - f).is_nan()));
        }

        #[test]
        fn noise_is_bounded(x in -1000.0f32..1000.0, y in -1000.0f32..1000.0, z in -1000.0f32..1000.0) {
            let n = snoise3(Vec3::new(x, y, z));
            prop_assert!((-1.05..=1.05).contains(&n), "{}", n);
            let n = noise3(Vec3::new(x, y, z));
            prop_assert!((-0.025..=1.025).contains(&n));
        }

        #[test]
        fn noise_is_continuous(x in -50.0f32..50.0, y in -50.0f32..50.0, z in -50.0f32..50.0) {
            // The gradient of improved noise is bounded (well under 8), so a step of 1e-3 moves
            // the value by less than 1e-2, also across cell boundaries.
            let p = Vec3::new(x, y, z);
            let d = Vec3::splat(1e-3);
            prop_assert!((snoise3(p) - snoise3(p + d)).abs() < 1e-2);
        }

        #[test]
        fn cellnoise_constant_in_cell(x in -100.0f32..100.0, y in -100.0f32..100.0, z in -100.0f32..100.0,
                                      fx in 0.0f32..0.999, fy in 0.0f32..0.999, fz in 0.0f32..0.999) {
            let c = Vec3::new(x.floor(), y.floor(), z.floor());
            let a = cellnoise3(c);
            prop_assert_eq!(a, cellnoise3(c + Vec3::new(fx, fy, fz)));
            prop_assert!((0.0..1.0).contains(&a));
            prop_assert_eq!(cellnoise1(c.x), cellnoise1(c.x + fx));
            prop_assert_eq!(cellnoise2(c.x, c.y), cellnoise2(c.x + fx, c.y + fy));
        }
    }

    #[test]
    fn cellnoise_is_roughly_uniform() {
        let mut buckets = [0u32; 10];
        for i in 0..10_000 {
            let v = cellnoise1(i as f32);
            buckets[(v * 10.0) as usize] += 1;
        }
        for b in buckets {
            assert!((850..1150).contains(&b), "{buckets:?}");
        }
        // Neighbouring cells are not correlated with each other.
        assert!(cellnoise3(Vec3::ZERO) != cellnoise3(Vec3::X));
    }

    #[test]
    fn nan_input_does_not_panic() {
        let _ = snoise3(Vec3::splat(f32::NAN));
        let _ = cellnoise3(Vec3::splat(f32::NAN));
        let _ = psnoise3(Vec3::splat(f32::INFINITY), Vec3::splat(f32::NAN));
    }

    #[test]
    fn huge_coordinates_neither_overflow_nor_panic() {
        for v in [1e19f32, -1e19, f32::MAX, -f32::MAX, 9.2e18] {
            let n = snoise3(Vec3::new(v, v, -v));
            assert!(n.is_finite() && n.abs() <= 1.5, "{v}: {n}");
        }
    }
}
