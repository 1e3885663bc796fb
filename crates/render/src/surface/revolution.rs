//! Surface of revolution about the z axis from a 2-D profile curve r(z) (bowling pins, vases).
//!
//! The profile is a sequence of points `(r, z)` joined piecewise-linearly or by a uniform
//! Catmull-Rom spline (end tangents from reflected phantom points `p₋₁ = 2p₀ − p₁`). Profile
//! parameter: `v ∈ [0, 1]` uniform in segment index, `s = v·(n−1)`, segment `k = ⌊s⌋`.
//! With `φ = 2π·u`:
//! `P = (r cosφ, r sinφ, z)`, `∂P/∂u = 2π·(−r sinφ, r cosφ, 0)`, `∂P/∂v = (r' cosφ, r' sinφ, z')`,
//! `∂²P/∂u∂v = 2π·(−r' sinφ, r' cosφ, 0)`, and `∂P/∂u × ∂P/∂v = 2πr·(z' cosφ, z' sinφ, −r')`,
//! which points outwards when the profile runs upwards (z' > 0). On the axis (r = 0) the limit
//! normal is `±normalize(z' cosφ, z' sinφ, −r')` (via [`normal_from_partials`]): (0, 0, ∓1) for a
//! profile meeting the axis at right angles (flat base or crown).
//!
//! Closed when both profile ends lie on the axis (r = 0), else two-sided.
//! Catmull-Rom may overshoot between points; keep profile points dense where r changes quickly.
//! Tessellation: u segments from 2π of turning; v segments per profile segment from the turning
//! of the profile curve there (sampled at 8 points), at least 1 (exact for linear profiles).

use std::f32::consts::TAU;

use glam::{Vec2, Vec3};

use super::{
    clamp01, normal_from_partials, polyline_turning, tessellate_params, Sidedness, Surface,
    SurfacePoint, TessQuality, TriMesh,
};
use crate::error::SurfaceError;

/// How profile points are joined.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ProfileKind {
    /// Straight segments (creases at the points).
    Linear,
    /// Uniform Catmull-Rom spline through the points (C¹).
    CatmullRom,
}

/// A profile curve of points `(r, z)` with r ≥ 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    points: Vec<Vec2>,
    kind: ProfileKind,
}

impl Profile {
    /// A profile through at least two finite points `(r, z)` with r ≥ 0 and no repeated points.
    pub fn new(points: Vec<Vec2>, kind: ProfileKind) -> Result<Self, SurfaceError> {
        if points.len() < 2 {
            return Err(SurfaceError::Invalid(format!(
                "profile needs 2 points, has {}",
                points.len()
            )));
        }
        if let Some(p) = points.iter().find(|p| !p.is_finite() || p.x < 0.0) {
            return Err(SurfaceError::Invalid(format!(
                "profile point {p} is not finite with r >= 0"
            )));
        }
        if points.windows(2).any(|w| w[0] == w[1]) {
            return Err(SurfaceError::Invalid("profile repeats a point".into()));
        }
        Ok(Self { points, kind })
    }

    /// How the points are joined.
    pub fn kind(&self) -> ProfileKind {
        self.kind
    }

    /// The profile's points `(r, z)`.
    pub fn points(&self) -> &[Vec2] {
        &self.points
    }

    fn segments(&self) -> usize {
        self.points.len() - 1
    }

    fn point(&self, k: isize) -> Vec2 {
        let n = self.points.len() as isize;
        if k < 0 {
            2.0 * self.points[0] - self.points[1]
        } else if k >= n {
            2.0 * self.points[(n - 1) as usize] - self.points[(n - 2) as usize]
        } else {
            self.points[k as usize]
        }
    }

    /// `(r, z)` and its derivative with respect to v at profile parameter `v ∈ [0, 1]`.
    pub fn eval(&self, v: f32) -> (Vec2, Vec2) {
        let n = self.segments();
        let s = clamp01(v) * n as f32;
        let k = (s.floor() as usize).min(n - 1);
        let t = s - k as f32;
        let ki = k as isize;
        let (p1, p2) = (self.point(ki), self.point(ki + 1));
        match self.kind {
            ProfileKind::Linear => (p1 + (p2 - p1) * t, (p2 - p1) * n as f32),
            ProfileKind::CatmullRom => {
                let (p0, p3) = (self.point(ki - 1), self.point(ki + 2));
                let a = p2 - p0;
                let b = 2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3;
                let c = -p0 + 3.0 * p1 - 3.0 * p2 + p3;
                let pos = 0.5 * (2.0 * p1 + a * t + b * (t * t) + c * (t * t * t));
                let der = 0.5 * (a + 2.0 * b * t + 3.0 * c * (t * t));
                (pos, der * n as f32)
            }
        }
    }
}

/// The surface swept by a [`Profile`] around the z axis.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceOfRevolution {
    profile: Profile,
    scale: f32,
}

impl SurfaceOfRevolution {
    /// Sweeps `profile` around the z axis.
    pub fn new(profile: Profile) -> Self {
        let (mut lo, mut hi) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        for p in &profile.points {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let scale = (hi - lo).length().max(1e-6);
        Self { profile, scale }
    }

    /// The profile.
    pub fn profile(&self) -> &Profile {
        &self.profile
    }
}

impl Surface for SurfaceOfRevolution {
    fn eval(&self, u: f32, v: f32) -> SurfacePoint {
        let (u, v) = (clamp01(u), clamp01(v));
        let (rz, d) = self.profile.eval(v);
        // Exact seam: u = 1 uses the trigonometry of u = 0 so seam vertices coincide bitwise.
        let (sin_phi, cos_phi) = if u >= 1.0 {
            (0.0, 1.0)
        } else {
            (TAU * u).sin_cos()
        };
        let (r, z) = (rz.x, rz.y);
        let p = Vec3::new(r * cos_phi, r * sin_phi, z);
        let dpdu = Vec3::new(-r * sin_phi, r * cos_phi, 0.0) * TAU;
        let dpdv = Vec3::new(d.x * cos_phi, d.x * sin_phi, d.y);
        let puv = Vec3::new(-d.x * sin_phi, d.x * cos_phi, 0.0) * TAU;
        let n = normal_from_partials(dpdu, dpdv, puv, u, v, self.scale, || {
            // Meridian direction rotated by 90° about the tangent circle: (z', −r') in (ρ, z).
            let m = Vec3::new(d.y * cos_phi, d.y * sin_phi, -d.x);
            Some(m.normalize_or_zero())
        });
        SurfacePoint { p, dpdu, dpdv, n }
    }

    fn tessellate(&self, quality: TessQuality) -> TriMesh {
        let nu = quality.segments_for_angle(TAU).max(3);
        let us: Vec<f32> = (0..=nu).map(|i| i as f32 / nu as f32).collect();
        let n = self.profile.segments();
        let mut vs = vec![0.0f32];
        for k in 0..n {
            let count = match self.profile.kind {
                ProfileKind::Linear => 1,
                ProfileKind::CatmullRom => {
                    let samples: Vec<Vec3> = (0..=8)
                        .map(|i| {
                            let v = (k as f32 + i as f32 / 8.0) / n as f32;
                            let (rz, _) = self.profile.eval(v);
                            Vec3::new(rz.x, rz.y, 0.0)
                        })
                        .collect();
                    quality.segments_for_angle(polyline_turning(&samples))
                }
            };
            for i in 1..=count {
                vs.push((k as f32 + i as f32 / count as f32) / n as f32);
            }
        }
        tessellate_params(self, &us, &vs)
    }

    fn sidedness(&self) -> Sidedness {
        let pts = &self.profile.points;
        if pts[0].x == 0.0 && pts[pts.len() - 1].x == 0.0 {
            Sidedness::Closed
        } else {
            Sidedness::TwoSided
        }
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_util::{check_derivatives, check_mesh_orientation};
    use super::*;

    fn pin() -> SurfaceOfRevolution {
        let pts = [
            (0.0, 0.0),
            (0.5, 0.02),
            (0.9, 0.6),
            (1.1, 1.4),
            (0.5, 2.6),
            (0.75, 3.3),
            (0.3, 3.78),
            (0.0, 3.8),
        ];
        let profile = Profile::new(
            pts.iter().map(|&(r, z)| Vec2::new(r, z)).collect(),
            ProfileKind::CatmullRom,
        )
        .unwrap();
        SurfaceOfRevolution::new(profile)
    }

    #[test]
    fn catmull_rom_interpolates_points_with_matching_derivative() {
        let s = pin();
        let n = 7.0;
        for (k, p) in s.profile.points().iter().enumerate() {
            let (q, _) = s.profile.eval(k as f32 / n);
            assert!((q - *p).length() < 1e-5, "{q} vs {p}");
        }
        let h = 1e-3;
        for v in [0.1, 0.33, 0.5, 0.77] {
            let (_, d) = s.profile.eval(v);
            let fd = (s.profile.eval(v + h).0 - s.profile.eval(v - h).0) / (2.0 * h);
            assert!((d - fd).length() < 1e-2 * (1.0 + d.length()), "{d} vs {fd}");
        }
    }

    #[test]
    fn pin_is_closed_with_axis_limit_normals() {
        let s = pin();
        assert!(s.is_closed());
        check_derivatives(&s, 5e-3);
        let bottom = s.eval(0.4, 0.0).n;
        let top = s.eval(0.4, 1.0).n;
        assert!(bottom.z < -0.99, "{bottom}");
        assert!(top.z > 0.99, "{top}");
        let m = s.tessellate(TessQuality::default());
        check_mesh_orientation(&m);
        assert!(m.normals.iter().all(|n| n.is_finite()));
    }

    #[test]
    fn linear_cylinder_is_exact() {
        let profile = Profile::new(
            vec![Vec2::new(1.0, 0.0), Vec2::new(1.0, 2.0)],
            ProfileKind::Linear,
        )
        .unwrap();
        let s = SurfaceOfRevolution::new(profile);
        assert!(!s.is_closed());
        let sp = s.eval(0.25, 0.5);
        assert!((sp.p - Vec3::new(0.0, 1.0, 1.0)).length() < 1e-5);
        assert!((sp.n - Vec3::Y).length() < 1e-5);
        let m = s.tessellate(TessQuality::default());
        assert_eq!(m.triangles.len(), 2 * 48);
    }

    #[test]
    fn bad_profiles_are_rejected() {
        assert!(Profile::new(vec![Vec2::ZERO], ProfileKind::Linear).is_err());
        assert!(Profile::new(vec![Vec2::ZERO, Vec2::new(-1.0, 1.0)], ProfileKind::Linear).is_err());
        assert!(Profile::new(vec![Vec2::ZERO, Vec2::ZERO], ProfileKind::Linear).is_err());
        assert!(Profile::new(vec![Vec2::ZERO, Vec2::NAN], ProfileKind::Linear).is_err());
    }
}
