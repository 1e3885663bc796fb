//! Per-light shading terms shared by the dynamic phase of native shaders and the shading
//! language's `diffuse`, `specular`, `phong`, `ambient`, `faceforward`, `reflect`, `fresnel`.
//!
//! A light's contribution at a surface point is a [`LightSample`]: its colour `cl` (RSL `Cl`)
//! and `l`, the **unnormalized** vector from the surface point towards the light (RSL `L` inside
//! `illuminance`). Ambient samples have no direction. Semantics (RISpec 3.2 §15.4,
//! `shared/reference/shading-stdlib.md`):
//! - `diffuse(N) = Σ_{non-ambient, L·N > 0} Cl·(normalize(L)·N)`;
//! - `specular(N, V, r) = Σ_{non-ambient, L·N > 0} Cl·max(0, N·H)^(SPECULAR_ROUGHNESS_SCALE / r)`,
//!   `H = normalize(normalize(L) + V)`;
//! - `phong(N, V, size) = Σ Cl·max(0, R·normalize(L))^size`, `R = reflect(−V, N)`;
//! - `ambient() = Σ_{ambient} Cl`.
//!
//! Normals and view vectors are normalized inside (a zero vector contributes nothing, never NaN).
//! Invariant: pure, allocation-free, no panics.

use std::ops::Not;

use glam::Vec3;

/// Scale of the specular exponent: `exponent = SPECULAR_ROUGHNESS_SCALE / roughness`.
/// RISpec uses 1 (Aqsis uses 8); we follow the spec.
pub const SPECULAR_ROUGHNESS_SCALE: f32 = 1.0;

/// Smallest roughness used in the exponent (avoids division by zero).
pub const MIN_ROUGHNESS: f32 = 1e-4;

/// One light's contribution at a surface point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightSample {
    /// Light colour arriving at the point (RSL `Cl`), attenuation included.
    pub cl: Vec3,
    /// From the surface point towards the light, unnormalized (RSL `L` in `illuminance`).
    pub l: Vec3,
    /// Ambient lights have no direction and only count in `ambient()`.
    pub ambient: bool,
}

/// RSL `faceforward(N, I, Nref)`: `N` flipped if needed so that it faces against `I`
/// (`sign(−I·Nref)·N`, with `I·Nref = 0` keeping `N`).
#[inline]
pub fn faceforward(n: Vec3, i: Vec3, nref: Vec3) -> Vec3 {
    if (-i).dot(nref) < 0.0 {
        -n
    } else {
        n
    }
}

/// RSL `reflect(I, N) = I − 2(I·N)N` (`N` assumed normalized).
#[inline]
pub fn reflect(i: Vec3, n: Vec3) -> Vec3 {
    i - 2.0 * i.dot(n) * n
}

/// RSL `refract(I, N, eta)`: the refracted direction for relative index `eta` (inside/outside
/// ratio as RISpec defines it), or zero on total internal reflection. `I`, `N` normalized.
#[inline]
pub fn refract(i: Vec3, n: Vec3, eta: f32) -> Vec3 {
    let idotn = i.dot(n);
    let k = 1.0 - eta * eta * (1.0 - idotn * idotn);
    if k < 0.0 {
        Vec3::ZERO
    } else {
        eta * i - (eta * idotn + k.sqrt()) * n
    }
}

/// Result of RSL `fresnel`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fresnel {
    /// Reflected fraction.
    pub kr: f32,
    /// Transmitted fraction, `1 − kr`.
    pub kt: f32,
    /// Reflected direction.
    pub r: Vec3,
    /// Transmitted direction (zero on total internal reflection).
    pub t: Vec3,
}

/// RSL `fresnel(I, N, eta, Kr, Kt, R, T)`: unpolarized dielectric Fresnel terms.
/// `eta` is the ratio of the index on `I`'s side to the index on the other side. If `N` points
/// away from `I`'s origin side it is flipped first, so the result never depends on orientation.
#[inline]
pub fn fresnel(i: Vec3, n: Vec3, eta: f32) -> Fresnel {
    let i = i.normalize_or_zero();
    let mut n = n.normalize_or_zero();
    if i.dot(n) > 0.0 {
        n = -n;
    }
    let cos_i = -i.dot(n);
    let r = reflect(i, n);
    let sin2_t = eta * eta * (1.0 - cos_i * cos_i);
    if sin2_t >= 1.0 {
        return Fresnel {
            kr: 1.0,
            kt: 0.0,
            r,
            t: Vec3::ZERO,
        };
    }
    let cos_t = (1.0 - sin2_t).sqrt();
    let rs = (eta * cos_i - cos_t) / (eta * cos_i + cos_t);
    let rp = (cos_i - eta * cos_t) / (cos_i + eta * cos_t);
    let kr = if rs.is_finite() && rp.is_finite() {
        (0.5 * (rs * rs + rp * rp)).clamp(0.0, 1.0)
    } else {
        1.0
    };
    Fresnel {
        kr,
        kt: 1.0 - kr,
        r,
        t: eta * i + (eta * cos_i - cos_t) * n,
    }
}

/// Lambert term of one light: `normalize(L)·N` if `L` is in `N`'s hemisphere, else 0.
/// `n` must be normalized.
#[inline]
pub fn diffuse_term(l: Vec3, n: Vec3) -> f32 {
    let ln = l.normalize_or_zero();
    let c = ln.dot(n);
    if c > 0.0 {
        c
    } else {
        0.0
    }
}

/// Blinn specular term of one light, `max(0, N·H)^(SPECULAR_ROUGHNESS_SCALE/roughness)`, zero for
/// lights behind the surface. `n`, `v` normalized.
#[inline]
pub fn specular_term(l: Vec3, n: Vec3, v: Vec3, roughness: f32) -> f32 {
    let ln = l.normalize_or_zero();
    if (ln.dot(n) > 0.0).not() {
        return 0.0;
    }
    let h = (ln + v).normalize_or_zero();
    let nh = n.dot(h).max(0.0);
    nh.powf(SPECULAR_ROUGHNESS_SCALE / roughness.max(MIN_ROUGHNESS))
}

/// Phong term of one light, `max(0, R·normalize(L))^size`, `r` the reflected view direction.
#[inline]
pub fn phong_term(l: Vec3, n: Vec3, r: Vec3, size: f32) -> f32 {
    let ln = l.normalize_or_zero();
    if (ln.dot(n) > 0.0).not() {
        return 0.0;
    }
    r.dot(ln).max(0.0).powf(size)
}

/// RSL `diffuse(N)` over the given light samples.
#[inline]
pub fn diffuse(lights: &[LightSample], n: Vec3) -> Vec3 {
    let n = n.normalize_or_zero();
    lights
        .iter()
        .filter(|s| !s.ambient)
        .map(|s| s.cl * diffuse_term(s.l, n))
        .sum()
}

/// RSL `specular(N, V, roughness)` over the given light samples (`V` towards the viewer).
#[inline]
pub fn specular(lights: &[LightSample], n: Vec3, v: Vec3, roughness: f32) -> Vec3 {
    let n = n.normalize_or_zero();
    let v = v.normalize_or_zero();
    lights
        .iter()
        .filter(|s| !s.ambient)
        .map(|s| s.cl * specular_term(s.l, n, v, roughness))
        .sum()
}

/// RSL `phong(N, V, size)` over the given light samples.
#[inline]
pub fn phong(lights: &[LightSample], n: Vec3, v: Vec3, size: f32) -> Vec3 {
    let n = n.normalize_or_zero();
    let r = reflect(-v.normalize_or_zero(), n);
    lights
        .iter()
        .filter(|s| !s.ambient)
        .map(|s| s.cl * phong_term(s.l, n, r, size))
        .sum()
}

/// RSL `ambient()`: the sum of the ambient lights.
#[inline]
pub fn ambient(lights: &[LightSample]) -> Vec3 {
    lights.iter().filter(|s| s.ambient).map(|s| s.cl).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn light(l: Vec3) -> LightSample {
        LightSample {
            cl: Vec3::ONE,
            l,
            ambient: false,
        }
    }

    #[test]
    fn faceforward_and_reflect() {
        let n = Vec3::Z;
        assert_eq!(faceforward(n, Vec3::new(0.0, 0.0, -1.0), n), n);
        assert_eq!(faceforward(n, Vec3::new(0.0, 0.0, 1.0), n), -n);
        assert_eq!(
            reflect(Vec3::new(1.0, 0.0, -1.0), n),
            Vec3::new(1.0, 0.0, 1.0)
        );
    }

    #[test]
    fn diffuse_sums_lit_hemisphere_only() {
        let n = Vec3::Z;
        let lights = [
            light(Vec3::new(0.0, 0.0, 5.0)),
            light(Vec3::new(0.0, 0.0, -5.0)),
            LightSample {
                cl: Vec3::splat(0.25),
                l: Vec3::ZERO,
                ambient: true,
            },
        ];
        assert!((diffuse(&lights, n) - Vec3::ONE).length() < 1e-6);
        assert_eq!(ambient(&lights), Vec3::splat(0.25));
        let oblique = [light(Vec3::new(1.0, 0.0, 1.0))];
        assert!((diffuse(&oblique, n).x - std::f32::consts::FRAC_1_SQRT_2).abs() < 1e-6);
        assert_eq!(diffuse(&[], n), Vec3::ZERO);
        assert_eq!(diffuse(&lights, Vec3::ZERO), Vec3::ZERO);
    }

    #[test]
    fn specular_peaks_at_mirror_direction() {
        let n = Vec3::Z;
        let v = Vec3::new(1.0, 0.0, 1.0).normalize();
        let mirror = [light(Vec3::new(-1.0, 0.0, 1.0))];
        assert!((specular(&mirror, n, v, 0.1).x - 1.0).abs() < 1e-5);
        let off = [light(Vec3::new(0.0, 0.0, 1.0))];
        let s = specular(&off, n, v, 0.1).x;
        assert!(s > 0.0 && s < 0.5, "{s}");
        assert!(specular(&off, n, v, 0.0).x.is_finite());
        assert!((phong(&mirror, n, v, 20.0).x - 1.0).abs() < 1e-5);
    }

    #[test]
    fn fresnel_limits() {
        let n = Vec3::Z;
        let f = fresnel(Vec3::new(0.0, 0.0, -1.0), n, 1.0 / 1.5);
        assert!((f.kr - 0.04).abs() < 1e-3, "{}", f.kr);
        assert!((f.kr + f.kt - 1.0).abs() < 1e-6);
        // Grazing incidence reflects (almost) everything.
        let g = fresnel(Vec3::new(1.0, 0.0, -1e-4), n, 1.0 / 1.5);
        assert!(g.kr > 0.99);
        // Total internal reflection from the dense side.
        let t = fresnel(Vec3::new(1.0, 0.0, -0.2), n, 1.5);
        assert_eq!((t.kr, t.t), (1.0, Vec3::ZERO));
        assert_eq!(
            refract(Vec3::new(0.0, 0.0, -1.0), n, 1.0),
            Vec3::new(0.0, 0.0, -1.0)
        );
    }

    proptest! {
        #[test]
        fn terms_are_bounded(lx in -1.0f32..1.0, ly in -1.0f32..1.0, lz in -1.0f32..1.0,
                             vx in -1.0f32..1.0, vy in -1.0f32..1.0, r in 0.0f32..1.0) {
            let n = Vec3::Z;
            let l = Vec3::new(lx, ly, lz);
            let v = Vec3::new(vx, vy, 1.0).normalize();
            let d = diffuse_term(l, n);
            let s = specular_term(l, n, v, r);
            prop_assert!((0.0..=1.0).contains(&d));
            prop_assert!((0.0..=1.0 + 1e-6).contains(&s));
            let f = fresnel(Vec3::new(lx, ly, -1.0), n, 1.0 / 1.33);
            prop_assert!((0.0..=1.0).contains(&f.kr));
        }
    }
}
