//! RIB polygons (`Polygon`, `PointsPolygons`, `PointsGeneralPolygons`) as one uv-parameterized
//! triangle mesh ([`MeshSurface`]).
//!
//! A shadermap needs a (u, v) over the object: with `"st"` (per vertex or per face corner)
//! that is (s, t), clamped to [0, 1]; without it each polygon gets its own cell of a square
//! atlas (⌈√faces⌉ cells a side, a 5 % margin each) and is projected onto its own plane there,
//! keeping its aspect, so no two polygons share texels. Each polygon is triangulated by ear
//! clipping in its plane (concave outlines are fine; holes of a general polygon are filled,
//! the caller warns). Vertex normals are the polygon's Newell normal (flat shading).

use glam::{Vec2, Vec3};
use render::surface::{MeshSurface, Sidedness, TriMesh};

/// Most corners of one polygon (ear clipping is quadratic in them).
pub const MAX_POLYGON_CORNERS: usize = 1 << 12;

/// Texture coordinates of a polygon set.
pub enum St<'a> {
    /// None given: the atlas.
    None,
    /// One (s, t) per point.
    PerPoint(&'a [f32]),
    /// One (s, t) per face corner, in corner order.
    PerCorner(&'a [f32]),
}

/// Newell's normal of a loop (unnormalized; zero for a degenerate loop).
fn newell(p: &[Vec3]) -> Vec3 {
    let mut n = Vec3::ZERO;
    for k in 0..p.len() {
        let (a, b) = (p[k], p[(k + 1) % p.len()]);
        n += Vec3::new(
            (a.y - b.y) * (a.z + b.z),
            (a.z - b.z) * (a.x + b.x),
            (a.x - b.x) * (a.y + b.y),
        );
    }
    n
}

/// Ear-clipping triangulation of a simple polygon given counter-clockwise in 2-D; returns
/// triangles as indices into `q`.
fn ear_clip(q: &[Vec2]) -> Vec<[usize; 3]> {
    let mut idx: Vec<usize> = (0..q.len()).collect();
    let mut out = Vec::with_capacity(q.len().saturating_sub(2));
    let cross = |a: Vec2, b: Vec2, c: Vec2| (b - a).perp_dot(c - a);
    while idx.len() > 3 {
        let n = idx.len();
        let ear = (0..n).find(|&k| {
            let (a, b, c) = (q[idx[(k + n - 1) % n]], q[idx[k]], q[idx[(k + 1) % n]]);
            if cross(a, b, c) <= 0.0 {
                return false;
            }
            idx.iter().all(|&m| {
                let p = q[m];
                p == a
                    || p == b
                    || p == c
                    || !(cross(a, b, p) >= 0.0 && cross(b, c, p) >= 0.0 && cross(c, a, p) >= 0.0)
            })
        });
        // No ear (degenerate or self-intersecting input): take the next corner anyway.
        let k = ear.unwrap_or(1);
        out.push([idx[(k + n - 1) % n], idx[k], idx[(k + 1) % n]]);
        idx.remove(k);
    }
    if idx.len() == 3 {
        out.push([idx[0], idx[1], idx[2]]);
    }
    out
}

/// The mesh of `faces` (each a list of point indices, the outline) over `points`.
pub fn polygon_surface(
    points: &[Vec3],
    faces: &[&[u32]],
    st: St<'_>,
) -> Result<MeshSurface, String> {
    let cells = (faces.len() as f32).sqrt().ceil().max(1.0) as usize;
    let mut mesh = TriMesh::default();
    let mut corner = 0usize;
    for (f, face) in faces.iter().enumerate() {
        if face.len() > MAX_POLYGON_CORNERS {
            return Err(format!(
                "a polygon has {} corners, more than {MAX_POLYGON_CORNERS}",
                face.len()
            ));
        }
        let p: Vec<Vec3> = face.iter().map(|&i| points[i as usize]).collect();
        let normal = newell(&p);
        if normal.length() <= 0.0 || !normal.is_finite() {
            corner += face.len();
            continue; // A degenerate polygon covers nothing.
        }
        let n = normal.normalize();
        // A basis of the polygon's plane with e1 × e2 = n, so its outline is counter-clockwise.
        let e1 = (p[1] - p[0])
            .reject_from(n)
            .try_normalize()
            .unwrap_or_else(|| n.any_orthonormal_vector());
        let e2 = n.cross(e1);
        let q: Vec<Vec2> = p
            .iter()
            .map(|x| Vec2::new((*x - p[0]).dot(e1), (*x - p[0]).dot(e2)))
            .collect();
        let uv: Vec<Vec2> = match st {
            St::PerPoint(st) => face
                .iter()
                .map(|&i| Vec2::new(st[2 * i as usize], st[2 * i as usize + 1]))
                .collect::<Vec<_>>(),
            St::PerCorner(st) => (0..face.len())
                .map(|k| Vec2::new(st[2 * (corner + k)], st[2 * (corner + k) + 1]))
                .collect::<Vec<_>>(),
            St::None => {
                let lo = q.iter().fold(Vec2::splat(f32::MAX), |a, b| a.min(*b));
                let hi = q.iter().fold(Vec2::splat(f32::MIN), |a, b| a.max(*b));
                let extent = (hi - lo).max_element().max(f32::MIN_POSITIVE);
                let cell = Vec2::new((f % cells) as f32, (f / cells) as f32);
                q.iter()
                    .map(|x| (cell + Vec2::splat(0.05) + (*x - lo) / extent * 0.9) / cells as f32)
                    .collect()
            }
        }
        .into_iter()
        .map(|t| t.clamp(Vec2::ZERO, Vec2::ONE))
        .collect();
        let base = mesh.positions.len() as u32;
        mesh.positions.extend_from_slice(&p);
        mesh.normals.extend(std::iter::repeat_n(n, p.len()));
        mesh.uvs.extend_from_slice(&uv);
        for t in ear_clip(&q) {
            mesh.triangles.push(t.map(|k| base + k as u32));
        }
        corner += face.len();
    }
    if mesh.triangles.is_empty() {
        return Err("every polygon is degenerate (zero area)".into());
    }
    MeshSurface::new(mesh, Sidedness::TwoSided).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use render::surface::Surface;

    #[test]
    fn a_concave_polygon_is_covered_exactly() {
        // An L shape: area 3.
        let p = [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(2.0, 1.0, 0.0),
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::new(1.0, 2.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
        ];
        let face: Vec<u32> = (0..6).collect();
        let s = polygon_surface(&p, &[&face], St::None).unwrap();
        let mesh = s.tessellate(Default::default());
        assert!((mesh.area() - 3.0).abs() < 1e-4, "{}", mesh.area());
        // Every point of the surface is on the polygon's plane, facing +z.
        let sp = s.eval(0.3, 0.3);
        assert!(sp.p.z.abs() < 1e-6 && sp.n.z > 0.99);
    }

    #[test]
    fn two_faces_get_their_own_atlas_cells_and_st_is_used_when_given() {
        let p = [
            Vec3::ZERO,
            Vec3::X,
            Vec3::new(1.0, 1.0, 0.0),
            Vec3::Y,
            Vec3::new(0.0, 0.0, 1.0),
        ];
        let (a, b): (&[u32], &[u32]) = (&[0, 1, 2, 3], &[0, 4, 1]);
        let s = polygon_surface(&p, &[a, b], St::None).unwrap();
        let m = s.tessellate(Default::default());
        assert!(m.uvs.iter().all(|t| t.x <= 1.0 && t.y <= 1.0));
        assert!(m.uvs[..4].iter().all(|t| t.x < 0.5) && m.uvs[4..].iter().all(|t| t.x > 0.5));
        let st = [0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0];
        let s = polygon_surface(&p[..4], &[a], St::PerPoint(&st)).unwrap();
        assert!((s.eval(0.5, 0.5).p - Vec3::new(0.5, 0.5, 0.0)).length() < 1e-5);
    }
}
