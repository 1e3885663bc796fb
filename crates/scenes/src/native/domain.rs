//! The shader-space domain the native solid-texture shaders accept.
//!
//! [`clamp_domain`] maps a point to a bounded, finite one before it reaches the stdlib noise:
//! each coordinate is clamped to ±[`MAX_COORD`] and NaN becomes 0. Far beyond any scene
//! (10⁶ shader units), it keeps noise lattice indices (`⌊x·frequency⌋` as i64, then hashed)
//! far from i64 overflow, which would otherwise panic in debug builds for coordinates near
//! 10¹⁹ (see the report of issue 4); a shader therefore never panics on bad input.

use glam::Vec3;

/// Largest coordinate magnitude a solid texture is evaluated at.
pub const MAX_COORD: f32 = 1.0e6;

/// `p` with every coordinate clamped to ±[`MAX_COORD`] and NaN replaced by 0.
#[inline]
pub fn clamp_domain(p: Vec3) -> Vec3 {
    let c = |x: f32| {
        if x.is_nan() {
            0.0
        } else {
            x.clamp(-MAX_COORD, MAX_COORD)
        }
    };
    Vec3::new(c(p.x), c(p.y), c(p.z))
}
