//! `bowling_ball`: swirled urethane — turbulence on the reference-pose (shader-space) position,
//! modulated by a colour spline (paper §4 "Bowling", DESIGN.md §8), factored with **one** channel
//! across the boundary.
//!
//! Static phase, with `fw = filterwidthp(P)`:
//! `index = clamp(0.5 + gain·(turbulence(freq·P, freq·fw, octaves, 2, ½) − 0.35) + swirl, 0, 1)`
//! where `swirl = 0.25·filteredsnoise(0.7·freq·P, 0.7·freq·fw)` adds large marbled bands. The
//! frequency-clamped turbulence (stdlib) band-limits every octave to the texel spacing; `octaves`
//! is the **complexity** knob. Because P is the reference pose in shader space, the pattern rides
//! on the rolling ball.
//!
//! Dynamic phase: `Cs = spline(index; knots…)` (Catmull-Rom, RSL `spline`), then glossy plastic:
//! `Ci = Cs·(Ka·ambient() + Kd·diffuse(Nf)) + Ks·specular(Nf, V, roughness)
//!      + Kr·specular(Nf, V, 4·roughness)` (a sharp and a broad lobe, like a polished coat).
//! The spline lookup is in the dynamic phase, so the shadermap filters the *index* (the paper's
//! single channel), not colour.

use super::domain::clamp_domain;
use glam::Vec3;
use render::shading::{DynamicInputs, DynamicPhase, StaticInputs, StaticPhase};
use shadermap::TexelPrecision;
use sl::interp::Value;
use sl::stdlib::{
    ambient, diffuse_specular, faceforward, filteredsnoise, specular, spline_vec3, turbulence,
    OctaveSchedule,
};

/// Static phase: the spline index.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BowlingBallStatic {
    /// Base frequency of the turbulence (per shader unit).
    pub freq: f32,
    /// Contrast of the turbulence around its mean.
    pub gain: f32,
    /// Turbulence octaves (fractional allowed; frequency-clamped).
    pub octaves: f32,
}

impl Default for BowlingBallStatic {
    fn default() -> Self {
        BowlingBallStatic {
            freq: 14.0,
            gain: 2.2,
            octaves: 6.0,
        }
    }
}

impl BowlingBallStatic {
    /// This instance with `octaves` turbulence octaves.
    pub fn with_octaves(self, octaves: f32) -> Self {
        BowlingBallStatic { octaves, ..self }
    }

    /// Noise evaluations one [`StaticPhase::eval`] at `x` makes.
    pub fn noise_evals(&self, x: &StaticInputs) -> u32 {
        let fw = x.filterwidth_p() * self.freq;
        OctaveSchedule::new(fw, self.octaves, 2.0, 0.5).count() as u32 + 1
    }
}

impl StaticPhase for BowlingBallStatic {
    /// Each point shaded from its own inputs alone.
    fn pointwise(&self) -> bool {
        true
    }

    /// Its spline index lies in [0, 1]: half keeps it finer than the spline's 8-bit colours.
    fn texel_precision(&self) -> TexelPrecision {
        TexelPrecision::Half
    }

    fn name(&self) -> &str {
        "bowling_ball_static"
    }

    fn channels(&self) -> &[&'static str] {
        &["index"]
    }

    #[inline]
    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        let fw = x.filterwidth_p() * self.freq;
        let p = clamp_domain(x.p) * self.freq;
        let t = turbulence(p, fw, self.octaves, 2.0, 0.5);
        let swirl = 0.25 * filteredsnoise(p * 0.7 + Vec3::splat(5.3), fw * 0.7);
        let index = (0.5 + self.gain * (t - 0.35) + swirl).clamp(0.0, 1.0);
        if let Some(o) = out.first_mut() {
            *o = index;
        }
    }

    /// `freq`, `gain`, `octaves` of `bowling_ball_static.sl`.
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("freq", Value::Float(self.freq)),
            ("gain", Value::Float(self.gain)),
            ("octaves", Value::Float(self.octaves)),
        ]
    }
}

/// The knot parameters of `bowling_ball_dynamic.sl` (SL has no array parameters).
const SL_KNOTS: [&str; 7] = [
    "knot0", "knot1", "knot2", "knot3", "knot4", "knot5", "knot6",
];

/// Dynamic phase: colour spline and glossy plastic.
#[derive(Debug, Clone, PartialEq)]
pub struct BowlingBallDynamic {
    /// Catmull-Rom colour knots (at least 4; the ends only shape the tangents).
    pub knots: Vec<Vec3>,
    /// `Ka`.
    pub ka: f32,
    /// `Kd`.
    pub kd: f32,
    /// Sharp specular lobe weight.
    pub ks: f32,
    /// Broad specular lobe weight.
    pub kr: f32,
    /// Roughness of the sharp lobe.
    pub roughness: f32,
}

impl Default for BowlingBallDynamic {
    /// Deep blue and violet swirls with pale streaks.
    fn default() -> Self {
        BowlingBallDynamic {
            knots: vec![
                Vec3::new(0.02, 0.02, 0.10),
                Vec3::new(0.02, 0.03, 0.18),
                Vec3::new(0.05, 0.10, 0.45),
                Vec3::new(0.25, 0.10, 0.50),
                Vec3::new(0.70, 0.65, 0.90),
                Vec3::new(0.10, 0.05, 0.30),
                Vec3::new(0.03, 0.02, 0.12),
            ],
            ka: 1.0,
            kd: 0.6,
            ks: 0.9,
            kr: 0.25,
            roughness: 0.02,
        }
    }
}

impl DynamicPhase for BowlingBallDynamic {
    fn name(&self) -> &str {
        "bowling_ball_dynamic"
    }

    fn expected_channels(&self) -> Option<&[&'static str]> {
        Some(&["index"])
    }

    #[inline]
    fn shade(&self, x: &DynamicInputs, s: &[f32]) -> Vec3 {
        let index = s.first().copied().unwrap_or(0.0);
        // Fewer than 4 knots is the only error: shade black rather than panic.
        let cs = spline_vec3(index, &self.knots).unwrap_or(Vec3::ZERO);
        let nf = faceforward(x.n.normalize_or_zero(), x.i, x.ng);
        let v = -x.i.normalize_or_zero();
        let (diffuse, highlight) = diffuse_specular(x.lights, nf, v, self.roughness);
        cs * (self.ka * ambient(x.lights) + self.kd * diffuse)
            + self.ks * highlight
            + self.kr * specular(x.lights, nf, v, 4.0 * self.roughness)
    }

    /// `knot0`…`knot6`, `Ka`, `Kd`, `Ks`, `Kr`, `roughness` of `bowling_ball_dynamic.sl`. The SL
    /// shader has exactly seven knots; with any other count the list also names `knots`, which
    /// the SL shader lacks, so swapping it in fails with an unknown-parameter error rather than
    /// rendering other colours.
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        let mut params: Vec<(&'static str, Value)> = SL_KNOTS
            .iter()
            .zip(&self.knots)
            .map(|(&name, &k)| (name, Value::Triple(k)))
            .collect();
        if self.knots.len() != SL_KNOTS.len() {
            params.push(("knots", Value::Float(self.knots.len() as f32)));
        }
        params.extend([
            ("Ka", Value::Float(self.ka)),
            ("Kd", Value::Float(self.kd)),
            ("Ks", Value::Float(self.ks)),
            ("Kr", Value::Float(self.kr)),
            ("roughness", Value::Float(self.roughness)),
        ]);
        params
    }
}
