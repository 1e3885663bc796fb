//! Cheap, deterministic `log2` and `exp2` for FELINE's plan (DESIGN.md §5 steps 5 and 7).
//!
//! [`log2_lanes`] and [`exp2_lanes`] are the same functions on four lanes, the same IEEE
//! operations in the same order, so lane `k` is the scalar function of input `k`, to the bit.
//!
//! Both split the float into exponent bits and a mantissa and evaluate a degree-5 polynomial
//! (least-squares minimax fits) in plain IEEE single arithmetic, so they return the same bits on
//! every machine and thread, unlike libm calls whose implementation may vary.
//!
//! Accuracy (tested against libm below):
//! - [`log2`]: absolute error ≤ 2e-5 for inputs in [2^−24, 2^24] (the polynomial's 1.6e-5 plus
//!   rounding; beyond, the result's own ulp adds), exact (an integer) at powers of two. It sets the level of detail, so the error moves the trilinear lerp weight between two
//!   levels by at most 2e-5.
//! - [`exp2`]: relative error ≤ 5e-7 for inputs in [−126, 0]; 0 below −126. It sets the Gaussian
//!   falloff of the probe weights, which are normalized afterwards.

use bytemuck::cast;
use wide::{f32x4, i32x4, CmpGt, CmpLt};

/// Coefficients of `log2(1 + y) ≈ y·(c1 + y·(c2 + …))` on `y ∈ [0, 1)`.
const LOG2: [f32; 5] = [
    1.441_917_1,
    -0.709_096_43,
    0.415_606_05,
    -0.193_575_7,
    0.045_149_047,
];

/// Coefficients of `2^f − 1 ≈ f·(d1 + f·(d2 + …))` on `f ∈ [0, 1)`.
const EXP2: [f32; 5] = [
    0.693_151_7,
    0.240_159_27,
    0.055_818_677,
    0.008_990_995,
    0.001_879_319,
];

/// `y·(k[0] + y·(k[1] + …))` by Horner's rule.
#[inline(always)]
fn horner(k: &[f32; 5], y: f32) -> f32 {
    y * (k[0] + y * (k[1] + y * (k[2] + y * (k[3] + y * k[4]))))
}

/// `log2(x)` for a normal positive finite `x` (see the module's accuracy note); other inputs
/// give a finite but meaningless value.
#[inline(always)]
pub(crate) fn log2(x: f32) -> f32 {
    let bits = x.to_bits();
    let exponent = ((bits >> 23) & 0xff) as i32 - 127;
    let mantissa = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    exponent as f32 + horner(&LOG2, mantissa - 1.0)
}

/// `2^x` for `x ≤ 0` (see the module's accuracy note): 0 below −126, 1 at 0, never negative.
#[inline(always)]
pub(crate) fn exp2(x: f32) -> f32 {
    // Also 0 for NaN.
    if x.is_nan() || x < -126.0 {
        return 0.0;
    }
    let x = x.min(0.0);
    // floor(x) for x in [−126, 0]: truncation rounds up for negative non-integers.
    let t = x as i32;
    let i = t - ((t as f32) > x) as i32;
    let f = x - i as f32;
    let scale = f32::from_bits(((i + 127) as u32) << 23);
    scale * (1.0 + horner(&EXP2, f))
}

/// [`horner`] on four lanes.
#[inline(always)]
fn horner_lanes(k: &[f32; 5], y: f32x4) -> f32x4 {
    let c = |i: usize| f32x4::splat(k[i]);
    y * (c(0) + y * (c(1) + y * (c(2) + y * (c(3) + y * c(4)))))
}

/// [`log2`] of each lane.
#[inline(always)]
pub(crate) fn log2_lanes(x: f32x4) -> f32x4 {
    let bits: i32x4 = cast(x);
    let exponent: i32x4 = ((bits >> 23_i32) & i32x4::splat(0xff)) - i32x4::splat(127);
    let mantissa: f32x4 = cast((bits & i32x4::splat(0x007f_ffff)) | i32x4::splat(0x3f80_0000));
    exponent.round_float() + horner_lanes(&LOG2, mantissa - f32x4::ONE)
}

/// [`exp2`] of each lane.
#[inline(always)]
pub(crate) fn exp2_lanes(x: f32x4) -> f32x4 {
    let zero = x.is_nan() | x.cmp_lt(f32x4::splat(-126.0));
    let x = x.min(f32x4::ZERO);
    let t = x.trunc_int();
    // A true comparison is all ones, -1 as an integer: t + mask is t − 1 where t > x.
    let i = t + cast::<f32x4, i32x4>(t.round_float().cmp_gt(x));
    let f = x - i.round_float();
    let scale: f32x4 = cast((i + i32x4::splat(127)) << 23_i32);
    zero.blend(f32x4::ZERO, scale * (f32x4::ONE + horner_lanes(&EXP2, f)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn log2_is_exact_at_powers_of_two() {
        for k in -126..=127 {
            assert_eq!(log2(2f32.powi(k)), k as f32);
        }
    }

    #[test]
    fn exp2_edges() {
        assert_eq!(exp2(0.0), 1.0);
        assert_eq!(exp2(-1.0), 0.5);
        assert_eq!(exp2(-126.0), f32::MIN_POSITIVE);
        assert_eq!(exp2(-127.0), 0.0);
        assert_eq!(exp2(f32::NEG_INFINITY), 0.0);
        assert_eq!(exp2(f32::NAN), 0.0);
    }

    proptest! {
        #[test]
        fn lanes_are_the_scalar_functions_to_the_bit(
            a in proptest::num::f32::ANY, b in -200.0f32..1e30, c in 1e-30f32..1e30, d in -130.0f32..=0.0,
        ) {
            let x = [a, b, c, d];
            let (l, e) = (log2_lanes(f32x4::from(x)).to_array(), exp2_lanes(f32x4::from(x)).to_array());
            for k in 0..4 {
                prop_assert_eq!(l[k].to_bits(), log2(x[k]).to_bits(), "log2 {}", x[k]);
                prop_assert_eq!(e[k].to_bits(), exp2(x[k]).to_bits(), "exp2 {}", x[k]);
            }
        }

        #[test]
        fn log2_within_2e_5_of_libm(x in 6e-8f32..1.6e7) {
            prop_assert!((log2(x) - x.log2()).abs() <= 2e-5, "{x}: {} vs {}", log2(x), x.log2());
        }

        #[test]
        fn log2_near_one_within_2e_5(x in 1.0f32..4.0) {
            prop_assert!((log2(x) - x.log2()).abs() <= 2e-5);
        }

        #[test]
        fn exp2_within_5e_7_relative_of_libm(x in -126.0f32..=0.0) {
            let (a, b) = (exp2(x), x.exp2());
            prop_assert!(a >= 0.0 && (a - b).abs() <= 5e-7 * b, "{x}: {a} vs {b}");
        }
    }
}
