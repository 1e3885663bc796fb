//! A triangle mesh with per-vertex uv, evaluated as a parametric surface.
//!
//! Owns [`MeshSurface`]. `eval(u, v)` finds the triangle containing (u, v) through a
//! [`UvGrid`] and interpolates barycentrically; **outside every triangle it uses the nearest
//! triangle**, evaluated at its closest point to (u, v) (so P is continuous and stays on the mesh).
//!
//! Per triangle, with edges `e₁ = P₁ − P₀`, `e₂ = P₂ − P₀` and uv edges `(Δu₁, Δv₁)`, `(Δu₂, Δv₂)`,
//! `det = Δu₁Δv₂ − Δu₂Δv₁`: `∂P/∂u = (e₁Δv₂ − e₂Δv₁)/det`, `∂P/∂v = (e₂Δu₁ − e₁Δu₂)/det`
//! (constant over the triangle). The normal `n` is the barycentric interpolation of the vertex
//! normals, normalized — the smooth shading normal the mesh was authored with — falling back to
//! the face normal `normalize(e₁ × e₂)` where that interpolation vanishes. (This is the one
//! surface whose `n` is not `dpdu × dpdv`: a mesh's uv layout may be mirrored.)

use glam::{Vec2, Vec3};

use super::{clamp01, Sidedness, Surface, SurfacePoint, TessQuality, TriMesh, UvGrid};
use crate::error::SurfaceError;

/// A triangle mesh evaluated through its uv parameterization.
#[derive(Debug, Clone, PartialEq)]
pub struct MeshSurface {
    mesh: TriMesh,
    grid: UvGrid,
    dpduv: Vec<(Vec3, Vec3)>,
    face_normals: Vec<Vec3>,
    sidedness: Sidedness,
}

impl MeshSurface {
    /// Wraps a mesh; fails if it is invalid or no triangle has non-zero uv area.
    pub fn new(mesh: TriMesh, sidedness: Sidedness) -> Result<Self, SurfaceError> {
        mesh.validate().map_err(SurfaceError::Invalid)?;
        if mesh
            .positions
            .iter()
            .chain(&mesh.normals)
            .any(|p| !p.is_finite())
            || mesh.uvs.iter().any(|t| !t.is_finite())
        {
            return Err(SurfaceError::Invalid(
                "mesh has non-finite attributes".into(),
            ));
        }
        let grid = UvGrid::new(&mesh.uvs, &mesh.triangles);
        if grid.indexed_triangles() == 0 {
            return Err(SurfaceError::Invalid(
                "no triangle has non-zero uv area".into(),
            ));
        }
        let mut dpduv = Vec::with_capacity(mesh.triangles.len());
        let mut face_normals = Vec::with_capacity(mesh.triangles.len());
        for t in &mesh.triangles {
            let [p0, p1, p2] = t.map(|i| mesh.positions[i as usize]);
            let [t0, t1, t2] = t.map(|i| mesh.uvs[i as usize]);
            let (e1, e2) = (p1 - p0, p2 - p0);
            let (d1, d2) = (t1 - t0, t2 - t0);
            let det = d1.perp_dot(d2);
            let pair = if det.abs() > 0.0 {
                ((e1 * d2.y - e2 * d1.y) / det, (e2 * d1.x - e1 * d2.x) / det)
            } else {
                (Vec3::ZERO, Vec3::ZERO)
            };
            dpduv.push(pair);
            face_normals.push(e1.cross(e2).normalize_or_zero());
        }
        Ok(Self {
            mesh,
            grid,
            dpduv,
            face_normals,
            sidedness,
        })
    }

    /// The wrapped mesh.
    pub fn mesh(&self) -> &TriMesh {
        &self.mesh
    }

    /// The triangle (u, v) maps to and its barycentrics (nearest triangle outside the mesh).
    pub fn locate(&self, u: f32, v: f32) -> Option<(u32, [f32; 3])> {
        self.grid.nearest(Vec2::new(clamp01(u), clamp01(v)))
    }
}

impl Surface for MeshSurface {
    fn eval(&self, u: f32, v: f32) -> SurfacePoint {
        let Some((tri, b)) = self.locate(u, v) else {
            // Unreachable after construction (at least one triangle is indexed); stay finite.
            return SurfacePoint {
                p: Vec3::ZERO,
                dpdu: Vec3::X,
                dpdv: Vec3::Y,
                n: Vec3::Z,
            };
        };
        let t = self.mesh.triangles[tri as usize].map(|i| i as usize);
        let p = self.mesh.positions[t[0]] * b[0]
            + self.mesh.positions[t[1]] * b[1]
            + self.mesh.positions[t[2]] * b[2];
        let ns = self.mesh.normals[t[0]] * b[0]
            + self.mesh.normals[t[1]] * b[1]
            + self.mesh.normals[t[2]] * b[2];
        let face = self.face_normals[tri as usize];
        let n = if ns.length() > 1e-6 {
            ns.normalize()
        } else if face != Vec3::ZERO {
            face
        } else {
            Vec3::Z
        };
        let (dpdu, dpdv) = self.dpduv[tri as usize];
        SurfacePoint { p, dpdu, dpdv, n }
    }

    /// The mesh itself (already a tessellation; `quality` is ignored).
    fn tessellate(&self, _quality: TessQuality) -> TriMesh {
        self.mesh.clone()
    }

    fn sidedness(&self) -> Sidedness {
        self.sidedness
    }
}

#[cfg(test)]
mod tests {
    use super::super::{BilinearPatch, Sphere};
    use super::*;

    #[test]
    fn mesh_of_a_plane_reproduces_the_plane() {
        let patch = BilinearPatch::new(
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(2.0, 1.0, 0.0),
        );
        let s = MeshSurface::new(
            patch.tessellate(TessQuality::default()),
            Sidedness::TwoSided,
        )
        .unwrap();
        for (u, v) in [(0.1, 0.2), (0.5, 0.5), (0.9, 0.05)] {
            let a = s.eval(u, v);
            let b = patch.eval(u, v);
            assert!((a.p - b.p).length() < 1e-5);
            assert!((a.dpdu - b.dpdu).length() < 1e-5 && (a.dpdv - b.dpdv).length() < 1e-5);
            assert!((a.n - b.n).length() < 1e-5);
        }
    }

    #[test]
    fn mesh_of_a_sphere_approximates_the_sphere() {
        let sphere = Sphere::new(1.0);
        let s =
            MeshSurface::new(sphere.tessellate(TessQuality::default()), Sidedness::Closed).unwrap();
        for k in 0..50 {
            let (u, v) = (
                (k as f32 * 0.377).fract(),
                0.05 + 0.9 * (k as f32 * 0.613).fract(),
            );
            let a = s.eval(u, v);
            let b = sphere.eval(u, v);
            assert!((a.p - b.p).length() < 0.01, "({u},{v})");
            assert!(a.n.dot(b.n) > 0.999);
        }
        assert!(s.is_closed());
    }

    #[test]
    fn outside_uvs_use_the_nearest_triangle() {
        // One triangle covering the lower-left half of uv space.
        let mesh = TriMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: vec![Vec3::Z; 3],
            uvs: vec![Vec2::ZERO, Vec2::X, Vec2::Y],
            triangles: vec![[0, 1, 2]],
        };
        let s = MeshSurface::new(mesh, Sidedness::TwoSided).unwrap();
        let sp = s.eval(1.0, 1.0);
        assert!(
            (sp.p - Vec3::new(0.5, 0.5, 0.0)).length() < 1e-5,
            "{}",
            sp.p
        );
        assert!((s.eval(f32::NAN, 0.5).p - Vec3::new(0.0, 0.5, 0.0)).length() < 1e-5);
    }

    #[test]
    fn invalid_meshes_are_rejected() {
        let mut mesh = TriMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            normals: vec![Vec3::Z; 3],
            uvs: vec![Vec2::ZERO; 3],
            triangles: vec![[0, 1, 2]],
        };
        assert!(MeshSurface::new(mesh.clone(), Sidedness::TwoSided).is_err());
        mesh.triangles = vec![[0, 1, 5]];
        assert!(MeshSurface::new(mesh, Sidedness::TwoSided).is_err());
    }
}
