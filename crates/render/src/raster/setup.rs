//! Triangle setup: near-plane clipping, projection, and the affine planes that give coverage,
//! depth and exact perspective-correct attribute derivatives at any raster position.
//!
//! Owns [`ScreenTriangle`] and the crate-private `setup_triangle`.
//!
//! Formulas. For a (clipped) triangle with raster vertices `(xₖ, yₖ)` and depths `wₖ`:
//! - screen barycentrics are affine: `λₖ(x, y) = Aₖx + Bₖy + Cₖ` (edge function opposite vertex k
//!   divided by twice the signed area), so inside ⇔ all `λₖ ≥ 0` whatever the winding;
//! - inverse depth is affine: `q = Σ λₖ qₖ` with `qₖ = 1/wₖ`; depth is `1/q` (the z-test keeps
//!   the largest q);
//! - perspective-correct barycentrics `bₖ = λₖqₖ / q`, and exactly, by the quotient rule,
//!   `∂bₖ/∂x = (Aₖqₖ − bₖ·∂q/∂x)/q` with `∂q/∂x = Σ Aₖqₖ` (same for y with Bₖ);
//! - any vertex attribute `a = Σ bₖaₖ` has `∂a/∂x = Σ (∂bₖ/∂x)·aₖ`. This gives uv, ∂uv/∂x,y,
//!   P, ∂P/∂x,y — analytic at the sample, no finite differences.
//!
//! Clipping: in camera space against `depth ≥ near` (Sutherland–Hodgman), giving 0, 1 or 2
//! triangles. Clipped vertices carry attributes interpolated linearly along the 3-D edge, which is
//! exact because attributes are linear over the original 3-D triangle. Planes are in f64 so that
//! vertices close to the near plane (huge raster coordinates) stay accurate.
//!
//! Orientation: a triangle faces the eye when its camera-space normal `(c₁−c₀)×(c₂−c₀)` points
//! towards the eye, i.e. `ng·c₀ < 0`. Back faces of closed objects are culled; back faces of
//! two-sided objects are kept, flagged, and get flipped normals at resolve time.

use glam::{DVec2, DVec3, Vec2, Vec3};
use wide::{f64x2, CmpEq, CmpLt};

use crate::camera::CameraFrame;

/// A vertex entering setup: camera-space position and the attributes carried through clipping.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SetupVertex {
    pub cam: DVec3,
    pub uv: Vec2,
    pub p: Vec3,
    pub n: Vec3,
}

impl SetupVertex {
    fn lerp(&self, o: &Self, t: f64) -> Self {
        let tf = t as f32;
        Self {
            cam: self.cam.lerp(o.cam, t),
            uv: self.uv.lerp(o.uv, tf),
            p: self.p.lerp(o.p, tf),
            n: self.n.lerp(o.n, tf),
        }
    }
}

/// A projected triangle ready for coverage tests and attribute interpolation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScreenTriangle {
    /// Object index in the frame.
    pub object: u32,
    /// Triangle index in the object's mesh.
    pub triangle: u32,
    /// Seen from the back (two-sided objects only).
    pub back_facing: bool,
    /// `λₖ = lambda[k].x·x + lambda[k].y·y + lambda[k].z`.
    pub(crate) lambda: [DVec3; 3],
    /// Accept `λₖ == 0` on edge k (top-left rule).
    pub(crate) top_left: [bool; 3],
    /// Inverse depth per vertex.
    pub(crate) q: [f64; 3],
    /// Pixel bounding box `[x0, x1) × [y0, y1)`, clamped to the image.
    pub bbox: [u32; 4],
    pub(crate) uv: [Vec2; 3],
    pub(crate) p: [Vec3; 3],
    pub(crate) n: [Vec3; 3],
    /// Unit geometric normal in world space (winding side, before any back-face flip).
    pub(crate) ng: Vec3,
}

/// Attributes of a triangle at one raster position, and their raster derivatives there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Interpolated {
    pub uv: Vec2,
    pub p: Vec3,
    pub n: Vec3,
    pub depth: f64,
    pub d: Derivatives,
}

/// Unscaled per-pixel raster derivatives of uv and P.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Derivatives {
    pub duv_dx: Vec2,
    pub duv_dy: Vec2,
    pub dpdx: Vec3,
    pub dpdy: Vec3,
}

impl ScreenTriangle {
    /// Screen barycentrics at `pos`.
    #[inline]
    pub(crate) fn lambdas(&self, pos: DVec2) -> [f64; 3] {
        let l = |k: usize| self.lambda[k].x * pos.x + self.lambda[k].y * pos.y + self.lambda[k].z;
        [l(0), l(1), l(2)]
    }

    /// Coverage test with the top-left tie rule; returns inverse depth q if covered.
    #[inline]
    pub(crate) fn cover(&self, pos: DVec2) -> Option<f64> {
        let l = self.lambdas(pos);
        for (lk, &tl) in l.iter().zip(&self.top_left) {
            if *lk < 0.0 || (*lk == 0.0 && !tl) {
                return None;
            }
        }
        Some(l[0] * self.q[0] + l[1] * self.q[1] + l[2] * self.q[2])
    }

    /// The triangle's coverage test for two positions at once ([`PairCover`]).
    #[inline(always)]
    pub(crate) fn pair_cover(&self) -> PairCover {
        let (zero, all) = (f64x2::ZERO, f64x2::ZERO.cmp_eq(f64x2::ZERO));
        PairCover {
            edges: std::array::from_fn(|k| self.lambda[k].to_array().map(f64x2::splat)),
            q: self.q.map(f64x2::splat),
            not_top_left: self.top_left.map(|tl| if tl { zero } else { all }),
        }
    }

    /// Perspective-correct attributes and their exact raster derivatives at `pos`.
    pub(crate) fn interpolate(&self, pos: DVec2) -> Interpolated {
        self.interpolate_with::<true>(pos)
    }

    /// [`ScreenTriangle::interpolate`], leaving the derivatives zero unless `DERIVATIVES`.
    #[inline]
    pub(crate) fn interpolate_with<const DERIVATIVES: bool>(&self, pos: DVec2) -> Interpolated {
        let l = self.lambdas(pos);
        let q = l[0] * self.q[0] + l[1] * self.q[1] + l[2] * self.q[2];
        let qx = self.lambda[0].x * self.q[0]
            + self.lambda[1].x * self.q[1]
            + self.lambda[2].x * self.q[2];
        let qy = self.lambda[0].y * self.q[0]
            + self.lambda[1].y * self.q[1]
            + self.lambda[2].y * self.q[2];
        let inv_q = 1.0 / q;
        let mut b = [0.0f64; 3];
        let mut bx = [0.0f64; 3];
        let mut by = [0.0f64; 3];
        for k in 0..3 {
            b[k] = l[k] * self.q[k] * inv_q;
            bx[k] = (self.lambda[k].x * self.q[k] - b[k] * qx) * inv_q;
            by[k] = (self.lambda[k].y * self.q[k] - b[k] * qy) * inv_q;
        }
        let mix2 = |w: &[f64; 3], a: &[Vec2; 3]| {
            a[0].as_dvec2() * w[0] + a[1].as_dvec2() * w[1] + a[2].as_dvec2() * w[2]
        };
        let mix3 = |w: &[f64; 3], a: &[Vec3; 3]| {
            a[0].as_dvec3() * w[0] + a[1].as_dvec3() * w[1] + a[2].as_dvec3() * w[2]
        };
        let n = mix3(&b, &self.n).as_vec3();
        let n = if n.length_squared() > 1e-12 {
            n.normalize()
        } else {
            self.ng
        };
        Interpolated {
            uv: mix2(&b, &self.uv).as_vec2(),
            p: mix3(&b, &self.p).as_vec3(),
            n,
            depth: inv_q,
            d: if DERIVATIVES {
                Derivatives {
                    duv_dx: mix2(&bx, &self.uv).as_vec2(),
                    duv_dy: mix2(&by, &self.uv).as_vec2(),
                    dpdx: mix3(&bx, &self.p).as_vec3(),
                    dpdy: mix3(&by, &self.p).as_vec3(),
                }
            } else {
                Derivatives::default()
            },
        }
    }
}

/// [`ScreenTriangle::cover`] for two positions at once, in the two lanes of SSE2 vectors: the
/// same f64 arithmetic in the same order, so the same answers to the bit, and no branch per
/// edge. Made once per triangle ([`ScreenTriangle::pair_cover`]), its constants splatted.
pub(crate) struct PairCover {
    /// Per edge k, λₖ's (a, b, c): `λₖ = a·x + b·y + c`.
    edges: [[f64x2; 3]; 3],
    /// Inverse depth per vertex.
    q: [f64x2; 3],
    /// Per edge, all bits set where λₖ = 0 is outside (not a top-left edge).
    not_top_left: [f64x2; 3],
}

impl PairCover {
    /// The lanes' inverse depths at (`x`, `y`), and the lanes not covered (all bits set).
    #[inline(always)]
    pub(crate) fn test(&self, x: f64x2, y: f64x2) -> (f64x2, f64x2) {
        let zero = f64x2::ZERO;
        let mut rejected = zero;
        let mut q = zero;
        for k in 0..3 {
            let [a, b, c] = self.edges[k];
            let l = a * x + b * y + c;
            // As `cover`: a lane is out if λ < 0, or λ = 0 on an edge that is not top-left.
            rejected = rejected | l.cmp_lt(zero) | (l.cmp_eq(zero) & self.not_top_left[k]);
            let term = l * self.q[k];
            q = if k == 0 { term } else { q + term };
        }
        (q, rejected)
    }
}

/// Result of setting up one input triangle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum SetupOutcome {
    /// Emitted this many screen triangles (1 or 2), `clipped` if the near plane cut it.
    Emitted { count: usize, clipped: bool },
    /// Back face of a closed object.
    Culled,
    /// Entirely in front of the near plane, off screen, or degenerate.
    Rejected,
}

/// Clips, projects and sets up one world-space triangle; pushes 0–2 screen triangles to `out`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn setup_triangle(
    camera: &CameraFrame,
    object: u32,
    triangle: u32,
    verts: [SetupVertex; 3],
    ng_world: Vec3,
    cull_back: bool,
    out: &mut Vec<ScreenTriangle>,
) -> SetupOutcome {
    let [c0, c1, c2] = verts.map(|v| v.cam);
    let ng_cam = (c1 - c0).cross(c2 - c0);
    let facing = ng_cam.dot(c0);
    if !facing.is_finite() || facing == 0.0 {
        return SetupOutcome::Rejected;
    }
    let back_facing = facing > 0.0;
    if back_facing && cull_back {
        return SetupOutcome::Culled;
    }

    // Clip against depth = −z ≥ near.
    let near = f64::from(camera.near);
    let dist = |v: &SetupVertex| -v.cam.z - near;
    let mut poly = [verts[0]; 4];
    let mut len = 0;
    let mut clipped = false;
    for k in 0..3 {
        let (a, b) = (&verts[k], &verts[(k + 1) % 3]);
        let (da, db) = (dist(a), dist(b));
        if da >= 0.0 {
            poly[len] = *a;
            len += 1;
        } else {
            clipped = true;
        }
        if (da >= 0.0) != (db >= 0.0) {
            let t = da / (da - db);
            poly[len] = a.lerp(b, t);
            len += 1;
        }
    }
    if len < 3 {
        return SetupOutcome::Rejected;
    }
    let mut count = 0;
    for k in 1..len - 1 {
        if let Some(t) = project(
            camera,
            object,
            triangle,
            back_facing,
            [poly[0], poly[k], poly[k + 1]],
            ng_world,
        ) {
            out.push(t);
            count += 1;
        }
    }
    if count == 0 {
        SetupOutcome::Rejected
    } else {
        SetupOutcome::Emitted { count, clipped }
    }
}

/// Projects a triangle lying in front of the near plane and builds its planes.
fn project(
    camera: &CameraFrame,
    object: u32,
    triangle: u32,
    back_facing: bool,
    verts: [SetupVertex; 3],
    ng: Vec3,
) -> Option<ScreenTriangle> {
    let f = f64::from(camera.focal_px);
    let (cx, cy) = (
        0.5 * f64::from(camera.width),
        0.5 * f64::from(camera.height),
    );
    let mut r = [DVec2::ZERO; 3];
    let mut q = [0.0f64; 3];
    for k in 0..3 {
        let c = verts[k].cam;
        let w = -c.z;
        q[k] = 1.0 / w;
        r[k] = DVec2::new(cx + f * c.x * q[k], cy - f * c.y * q[k]);
    }
    // Twice the signed area.
    let area2 = (r[1] - r[0]).perp_dot(r[2] - r[0]);
    let scale = (r[1] - r[0])
        .length_squared()
        .max((r[2] - r[0]).length_squared());
    if !area2.is_finite() || area2.abs() <= 1e-12 * scale.max(1e-300) {
        return None;
    }
    let lo = r[0].min(r[1]).min(r[2]);
    let hi = r[0].max(r[1]).max(r[2]);
    let (w, h) = (f64::from(camera.width), f64::from(camera.height));
    if hi.x < 0.0 || hi.y < 0.0 || lo.x >= w || lo.y >= h {
        return None;
    }
    // `⌊lo⌋` clamped to the image, and `⌊hi⌋ + 1`: here `lo < (w, h)` and `hi ≥ 0`, all
    // finite, so over the clamped values truncation is the floor.
    let (width, height) = (camera.width, camera.height);
    let bbox = [
        lo.x.max(0.0) as u32,
        lo.y.max(0.0) as u32,
        (hi.x.min(w) as u32 + 1).min(width),
        (hi.y.min(h) as u32 + 1).min(height),
    ];
    let mut lambda = [DVec3::ZERO; 3];
    let mut top_left = [false; 3];
    for k in 0..3 {
        // Edge from vertex i to j, opposite vertex k.
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let e = r[j] - r[i];
        // E(x, y) = e.x·(y − yᵢ) − e.y·(x − xᵢ); λₖ = E / area2 (positive inside for any winding).
        let a = -e.y / area2;
        let b = e.x / area2;
        let c = (e.y * r[i].x - e.x * r[i].y) / area2;
        lambda[k] = DVec3::new(a, b, c);
        // Inward normal (a, b): left edges point right, top edges point down (y is down).
        top_left[k] = a > 0.0 || (a == 0.0 && b > 0.0);
    }
    Some(ScreenTriangle {
        object,
        triangle,
        back_facing,
        lambda,
        top_left,
        q,
        bbox,
        uv: verts.map(|v| v.uv),
        p: verts.map(|v| v.p),
        n: verts.map(|v| v.n),
        ng,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::camera::{Camera, CameraPose};
    use crate::transform::Transform;

    /// A 32×32 camera at the origin looking down −z.
    pub(crate) fn camera() -> CameraFrame {
        Camera::new(
            CameraPose::Transform(Transform::IDENTITY.into()),
            60.0,
            32,
            32,
        )
        .unwrap()
        .with_near(0.5)
        .unwrap()
        .at(0.0)
        .unwrap()
    }

    pub(crate) fn vert(cam: DVec3, uv: Vec2) -> SetupVertex {
        SetupVertex {
            cam,
            uv,
            p: cam.as_vec3(),
            n: Vec3::Z,
        }
    }

    /// Reproducible draws for grid-aligned test vertices: `next(n)` is in `0..n` (a 64-bit LCG).
    pub(crate) fn grid_random(mut seed: u64) -> impl FnMut(u64) -> u64 {
        move |n| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % n
        }
    }

    #[test]
    fn barycentrics_sum_to_one_and_reproduce_vertices() {
        let c = camera();
        let mut out = Vec::new();
        let v = [
            vert(DVec3::new(-1.0, -1.0, -3.0), Vec2::ZERO),
            vert(DVec3::new(1.0, -1.0, -4.0), Vec2::X),
            vert(DVec3::new(0.0, 1.0, -5.0), Vec2::Y),
        ];
        let outcome = setup_triangle(&c, 0, 0, v, Vec3::Z, false, &mut out);
        assert_eq!(
            outcome,
            SetupOutcome::Emitted {
                count: 1,
                clipped: false
            }
        );
        let t = out[0];
        for vk in &v {
            let (r, depth) = c.raster_from_camera(vk.cam.as_vec3());
            let s = t.interpolate(r.as_dvec2());
            assert!((s.uv - vk.uv).length() < 1e-5);
            assert!((s.depth - f64::from(depth)).abs() < 1e-4);
        }
        let l = t.lambdas(DVec2::new(13.0, 17.0));
        assert!((l[0] + l[1] + l[2] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn paired_coverage_is_coverage_lane_by_lane() {
        // Vertices on a coarse grid, so that many positions lie exactly on edges and corners
        // (the top-left rule decides those) and some triangles are degenerate-thin.
        let c = camera();
        let mut out = Vec::new();
        let (mut inside, mut outside, mut on_edge) = (0, 0, 0);
        let mut next = grid_random(7);
        for _ in 0..200 {
            let mut v = [vert(DVec3::ZERO, Vec2::ZERO); 3];
            for vk in &mut v {
                let (x, y) = (next(9) as f64 - 4.0, next(9) as f64 - 4.0);
                *vk = vert(
                    DVec3::new(x * 0.25, y * 0.25, -1.0 - next(3) as f64),
                    Vec2::ZERO,
                );
            }
            out.clear();
            setup_triangle(&c, 0, 0, v, Vec3::Z, false, &mut out);
            for t in &out {
                for _ in 0..64 {
                    let p =
                        [0, 1].map(|_| DVec2::new(next(65) as f64 * 0.5, next(65) as f64 * 0.5));
                    let (q, rejected) = t
                        .pair_cover()
                        .test(f64x2::new([p[0].x, p[1].x]), f64x2::new([p[0].y, p[1].y]));
                    let (q, rejected) = (q.to_array(), rejected.move_mask());
                    for lane in 0..2 {
                        let covered = rejected & (1 << lane) == 0;
                        let l = t.lambdas(p[lane]);
                        on_edge += usize::from(l.contains(&0.0));
                        (inside, outside) = if covered {
                            (inside + 1, outside)
                        } else {
                            (inside, outside + 1)
                        };
                        match t.cover(p[lane]) {
                            Some(qs) => assert!(covered && qs.to_bits() == q[lane].to_bits()),
                            None => assert!(!covered),
                        }
                    }
                }
            }
        }
        assert!(
            inside > 100 && outside > 100 && on_edge > 10,
            "{inside} {outside} {on_edge}"
        );
    }

    #[test]
    fn bounding_box_is_the_clamped_floor_of_the_vertices() {
        // Triangles inside, across and beyond the image's edges.
        let c = camera();
        let (w, h) = (f64::from(c.width), f64::from(c.height));
        let mut out = Vec::new();
        let mut next = grid_random(3);
        for _ in 0..500 {
            let v = [0; 3].map(|_| {
                let (x, y) = (next(41) as f64 - 20.0, next(41) as f64 - 20.0);
                vert(DVec3::new(x * 0.1, y * 0.1, -1.0), Vec2::ZERO)
            });
            out.clear();
            setup_triangle(&c, 0, 0, v, Vec3::Z, false, &mut out);
            for t in &out {
                // Projected as `project` does (here every depth is 1).
                let (f, cx, cy) = (f64::from(c.focal_px), 0.5 * w, 0.5 * h);
                let r = v.map(|vk| DVec2::new(cx + f * vk.cam.x, cy - f * vk.cam.y));
                let lo = r[0].min(r[1]).min(r[2]);
                let hi = r[0].max(r[1]).max(r[2]);
                let want = [
                    lo.x.floor().clamp(0.0, w) as u32,
                    lo.y.floor().clamp(0.0, h) as u32,
                    (hi.x.floor() + 1.0).clamp(0.0, w) as u32,
                    (hi.y.floor() + 1.0).clamp(0.0, h) as u32,
                ];
                assert_eq!(t.bbox, want, "{r:?}");
            }
        }
    }

    #[test]
    fn near_plane_clip_makes_two_triangles() {
        let c = camera();
        let mut out = Vec::new();
        // One vertex behind the eye, two in front: the clipped polygon is a quad.
        let v = [
            vert(DVec3::new(-1.0, -1.0, 1.0), Vec2::ZERO),
            vert(DVec3::new(1.0, -1.0, -4.0), Vec2::X),
            vert(DVec3::new(0.0, 1.0, -4.0), Vec2::Y),
        ];
        let outcome = setup_triangle(&c, 0, 0, v, Vec3::Z, false, &mut out);
        assert_eq!(
            outcome,
            SetupOutcome::Emitted {
                count: 2,
                clipped: true
            }
        );
        for t in &out {
            assert!(t.q.iter().all(|&q| q > 0.0 && q <= 2.0 + 1e-9));
        }
        let behind = [
            vert(DVec3::new(-1.0, -1.0, 1.0), Vec2::ZERO),
            vert(DVec3::new(1.0, -1.0, 1.0), Vec2::X),
            vert(DVec3::new(0.0, 1.0, -0.1), Vec2::Y),
        ];
        assert_eq!(
            setup_triangle(&c, 0, 0, behind, Vec3::Z, false, &mut out),
            SetupOutcome::Rejected
        );
    }

    #[test]
    fn back_faces_are_culled_only_when_asked() {
        let c = camera();
        let mut out = Vec::new();
        // Clockwise seen from the eye: its normal points away.
        let v = [
            vert(DVec3::new(-1.0, -1.0, -3.0), Vec2::ZERO),
            vert(DVec3::new(0.0, 1.0, -3.0), Vec2::Y),
            vert(DVec3::new(1.0, -1.0, -3.0), Vec2::X),
        ];
        assert_eq!(
            setup_triangle(&c, 0, 0, v, Vec3::Z, true, &mut out),
            SetupOutcome::Culled
        );
        assert!(matches!(
            setup_triangle(&c, 0, 0, v, Vec3::Z, false, &mut out),
            SetupOutcome::Emitted { .. }
        ));
        assert!(out[0].back_facing);
    }
}
