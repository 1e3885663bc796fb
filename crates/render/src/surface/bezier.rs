//! Bicubic Bézier patch (the Utah teapot is 32 of them).
//!
//! Control points `cp[i][j]`, i, j ∈ 0..4: **u runs along j, v along i**, matching the teapot
//! data file. `P(u,v) = Σᵢ Σⱼ Bᵢ(v)·Bⱼ(u)·cp[i][j]` with the Bernstein cubics
//! `B₀ = (1−t)³, B₁ = 3t(1−t)², B₂ = 3t²(1−t), B₃ = t³` and their derivatives
//! `B₀' = −3(1−t)², B₁' = 3(1−t)(1−3t), B₂' = 3t(2−3t), B₃' = 3t²`; the partials use B' in one
//! direction, and the twist `∂²P/∂u∂v` uses B' in both.
//!
//! Degenerate normals: where a boundary row of control points collapses to one point (teapot lid
//! apex, bottom centre) `∂P/∂u = 0` and the normal is the limit
//! `±normalize(∂²P/∂u∂v × ∂P/∂v)` (see [`normal_from_partials`]); if that is degenerate too, the
//! normal at a point nudged 10⁻³ into the interior is used.
//!
//! Tessellation: segments along u from the largest total turning angle of the four control
//! polygon rows (an upper bound on the curve's turning), along v from the four columns; at least
//! 2 per direction. Patches are open ([`Sidedness::TwoSided`]).

use glam::Vec3;

use super::{
    clamp01, normal_from_partials, polyline_turning, tessellate_grid, Sidedness, Surface,
    SurfacePoint, TessQuality, TriMesh,
};

/// A bicubic Bézier patch; `cp[i][j]` with u along j and v along i.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BezierPatch {
    cp: [[Vec3; 4]; 4],
    scale: f32,
}

#[inline]
fn bernstein(t: f32) -> [f32; 4] {
    let s = 1.0 - t;
    [s * s * s, 3.0 * t * s * s, 3.0 * t * t * s, t * t * t]
}

#[inline]
fn bernstein_deriv(t: f32) -> [f32; 4] {
    let s = 1.0 - t;
    [
        -3.0 * s * s,
        3.0 * s * (1.0 - 3.0 * t),
        3.0 * t * (2.0 - 3.0 * t),
        3.0 * t * t,
    ]
}

impl BezierPatch {
    /// A patch from its 4 × 4 control points (`cp[i][j]`, u along j, v along i).
    pub fn new(cp: [[Vec3; 4]; 4]) -> Self {
        let mut lo = Vec3::splat(f32::INFINITY);
        let mut hi = Vec3::splat(f32::NEG_INFINITY);
        for p in cp.iter().flatten() {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let scale = (hi - lo).length();
        let scale = if scale.is_finite() && scale > 0.0 {
            scale
        } else {
            1.0
        };
        Self { cp, scale }
    }

    /// The control points.
    pub fn control_points(&self) -> &[[Vec3; 4]; 4] {
        &self.cp
    }

    /// Position, ∂P/∂u, ∂P/∂v and ∂²P/∂u∂v at (u, v) (no clamping).
    #[inline]
    fn partials(&self, u: f32, v: f32) -> (Vec3, Vec3, Vec3, Vec3) {
        let (bu, du) = (bernstein(u), bernstein_deriv(u));
        let (bv, dv) = (bernstein(v), bernstein_deriv(v));
        let mut p = Vec3::ZERO;
        let mut pu = Vec3::ZERO;
        let mut pv = Vec3::ZERO;
        let mut puv = Vec3::ZERO;
        for i in 0..4 {
            // Row i is a cubic in u; combine it with the v weights.
            let mut row = Vec3::ZERO;
            let mut row_u = Vec3::ZERO;
            for j in 0..4 {
                row += self.cp[i][j] * bu[j];
                row_u += self.cp[i][j] * du[j];
            }
            p += row * bv[i];
            pu += row_u * bv[i];
            pv += row * dv[i];
            puv += row_u * dv[i];
        }
        (p, pu, pv, puv)
    }
}

impl Surface for BezierPatch {
    fn eval(&self, u: f32, v: f32) -> SurfacePoint {
        let (u, v) = (clamp01(u), clamp01(v));
        let (p, dpdu, dpdv, puv) = self.partials(u, v);
        let n = normal_from_partials(dpdu, dpdv, puv, u, v, self.scale, || {
            let (uu, vv) = (u + (0.5 - u) * 2e-3, v + (0.5 - v) * 2e-3);
            let (_, a, b, _) = self.partials(uu, vv);
            Some(a.cross(b).normalize_or_zero())
        });
        SurfacePoint { p, dpdu, dpdv, n }
    }

    fn tessellate(&self, quality: TessQuality) -> TriMesh {
        let rows = (0..4)
            .map(|i| polyline_turning(&self.cp[i]))
            .fold(0.0f32, f32::max);
        let cols = (0..4)
            .map(|j| {
                polyline_turning(&[self.cp[0][j], self.cp[1][j], self.cp[2][j], self.cp[3][j]])
            })
            .fold(0.0f32, f32::max);
        let nu = quality.segments_for_angle(rows).max(2);
        let nv = quality.segments_for_angle(cols).max(2);
        tessellate_grid(self, nu, nv)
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

    fn wavy() -> BezierPatch {
        let mut cp = [[Vec3::ZERO; 4]; 4];
        for (i, row) in cp.iter_mut().enumerate() {
            for (j, p) in row.iter_mut().enumerate() {
                let z = if (i + j) % 2 == 0 { 0.3 } else { -0.2 };
                *p = Vec3::new(j as f32, i as f32, z);
            }
        }
        BezierPatch::new(cp)
    }

    #[test]
    fn corners_interpolate_control_points() {
        let s = wavy();
        assert!((s.eval(0.0, 0.0).p - s.cp[0][0]).length() < 1e-6);
        assert!((s.eval(1.0, 0.0).p - s.cp[0][3]).length() < 1e-6);
        assert!((s.eval(0.0, 1.0).p - s.cp[3][0]).length() < 1e-6);
        assert!((s.eval(1.0, 1.0).p - s.cp[3][3]).length() < 1e-6);
    }

    #[test]
    fn derivatives_match_differences() {
        check_derivatives(&wavy(), 2e-3);
        check_mesh_orientation(&wavy().tessellate(TessQuality::default()));
    }

    #[test]
    fn flat_patch_reproduces_bilinear_plane() {
        let mut cp = [[Vec3::ZERO; 4]; 4];
        for (i, row) in cp.iter_mut().enumerate() {
            for (j, p) in row.iter_mut().enumerate() {
                *p = Vec3::new(j as f32 / 3.0, i as f32 / 3.0, 0.0);
            }
        }
        let s = BezierPatch::new(cp);
        let sp = s.eval(0.25, 0.6);
        assert!((sp.p - Vec3::new(0.25, 0.6, 0.0)).length() < 1e-6);
        assert!((sp.dpdu - Vec3::X).length() < 1e-5 && (sp.dpdv - Vec3::Y).length() < 1e-5);
        assert_eq!(sp.n, Vec3::Z);
    }

    #[test]
    fn collapsed_row_uses_limit_normal() {
        // A dome quarter: row 0 collapsed to the apex, row 1 level with it (smooth apex), rows
        // spreading outwards and down. u turns counter-clockwise, v runs outwards, so
        // dPdu × dPdv points down (−z) and the limit normal at the apex must be −z.
        let heights = [1.0, 1.0, 0.8, 0.5];
        let mut cp = [[Vec3::ZERO; 4]; 4];
        for (i, row) in cp.iter_mut().enumerate() {
            for (j, p) in row.iter_mut().enumerate() {
                let a = std::f32::consts::FRAC_PI_2 * j as f32 / 3.0;
                let r = i as f32 / 3.0;
                *p = Vec3::new(r * a.cos(), r * a.sin(), heights[i]);
            }
        }
        let s = BezierPatch::new(cp);
        assert!(s.eval(0.5, 0.5).n.z < 0.0);
        for u in [0.0, 0.3, 1.0] {
            let sp = s.eval(u, 0.0);
            assert!(sp.dpdu.length() < 1e-6);
            assert!((sp.n + Vec3::Z).length() < 1e-4, "{}", sp.n);
            // Continuous with the interior.
            assert!(sp.n.dot(s.eval(u, 1e-3).n) > 0.999);
        }
    }
}
