//! Scalar and vector maths with RenderMan Shading Language semantics (RISpec 3.2 §15.1).
//!
//! Decisions where implementations disagree (see `shared/reference/shading-stdlib.md`):
//! - `step(edge, x)` is 0 for `x < edge`, else 1;
//! - `smoothstep(a, b, x)` is 0 below `a`, 1 at or above `b`, `t²(3−2t)` between; with `b <= a`
//!   it degenerates to `step(a, x)`;
//! - `rmod(a, b) = a − b·floor(a/b)` (result has the sign of `b`); `rmod(a, 0)` returns 0;
//! - `sign(0) = 0`.
//!
//! Invariant: everything is pure, allocation-free and never panics (NaN propagates).

use glam::Vec3;

/// RSL `PI`.
pub const PI: f32 = std::f32::consts::PI;

/// Linear blend `a·(1−t) + b·t`.
#[inline]
pub fn mix(a: f32, b: f32, t: f32) -> f32 {
    a * (1.0 - t) + b * t
}

/// Linear blend of vectors/colours, the same formula per component.
#[inline]
pub fn mix_vec3(a: Vec3, b: Vec3, t: f32) -> Vec3 {
    a * (1.0 - t) + b * t
}

/// RSL `step(edge, x)`: 0 if `x < edge`, else 1.
#[inline]
pub fn step(edge: f32, x: f32) -> f32 {
    if x < edge {
        0.0
    } else {
        1.0
    }
}

/// RSL `smoothstep(a, b, x)`: Hermite ramp from 0 at `a` to 1 at `b`.
#[inline]
pub fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    if x < a {
        return 0.0;
    }
    if x >= b {
        return 1.0;
    }
    let t = (x - a) / (b - a);
    t * t * (3.0 - 2.0 * t)
}

/// RSL `clamp(x, lo, hi) = min(max(x, lo), hi)`; unlike `f32::clamp` it never panics when
/// `lo > hi` (it returns `hi` then). NaN propagates.
#[inline]
pub fn clamp(x: f32, lo: f32, hi: f32) -> f32 {
    let y = if x < lo { lo } else { x };
    if y > hi {
        hi
    } else {
        y
    }
}

/// Per-component `clamp` for vectors/colours.
#[inline]
pub fn clamp_vec3(x: Vec3, lo: Vec3, hi: Vec3) -> Vec3 {
    Vec3::new(
        clamp(x.x, lo.x, hi.x),
        clamp(x.y, lo.y, hi.y),
        clamp(x.z, lo.z, hi.z),
    )
}

/// RSL `mod(a, b) = a − b·floor(a/b)`; `b == 0` gives 0 rather than NaN.
#[inline]
pub fn rmod(a: f32, b: f32) -> f32 {
    if b == 0.0 {
        return 0.0;
    }
    a - b * (a / b).floor()
}

/// RSL `sign(x)`: −1, 0 or 1.
#[inline]
pub fn sign(x: f32) -> f32 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// RSL `radians(deg)`.
#[inline]
pub fn radians(deg: f32) -> f32 {
    deg * (PI / 180.0)
}

/// RSL `degrees(rad)`.
#[inline]
pub fn degrees(rad: f32) -> f32 {
    rad * (180.0 / PI)
}

/// RSL `boxstep(a, b, x)`: linear ramp 0 at `a` to 1 at `b` (`step(a, x)` when `b <= a`).
#[inline]
pub fn boxstep(a: f32, b: f32, x: f32) -> f32 {
    if b <= a {
        return step(a, x);
    }
    clamp((x - a) / (b - a), 0.0, 1.0)
}

/// RSL `inversesqrt(x)`.
#[inline]
pub fn inversesqrt(x: f32) -> f32 {
    1.0 / x.sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn basics() {
        assert_eq!(mix(2.0, 4.0, 0.25), 2.5);
        assert_eq!(mix_vec3(Vec3::ZERO, Vec3::ONE, 0.5), Vec3::splat(0.5));
        assert_eq!(step(1.0, 0.999), 0.0);
        assert_eq!(step(1.0, 1.0), 1.0);
        assert_eq!(smoothstep(0.0, 1.0, 0.5), 0.5);
        assert_eq!(smoothstep(0.0, 1.0, -1.0), 0.0);
        assert_eq!(smoothstep(0.0, 1.0, 1.0), 1.0);
        assert_eq!(smoothstep(1.0, 1.0, 1.0), 1.0);
        assert_eq!(smoothstep(1.0, 1.0, 0.5), 0.0);
        assert_eq!(rmod(-1.0, 3.0), 2.0);
        assert_eq!(rmod(5.5, 2.0), 1.5);
        assert_eq!(rmod(1.0, 0.0), 0.0);
        assert_eq!(sign(-3.0), -1.0);
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(clamp(5.0, 1.0, 0.0), 0.0);
        assert!(clamp(f32::NAN, 0.0, 1.0).is_nan());
        assert_eq!(boxstep(0.0, 2.0, 1.0), 0.5);
        assert!((degrees(radians(30.0)) - 30.0).abs() < 1e-5);
    }

    proptest! {
        #[test]
        fn smoothstep_is_monotone_in_unit(a in -10.0f32..10.0, w in 0.01f32..10.0, x in -20.0f32..20.0, dx in 0.0f32..1.0) {
            let b = a + w;
            let s0 = smoothstep(a, b, x);
            let s1 = smoothstep(a, b, x + dx);
            prop_assert!((0.0..=1.0).contains(&s0));
            prop_assert!(s1 >= s0 - 1e-6);
        }

        #[test]
        fn rmod_in_range(a in -1e4f32..1e4, b in 0.01f32..100.0) {
            let m = rmod(a, b);
            prop_assert!(m >= 0.0 && m <= b, "{}", m);
        }
    }
}
