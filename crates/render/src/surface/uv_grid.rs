//! Uniform grid over triangles in (u, v) space: point location and nearest-triangle queries.
//!
//! Owns [`UvGrid`], the acceleration structure behind `MeshSurface::eval` ([`super::MeshSurface`]). The grid
//! covers the bounding box of the triangles' uv coordinates with `res_u × res_v` cells
//! (`res ≈ √(triangle count)` per axis, at most 1024), and stores for each cell the triangles
//! whose uv bounding box overlaps it, in compressed rows (`cell_start`, `cell_tris`).
//!
//! Queries (allocation-free, deterministic):
//! - [`UvGrid::locate`]: the first triangle (lowest index in the cell) containing the point,
//!   barycentric coordinates within a tolerance of 10⁻⁶;
//! - [`UvGrid::nearest`]: the triangle whose closest point is nearest, found by searching rings
//!   of cells outwards until no unvisited cell can hold a closer triangle; ties go to the lower
//!   triangle index. The barycentrics returned are those of the closest point (all in [0, 1]).
//!
//! Triangles with (near) zero uv area cannot be located and are left out of the grid.

use glam::Vec2;

/// A triangle index and barycentric coordinates `(b0, b1, b2)`, summing to 1.
pub type UvHit = (u32, [f32; 3]);

/// Uniform grid index over uv triangles.
#[derive(Debug, Clone, PartialEq)]
pub struct UvGrid {
    lo: Vec2,
    cell: Vec2,
    res_u: usize,
    res_v: usize,
    cell_start: Vec<u32>,
    cell_tris: Vec<u32>,
    tri_uv: Vec<[Vec2; 3]>,
    /// Number of triangles indexed (non-degenerate in uv).
    indexed: usize,
}

const BARY_EPS: f32 = 1e-6;

fn barycentric(p: Vec2, t: &[Vec2; 3]) -> Option<[f32; 3]> {
    let e1 = t[1] - t[0];
    let e2 = t[2] - t[0];
    let det = e1.perp_dot(e2);
    if det.abs() <= f32::EPSILON * e1.length_squared().max(e2.length_squared()) || !det.is_finite()
    {
        return None;
    }
    let d = p - t[0];
    let b1 = d.perp_dot(e2) / det;
    let b2 = e1.perp_dot(d) / det;
    Some([1.0 - b1 - b2, b1, b2])
}

fn closest_on_segment(p: Vec2, a: Vec2, b: Vec2) -> (Vec2, f32) {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (a + ab * t, t)
}

/// Closest point of triangle `t` to `p`: squared distance and its barycentrics.
fn closest_on_triangle(p: Vec2, t: &[Vec2; 3]) -> (f32, [f32; 3]) {
    if let Some(b) = barycentric(p, t) {
        if b.iter().all(|&x| x >= -BARY_EPS) {
            return (0.0, b);
        }
    }
    let mut best = (f32::INFINITY, [1.0, 0.0, 0.0]);
    for k in 0..3 {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        let (q, s) = closest_on_segment(p, a, b);
        let d2 = (q - p).length_squared();
        if d2 < best.0 {
            let mut bary = [0.0; 3];
            bary[k] = 1.0 - s;
            bary[(k + 1) % 3] = s;
            best = (d2, bary);
        }
    }
    best
}

impl UvGrid {
    /// Builds the grid over `triangles` with vertex coordinates `uvs` (indices must be in range;
    /// out-of-range triangles are skipped).
    pub fn new(uvs: &[Vec2], triangles: &[[u32; 3]]) -> Self {
        let mut tri_uv = Vec::with_capacity(triangles.len());
        let mut lo = Vec2::splat(f32::INFINITY);
        let mut hi = Vec2::splat(f32::NEG_INFINITY);
        for t in triangles {
            let corners = t.map(|i| uvs.get(i as usize).copied().unwrap_or(Vec2::NAN));
            tri_uv.push(corners);
            if corners.iter().all(|c| c.is_finite()) && barycentric(Vec2::ZERO, &corners).is_some()
            {
                for c in corners {
                    lo = lo.min(c);
                    hi = hi.max(c);
                }
            }
        }
        if !lo.is_finite() {
            lo = Vec2::ZERO;
            hi = Vec2::ONE;
        }
        let res = ((triangles.len() as f32).sqrt().ceil() as usize).clamp(1, 1024);
        let extent = (hi - lo).max(Vec2::splat(1e-12));
        let cell = extent / res as f32;
        let mut grid = Self {
            lo,
            cell,
            res_u: res,
            res_v: res,
            cell_start: Vec::new(),
            cell_tris: Vec::new(),
            tri_uv,
            indexed: 0,
        };
        // Two passes: count per cell, then fill (compressed rows).
        let mut counts = vec![0u32; res * res + 1];
        let mut ranges = Vec::with_capacity(grid.tri_uv.len());
        for t in &grid.tri_uv {
            let ok = t.iter().all(|c| c.is_finite()) && barycentric(Vec2::ZERO, t).is_some();
            let range = ok.then(|| grid.cell_range(t));
            if let Some((u0, u1, v0, v1)) = range {
                for cv in v0..=v1 {
                    for cu in u0..=u1 {
                        counts[cv * res + cu + 1] += 1;
                    }
                }
                grid.indexed += 1;
            }
            ranges.push(range);
        }
        for k in 1..counts.len() {
            counts[k] += counts[k - 1];
        }
        let mut fill = counts.clone();
        grid.cell_tris = vec![0; counts[res * res] as usize];
        for (tri, range) in ranges.iter().enumerate() {
            if let Some((u0, u1, v0, v1)) = *range {
                for cv in v0..=v1 {
                    for cu in u0..=u1 {
                        let slot = &mut fill[cv * res + cu];
                        grid.cell_tris[*slot as usize] = tri as u32;
                        *slot += 1;
                    }
                }
            }
        }
        grid.cell_start = counts;
        grid
    }

    /// Number of triangles in the index (those with non-zero uv area).
    pub fn indexed_triangles(&self) -> usize {
        self.indexed
    }

    fn cell_of(&self, p: Vec2) -> (usize, usize) {
        let c = ((p - self.lo) / self.cell).floor();
        let cu = if c.x.is_finite() {
            (c.x.max(0.0) as usize).min(self.res_u - 1)
        } else {
            0
        };
        let cv = if c.y.is_finite() {
            (c.y.max(0.0) as usize).min(self.res_v - 1)
        } else {
            0
        };
        (cu, cv)
    }

    fn cell_range(&self, t: &[Vec2; 3]) -> (usize, usize, usize, usize) {
        let lo = t[0].min(t[1]).min(t[2]);
        let hi = t[0].max(t[1]).max(t[2]);
        let (u0, v0) = self.cell_of(lo);
        let (u1, v1) = self.cell_of(hi);
        (u0, u1, v0, v1)
    }

    fn cell_triangles(&self, cu: usize, cv: usize) -> &[u32] {
        let k = cv * self.res_u + cu;
        &self.cell_tris[self.cell_start[k] as usize..self.cell_start[k + 1] as usize]
    }

    /// The lowest-index triangle containing `p`, with barycentrics; `None` outside all triangles.
    pub fn locate(&self, p: Vec2) -> Option<UvHit> {
        if !p.is_finite() {
            return None;
        }
        let (cu, cv) = self.cell_of(p);
        self.cell_triangles(cu, cv).iter().find_map(|&tri| {
            let b = barycentric(p, &self.tri_uv[tri as usize])?;
            b.iter().all(|&x| x >= -BARY_EPS).then_some((tri, b))
        })
    }

    /// The containing triangle if any, else the nearest one (closest-point barycentrics).
    /// `None` only when no triangle is indexed.
    pub fn nearest(&self, p: Vec2) -> Option<UvHit> {
        if let Some(hit) = self.locate(p) {
            return Some(hit);
        }
        if self.indexed == 0 {
            return None;
        }
        let p = if p.is_finite() { p } else { self.lo };
        let (cu, cv) = self.cell_of(p);
        // Distance from p to its clamped position in the grid bounds bounds the ring search.
        let clamped = p.clamp(
            self.lo,
            self.lo + self.cell * Vec2::new(self.res_u as f32, self.res_v as f32),
        );
        let offset = (p - clamped).length();
        let cell_min = self.cell.x.min(self.cell.y);
        let max_ring = self.res_u.max(self.res_v);
        let mut best: Option<(f32, UvHit)> = None;
        for ring in 0..=max_ring {
            let (r, cu, cv) = (ring as isize, cu as isize, cv as isize);
            for dv in -r..=r {
                for du in -r..=r {
                    if du.abs().max(dv.abs()) != r {
                        continue;
                    }
                    let (x, y) = (cu + du, cv + dv);
                    if x < 0 || y < 0 || x >= self.res_u as isize || y >= self.res_v as isize {
                        continue;
                    }
                    for &tri in self.cell_triangles(x as usize, y as usize) {
                        let (d2, b) = closest_on_triangle(p, &self.tri_uv[tri as usize]);
                        let better = match best {
                            None => true,
                            Some((bd, (bt, _))) => d2 < bd || (d2 == bd && tri < bt),
                        };
                        if better {
                            best = Some((d2, (tri, b)));
                        }
                    }
                }
            }
            if let Some((d2, _)) = best {
                // Unvisited cells are at least ring·cell_min from the clamped point.
                if d2.sqrt() <= ring as f32 * cell_min - offset {
                    break;
                }
            }
        }
        best.map(|(_, hit)| hit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An n × n grid of squares split into two triangles each, over [0,1]².
    fn square_grid(n: u32) -> (Vec<Vec2>, Vec<[u32; 3]>) {
        let mut uvs = Vec::new();
        for j in 0..=n {
            for i in 0..=n {
                uvs.push(Vec2::new(i as f32 / n as f32, j as f32 / n as f32));
            }
        }
        let idx = |i: u32, j: u32| j * (n + 1) + i;
        let mut tris = Vec::new();
        for j in 0..n {
            for i in 0..n {
                tris.push([idx(i, j), idx(i + 1, j), idx(i + 1, j + 1)]);
                tris.push([idx(i, j), idx(i + 1, j + 1), idx(i, j + 1)]);
            }
        }
        (uvs, tris)
    }

    fn brute_nearest(p: Vec2, uvs: &[Vec2], tris: &[[u32; 3]]) -> f32 {
        tris.iter()
            .map(|t| closest_on_triangle(p, &t.map(|i| uvs[i as usize])).0)
            .fold(f32::INFINITY, f32::min)
    }

    #[test]
    fn locate_reconstructs_the_point() {
        let (uvs, tris) = square_grid(7);
        let grid = UvGrid::new(&uvs, &tris);
        for k in 0..100 {
            let p = Vec2::new((k as f32 * 0.37).fract(), (k as f32 * 0.61).fract());
            let (tri, b) = grid.locate(p).expect("inside");
            let t = tris[tri as usize].map(|i| uvs[i as usize]);
            let q = t[0] * b[0] + t[1] * b[1] + t[2] * b[2];
            assert!((p - q).length() < 1e-5);
        }
    }

    #[test]
    fn nearest_agrees_with_brute_force_outside_and_in_holes() {
        let (uvs, mut tris) = square_grid(6);
        // Punch a hole: drop every third triangle.
        tris = tris
            .into_iter()
            .enumerate()
            .filter(|(k, _)| k % 3 != 0)
            .map(|(_, t)| t)
            .collect();
        let grid = UvGrid::new(&uvs, &tris);
        for k in 0..200 {
            let p = Vec2::new(
                (k as f32 * 0.137).fract() * 1.6 - 0.3,
                (k as f32 * 0.291).fract() * 1.6 - 0.3,
            );
            let (tri, b) = grid.nearest(p).unwrap();
            let t = tris[tri as usize].map(|i| uvs[i as usize]);
            let q = t[0] * b[0] + t[1] * b[1] + t[2] * b[2];
            let expected = brute_nearest(p, &uvs, &tris).sqrt();
            assert!(((q - p).length() - expected).abs() < 1e-5, "{p}");
            assert!(b.iter().all(|&x| (-1e-5..=1.0 + 1e-5).contains(&x)));
        }
    }

    #[test]
    fn degenerate_input_is_handled() {
        let grid = UvGrid::new(
            &[Vec2::ZERO, Vec2::ZERO, Vec2::ZERO],
            &[[0, 1, 2], [0, 1, 9]],
        );
        assert_eq!(grid.indexed_triangles(), 0);
        assert!(grid.nearest(Vec2::new(0.5, 0.5)).is_none());
        let (uvs, tris) = square_grid(2);
        let grid = UvGrid::new(&uvs, &tris);
        assert!(grid.nearest(Vec2::NAN).is_some());
    }
}
