//! Four lights at a time: the diffuse and Blinn specular terms and the highlight power on
//! `wide::f32x4` lanes, one light per lane.
//!
//! Invariant: every lane computes exactly the IEEE single operations of the scalar terms in
//! [`super`] (`diffuse_term`, `specular_term`, glam's `normalize_or_zero` and `dot`) in the same
//! order — only `+ − × ÷ √`, compares and selects, never a reciprocal estimate or a fused
//! multiply-add — so a lane gives the scalar term's bits (property-tested in `super`). The
//! highlight power [`unit_pow4`] *is* the scalar [`unit_pow`](super::unit_pow), which runs it on
//! one lane.

use glam::Vec3;
use wide::{f32x4, i32x4, CmpGe, CmpGt, CmpLe, CmpLt};

/// `normalize_or_zero` of four vectors given by components (glam's: `v · (1/√(v·v))`, zero
/// where that reciprocal is not a positive finite number).
#[inline(always)]
fn normalize4(x: f32x4, y: f32x4, z: f32x4) -> (f32x4, f32x4, f32x4) {
    let rcp = f32x4::ONE / (x * x + y * y + z * z).sqrt();
    let ok = rcp.is_finite() & rcp.cmp_gt(f32x4::ZERO);
    (
        ok.blend(x * rcp, f32x4::ZERO),
        ok.blend(y * rcp, f32x4::ZERO),
        ok.blend(z * rcp, f32x4::ZERO),
    )
}

/// Three vectors by component, one per lane.
pub(super) type Lanes3 = [f32x4; 3];

/// Four vectors, one per lane.
#[inline(always)]
pub(super) fn lanes3(w: [Vec3; 4]) -> Lanes3 {
    [
        f32x4::from(w.map(|w| w.x)),
        f32x4::from(w.map(|w| w.y)),
        f32x4::from(w.map(|w| w.z)),
    ]
}

/// `v` on every lane.
#[inline(always)]
pub(super) fn splat3(v: Vec3) -> Lanes3 {
    [f32x4::splat(v.x), f32x4::splat(v.y), f32x4::splat(v.z)]
}

/// Four `(diffuse_term, specular_term)` pairs: lane k is light direction `l[k]` (unnormalized)
/// at normal `n[k]` and view `v[k]` (both normalized) — four lights at one sample, or one
/// light at four samples.
#[inline(always)]
pub(super) fn diffuse_specular4(l: Lanes3, n: Lanes3, v: Lanes3, exponent: f32) -> [f32x4; 2] {
    let (lx, ly, lz) = normalize4(l[0], l[1], l[2]);
    let c = lx * n[0] + ly * n[1] + lz * n[2];
    let lit = c.cmp_gt(f32x4::ZERO);
    let (hx, hy, hz) = normalize4(lx + v[0], ly + v[1], lz + v[2]);
    let nh = n[0] * hx + n[1] * hy + n[2] * hz;
    let nh = nh.cmp_gt(f32x4::ZERO).blend(nh, f32x4::ZERO);
    let ks = unit_pow4(nh, f32x4::splat(exponent));
    [lit.blend(c, f32x4::ZERO), lit.blend(ks, f32x4::ZERO)]
}

/// `1.5·2^23`: adding and subtracting it rounds a float of magnitude below 2^22 to the nearest
/// integer (ties to even) in plain IEEE arithmetic, the same on every lane and machine.
const ROUND: f32 = 12_582_912.0;

/// [`unit_pow`](super::unit_pow) on four lanes (its documentation states the accuracy).
#[inline(always)]
pub(super) fn unit_pow4(x: f32x4, e: f32x4) -> f32x4 {
    let zero = f32x4::ZERO;
    let one = f32x4::ONE;
    // log2(x) = k + log2(m), m in [√½, √2); ln(m) = 2·atanh(s), s = (m − 1)/(m + 1).
    // Subnormal x: scale by 2^24 first (k then counts 24 less).
    let subnormal = x.cmp_lt(f32x4::splat(f32::MIN_POSITIVE));
    let xs = subnormal.blend(x * f32x4::splat(16_777_216.0), x);
    let bits: i32x4 = bytemuck::cast(xs);
    let biased: i32x4 = (bits >> 23) & i32x4::splat(0xff);
    let mantissa: f32x4 =
        bytemuck::cast((bits & i32x4::splat(0x007f_ffff)) | i32x4::splat(0x3f80_0000));
    let high = mantissa.cmp_gt(f32x4::splat(std::f32::consts::SQRT_2));
    let m = high.blend(mantissa * f32x4::splat(0.5), mantissa);
    let k = biased.round_float() - f32x4::splat(127.0) + high.blend(one, zero)
        - subnormal.blend(f32x4::splat(24.0), zero);
    let s = (m - one) / (m + one);
    let s2 = s * s;
    let series = one
        + s2 * (f32x4::splat(1.0 / 3.0)
            + s2 * (f32x4::splat(1.0 / 5.0) + s2 * (f32x4::splat(1.0 / 7.0) + s2 / 9.0)));
    let y = e * (k + f32x4::splat(2.0 * std::f32::consts::LOG2_E) * (s * series));
    // 2^y = 2^i · e^(t), i = round(y), t = (y − i)·ln 2 in [−½ ln 2, ½ ln 2].
    let underflow = y.cmp_lt(f32x4::splat(-100.0));
    let yc = underflow.blend(zero, y);
    let i = (yc + f32x4::splat(ROUND)) - f32x4::splat(ROUND);
    let t = (yc - i) * f32x4::splat(std::f32::consts::LN_2);
    let p = one
        + t * (one
            + t * (f32x4::splat(1.0 / 2.0)
                + t * (f32x4::splat(1.0 / 6.0)
                    + t * (f32x4::splat(1.0 / 24.0)
                        + t * (f32x4::splat(1.0 / 120.0) + t / 720.0)))));
    let scale: f32x4 = bytemuck::cast((i.trunc_int() + i32x4::splat(127)) << 23);
    let pow = underflow.blend(zero, p * scale);
    // The edges, last so they win: NaN in, NaN out; x ≤ 0 gives 0 (1 for e ≤ 0); x ≥ 1 gives 1.
    let nonpositive = x.cmp_le(zero);
    let edge = nonpositive.blend(e.cmp_gt(zero).blend(zero, one), pow);
    let edge = x.cmp_ge(one).blend(one, edge);
    (x.is_nan() | e.is_nan()).blend(f32x4::splat(f32::NAN), edge)
}
