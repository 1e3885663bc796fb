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

mod lanes;

use std::ops::Not;

use glam::Vec3;
use wide::f32x4;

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

/// The specular exponent of `roughness`: `SPECULAR_ROUGHNESS_SCALE / max(roughness, MIN_ROUGHNESS)`.
#[inline]
pub fn specular_exponent(roughness: f32) -> f32 {
    SPECULAR_ROUGHNESS_SCALE / roughness.max(MIN_ROUGHNESS)
}

/// Blinn specular term of one light, `max(0, N·H)^exponent` ([`specular_exponent`]), zero for
/// lights behind the surface. `n`, `v` normalized.
#[inline]
pub fn specular_term(l: Vec3, n: Vec3, v: Vec3, exponent: f32) -> f32 {
    let ln = l.normalize_or_zero();
    if (ln.dot(n) > 0.0).not() {
        return 0.0;
    }
    blinn(ln, n, v, exponent)
}

/// `max(0, N·normalize(ln + V))^exponent` for the normalized light direction `ln`.
#[inline(always)]
fn blinn(ln: Vec3, n: Vec3, v: Vec3, exponent: f32) -> f32 {
    let h = (ln + v).normalize_or_zero();
    unit_pow(n.dot(h).max(0.0), exponent)
}

/// Phong term of one light, `max(0, R·normalize(L))^size`, `r` the reflected view direction.
#[inline]
pub fn phong_term(l: Vec3, n: Vec3, r: Vec3, size: f32) -> f32 {
    let ln = l.normalize_or_zero();
    if (ln.dot(n) > 0.0).not() {
        return 0.0;
    }
    unit_pow(r.dot(ln).max(0.0), size)
}

/// `x^e` for `x` in [0, 1] and `e > 0`, the power of the highlight models (`specular`,
/// `phong`): 0 at `x = 0`, 1 at `x = 1`; against libm, relative error ≤ 2e-6 + 2e-7·|log2 x^e|
/// (the rounding of `e·log2 x` in single precision) where `x^e ≥ 2^-100`, and at most 2^-100
/// below (tested below).
///
/// Decision: the highlight is the hottest call of every dynamic phase (a power per light per
/// sample), and libm's `powf` was 13% of a whole render. This one is a few multiplies in plain
/// IEEE single arithmetic — `log2` by an `atanh` series on the mantissa in [√½, √2), `exp2` by
/// a Taylor polynomial on [−½ ln 2, ½ ln 2] — evaluated on four lanes
/// ([`lanes::unit_pow4`], four lights at once in [`diffuse_specular`]), so it gives the same bits
/// on every lane and machine. RSL's `pow()` stays libm's.
#[inline]
pub fn unit_pow(x: f32, e: f32) -> f32 {
    lanes::unit_pow4(f32x4::splat(x), f32x4::splat(e)).to_array()[0]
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
    let e = specular_exponent(roughness);
    lights
        .iter()
        .filter(|s| !s.ambient)
        .map(|s| s.cl * specular_term(s.l, n, v, e))
        .sum()
}

/// `(diffuse(N), specular(N, V, roughness))` in one pass over the lights, each bit for bit
/// what the two functions give: the lighting of `plastic` and its kin. Lights go four at a time
/// through [`lanes::diffuse_specular4`], and their terms are summed in the lights' order.
#[inline]
pub fn diffuse_specular(lights: &[LightSample], n: Vec3, v: Vec3, roughness: f32) -> (Vec3, Vec3) {
    let n = n.normalize_or_zero();
    let v = v.normalize_or_zero();
    let e = specular_exponent(roughness);
    let (mut d, mut sp) = (Vec3::ZERO, Vec3::ZERO);
    for four in lights.chunks(4) {
        let l = lanes::lanes3(std::array::from_fn(|j| {
            four.get(j).map_or(Vec3::ZERO, |s| s.l)
        }));
        let [kd, ks] = lanes::diffuse_specular4(l, lanes::splat3(n), lanes::splat3(v), e);
        let (kd, ks) = (kd.to_array(), ks.to_array());
        for (j, s) in four.iter().enumerate().filter(|(_, s)| !s.ambient) {
            d += s.cl * kd[j];
            sp += s.cl * ks[j];
        }
    }
    (d, sp)
}

/// [`diffuse_specular`] of four samples at once, lanes being samples: `lights[k]`, `n[k]`,
/// `v[k]` are sample k's (every sample sees the same lights, in the same order). Each result
/// is bit for bit sample k's `diffuse_specular` (property-tested); a batch of samples with few
/// lights fills the lanes this way where four lights at a time would leave them empty.
pub fn diffuse_specular_samples(
    lights: [&[LightSample]; 4],
    n_in: [Vec3; 4],
    v_in: [Vec3; 4],
    roughness: f32,
) -> [(Vec3, Vec3); 4] {
    let count = lights[0].len();
    if lights.iter().any(|l| l.len() != count) {
        // Not the same lights: sample by sample.
        return std::array::from_fn(|k| diffuse_specular(lights[k], n_in[k], v_in[k], roughness));
    }
    let (n, v) = (
        lanes::lanes3(n_in.map(Vec3::normalize_or_zero)),
        lanes::lanes3(v_in.map(Vec3::normalize_or_zero)),
    );
    let e = specular_exponent(roughness);
    // The sums on lanes too: per channel `sum + cl·k`, the scalar `+=` of each sample, in the
    // same order; a sample's ambient lights leave its lane as it was.
    let mut sums = [[f32x4::ZERO; 3]; 2];
    for j in 0..count {
        let here = lights.map(|l| l[j]);
        let lit = here.map(|s| !s.ambient);
        if !lit.contains(&true) {
            continue;
        }
        let [kd, ks] = lanes::diffuse_specular4(lanes::lanes3(here.map(|s| s.l)), n, v, e);
        let cl = lanes::lanes3(here.map(|s| s.cl));
        let keep = f32x4::from(lit.map(|b| f32::from_bits(if b { u32::MAX } else { 0 })));
        let some_ambient = lit.contains(&false);
        for (sum, k) in sums.iter_mut().zip([kd, ks]) {
            for (s, c) in sum.iter_mut().zip(cl) {
                let added = *s + c * k;
                *s = if some_ambient {
                    keep.blend(added, *s)
                } else {
                    added
                };
            }
        }
    }
    let [d, sp] = sums.map(|v| v.map(|c| c.to_array()));
    std::array::from_fn(|k| {
        (
            Vec3::new(d[0][k], d[1][k], d[2][k]),
            Vec3::new(sp[0][k], sp[1][k], sp[2][k]),
        )
    })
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
    fn unit_pow_meets_its_bound_on_a_sweep() {
        for i in 1..=2000 {
            let x = i as f32 / 2000.0;
            for k in 0..=120 {
                let e = 10f32.powf(-2.0 + k as f32 / 20.0);
                let (ours, libm) = (unit_pow(x, e), x.powf(e));
                if libm >= 2f32.powi(-100) {
                    let tol = (2e-6 + 2e-7 * libm.log2().abs()) * libm;
                    assert!((ours - libm).abs() <= tol, "{x}^{e}: {ours} vs {libm}");
                } else {
                    assert!(ours <= 2f32.powi(-100), "{x}^{e}: {ours} vs {libm}");
                }
            }
        }
    }

    #[test]
    fn unit_pow_edges() {
        assert_eq!(unit_pow(0.0, 12.5), 0.0);
        assert_eq!(unit_pow(1.0, 12.5), 1.0);
        assert_eq!(unit_pow(0.5, 1.0), 0.5);
        assert_eq!(unit_pow(0.25, 0.5), 0.5);
        assert!(unit_pow(f32::NAN, 2.0).is_nan());
        let sub = unit_pow(1e-40, 0.5) / 1e-40f32.powf(0.5);
        assert!((sub - 1.0).abs() < 3e-6, "{sub}");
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
            let s = specular_term(l, n, v, specular_exponent(r));
            prop_assert!((0.0..=1.0).contains(&d));
            prop_assert!((0.0..=1.0 + 1e-6).contains(&s));
            let f = fresnel(Vec3::new(lx, ly, -1.0), n, 1.0 / 1.33);
            prop_assert!((0.0..=1.0).contains(&f.kr));
        }

        #[test]
        fn unit_pow_agrees_with_libm(x in 0.0f32..=1.0, e in 0.01f32..10_000.0) {
            let (ours, libm) = (unit_pow(x, e), x.powf(e));
            if libm >= 2f32.powi(-100) {
                let tol = (2e-6 + 2e-7 * libm.log2().abs()) * libm;
                prop_assert!((ours - libm).abs() <= tol, "{x}^{e}: {ours} vs {libm}");
            } else {
                prop_assert!(ours <= 2f32.powi(-100), "{x}^{e}: {ours} vs {libm}");
            }
        }

        #[test]
        fn fused_lighting_is_bit_identical(ls in proptest::collection::vec(
                (-5.0f32..5.0, -5.0f32..5.0, -5.0f32..5.0, 0.0f32..2.0, any::<bool>()), 0..6),
                nx in -1.0f32..1.0, vx in -1.0f32..1.0, r in 0.0f32..1.0) {
            let lights: Vec<LightSample> = ls
                .iter()
                .map(|&(x, y, z, c, ambient)| LightSample { cl: Vec3::splat(c), l: Vec3::new(x, y, z), ambient })
                .collect();
            let (n, v) = (Vec3::new(nx, 0.3, 1.0), Vec3::new(vx, -0.2, 1.0));
            let (d, s) = diffuse_specular(&lights, n, v, r);
            prop_assert_eq!(d, diffuse(&lights, n));
            prop_assert_eq!(s, specular(&lights, n, v, r));
            // The same lights at four samples (other normals and views on the other lanes).
            let ns = [n, Vec3::Z, Vec3::new(0.2, -1.0, 0.5), -n];
            let vs = [v, Vec3::new(0.0, 0.6, 1.0), Vec3::X, Vec3::new(vx, 1.0, 0.1)];
            let four = diffuse_specular_samples([&lights[..]; 4], ns, vs, r);
            for k in 0..4 {
                prop_assert_eq!(four[k], diffuse_specular(&lights, ns[k], vs[k], r));
            }
        }
    }
}
