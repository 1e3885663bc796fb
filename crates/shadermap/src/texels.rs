//! How a tile stores its texels: IEEE single ([`TexelPrecision::Float`], the default) or IEEE
//! half ([`TexelPrecision::Half`]: half the bytes, so a budget holds twice the tiles and a
//! lookup's reads touch half the cache lines).
//!
//! A map's precision is part of its [`crate::ShadermapDesc`]. Producers always write `f32`; a
//! half map's tile is rounded once, to nearest even, when it is stored (the `half` crate), and
//! every read widens its halves back exactly, so the filters' arithmetic is the same `f32`
//! arithmetic on either precision. Half keeps 11 significant bits (relative error ≤ 2⁻¹¹ ≈
//! 4.9e-4) over ±65504: enough for colours, weights and normals, not for positions or values
//! beyond that range (they become ±∞): the precision is the map's choice, not a global one.
//!
//! The filters read stored texels through a [`Storage`]: [`Float`], [`Half`] (portable: the
//! `half` crate's conversion, lane by lane) and, on x86-64 CPUs with F16C, [`HalfF16c`] (four
//! halves widened by one instruction), which the sampler uses only inside a function compiled
//! for F16C after detecting it at run time (`sampler.rs`).

use half::f16;
use half::slice::{HalfBitsSliceExt, HalfFloatSliceExt};
use wide::f32x4;

/// How a map's tiles store their texels.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum TexelPrecision {
    /// IEEE single, 4 bytes a channel: exactly what the producer wrote.
    #[default]
    Float,
    /// IEEE half, 2 bytes a channel: the producer's values rounded to nearest even.
    Half,
}

impl TexelPrecision {
    /// Bytes per stored channel.
    pub fn bytes(self) -> usize {
        match self {
            TexelPrecision::Float => 4,
            TexelPrecision::Half => 2,
        }
    }

    /// The name the command line and the reports use: `float` or `half`.
    pub fn name(self) -> &'static str {
        match self {
            TexelPrecision::Float => "float",
            TexelPrecision::Half => "half",
        }
    }
}

/// A tile's stored channels (the lane padding included), in its map's precision.
#[derive(Debug)]
pub(crate) enum Texels {
    Float(Box<[f32]>),
    /// The halves' bits.
    Half(Box<[u16]>),
}

impl Texels {
    /// `data` stored in `precision`, and how many of its finite values that made infinite
    /// (beyond half's ±65504).
    pub(crate) fn store(precision: TexelPrecision, data: Box<[f32]>) -> (Self, u64) {
        match precision {
            TexelPrecision::Float => (Texels::Float(data), 0),
            TexelPrecision::Half => {
                let mut bits = vec![0u16; data.len()].into_boxed_slice();
                bits.reinterpret_cast_mut::<f16>()
                    .convert_from_f32_slice(&data);
                let overflows = data
                    .iter()
                    .zip(&bits)
                    .filter(|(x, &b)| x.is_finite() && f16::from_bits(b).is_infinite())
                    .count();
                (Texels::Half(bits), overflows as u64)
            }
        }
    }

    /// Stored values (channels and padding).
    pub(crate) fn len(&self) -> usize {
        match self {
            Texels::Float(d) => d.len(),
            Texels::Half(d) => d.len(),
        }
    }

    /// Bytes of `values` stored values.
    pub(crate) fn bytes_of(&self, values: usize) -> usize {
        values * self.precision().bytes()
    }

    pub(crate) fn precision(&self) -> TexelPrecision {
        match self {
            Texels::Float(_) => TexelPrecision::Float,
            Texels::Half(_) => TexelPrecision::Half,
        }
    }

    /// Values `at..at + out.len()`, widened to `f32` (exactly).
    pub(crate) fn read(&self, at: usize, out: &mut [f32]) {
        match self {
            Texels::Float(d) => out.copy_from_slice(&d[at..at + out.len()]),
            Texels::Half(d) => {
                let n = out.len();
                for (o, &b) in out.iter_mut().zip(&d[at..at + n]) {
                    *o = f16::from_bits(b).to_f32();
                }
            }
        }
    }
}

/// How the filters read one precision's stored values.
pub(crate) trait Storage: Copy {
    /// A stored value.
    type Value: Copy;
    /// The tile's values, if it has this storage's precision (every tile of a map has the
    /// map's).
    fn values(texels: &Texels) -> Option<&[Self::Value]>;
    /// Value `at`, widened.
    fn get(values: &[Self::Value], at: usize) -> f32;
    /// Values `at..at + 4`, widened, as one vector; the tile's lane padding keeps them in
    /// bounds.
    fn load4(values: &[Self::Value], at: usize) -> f32x4;
}

/// Single-precision tiles.
#[derive(Clone, Copy)]
pub(crate) struct Float;

/// Half-precision tiles, widened by the `half` crate (any CPU).
#[derive(Clone, Copy)]
pub(crate) struct Half;

impl Storage for Float {
    type Value = f32;
    #[inline(always)]
    fn values(texels: &Texels) -> Option<&[f32]> {
        match texels {
            Texels::Float(d) => Some(d),
            Texels::Half(_) => None,
        }
    }
    #[inline(always)]
    fn get(values: &[f32], at: usize) -> f32 {
        values[at]
    }
    #[inline(always)]
    fn load4(values: &[f32], at: usize) -> f32x4 {
        let v: [f32; 4] = values[at..at + 4].try_into().unwrap_or([0.0; 4]);
        f32x4::from(v)
    }
}

impl Storage for Half {
    type Value = u16;
    #[inline(always)]
    fn values(texels: &Texels) -> Option<&[u16]> {
        match texels {
            Texels::Half(d) => Some(d),
            Texels::Float(_) => None,
        }
    }
    #[inline(always)]
    fn get(values: &[u16], at: usize) -> f32 {
        f16::from_bits(values[at]).to_f32()
    }
    #[inline(always)]
    fn load4(values: &[u16], at: usize) -> f32x4 {
        let v: [u16; 4] = values[at..at + 4].try_into().unwrap_or([0; 4]);
        f32x4::from(v.map(|b| f16::from_bits(b).to_f32()))
    }
}

/// Half-precision tiles widened by F16C's `vcvtph2ps`, four values in one instruction. Only
/// for code compiled with the `f16c` target feature on a CPU that has it: the sampler's
/// F16C entry point, called after `is_x86_feature_detected!("f16c")`.
#[cfg(target_arch = "x86_64")]
#[derive(Clone, Copy)]
pub(crate) struct HalfF16c;

#[cfg(target_arch = "x86_64")]
impl Storage for HalfF16c {
    type Value = u16;
    #[inline(always)]
    fn values(texels: &Texels) -> Option<&[u16]> {
        Half::values(texels)
    }
    #[inline(always)]
    fn get(values: &[u16], at: usize) -> f32 {
        Half::get(values, at)
    }
    #[inline(always)]
    #[allow(unsafe_code)]
    fn load4(values: &[u16], at: usize) -> f32x4 {
        use std::arch::x86_64::{_mm_cvtph_ps, _mm_cvtsi64_si128};
        let v: [u16; 4] = values[at..at + 4].try_into().unwrap_or([0; 4]);
        let bits = bytemuck::cast::<[u16; 4], i64>(v);
        // SAFETY: SSE2 is x86-64's baseline, and `HalfF16c` is only used by the sampler's F16C
        // entry point, which runs only after the CPU was found to have F16C; both instructions
        // work on registers only.
        bytemuck::cast(unsafe { _mm_cvtph_ps(_mm_cvtsi64_si128(bits)) })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_storage_rounds_once_and_widens_exactly() {
        let data: Box<[f32]> = [0.1f32, 1.0, -2.5, 65504.0, 1e5, 6e-8, f32::INFINITY, 0.0].into();
        let (t, overflows) = Texels::store(TexelPrecision::Half, data.clone());
        assert_eq!(overflows, 1, "1e5 overflows; ±∞ stays what it was");
        assert_eq!((t.len(), t.bytes_of(t.len())), (8, 16));
        let mut out = [0.0f32; 8];
        t.read(0, &mut out);
        for (&o, &x) in out.iter().zip(data.iter()) {
            assert_eq!(o, f16::from_f32(x).to_f32());
        }
        assert_eq!(out[5..], [f16::from_f32(6e-8).to_f32(), f32::INFINITY, 0.0]);
        assert!(out[4].is_infinite(), "beyond ±65504 a half is infinite");
        assert!((out[0] - 0.1).abs() <= 0.1 * 2f32.powi(-11));
    }

    #[test]
    fn float_storage_is_the_producers_values() {
        let data: Box<[f32]> = [0.1f32, f32::MAX, -0.0, 1e-40].into();
        let (t, overflows) = Texels::store(TexelPrecision::Float, data.clone());
        assert_eq!(overflows, 0);
        let mut out = [1.0f32; 4];
        t.read(0, &mut out);
        assert_eq!(
            out.map(f32::to_bits),
            [0.1f32, f32::MAX, -0.0, 1e-40].map(f32::to_bits)
        );
        assert_eq!(t.bytes_of(4), 16);
    }

    #[test]
    fn every_half_widens_alike_on_every_path() {
        let bits: Vec<u16> = (0..=u16::MAX).chain([0, 0, 0]).collect();
        for at in 0..=u16::MAX as usize {
            let one = Half::get(&bits, at);
            let four = Half::load4(&bits, at).to_array();
            assert_eq!(one.to_bits(), four[0].to_bits());
            #[cfg(target_arch = "x86_64")]
            if std::arch::is_x86_feature_detected!("f16c") {
                let hw = HalfF16c::load4(&bits, at).to_array();
                let same =
                    |a: f32, b: f32| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
                assert!(
                    (0..4).all(|k| same(hw[k], four[k])),
                    "{at}: {hw:?} {four:?}"
                );
            }
        }
    }
}
