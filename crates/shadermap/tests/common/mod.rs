//! Shared fixtures for the shadermap integration tests: an analytic band-limited pattern produced
//! per level, its brute-force supersampled ground truth, and small helpers.
#![allow(dead_code)]

use shadermap::*;
use std::f64::consts::PI;

/// A deterministic generator for test data (xorshift64*).
pub struct Rng(pub u64);

impl Rng {
    pub fn next_f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.next_f64()
    }
}

/// A sum of sinusoids with integer frequencies (seamless under periodic wrap). Each level stores
/// it prefiltered by a Gaussian of `SIGMA` texels of that level (frequency clamping, paper §3.6).
#[derive(Clone)]
pub struct Waves {
    pub waves: Vec<([f64; 2], f64, f64)>, // (cycles per unit uv, amplitude, phase)
}

/// Prefilter width of each level, in that level's texels.
pub const SIGMA: f64 = 0.5;

impl Waves {
    pub fn new(seed: u64, count: usize, res: f64) -> Self {
        let mut rng = Rng(seed);
        let waves = (0..count)
            .map(|_| {
                // Periods between 2.5 and 16 level-0 texels, any direction: a footprint of a few
                // texels averages them away, so point sampling aliases.
                let period = rng.range(2.5, 8.0);
                let angle = rng.range(0.0, PI);
                let f = res / period;
                let k = [(f * angle.cos()).round(), (f * angle.sin()).round()];
                (k, 1.0 / count as f64, rng.range(0.0, 2.0 * PI))
            })
            .collect();
        Waves { waves }
    }

    /// The stored value of a texel centre of a level with `texels` texels a side.
    pub fn at_level(&self, u: f64, v: f64, texels: f64) -> f64 {
        self.waves
            .iter()
            .map(|&(k, a, phi)| {
                let f = k[0].hypot(k[1]) / texels; // cycles per texel of this level
                let atten = (-2.0 * PI * PI * SIGMA * SIGMA * f * f).exp();
                a * atten * (2.0 * PI * (k[0] * u + k[1] * v) + phi).sin()
            })
            .sum()
    }

    /// The continuous pattern.
    pub fn exact(&self, u: f64, v: f64) -> f64 {
        self.waves
            .iter()
            .map(|&(k, a, phi)| a * (2.0 * PI * (k[0] * u + k[1] * v) + phi).sin())
            .sum()
    }

    /// Ground truth for a footprint: the continuous pattern averaged over the unit pixel disk with
    /// the Gaussian weight exp(−α|s|²), brute-force supersampled.
    pub fn ground_truth(&self, fp: &Footprint, alpha: f64) -> f64 {
        let n = 40;
        let (mut sum, mut wsum) = (0.0, 0.0);
        for j in 0..n {
            for i in 0..n {
                let sx = 2.0 * (i as f64 + 0.5) / n as f64 - 1.0;
                let sy = 2.0 * (j as f64 + 0.5) / n as f64 - 1.0;
                let r2 = sx * sx + sy * sy;
                if r2 > 1.0 {
                    continue;
                }
                let w = (-alpha * r2).exp();
                let u = fp.u as f64 + fp.dudx as f64 * sx + fp.dudy as f64 * sy;
                let v = fp.v as f64 + fp.dvdx as f64 * sx + fp.dvdy as f64 * sy;
                sum += w * self.exact(u, v);
                wsum += w;
            }
        }
        sum / wsum
    }
}

/// A cache holding one map of the pattern at `res`² texels, tile size `tile`.
pub fn waves_cache(
    waves: &Waves,
    res: u32,
    tile: u32,
    budget: Option<usize>,
) -> (TileCache, MapId) {
    let mut cache = TileCache::new(CacheConfig {
        budget_bytes: budget,
    });
    let pyramid = Pyramid::new(res, res, tile, Wrap::Periodic, Wrap::Periodic).unwrap();
    let desc = ShadermapDesc {
        name: "waves".into(),
        channels: ChannelLayout::new(["value"]).unwrap(),
        pyramid,
        precision: TexelPrecision::Float,
    };
    let w = waves.clone();
    let map = cache
        .register(desc, move |g: &TileGrid, out: &mut [f32]| {
            let texels = 1.0 / g.du as f64;
            for (o, (u, v)) in out.iter_mut().zip(g.centres()) {
                *o = w.at_level(u as f64, v as f64, texels) as f32;
            }
            Ok(())
        })
        .unwrap();
    (cache, map)
}

/// A footprint of anisotropy `aniso` with minor radius `minor` level-0 texels, rotated by `angle`,
/// on a `res`² map: J = R(angle)·diag(M, m) in texels.
pub fn footprint(u: f32, v: f32, minor: f64, aniso: f64, angle: f64, res: f64) -> Footprint {
    let major = minor * aniso;
    let (c, s) = (angle.cos(), angle.sin());
    Footprint::new(
        u,
        v,
        (major * c / res) as f32,
        (major * s / res) as f32,
        (-minor * s / res) as f32,
        (minor * c / res) as f32,
    )
}
