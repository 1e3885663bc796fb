//! Sphere of radius r centred at the origin, RenderMan-like parameterization.
//!
//! `φ = 2π·u`, `θ = π·v` where θ is the polar angle measured from the **−z pole** (so v runs
//! from bottom to top, like RenderMan's sweep from zmin to zmax, and `dPdu × dPdv` points out):
//! `P = r·(sinθ cosφ, sinθ sinφ, −cosθ)`,
//! `∂P/∂u = 2πr·(−sinθ sinφ, sinθ cosφ, 0)`, `∂P/∂v = πr·(cosθ cosφ, cosθ sinφ, sinθ)`.
//! The normal is `P/r` exactly: it equals `normalize(∂P/∂u × ∂P/∂v)` wherever that is defined
//! and is its limit at the poles (v = 0, 1), where `∂P/∂u` vanishes.
//!
//! Tessellation: `nu = segments(2π)`, `nv = segments(π)` at the quality's angle (48 × 24 at the
//! default 7.5°), at least 3 × 2. The seam u = 0/1 has duplicated vertices with u = 0 and u = 1.
//! The sphere is closed.

use std::f32::consts::{PI, TAU};

use glam::Vec3;

use super::{clamp01, tessellate_grid, Sidedness, Surface, SurfacePoint, TessQuality, TriMesh};

/// A sphere centred at the object-space origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    radius: f32,
}

impl Sphere {
    /// A sphere of the given radius (non-finite or non-positive radii become 1).
    pub fn new(radius: f32) -> Self {
        let radius = if radius.is_finite() && radius > 0.0 {
            radius
        } else {
            1.0
        };
        Self { radius }
    }

    /// The radius.
    pub fn radius(&self) -> f32 {
        self.radius
    }
}

impl Surface for Sphere {
    fn eval(&self, u: f32, v: f32) -> SurfacePoint {
        let (u, v) = (clamp01(u), clamp01(v));
        // Exact seam: u = 1 uses the trigonometry of u = 0 so seam vertices coincide bitwise.
        let (sin_phi, cos_phi) = if u >= 1.0 {
            (0.0, 1.0)
        } else {
            (TAU * u).sin_cos()
        };
        // Exact poles: sin(π) in f32 is not 0, which would leave slivers at the top pole.
        let (sin_theta, cos_theta) = if v >= 1.0 {
            (0.0, -1.0)
        } else {
            (PI * v).sin_cos()
        };
        let r = self.radius;
        let n = Vec3::new(sin_theta * cos_phi, sin_theta * sin_phi, -cos_theta);
        SurfacePoint {
            p: n * r,
            dpdu: Vec3::new(-sin_theta * sin_phi, sin_theta * cos_phi, 0.0) * (TAU * r),
            dpdv: Vec3::new(cos_theta * cos_phi, cos_theta * sin_phi, sin_theta) * (PI * r),
            n,
        }
    }

    fn tessellate(&self, quality: TessQuality) -> TriMesh {
        let nu = quality.segments_for_angle(TAU).max(3);
        let nv = quality.segments_for_angle(PI).max(2);
        tessellate_grid(self, nu, nv)
    }

    fn sidedness(&self) -> Sidedness {
        Sidedness::Closed
    }

    fn as_any(&self) -> Option<&dyn std::any::Any> {
        Some(self)
    }
}

#[cfg(test)]
mod tests {
    use super::super::test_util::{check_derivatives, check_mesh_orientation};
    use super::*;

    #[test]
    fn derivatives_and_normals() {
        let s = Sphere::new(2.0);
        check_derivatives(&s, 1e-3);
        for v in [0.0, 0.25, 0.5, 1.0] {
            let sp = s.eval(0.3, v);
            assert!((sp.p.length() - 2.0).abs() < 1e-5);
            assert!(sp.n.dot(sp.p.normalize()) > 0.99999);
        }
        assert_eq!(s.eval(0.7, 0.0).n, Vec3::new(0.0, 0.0, -1.0));
        assert!((s.eval(0.7, 1.0).n - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn tessellation_is_closed_and_close_to_the_sphere() {
        let s = Sphere::new(1.0);
        let m = s.tessellate(TessQuality::default());
        check_mesh_orientation(&m);
        // 48 × 24 grid minus the pole triangles that collapse to lines.
        assert_eq!(m.triangles.len(), 2 * 48 * 24 - 2 * 48);
        let area = m.area();
        assert!((area - 4.0 * PI).abs() / (4.0 * PI) < 0.01, "area {area}");
        assert!(s.is_closed());
    }
}
