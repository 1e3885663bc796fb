//! Rigid (similarity) transforms between coordinate spaces.
//!
//! Owns [`Transform`]: a rotation `R` (unit quaternion), a positive uniform scale `s` and a
//! translation `t`, mapping a point `p` of space *b* to `a_from_b(p) = R·(s·p) + t`. Names follow
//! the `a_from_b` convention of DESIGN.md §4 (`world_from_object`, `camera_from_world`), and
//! composition reads right to left: `world_from_camera * camera_from_object` is
//! `world_from_object`.
//!
//! Invariants: the rotation is kept normalized and the scale finite and positive, so the inverse
//! always exists: `b_from_a(q) = R⁻¹·(q − t)/s`. Because the scale is uniform, normals transform
//! like directions (`R·n`), with no inverse-transpose needed, and lengths scale by `s`.
//! Interpolation ([`Transform::lerp`]) slerps the rotation (shortest arc) and lerps scale and
//! translation, which is what keyframed rigid animation wants.

use glam::{Mat4, Quat, Vec3};

/// A similarity transform `p ↦ R·(s·p) + t` (rotation, uniform scale, translation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transform {
    /// Rotation (unit quaternion).
    pub rotation: Quat,
    /// Uniform scale (finite, > 0).
    pub scale: f32,
    /// Translation, applied last.
    pub translation: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Transform {
    /// The identity transform.
    pub const IDENTITY: Self = Self {
        rotation: Quat::IDENTITY,
        scale: 1.0,
        translation: Vec3::ZERO,
    };

    /// Builds a transform; a non-unit rotation is normalized, a non-positive or non-finite
    /// scale becomes 1, a non-finite translation becomes zero (never panics).
    pub fn new(rotation: Quat, scale: f32, translation: Vec3) -> Self {
        let rotation = if rotation.is_finite() && rotation.length_squared() > 1e-12 {
            rotation.normalize()
        } else {
            Quat::IDENTITY
        };
        let scale = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        let translation = if translation.is_finite() {
            translation
        } else {
            Vec3::ZERO
        };
        Self {
            rotation,
            scale,
            translation,
        }
    }

    /// A pure translation.
    pub fn from_translation(translation: Vec3) -> Self {
        Self::new(Quat::IDENTITY, 1.0, translation)
    }

    /// A pure rotation.
    pub fn from_rotation(rotation: Quat) -> Self {
        Self::new(rotation, 1.0, Vec3::ZERO)
    }

    /// A rotation by `angle_rad` radians about `axis` (normalized here; a zero axis gives identity).
    pub fn from_axis_angle(axis: Vec3, angle_rad: f32) -> Self {
        let axis = axis.normalize_or_zero();
        if axis == Vec3::ZERO {
            return Self::IDENTITY;
        }
        Self::from_rotation(Quat::from_axis_angle(axis, angle_rad))
    }

    /// A uniform scale about the origin.
    pub fn from_scale(scale: f32) -> Self {
        Self::new(Quat::IDENTITY, scale, Vec3::ZERO)
    }

    /// Maps a point: `R·(s·p) + t`.
    #[inline]
    pub fn transform_point(&self, p: Vec3) -> Vec3 {
        self.rotation * (self.scale * p) + self.translation
    }

    /// Maps a direction (tangent, dP/du): `R·(s·d)`; no translation.
    #[inline]
    pub fn transform_vector(&self, d: Vec3) -> Vec3 {
        self.rotation * (self.scale * d)
    }

    /// Maps a unit normal: `R·n` (uniform scale keeps normals perpendicular; the result stays unit).
    #[inline]
    pub fn transform_normal(&self, n: Vec3) -> Vec3 {
        self.rotation * n
    }

    /// The inverse transform `b_from_a` of this `a_from_b`.
    pub fn inverse(&self) -> Self {
        let rotation = self.rotation.conjugate();
        let scale = 1.0 / self.scale;
        let translation = -(rotation * self.translation) * scale;
        Self {
            rotation,
            scale,
            translation,
        }
    }

    /// The 4×4 matrix of this transform (column vectors, `M·[p,1]`).
    pub fn to_mat4(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(
            Vec3::splat(self.scale),
            self.rotation,
            self.translation,
        )
    }

    /// Interpolates from `self` (at `alpha = 0`) to `other` (at 1): slerped rotation (shortest arc),
    /// lerped scale and translation.
    pub fn lerp(&self, other: &Self, alpha: f32) -> Self {
        Self::new(
            self.rotation.slerp(other.rotation, alpha),
            self.scale + (other.scale - self.scale) * alpha,
            self.translation.lerp(other.translation, alpha),
        )
    }
}

impl std::ops::Mul for Transform {
    type Output = Transform;

    /// Composition: `(a_from_b * b_from_c)(p) = a_from_b(b_from_c(p))`.
    fn mul(self, rhs: Transform) -> Transform {
        Transform::new(
            self.rotation * rhs.rotation,
            self.scale * rhs.scale,
            self.transform_point(rhs.translation),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Transform {
        Transform::new(
            Quat::from_axis_angle(Vec3::new(1.0, 2.0, 3.0).normalize(), 0.7),
            2.5,
            Vec3::new(1.0, -2.0, 0.5),
        )
    }

    #[test]
    fn inverse_round_trips_points() {
        let t = sample();
        let p = Vec3::new(0.3, -4.0, 7.0);
        let q = t.inverse().transform_point(t.transform_point(p));
        assert!((p - q).length() < 1e-5, "{p} vs {q}");
    }

    #[test]
    fn composition_matches_matrix_product() {
        let a = sample();
        let b = Transform::new(Quat::from_rotation_z(1.2), 0.5, Vec3::new(3.0, 0.0, -1.0));
        let p = Vec3::new(1.0, 2.0, 3.0);
        let via_compose = (a * b).transform_point(p);
        let via_matrix = (a.to_mat4() * b.to_mat4()).transform_point3(p);
        assert!((via_compose - via_matrix).length() < 1e-4);
        assert!((via_compose - a.transform_point(b.transform_point(p))).length() < 1e-4);
    }

    #[test]
    fn normals_stay_perpendicular_to_tangents() {
        let t = sample();
        let tangent = Vec3::new(1.0, 1.0, 0.0);
        let normal = Vec3::new(1.0, -1.0, 0.0).normalize();
        let d = t.transform_vector(tangent).dot(t.transform_normal(normal));
        assert!(d.abs() < 1e-5);
        assert!((t.transform_normal(normal).length() - 1.0).abs() < 1e-5);
    }

    #[test]
    fn bad_input_is_sanitized() {
        let t = Transform::new(
            Quat::from_xyzw(0.0, 0.0, 0.0, 0.0),
            -1.0,
            Vec3::splat(f32::NAN),
        );
        assert_eq!(t, Transform::IDENTITY);
        assert_eq!(
            Transform::from_axis_angle(Vec3::ZERO, 1.0),
            Transform::IDENTITY
        );
    }

    #[test]
    fn lerp_endpoints_and_midpoint() {
        let a = Transform::from_translation(Vec3::ZERO);
        let b = Transform::new(
            Quat::from_rotation_z(std::f32::consts::FRAC_PI_2),
            3.0,
            Vec3::X * 2.0,
        );
        assert_eq!(a.lerp(&b, 0.0).translation, Vec3::ZERO);
        let mid = a.lerp(&b, 0.5);
        assert!((mid.translation - Vec3::X).length() < 1e-6);
        assert!((mid.scale - 2.0).abs() < 1e-6);
        let x = mid.transform_vector(Vec3::X).normalize();
        let expected = Vec3::new(
            std::f32::consts::FRAC_1_SQRT_2,
            std::f32::consts::FRAC_1_SQRT_2,
            0.0,
        );
        assert!((x - expected).length() < 1e-5);
    }
}
