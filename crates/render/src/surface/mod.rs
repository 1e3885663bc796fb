//! Parametric surfaces in their reference (object) pose, and their tessellation.
//!
//! Owns the [`Surface`] trait, [`SurfacePoint`], [`TriMesh`], [`TessQuality`], [`Sidedness`] and
//! the helpers every surface shares: degenerate-normal handling ([`normal_from_partials`]) and
//! regular-grid tessellation ([`tessellate_grid`]). One file per surface kind lives beside this
//! one: [`bilinear`], [`sphere`], the RISpec quadrics ([`quadric`]), [`revolution`], [`bezier`] (and crack-free sets of them, [`patch_set`]), [`teapot`], [`mesh`] (with its uv-space index [`uv_grid`]).
//!
//! Contract of [`Surface::eval`] (the static phase calls it once per shadermap texel, so it is a
//! hot path: no allocation, no `Result`, no panic):
//! - `u`, `v` are clamped to [0, 1]; a NaN coordinate is treated as 0.
//! - `p`, `dpdu`, `dpdv` are the position and its exact partial derivatives in object space.
//! - `n = normalize(dpdu × dpdv)` where that cross product is non-degenerate. Where it vanishes
//!   (a collapsed patch edge, a pole), `n` is the *limit normal* approached from the interior
//!   (see [`normal_from_partials`]); it is always finite and unit length, never NaN.
//!
//! Contract of [`Surface::tessellate`]: vertices carry `P`, `N` (the same `n` as `eval`) and uv;
//! triangles wind counter-clockwise seen from the side `n` points to, so the geometric normal
//! `(P1−P0)×(P2−P0)` agrees with `dpdu × dpdv`. Closed surfaces may be back-face culled.

pub mod bezier;
pub mod bilinear;
pub mod mesh;
pub mod patch_set;
pub mod quadric;
pub mod revolution;
pub mod sphere;
pub mod teapot;
pub mod uv_grid;

use glam::{Vec2, Vec3};

pub use bezier::BezierPatch;
pub use bilinear::BilinearPatch;
pub use mesh::MeshSurface;
pub use patch_set::tessellate_patch_set;
pub use quadric::{Quadric, QuadricKind};
pub use revolution::{Profile, ProfileKind, SurfaceOfRevolution};
pub use sphere::Sphere;
pub use teapot::{
    load_bezier_patches, parse_bezier_patches, teapot_patches, TeapotPatches, TEAPOT_DATA,
};
pub use uv_grid::UvGrid;

/// A point on a surface with its first derivatives, in object space.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// Position P(u, v).
    pub p: Vec3,
    /// ∂P/∂u.
    pub dpdu: Vec3,
    /// ∂P/∂v.
    pub dpdv: Vec3,
    /// Unit normal `normalize(dpdu × dpdv)`, or its limit where that is degenerate.
    pub n: Vec3,
}

/// Whether the back side of a surface can ever be seen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sidedness {
    /// A closed, consistently oriented surface: back faces are hidden and may be culled.
    Closed,
    /// An open surface: both sides are visible; the rasterizer flips normals on back faces.
    TwoSided,
}

/// How finely to tessellate: the largest angle (degrees) one segment may turn through, with
/// bounds on segments per parametric direction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TessQuality {
    /// Maximum turning angle per segment in degrees (smaller is finer). Default 7.5°.
    pub max_angle_deg: f32,
    /// Minimum segments per direction (≥ 1).
    pub min_segments: u32,
    /// Maximum segments per direction.
    pub max_segments: u32,
}

impl Default for TessQuality {
    fn default() -> Self {
        Self {
            max_angle_deg: 7.5,
            min_segments: 1,
            max_segments: 256,
        }
    }
}

impl TessQuality {
    /// Number of segments to span a total turning angle of `angle_rad` radians, within bounds.
    pub fn segments_for_angle(&self, angle_rad: f32) -> u32 {
        let step = self.max_angle_deg.clamp(0.1, 90.0).to_radians();
        let lo = self.min_segments.max(1);
        let hi = self.max_segments.max(lo);
        let n = if angle_rad.is_finite() {
            (angle_rad.max(0.0) / step).ceil() as u32
        } else {
            hi
        };
        n.clamp(lo, hi)
    }
}

/// An indexed triangle mesh with per-vertex attributes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TriMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Unit vertex normals (same length as `positions`).
    pub normals: Vec<Vec3>,
    /// Vertex (u, v) (same length as `positions`).
    pub uvs: Vec<Vec2>,
    /// Triangles as vertex indices, counter-clockwise seen from the normal side.
    pub triangles: Vec<[u32; 3]>,
}

impl TriMesh {
    /// Checks that attribute arrays agree in length and indices are in range.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.positions.len();
        if self.normals.len() != n || self.uvs.len() != n {
            return Err(format!(
                "attribute arrays differ in length: {} positions, {} normals, {} uvs",
                n,
                self.normals.len(),
                self.uvs.len()
            ));
        }
        if self
            .positions
            .iter()
            .chain(&self.normals)
            .any(|p| !p.is_finite())
            || self.uvs.iter().any(|t| !t.is_finite())
        {
            return Err("mesh has non-finite vertex attributes".to_string());
        }
        if let Some((t, _)) = self
            .triangles
            .iter()
            .enumerate()
            .find(|(_, tri)| tri.iter().any(|&i| i as usize >= n))
        {
            return Err(format!("triangle {t} indexes a vertex beyond {n}"));
        }
        Ok(())
    }

    /// Sum of triangle areas (triangles with out-of-range indices are skipped).
    pub fn area(&self) -> f32 {
        self.triangles
            .iter()
            .filter_map(|t| {
                let [a, b, c] = [t[0], t[1], t[2]].map(|i| self.positions.get(i as usize).copied());
                Some(0.5 * (b? - a?).cross(c? - a?).length())
            })
            .sum()
    }
}

/// A parametric surface over (u, v) ∈ [0, 1]², in its reference (object) pose.
pub trait Surface: Send + Sync {
    /// Position, partial derivatives and normal at (u, v). See the module doc for the contract.
    fn eval(&self, u: f32, v: f32) -> SurfacePoint;

    /// A triangle mesh approximating the surface (see the module doc for winding and attributes).
    fn tessellate(&self, quality: TessQuality) -> TriMesh;

    /// Whether back faces can be culled.
    fn sidedness(&self) -> Sidedness;

    /// `true` for [`Sidedness::Closed`].
    fn is_closed(&self) -> bool {
        self.sidedness() == Sidedness::Closed
    }

    /// The concrete surface, for code that writes scenes out (the RIB exporter); `None` for a
    /// surface that does not say what it is.
    fn as_any(&self) -> Option<&dyn std::any::Any> {
        None
    }
}

/// Clamps a parameter to [0, 1], mapping NaN to 0.
#[inline]
pub fn clamp01(x: f32) -> f32 {
    if x.is_nan() {
        0.0
    } else {
        x.clamp(0.0, 1.0)
    }
}

/// Relative threshold below which `|dpdu × dpdv|` counts as degenerate.
const DEGENERATE_REL: f32 = 1e-6;

/// The unit normal from partial derivatives, with the limit normal where they are degenerate.
///
/// Steps:
/// 1. `n = dpdu × dpdv` if `|n| > 1e-6·(|dpdu|·|dpdv| + scale²)`, where `scale` is a length
///    typical of the surface (so a vanishing derivative counts as degenerate).
/// 2. Collapsed u-edge (`dpdu ≈ 0`, e.g. a patch row collapsed to a pole at v = 0): near the
///    edge `dpdu(u, v₀+ε) ≈ ε·d²P/dudv`, so the limit is `±normalize(d²P/dudv × dpdv)`, with
///    the plus sign approaching from v > v₀ (v < ½) and minus from v < v₀ (v ≥ ½).
///    Symmetrically a collapsed v-edge uses `±normalize(dpdu × d²P/dudv)`, plus for u < ½.
/// 3. Otherwise `neighbour()` — typically the normal a little way into the patch interior.
/// 4. Last resort: +z. The result is always finite and unit length.
pub fn normal_from_partials(
    dpdu: Vec3,
    dpdv: Vec3,
    d2pdudv: Vec3,
    u: f32,
    v: f32,
    scale: f32,
    neighbour: impl FnOnce() -> Option<Vec3>,
) -> Vec3 {
    let s2 = scale * scale;
    let threshold = |a: Vec3, b: Vec3| DEGENERATE_REL * (a.length() * b.length() + s2);
    let n = dpdu.cross(dpdv);
    if n.is_finite() && n.length() > threshold(dpdu, dpdv) {
        return n.normalize();
    }
    let tiny = 1e-4 * scale.max(1e-12);
    if dpdu.length() <= tiny {
        let sign = if v < 0.5 { 1.0 } else { -1.0 };
        let m = d2pdudv.cross(dpdv) * sign;
        if m.is_finite() && m.length() > threshold(d2pdudv, dpdv) {
            return m.normalize();
        }
    }
    if dpdv.length() <= tiny {
        let sign = if u < 0.5 { 1.0 } else { -1.0 };
        let m = dpdu.cross(d2pdudv) * sign;
        if m.is_finite() && m.length() > threshold(dpdu, d2pdudv) {
            return m.normalize();
        }
    }
    match neighbour() {
        Some(m) if m.is_finite() && m.length() > 0.5 => m.normalize(),
        _ => Vec3::Z,
    }
}

/// Tessellates a surface on a regular `nu × nv` grid of (u, v); see [`tessellate_params`].
pub fn tessellate_grid(surface: &dyn Surface, nu: u32, nv: u32) -> TriMesh {
    let nu = nu.max(1);
    let nv = nv.max(1);
    let us: Vec<f32> = (0..=nu).map(|i| i as f32 / nu as f32).collect();
    let vs: Vec<f32> = (0..=nv).map(|j| j as f32 / nv as f32).collect();
    tessellate_params(surface, &us, &vs)
}

/// Tessellates a surface on the grid of parameter values `us × vs` (each increasing, ≥ 2 values).
///
/// Vertex (i, j) is `eval(us[i], vs[j])` at index `j·us.len() + i`; each grid cell becomes the
/// two triangles (00, 10, 11) and (00, 11, 01), which wind counter-clockwise around
/// `dpdu × dpdv`. Triangles collapsed to a line or point (at poles) are dropped.
pub fn tessellate_params(surface: &dyn Surface, us: &[f32], vs: &[f32]) -> TriMesh {
    let (nu, nv) = (us.len(), vs.len());
    let count = nu * nv;
    let mut mesh = TriMesh {
        positions: Vec::with_capacity(count),
        normals: Vec::with_capacity(count),
        uvs: Vec::with_capacity(count),
        triangles: Vec::with_capacity(2 * count),
    };
    for &v in vs {
        for &u in us {
            let sp = surface.eval(u, v);
            mesh.positions.push(sp.p);
            mesh.normals.push(sp.n);
            mesh.uvs.push(Vec2::new(clamp01(u), clamp01(v)));
        }
    }
    let idx = |i: usize, j: usize| (j * nu + i) as u32;
    for j in 0..nv.saturating_sub(1) {
        for i in 0..nu.saturating_sub(1) {
            let (a, b, c, d) = (idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1));
            for tri in [[a, b, c], [a, c, d]] {
                let [p0, p1, p2] = tri.map(|k| mesh.positions[k as usize]);
                let area2 = (p1 - p0).cross(p2 - p0).length();
                let scale = (p1 - p0).length().max((p2 - p0).length());
                if area2 > 1e-6 * scale * scale {
                    mesh.triangles.push(tri);
                }
            }
        }
    }
    mesh
}

/// Sum of the angles between consecutive edges of a polyline (its total turning), radians.
pub fn polyline_turning(points: &[Vec3]) -> f32 {
    let mut total = 0.0;
    let mut previous: Option<Vec3> = None;
    for w in points.windows(2) {
        let d = w[1] - w[0];
        if d.length_squared() <= 0.0 {
            continue;
        }
        if let Some(p) = previous {
            total += p.angle_between(d);
        }
        previous = Some(d);
    }
    total
}

#[cfg(test)]
pub(crate) mod test_util {
    //! Shared checks for surface tests: derivatives by central differences, normal agreement.
    use super::*;

    /// Checks `dpdu`, `dpdv` against central differences and `n` against their cross product
    /// at a grid of interior points.
    pub fn check_derivatives(s: &dyn Surface, tol: f32) {
        let h = 1e-3;
        for i in 1..10 {
            for j in 1..10 {
                let (u, v) = (i as f32 / 10.0, j as f32 / 10.0);
                let sp = s.eval(u, v);
                let fu = (s.eval(u + h, v).p - s.eval(u - h, v).p) / (2.0 * h);
                let fv = (s.eval(u, v + h).p - s.eval(u, v - h).p) / (2.0 * h);
                let scale = 1.0 + sp.dpdu.length().max(sp.dpdv.length());
                assert!(
                    (fu - sp.dpdu).length() < tol * scale,
                    "dpdu at ({u},{v}): {} vs {fu}",
                    sp.dpdu
                );
                assert!(
                    (fv - sp.dpdv).length() < tol * scale,
                    "dpdv at ({u},{v}): {} vs {fv}",
                    sp.dpdv
                );
                let c = sp.dpdu.cross(sp.dpdv);
                if c.length() > 1e-3 {
                    assert!(c.normalize().dot(sp.n) > 0.999, "normal at ({u},{v})");
                }
                assert!((sp.n.length() - 1.0).abs() < 1e-4);
            }
        }
    }

    /// Checks mesh validity and that triangle winding agrees with vertex normals.
    pub fn check_mesh_orientation(mesh: &TriMesh) {
        mesh.validate().unwrap();
        assert!(!mesh.triangles.is_empty());
        let mut agree = 0usize;
        for t in &mesh.triangles {
            let [a, b, c] = t.map(|i| i as usize);
            let ng = (mesh.positions[b] - mesh.positions[a])
                .cross(mesh.positions[c] - mesh.positions[a]);
            let n = mesh.normals[a] + mesh.normals[b] + mesh.normals[c];
            if ng.dot(n) > 0.0 {
                agree += 1;
            }
        }
        assert!(
            agree * 100 >= mesh.triangles.len() * 99,
            "{agree} of {} triangles agree with their normals",
            mesh.triangles.len()
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limit_normal_of_collapsed_row() {
        // A cone apex at v = 0: P = v·(cos 2πu, sin 2πu, -1) has dpdu = 0 at v = 0.
        let u = 0.3f32;
        let a = std::f32::consts::TAU * u;
        let dpdv = Vec3::new(a.cos(), a.sin(), -1.0);
        let d2 = std::f32::consts::TAU * Vec3::new(-a.sin(), a.cos(), 0.0);
        let n = normal_from_partials(Vec3::ZERO, dpdv, d2, u, 0.0, 1.0, || None);
        let interior = (d2 * 0.01).cross(dpdv).normalize();
        assert!(n.dot(interior) > 0.9999, "{n} vs {interior}");
    }

    #[test]
    fn fully_degenerate_input_gives_finite_unit_normal() {
        let n = normal_from_partials(Vec3::ZERO, Vec3::ZERO, Vec3::ZERO, 0.0, 0.0, 1.0, || None);
        assert_eq!(n, Vec3::Z);
        let n = normal_from_partials(Vec3::NAN, Vec3::X, Vec3::ZERO, 0.0, 0.0, 1.0, || {
            Some(Vec3::X * 3.0)
        });
        assert_eq!(n, Vec3::X);
    }

    #[test]
    fn segments_respect_bounds() {
        let q = TessQuality::default();
        assert_eq!(q.segments_for_angle(std::f32::consts::TAU), 48);
        assert_eq!(q.segments_for_angle(0.0), 1);
        assert_eq!(q.segments_for_angle(f32::NAN), 256);
        assert_eq!(clamp01(f32::NAN), 0.0);
        assert_eq!(clamp01(2.0), 1.0);
    }
}
