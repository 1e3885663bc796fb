//! RSL `spline`: piecewise cubic curves through knot sequences, for floats and colours/points.
//!
//! Semantics (RISpec 3.2 §15.1, `shared/reference/shading-stdlib.md`): the parameter `x` is
//! clamped to [0, 1] and mapped onto the curve's spans; each span is a cubic segment evaluated
//! with the basis matrix over four consecutive knots. For Catmull-Rom (the default), B-spline and
//! linear the window advances by one knot per span (`n − 3` spans for `n` knots); for Bezier by
//! three and for Hermite by two (`(n − 4)/step + 1` spans). Catmull-Rom interpolates: `x ≤ 0`
//! returns `k2`, `x ≥ 1` returns `k(n−1)`, and the end knots only shape the tangents.
//! Hermite knots are `(p0, r0, p1, r1, p2, r2, …)` (positions and tangents).
//!
//! Invariants: no allocation, no panics: fewer than 4 knots, or a count the basis cannot use
//! (Bezier needs `3k+1 ≥ 4`, Hermite `2k ≥ 4`), is a [`SplineError`].

use std::ops::{Add, Mul};

use glam::Vec3;
use thiserror::Error;

/// The spline bases RSL names in `spline("basis", …)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum SplineBasis {
    /// Interpolating Catmull-Rom, RSL's default.
    #[default]
    CatmullRom,
    /// Uniform cubic B-spline (approximating, C²).
    BSpline,
    /// Cubic Bezier segments sharing end points (step 3).
    Bezier,
    /// Hermite: alternating positions and tangents (step 2).
    Hermite,
    /// Piecewise linear through the interior knots.
    Linear,
}

/// Why a spline cannot be evaluated.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum SplineError {
    /// Every basis needs a window of four knots.
    #[error("spline needs at least 4 knots, got {0}")]
    TooFewKnots(usize),
    /// Bezier and Hermite splines need `4 + k·step` knots.
    #[error("{basis:?} spline needs 4 + k*{step} knots, got {knots}")]
    BadKnotCount {
        /// The basis asked for.
        basis: SplineBasis,
        /// Knots given.
        knots: usize,
        /// Knots per span of that basis.
        step: usize,
    },
    /// `spline("name", …)` with a name that is not a basis.
    #[error("unknown spline basis \"{0}\"")]
    UnknownBasis(String),
}

impl SplineBasis {
    /// Every basis.
    pub const ALL: [SplineBasis; 5] = [
        Self::CatmullRom,
        Self::BSpline,
        Self::Bezier,
        Self::Hermite,
        Self::Linear,
    ];

    /// Its RSL name.
    pub fn name(self) -> &'static str {
        match self {
            Self::CatmullRom => "catmull-rom",
            Self::BSpline => "b-spline",
            Self::Bezier => "bezier",
            Self::Hermite => "hermite",
            Self::Linear => "linear",
        }
    }

    /// The basis for an RSL basis name ([`name`](Self::name), or without the hyphen;
    /// case-insensitive).
    pub fn from_name(name: &str) -> Result<Self, SplineError> {
        let n = name.to_ascii_lowercase().replace('-', "");
        Self::ALL
            .into_iter()
            .find(|b| b.name().replace('-', "") == n)
            .ok_or_else(|| SplineError::UnknownBasis(name.to_owned()))
    }

    /// Knots the window advances per span.
    pub fn step(self) -> usize {
        match self {
            Self::Bezier => 3,
            Self::Hermite => 2,
            Self::CatmullRom | Self::BSpline | Self::Linear => 1,
        }
    }

    /// Number of spans for `knots` knots, or why there are none.
    pub fn spans(self, knots: usize) -> Result<usize, SplineError> {
        if knots < 4 {
            return Err(SplineError::TooFewKnots(knots));
        }
        let step = self.step();
        if (knots - 4) % step != 0 {
            return Err(SplineError::BadKnotCount {
                basis: self,
                knots,
                step,
            });
        }
        Ok((knots - 4) / step + 1)
    }

    /// Weights of the four window knots at local parameter `t` in [0, 1].
    #[inline]
    fn weights(self, t: f32) -> [f32; 4] {
        let t2 = t * t;
        let t3 = t2 * t;
        match self {
            Self::CatmullRom => [
                0.5 * (-t3 + 2.0 * t2 - t),
                0.5 * (3.0 * t3 - 5.0 * t2 + 2.0),
                0.5 * (-3.0 * t3 + 4.0 * t2 + t),
                0.5 * (t3 - t2),
            ],
            Self::BSpline => [
                (1.0 - t) * (1.0 - t) * (1.0 - t) / 6.0,
                (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0,
                (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0,
                t3 / 6.0,
            ],
            Self::Bezier => {
                let s = 1.0 - t;
                [s * s * s, 3.0 * t * s * s, 3.0 * t2 * s, t3]
            }
            Self::Hermite => [
                2.0 * t3 - 3.0 * t2 + 1.0,
                t3 - 2.0 * t2 + t,
                -2.0 * t3 + 3.0 * t2,
                t3 - t2,
            ],
            Self::Linear => [0.0, 1.0 - t, t, 0.0],
        }
    }
}

/// A value a spline can interpolate: floats and `Vec3` (colours, points).
pub trait Knot: Copy + Add<Output = Self> + Mul<f32, Output = Self> {}
impl Knot for f32 {}
impl Knot for Vec3 {}

/// Evaluates `spline(basis, x; knots…)`. `x` is clamped to [0, 1] (NaN is treated as 0).
#[inline]
pub fn spline<K: Knot>(basis: SplineBasis, x: f32, knots: &[K]) -> Result<K, SplineError> {
    let spans = basis.spans(knots.len())?;
    let x = if x > 0.0 { x.min(1.0) } else { 0.0 };
    let scaled = x * spans as f32;
    let span = (scaled as usize).min(spans - 1);
    let t = scaled - span as f32;
    let w = basis.weights(t);
    let k = &knots[span * basis.step()..span * basis.step() + 4];
    Ok(k[0] * w[0] + k[1] * w[1] + k[2] * w[2] + k[3] * w[3])
}

/// Catmull-Rom float spline, RSL's `spline(x, k…)`.
#[inline]
pub fn spline_f32(x: f32, knots: &[f32]) -> Result<f32, SplineError> {
    spline(SplineBasis::CatmullRom, x, knots)
}

/// Catmull-Rom colour/point spline, per component.
#[inline]
pub fn spline_vec3(x: f32, knots: &[Vec3]) -> Result<Vec3, SplineError> {
    spline(SplineBasis::CatmullRom, x, knots)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: f32, b: f32) -> bool {
        (a - b).abs() < 1e-5
    }

    #[test]
    fn reference_checks() {
        assert!(close(spline_f32(0.5, &[0.0, 1.0, 2.0, 3.0]).unwrap(), 1.5));
        assert!(close(
            spline_f32(0.3, &[0.0, 0.0, 1.0, 0.0, 0.0]).unwrap(),
            0.696
        ));
    }

    #[test]
    fn ends_and_clamping() {
        let k = [9.0, 1.0, 5.0, 3.0, 7.0];
        assert_eq!(spline_f32(-1.0, &k).unwrap(), 1.0);
        assert_eq!(spline_f32(0.0, &k).unwrap(), 1.0);
        assert!(close(spline_f32(1.0, &k).unwrap(), 3.0));
        assert!(close(spline_f32(7.0, &k).unwrap(), 3.0));
        assert_eq!(spline_f32(f32::NAN, &k).unwrap(), 1.0);
    }

    #[test]
    fn other_bases() {
        let b = [0.0, 1.0, 2.0, 3.0];
        // Bezier interpolates its end points.
        assert!(close(spline(SplineBasis::Bezier, 0.0, &b).unwrap(), 0.0));
        assert!(close(spline(SplineBasis::Bezier, 1.0, &b).unwrap(), 3.0));
        assert!(close(
            spline(
                SplineBasis::Bezier,
                1.0,
                &[0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
            )
            .unwrap(),
            6.0
        ));
        // B-spline of collinear knots is the line.
        assert!(close(spline(SplineBasis::BSpline, 0.5, &b).unwrap(), 1.5));
        // Hermite with positions 0→1 and zero tangents: a smoothstep.
        assert!(close(
            spline(SplineBasis::Hermite, 0.5, &[0.0, 0.0, 1.0, 0.0]).unwrap(),
            0.5
        ));
        assert!(close(
            spline(SplineBasis::Hermite, 0.25, &[0.0, 0.0, 1.0, 0.0]).unwrap(),
            0.15625
        ));
        assert!(close(
            spline(SplineBasis::Linear, 0.25, &[7.0, 0.0, 4.0, 7.0]).unwrap(),
            1.0
        ));
        let c = spline_vec3(0.5, &[Vec3::ZERO, Vec3::ZERO, Vec3::ONE, Vec3::ONE]).unwrap();
        assert!(close(c.y, 0.5));
    }

    #[test]
    fn errors_instead_of_panics() {
        assert_eq!(
            spline_f32(0.5, &[1.0, 2.0]),
            Err(SplineError::TooFewKnots(2))
        );
        assert_eq!(spline_f32(0.5, &[]), Err(SplineError::TooFewKnots(0)));
        assert!(matches!(
            spline(SplineBasis::Bezier, 0.5, &[0.0; 5]),
            Err(SplineError::BadKnotCount { .. })
        ));
        assert_eq!(
            SplineBasis::from_name("Catmull-Rom"),
            Ok(SplineBasis::CatmullRom)
        );
        assert!(SplineBasis::from_name("cubic").is_err());
    }

    proptest! {
        #[test]
        fn catmull_rom_passes_through_interior_knots(knots in proptest::collection::vec(-10.0f32..10.0, 4..12)) {
            let spans = knots.len() - 3;
            for i in 0..=spans {
                let x = i as f32 / spans as f32;
                let v = spline_f32(x, &knots).unwrap();
                prop_assert!((v - knots[i + 1]).abs() < 1e-3, "x={} v={} k={}", x, v, knots[i + 1]);
            }
        }

        #[test]
        fn bspline_stays_in_convex_hull(knots in proptest::collection::vec(-10.0f32..10.0, 4..12), x in 0.0f32..1.0) {
            let lo = knots.iter().copied().fold(f32::INFINITY, f32::min);
            let hi = knots.iter().copied().fold(f32::NEG_INFINITY, f32::max);
            let v = spline(SplineBasis::BSpline, x, &knots).unwrap();
            prop_assert!(v >= lo - 1e-4 && v <= hi + 1e-4);
        }
    }
}
