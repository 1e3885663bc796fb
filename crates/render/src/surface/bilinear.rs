//! Bilinear patch through four corners (planes, walls, floors).
//!
//! `P(u,v) = (1−u)(1−v)·P00 + u(1−v)·P10 + (1−u)v·P01 + uv·P11`, so
//! `∂P/∂u = (1−v)(P10−P00) + v(P11−P01)`, `∂P/∂v = (1−u)(P01−P00) + u(P11−P10)` and the
//! twist `∂²P/∂u∂v = P11 − P10 − P01 + P00`.
//!
//! Tessellation: a parallelogram (zero twist) is affine in (u, v), so two triangles reproduce
//! both P and uv exactly under perspective-correct interpolation. A non-parallelogram patch
//! (planar trapezoid or twisted) is not affine; it gets a grid whose size grows with the twist
//! relative to the patch size (16 × 16 for a strongly non-affine patch), and at least enough
//! segments for the normal's turning angle. Patches are open: [`Sidedness::TwoSided`].

use glam::Vec3;

use super::{
    clamp01, normal_from_partials, tessellate_grid, Sidedness, Surface, SurfacePoint, TessQuality,
    TriMesh,
};

/// A bilinear patch; corner `Pij` sits at (u, v) = (i, j).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BilinearPatch {
    /// Corner at (u, v) = (0, 0).
    pub p00: Vec3,
    /// Corner at (1, 0).
    pub p10: Vec3,
    /// Corner at (0, 1).
    pub p01: Vec3,
    /// Corner at (1, 1).
    pub p11: Vec3,
}

impl BilinearPatch {
    /// A patch from its corners at (0,0), (1,0), (0,1), (1,1).
    pub fn new(p00: Vec3, p10: Vec3, p01: Vec3, p11: Vec3) -> Self {
        Self { p00, p10, p01, p11 }
    }

    /// A parallelogram with corner `origin` and edge vectors `edge_u` (along u) and `edge_v`.
    /// Its normal is `normalize(edge_u × edge_v)`.
    pub fn parallelogram(origin: Vec3, edge_u: Vec3, edge_v: Vec3) -> Self {
        Self::new(
            origin,
            origin + edge_u,
            origin + edge_v,
            origin + edge_u + edge_v,
        )
    }

    fn twist(&self) -> Vec3 {
        self.p11 - self.p10 - self.p01 + self.p00
    }

    fn size(&self) -> f32 {
        (self.p11 - self.p00)
            .length()
            .max((self.p10 - self.p01).length())
    }
}

impl Surface for BilinearPatch {
    fn eval(&self, u: f32, v: f32) -> SurfacePoint {
        let (u, v) = (clamp01(u), clamp01(v));
        let p = self.p00 * ((1.0 - u) * (1.0 - v))
            + self.p10 * (u * (1.0 - v))
            + self.p01 * ((1.0 - u) * v)
            + self.p11 * (u * v);
        let dpdu = (self.p10 - self.p00) * (1.0 - v) + (self.p11 - self.p01) * v;
        let dpdv = (self.p01 - self.p00) * (1.0 - u) + (self.p11 - self.p10) * u;
        let twist = self.twist();
        let n = normal_from_partials(dpdu, dpdv, twist, u, v, self.size(), || {
            // Interior neighbour: nudge towards the centre.
            let (uu, vv) = (u + (0.5 - u) * 1e-2, v + (0.5 - v) * 1e-2);
            let du = (self.p10 - self.p00) * (1.0 - vv) + (self.p11 - self.p01) * vv;
            let dv = (self.p01 - self.p00) * (1.0 - uu) + (self.p11 - self.p10) * uu;
            Some(du.cross(dv).normalize_or_zero())
        });
        SurfacePoint { p, dpdu, dpdv, n }
    }

    fn tessellate(&self, quality: TessQuality) -> TriMesh {
        let size = self.size().max(1e-30);
        let rel_twist = self.twist().length() / size;
        let n = if rel_twist < 1e-6 {
            quality.min_segments.max(1)
        } else {
            // Normal turning between opposite corners bounds the curvature; the affinity error
            // of one cell shrinks with the square of the cell count.
            let corners = [
                self.eval(0.0, 0.0).n,
                self.eval(1.0, 0.0).n,
                self.eval(0.0, 1.0).n,
                self.eval(1.0, 1.0).n,
            ];
            let turn = corners[0]
                .angle_between(corners[3])
                .max(corners[1].angle_between(corners[2]));
            let affine = (rel_twist * 256.0).sqrt().ceil() as u32;
            quality
                .segments_for_angle(turn)
                .max(affine.min(16))
                .min(quality.max_segments.max(1))
        };
        tessellate_grid(self, n, n)
    }

    fn sidedness(&self) -> Sidedness {
        Sidedness::TwoSided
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
    fn plane_is_exact_and_oriented() {
        let s = BilinearPatch::parallelogram(Vec3::ZERO, Vec3::X * 2.0, Vec3::Y * 3.0);
        let sp = s.eval(0.5, 0.5);
        assert_eq!(sp.p, Vec3::new(1.0, 1.5, 0.0));
        assert_eq!(sp.n, Vec3::Z);
        let m = s.tessellate(TessQuality::default());
        assert_eq!(m.triangles.len(), 2);
        assert!((m.area() - 6.0).abs() < 1e-5);
        check_mesh_orientation(&m);
        assert!(!s.is_closed());
    }

    #[test]
    fn twisted_patch_derivatives() {
        let s = BilinearPatch::new(Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.7));
        check_derivatives(&s, 2e-3);
        let m = s.tessellate(TessQuality::default());
        assert!(m.triangles.len() > 2);
        check_mesh_orientation(&m);
    }

    #[test]
    fn collapsed_corner_has_finite_normal() {
        // A triangle as a bilinear patch: P10 == P11 collapses the u = 1 edge.
        let s = BilinearPatch::new(Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::X);
        for (u, v) in [(1.0, 0.0), (1.0, 1.0), (1.0, 0.5), (f32::NAN, 2.0)] {
            let n = s.eval(u, v).n;
            assert!(n.is_finite() && (n.length() - 1.0).abs() < 1e-5);
            assert!(n.z > 0.99, "{n} at ({u},{v})");
        }
    }
}
