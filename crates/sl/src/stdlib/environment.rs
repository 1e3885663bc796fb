//! Environment maps: a direction and its footprint as texture coordinates, so
//! `environment()` is a `texture()` lookup of the map through the same filter. Two layouts:
//! lat-long ([`latlong_region`]) and cube faces ([`cube_face_region`]).
//!
//! Convention (RenderMan's, +z up): t = acos(z/|D|)/π runs from the +z pole (t = 0, the image's
//! top row) to −z (t = 1); s = atan2(y, x)/2π taken into [0, 1) runs once around the z axis
//! from +x (s = 0) through +y (s = ¼). s is periodic and t clamped, so the lookup's filter
//! crosses the seam at s = 0 ≡ 1 without a discontinuity.
//!
//! The footprint: the axes of a direction's region (`dD_u`, `dD_v`, the change of D over one
//! du or dv step) map through the Jacobian of (s, t) at D, with the seam's jump removed by
//! differentiating instead of differencing. Near a pole, where the longitude's derivative has
//! no bound, the s axes are capped at one turn (the whole map's width).
//!
//! Cube maps: six square faces in the order +x, −x, +y, −y, +z, −z (RenderMan's and
//! OpenImageIO's); the face is the direction's major axis and (s, t) on it are OpenGL's
//! (`s = (sc/|m| + 1)/2`, `t = (tc/|m| + 1)/2` with (sc, tc) = (−z, −y) on +x, (z, −y) on −x,
//! (x, z) on +y, (x, −z) on −y, (x, −y) on +z, (−x, −y) on −z), the axes mapped by the same
//! quotient's derivative.
//!
//! Invariant: finite directions give finite, in-range centres; a zero direction maps to
//! (0, 0) with a zero region (face 0 for a cube).

use glam::Vec3;

/// (s, t) of direction `d` and the (ds, dt) of its region's two axes: `[s, t, ds_u, dt_u,
/// ds_v, dt_v]`, a `texture()` region.
pub fn latlong_region(d: Vec3, d_u: Vec3, d_v: Vec3) -> [f32; 6] {
    let len = d.length();
    if len.is_nan() || len <= f32::MIN_POSITIVE {
        return [0.0; 6];
    }
    let n = d / len;
    let (s, t) = latlong(n);
    // d n = (dD − n (n·dD)) / |D|;  ds = (x dy − y dx) / (2π (x² + y²));
    // dt = −dz / (π √(1 − z²)).
    let rho2 = (n.x * n.x + n.y * n.y).max(1e-12);
    let axis = |dd: Vec3| {
        let dn = (dd - n * n.dot(dd)) / len;
        let ds = (n.x * dn.y - n.y * dn.x) / (std::f32::consts::TAU * rho2);
        let dt = -dn.z / (std::f32::consts::PI * rho2.sqrt());
        [ds.clamp(-1.0, 1.0), dt]
    };
    let [su, tu] = axis(d_u);
    let [sv, tv] = axis(d_v);
    [s, t, su, tu, sv, tv]
}

/// The cube face (0–5: +x, −x, +y, −y, +z, −z) of direction `d` and the region on it,
/// `[s, t, ds_u, dt_u, ds_v, dt_v]` in the face's (s, t).
pub fn cube_face_region(d: Vec3, d_u: Vec3, d_v: Vec3) -> (usize, [f32; 6]) {
    let a = d.abs();
    if d.is_nan() || a.max_element() <= f32::MIN_POSITIVE {
        return (0, [0.0; 6]);
    }
    // (face, major axis m, sc, tc) as components with signs: value = sign · d[axis].
    let (face, m, sc, tc) = if a.x >= a.y && a.x >= a.z {
        if d.x > 0.0 {
            (0, (0, 1.0), (2, -1.0), (1, -1.0))
        } else {
            (1, (0, -1.0), (2, 1.0), (1, -1.0))
        }
    } else if a.y >= a.z {
        if d.y > 0.0 {
            (2, (1, 1.0), (0, 1.0), (2, 1.0))
        } else {
            (3, (1, -1.0), (0, 1.0), (2, -1.0))
        }
    } else if d.z > 0.0 {
        (4, (2, 1.0), (0, 1.0), (1, -1.0))
    } else {
        (5, (2, -1.0), (0, -1.0), (1, -1.0))
    };
    let comp = |v: Vec3, (axis, sign): (usize, f32)| sign * v[axis];
    let ma = comp(d, m);
    let coord = |c| 0.5 * (comp(d, c) / ma + 1.0);
    // d(c/m) = (dc·m − c·dm) / m².
    let axis = |dd: Vec3| {
        let dm = comp(dd, m);
        let deriv = |c| 0.5 * (comp(dd, c) * ma - comp(d, c) * dm) / (ma * ma);
        [deriv(sc), deriv(tc)]
    };
    let [su, tu] = axis(d_u);
    let [sv, tv] = axis(d_v);
    (face, [coord(sc), coord(tc), su, tu, sv, tv])
}

/// (s, t) of unit direction `n`.
fn latlong(n: Vec3) -> (f32, f32) {
    let s = n.y.atan2(n.x) / std::f32::consts::TAU;
    let s = if s < 0.0 { s + 1.0 } else { s };
    // `s + 1` may round to 1 for a tiny negative angle: the seam is s = 0.
    let s = if s >= 1.0 { 0.0 } else { s };
    let t = n.z.clamp(-1.0, 1.0).acos() / std::f32::consts::PI;
    (s, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn axes_and_poles_land_where_the_convention_says() {
        let at = |d: Vec3| {
            let r = latlong_region(d, Vec3::ZERO, Vec3::ZERO);
            (r[0], r[1])
        };
        let close = |(s, t): (f32, f32), (es, et): (f32, f32)| {
            assert!(
                (s - es).abs() < 1e-6 && (t - et).abs() < 1e-6,
                "{s},{t} vs {es},{et}"
            );
        };
        close(at(Vec3::X), (0.0, 0.5));
        close(at(Vec3::Y * 3.0), (0.25, 0.5));
        close(at(Vec3::NEG_X), (0.5, 0.5));
        close(at(Vec3::NEG_Y), (0.75, 0.5));
        assert!(at(Vec3::Z).1.abs() < 1e-6 && (at(Vec3::NEG_Z).1 - 1.0).abs() < 1e-6);
        assert_eq!(latlong_region(Vec3::ZERO, Vec3::X, Vec3::Y), [0.0; 6]);
    }

    #[test]
    fn the_jacobian_matches_finite_differences() {
        let d = Vec3::new(0.3, -0.8, 0.4);
        let (du, dv) = (Vec3::new(0.01, 0.02, 0.0), Vec3::new(0.0, 0.01, -0.02));
        let r = latlong_region(d, du, dv);
        for (k, dd) in [(2, du), (4, dv)] {
            let h = 1e-3;
            let a = latlong_region(d + dd * h, Vec3::ZERO, Vec3::ZERO);
            let b = latlong_region(d - dd * h, Vec3::ZERO, Vec3::ZERO);
            for c in 0..2 {
                let fd = (a[c] - b[c]) / (2.0 * h);
                assert!(
                    (fd - r[k + c]).abs() < 1e-3,
                    "axis {k} comp {c}: {fd} vs {}",
                    r[k + c]
                );
            }
        }
    }

    #[test]
    fn cube_faces_follow_the_major_axis() {
        let centre = |d: Vec3| cube_face_region(d, Vec3::ZERO, Vec3::ZERO);
        for (k, d) in [
            Vec3::X,
            Vec3::NEG_X,
            Vec3::Y,
            Vec3::NEG_Y,
            Vec3::Z,
            Vec3::NEG_Z,
        ]
        .into_iter()
        .enumerate()
        {
            let (face, r) = centre(d * 3.0);
            assert_eq!(face, k);
            assert!(
                (r[0] - 0.5).abs() < 1e-6 && (r[1] - 0.5).abs() < 1e-6,
                "{r:?}"
            );
        }
        // +z face: s grows with x, t with −y (the image's rows run down).
        let (face, r) = centre(Vec3::new(0.5, 0.25, 1.0));
        assert_eq!(face, 4);
        assert!(
            (r[0] - 0.75).abs() < 1e-6 && (r[1] - 0.375).abs() < 1e-6,
            "{r:?}"
        );
        // Across the edge between +x and +z the two faces meet: s = 1 on +x is s = 1 on +z.
        let e = 1e-4;
        let (fx, rx) = centre(Vec3::new(1.0, 0.0, 1.0 - e));
        let (fz, rz) = centre(Vec3::new(1.0 - e, 0.0, 1.0));
        assert_eq!((fx, fz), (0, 4));
        assert!(rx[0] < 1e-3 && rz[0] > 1.0 - 1e-3, "{rx:?} {rz:?}");
        assert_eq!(
            cube_face_region(Vec3::ZERO, Vec3::X, Vec3::Y),
            (0, [0.0; 6])
        );
    }

    #[test]
    fn cube_axes_match_finite_differences() {
        let d = Vec3::new(0.3, -0.8, 0.4);
        let (du, dv) = (Vec3::new(0.01, 0.02, 0.0), Vec3::new(0.0, 0.01, -0.02));
        let (face, r) = cube_face_region(d, du, dv);
        for (k, dd) in [(2, du), (4, dv)] {
            let h = 1e-3;
            let (fa, a) = cube_face_region(d + dd * h, Vec3::ZERO, Vec3::ZERO);
            let (fb, b) = cube_face_region(d - dd * h, Vec3::ZERO, Vec3::ZERO);
            assert_eq!((fa, fb), (face, face));
            for c in 0..2 {
                let fd = (a[c] - b[c]) / (2.0 * h);
                assert!(
                    (fd - r[k + c]).abs() < 1e-3,
                    "axis {k} comp {c}: {fd} vs {}",
                    r[k + c]
                );
            }
        }
    }

    #[test]
    fn the_seam_has_no_jump_in_the_footprint() {
        // Just either side of s = 0 the centres are a turn apart, the axes the same.
        let e = 1e-4;
        let du = Vec3::new(0.0, 0.05, 0.0);
        let a = latlong_region(Vec3::new(1.0, -e, 0.0), du, Vec3::ZERO);
        let b = latlong_region(Vec3::new(1.0, e, 0.0), du, Vec3::ZERO);
        assert!(a[0] > 0.99 && b[0] < 0.01, "{a:?} {b:?}");
        assert!((a[2] - b[2]).abs() < 1e-6 && a[2] > 0.0);
    }
}
