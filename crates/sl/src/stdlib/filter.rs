//! Band-limited (antialiased) building blocks for the static phase (paper §3.6): filtered noise,
//! fBm and turbulence with Peachey frequency clamping, box-filtered steps and pulse trains, and
//! the box-filter factor of a cosine ([`sincbox`]).
//!
//! Every function takes the filter width explicitly, in the units of its domain. In the static
//! phase the width comes from the texel spacing of the level being produced
//! ([`filterwidth`] turns derivatives into a width); in direct shading from screen derivatives.
//!
//! Frequency clamping (Peachey, *Texturing & Modeling*): octave `i` has frequency `f = lacunarityⁱ`
//! and amplitude `gainⁱ`; with `cutoff = 0.5 / width`, an octave gets weight
//! `clamp(2·(cutoff − f)/cutoff, 0, 1)`: 1 while `f ≤ cutoff/2`, fading to 0 at `f = cutoff`.
//! A fractional `octaves` additionally weights octave `i` by `clamp(octaves − i, 0, 1)`. The loop
//! stops at the first octave of weight 0, so both `octaves` and the width are real cost knobs:
//! [`OctaveSchedule`] says how many noise evaluations a call makes.
//!
//! Invariants: pure, allocation-free, no panics; widths are clamped to at least [`MIN_WIDTH`];
//! at most [`MAX_OCTAVES`] octaves are evaluated whatever the arguments.

use std::ops::Not;

use glam::Vec3;

use super::math::{clamp, smoothstep, PI};
use super::noise::snoise3;

/// Smallest filter width; RSL's `filterwidth` never returns less.
pub const MIN_WIDTH: f32 = 1e-6;

/// Upper bound on evaluated octaves (bounds the cost of degenerate arguments).
pub const MAX_OCTAVES: u32 = 32;

/// RSL `filterwidth(x) = max(|Du(x)·du| + |Dv(x)·dv|, 1e-6)` given the derivatives of `x`.
#[inline]
pub fn filterwidth(dx_du: f32, dx_dv: f32, du: f32, dv: f32) -> f32 {
    ((dx_du * du).abs() + (dx_dv * dv).abs()).max(MIN_WIDTH)
}

/// RSL `filterwidthp(p) = max(sqrt(area(p)), 1e-6)` given `area(p)`.
#[inline]
pub fn filterwidthp(area: f32) -> f32 {
    area.max(0.0).sqrt().max(MIN_WIDTH)
}

/// `snoise(p)` faded towards its mean (0) as the width `w` approaches the noise's Nyquist limit:
/// `snoise(p)·(1 − smoothstep(0.2, 0.75, w))`.
#[inline]
pub fn filteredsnoise(p: Vec3, w: f32) -> f32 {
    let fade = 1.0 - smoothstep(0.2, 0.75, w);
    if fade <= 0.0 {
        return 0.0;
    }
    snoise3(p) * fade
}

/// Box-filtered `|x|` over `[x − w/2, x + w/2]` (antiderivative `t·|t|/2`).
#[inline]
pub fn filteredabs(x: f32, w: f32) -> f32 {
    if (w > MIN_WIDTH).not() {
        return x.abs();
    }
    let integral = |t: f32| 0.5 * t * t.abs();
    let h = 0.5 * w;
    (integral(x + h) - integral(x - h)) / w
}

/// Box-filtered `step(edge, x)` with filter width `w`: a linear ramp of width `w` centred on
/// `edge` (a point sample when `w` is 0 or invalid).
#[inline]
pub fn filterstep(edge: f32, x: f32, w: f32) -> f32 {
    if (w > MIN_WIDTH).not() {
        return super::math::step(edge, x);
    }
    clamp((x + 0.5 * w - edge) / w, 0.0, 1.0)
}

/// Box-filtered pulse train of the given `period`: 0 in the groove `[0, edge)` of each period,
/// 1 elsewhere, filtered over `[x − dx/2, x + dx/2]`. Result in [0, 1]; tends to the duty
/// `1 − edge/period` as `dx` grows. Evaluated in f64 so large `x` keeps its precision.
/// A non-positive period returns 1 (no grooves).
#[inline]
pub fn filteredpulsetrain(edge: f32, period: f32, x: f32, dx: f32) -> f32 {
    if (period > 0.0).not() {
        return 1.0;
    }
    let (edge, period, x, dx) = (
        f64::from(edge),
        f64::from(period),
        f64::from(x),
        f64::from(dx),
    );
    let e = (edge / period).clamp(0.0, 1.0);
    let integral = |t: f64| (1.0 - e) * t.floor() + (t - t.floor() - e).max(0.0);
    let w = dx.abs() / period;
    let t = x / period;
    let value = if w > 1e-9 {
        (integral(t + 0.5 * w) - integral(t - 0.5 * w)) / w
    } else if t - t.floor() < e {
        0.0
    } else {
        1.0
    };
    value.clamp(0.0, 1.0) as f32
}

/// The box filter of `cos(2πx)` over a width `w` (in periods) is `cos(2πx)·sincbox(w)`: this is
/// `sinc(w) = sin(πw)/(πw)`, taken as 0 from its first zero (`w ≥ 1`) on, so a cosine fades out
/// instead of ringing back with the sinc's negative lobes; 1 for `w < 10⁻⁴` (and for `w ≤ 0`),
/// 0 for non-finite `w`.
#[inline]
pub fn sincbox(w: f32) -> f32 {
    if w >= 1.0 || !w.is_finite() {
        0.0
    } else if w < 1e-4 {
        1.0
    } else {
        (PI * w).sin() / (PI * w)
    }
}

/// One octave of a frequency-clamped spectral sum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Octave {
    /// Frequency multiplier `lacunarityⁱ`.
    pub frequency: f32,
    /// Amplitude `gainⁱ` times the clamping and fractional-octave weight.
    pub amplitude: f32,
}

/// The octaves an fBm/turbulence call evaluates (see the module doc). An iterator, so the sums
/// allocate nothing; `count()` is the number of noise evaluations the call costs.
#[derive(Clone, Debug)]
pub struct OctaveSchedule {
    index: u32,
    frequency: f32,
    gain_power: f32,
    cutoff: f32,
    octaves: f32,
    lacunarity: f32,
    gain: f32,
}

impl OctaveSchedule {
    /// Schedule for filter width `width` (of the base-frequency domain), up to `octaves`
    /// (fractional allowed; NaN or negative means none).
    pub fn new(width: f32, octaves: f32, lacunarity: f32, gain: f32) -> Self {
        let width = width.max(MIN_WIDTH);
        let octaves = if octaves > 0.0 {
            octaves.min(MAX_OCTAVES as f32)
        } else {
            0.0
        };
        Self {
            index: 0,
            frequency: 1.0,
            gain_power: 1.0,
            cutoff: 0.5 / width,
            octaves,
            lacunarity,
            gain,
        }
    }
}

impl Iterator for OctaveSchedule {
    type Item = Octave;

    fn next(&mut self) -> Option<Octave> {
        if self.index >= MAX_OCTAVES {
            return None;
        }
        let clamp_weight = clamp(2.0 * (self.cutoff - self.frequency) / self.cutoff, 0.0, 1.0);
        let octave_weight = clamp(self.octaves - self.index as f32, 0.0, 1.0);
        let weight = clamp_weight * octave_weight;
        if (weight > 0.0).not() {
            self.index = MAX_OCTAVES;
            return None;
        }
        let octave = Octave {
            frequency: self.frequency,
            amplitude: self.gain_power * weight,
        };
        self.index += 1;
        self.frequency *= self.lacunarity;
        self.gain_power *= self.gain;
        Some(octave)
    }
}

/// Frequency-clamped fractional Brownian motion: `Σ amp·filteredsnoise(p·f, w·f)`, signed,
/// roughly in `[−Σamp, Σamp]`. `w` is the filter width of `p`.
#[inline]
pub fn fbm(p: Vec3, w: f32, octaves: f32, lacunarity: f32, gain: f32) -> f32 {
    let w = w.max(MIN_WIDTH);
    OctaveSchedule::new(w, octaves, lacunarity, gain)
        .map(|o| o.amplitude * filteredsnoise(p * o.frequency, w * o.frequency))
        .sum()
}

/// Frequency-clamped turbulence: like [`fbm`] with a box-filtered `|noise|` per octave,
/// non-negative.
#[inline]
pub fn turbulence(p: Vec3, w: f32, octaves: f32, lacunarity: f32, gain: f32) -> f32 {
    let w = w.max(MIN_WIDTH);
    OctaveSchedule::new(w, octaves, lacunarity, gain)
        .map(|o| {
            let fw = w * o.frequency;
            o.amplitude * filteredabs(filteredsnoise(p * o.frequency, fw), fw)
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn sincbox_is_the_box_filter_of_a_cosine_until_its_first_zero() {
        assert_eq!(sincbox(0.0), 1.0);
        assert_eq!(sincbox(1.0), 0.0);
        assert_eq!(sincbox(3.5), 0.0);
        assert_eq!(sincbox(f32::NAN), 0.0);
        assert_eq!(sincbox(f32::INFINITY), 0.0);
        // Mean of cos(2πx) over [−w/2, w/2] by the midpoint rule.
        for w in [0.1f32, 0.5, 0.9] {
            let n = 1000;
            let mean: f32 = (0..n)
                .map(|k| (2.0 * PI * w * ((k as f32 + 0.5) / n as f32 - 0.5)).cos())
                .sum::<f32>()
                / n as f32;
            assert!((sincbox(w) - mean).abs() < 1e-4, "w = {w}");
        }
    }

    #[test]
    fn filterwidth_has_floor() {
        assert_eq!(filterwidth(0.0, 0.0, 0.1, 0.1), MIN_WIDTH);
        assert!((filterwidth(2.0, -1.0, 0.5, 0.5) - 1.5).abs() < 1e-6);
        assert!((filterwidthp(4.0) - 2.0).abs() < 1e-6);
    }

    #[test]
    fn octave_count_follows_octaves_and_width() {
        // Fine width: the octave knob decides.
        assert_eq!(OctaveSchedule::new(1e-4, 4.0, 2.0, 0.5).count(), 4);
        assert_eq!(OctaveSchedule::new(1e-4, 6.0, 2.0, 0.5).count(), 6);
        assert_eq!(OctaveSchedule::new(1e-4, 2.5, 2.0, 0.5).count(), 3);
        assert_eq!(OctaveSchedule::new(1e-4, 0.0, 2.0, 0.5).count(), 0);
        assert_eq!(OctaveSchedule::new(1e-4, f32::NAN, 2.0, 0.5).count(), 0);
        // Coarse width: cutoff = 0.5/0.05 = 10, full octaves f = 1, 2, 4, then f = 8 faded
        // with weight 2·(10−8)/10 = 0.4, f = 16 dropped.
        let s: Vec<_> = OctaveSchedule::new(0.05, 10.0, 2.0, 0.5).collect();
        assert_eq!(s.len(), 4);
        assert_eq!(s[2].amplitude, 0.25);
        assert!((s[3].amplitude - 0.125 * 0.4).abs() < 1e-6);
        // Width beyond the base frequency's limit: nothing evaluated.
        assert_eq!(OctaveSchedule::new(1.0, 8.0, 2.0, 0.5).count(), 0);
        // Degenerate lacunarity cannot loop forever.
        assert!(OctaveSchedule::new(1e-4, 1e9, 1.0, 1.0).count() <= MAX_OCTAVES as usize);
    }

    #[test]
    fn fbm_bounded_and_faded() {
        let p = Vec3::new(0.3, 1.7, 2.9);
        let v = fbm(p, 1e-3, 6.0, 2.0, 0.5);
        assert!(v.abs() <= 2.0);
        assert_eq!(fbm(p, 1.0, 6.0, 2.0, 0.5), 0.0);
        let t = turbulence(p, 1e-3, 6.0, 2.0, 0.5);
        assert!((0.0..=2.0).contains(&t));
        // The first octave of fBm at a fine width is plain snoise.
        assert!((fbm(p, 1e-4, 1.0, 2.0, 0.5) - snoise3(p)).abs() < 1e-6);
    }

    #[test]
    fn steps() {
        assert!((filterstep(0.5, 0.5, 0.2) - 0.5).abs() < 1e-6);
        assert_eq!(filterstep(0.5, 0.0, 0.2), 0.0);
        assert_eq!(filterstep(0.5, 1.0, 0.2), 1.0);
        assert_eq!(filterstep(0.5, 0.4, 0.0), 0.0);
        assert!((filteredabs(0.0, 2.0) - 0.5).abs() < 1e-6);
        assert_eq!(filteredabs(-3.0, 0.0), 3.0);
        assert_eq!(filteredpulsetrain(0.2, 1.0, 0.1, 0.0), 0.0);
        assert_eq!(filteredpulsetrain(0.2, 1.0, 0.5, 0.0), 1.0);
        assert_eq!(filteredpulsetrain(0.2, 0.0, 0.1, 0.0), 1.0);
    }

    proptest! {
        #[test]
        fn pulsetrain_in_unit_interval(edge in 0.0f32..1.0, period in 0.1f32..4.0, x in -1e3f32..1e3, dx in 0.0f32..10.0) {
            let v = filteredpulsetrain(edge * period, period, x, dx);
            prop_assert!((0.0..=1.0).contains(&v), "{}", v);
        }

        #[test]
        fn pulsetrain_tends_to_duty(edge in 0.0f32..1.0, period in 0.1f32..4.0, x in -100.0f32..100.0) {
            // Over a width of k periods the error is at most one period's worth: |err| <= 1/k.
            let v = filteredpulsetrain(edge * period, period, x, 100.0 * period);
            prop_assert!((v - (1.0 - edge)).abs() <= 0.011, "{} vs {}", v, 1.0 - edge);
        }

        #[test]
        fn fbm_bounded_by_amplitude_sum(x in -50.0f32..50.0, y in -50.0f32..50.0, w in 0.0f32..1.0, oct in 0.0f32..8.0) {
            let p = Vec3::new(x, y, 0.5);
            let bound: f32 = OctaveSchedule::new(w, oct, 2.0, 0.5).map(|o| o.amplitude).sum();
            prop_assert!(fbm(p, w, oct, 2.0, 0.5).abs() <= bound * 1.05 + 1e-6);
            let t = turbulence(p, w, oct, 2.0, 0.5);
            prop_assert!(t >= 0.0 && t <= bound * 1.05 + 1e-6);
        }
    }
}
