//! Stratified, jittered sample positions inside pixels, from a deterministic hash.
//!
//! Owns [`sample_position`] (and [`pixel_sample_positions`], all of a pixel's at once),
//! [`stratum_count`] and the hash [`jitter`]. With `spp = s²` samples
//! per pixel, sample `k` of pixel (x, y) lies in stratum `(k mod s, k div s)`:
//! `film = (x + (k mod s + jx)/s, y + (k div s + jy)/s)`, where `(jx, jy) ∈ [0, 1)²` comes from a
//! 64-bit mix (SplitMix64 finalizer) of (frame seed, x, y, k) — or is (½, ½) without jitter.
//!
//! Invariant: positions depend only on (x, y, k, spp, seed, jitter), never on tile order or
//! thread, so every pass that needs a sample's position recomputes the same value.

use glam::Vec2;

/// SplitMix64 finalizer: a bijective 64-bit mix.
#[inline]
fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Jitter in [0, 1)² for sample `k` of pixel (x, y) in the frame with `seed`.
#[inline]
pub fn jitter(x: u32, y: u32, k: u32, seed: u64) -> Vec2 {
    PixelHash::new(x, y, seed).jitter(k)
}

/// The part of the jitter hash shared by the samples of one pixel (x, y) of a frame.
#[derive(Debug, Clone, Copy)]
struct PixelHash(u64);

impl PixelHash {
    #[inline]
    fn new(x: u32, y: u32, seed: u64) -> Self {
        let h = mix64(seed.wrapping_add(0x9e37_79b9_7f4a_7c15));
        Self(mix64(mix64(h ^ u64::from(x)) ^ (u64::from(y) << 20)))
    }

    /// [`jitter`] of sample `k` of the pixel.
    #[inline]
    fn jitter(self, k: u32) -> Vec2 {
        let h = mix64(self.0 ^ (u64::from(k) << 40));
        let scale = 1.0 / (1u32 << 24) as f32;
        Vec2::new(
            (h >> 40) as f32 * scale,
            ((h >> 16) & 0x00ff_ffff) as f32 * scale,
        )
    }
}

/// `s = √spp` if `spp` is a perfect square in 1..=256, else `None`.
pub fn stratum_count(spp: u32) -> Option<u32> {
    if spp == 0 || spp > 256 {
        return None;
    }
    let s = (spp as f64).sqrt().round() as u32;
    (s * s == spp).then_some(s)
}

/// Film (raster) position of sample `k` of pixel (x, y); `s = √spp` strata per axis.
#[inline]
pub fn sample_position(x: u32, y: u32, k: u32, s: u32, seed: u64, jittered: bool) -> Vec2 {
    let hash = jittered.then(|| PixelHash::new(x, y, seed));
    position_in_stratum(x, y, k, s, hash)
}

/// The film positions of samples `0..s²` of pixel (x, y), in order: [`sample_position`] of
/// each, the pixel's part of the hash made once.
#[inline]
pub(crate) fn pixel_sample_positions(
    x: u32,
    y: u32,
    s: u32,
    seed: u64,
    jittered: bool,
) -> impl Iterator<Item = Vec2> {
    let hash = jittered.then(|| PixelHash::new(x, y, seed));
    let s = s.max(1);
    (0..s * s).map(move |k| position_in_stratum(x, y, k, s, hash))
}

/// Sample `k` of pixel (x, y) in stratum `(k mod s, k div s)`, jittered by the pixel's `hash`
/// (none: the stratum's centre).
#[inline]
fn position_in_stratum(x: u32, y: u32, k: u32, s: u32, hash: Option<PixelHash>) -> Vec2 {
    let s = s.max(1);
    let j = hash.map_or(Vec2::splat(0.5), |h| h.jitter(k));
    let inv = 1.0 / s as f32;
    Vec2::new(
        x as f32 + ((k % s) as f32 + j.x) * inv,
        y as f32 + ((k / s) as f32 + j.y) * inv,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strata_cover_each_cell_once() {
        for spp in [1, 4, 16, 64] {
            let s = stratum_count(spp).unwrap();
            let mut seen = vec![false; spp as usize];
            for k in 0..spp {
                let p = sample_position(3, 5, k, s, 7, true);
                assert!(p.x >= 3.0 && p.x < 4.0 && p.y >= 5.0 && p.y < 6.0);
                let cell = ((p.y - 5.0) * s as f32) as u32 * s + ((p.x - 3.0) * s as f32) as u32;
                assert!(!seen[cell as usize]);
                seen[cell as usize] = true;
            }
        }
        assert_eq!(stratum_count(3), None);
        assert_eq!(stratum_count(0), None);
        assert_eq!(stratum_count(1024), None);
    }

    #[test]
    fn a_pixels_positions_are_its_samples_positions() {
        for (spp, jittered) in [(1, true), (4, true), (16, false), (64, true)] {
            let s = stratum_count(spp).unwrap();
            let all: Vec<Vec2> = pixel_sample_positions(7, 2, s, 5, jittered).collect();
            assert_eq!(all.len(), spp as usize);
            for (k, p) in (0..spp).zip(&all) {
                assert_eq!(*p, sample_position(7, 2, k, s, 5, jittered));
            }
        }
    }

    #[test]
    fn jitter_is_deterministic_and_roughly_uniform() {
        assert_eq!(jitter(1, 2, 3, 4), jitter(1, 2, 3, 4));
        assert_ne!(jitter(1, 2, 3, 4), jitter(1, 2, 3, 5));
        let mut mean = Vec2::ZERO;
        let n = 4096;
        for i in 0..n {
            let j = jitter(i % 64, i / 64, 0, 1);
            assert!(j.x >= 0.0 && j.x < 1.0 && j.y >= 0.0 && j.y < 1.0);
            mean += j;
        }
        mean /= n as f32;
        assert!((mean - Vec2::splat(0.5)).length() < 0.02, "{mean}");
    }
}
