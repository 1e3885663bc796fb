//! In-memory images and the sRGB transfer function.
//!
//! Owns [`Image`] (linear RGB, f32, row-major, top row first), [`GrayImage`] (one f32 channel)
//! and the exact sRGB encode/decode pair (IEC 61966-2-1):
//! `encode(c) = 12.92·c` for `c ≤ 0.0031308`, else `1.055·c^(1/2.4) − 0.055`;
//! `decode(e) = e/12.92` for `e ≤ 0.04045`, else `((e + 0.055)/1.055)^2.4`.
//!
//! Invariant: `pixels.len() == width·height` (constructors check it).

use glam::Vec3;

use crate::error::ImageError;

/// sRGB-encodes a linear value (clamped to [0, 1]; NaN → 0).
#[inline]
pub fn srgb_encode(c: f32) -> f32 {
    let c = if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) };
    if c <= 0.003_130_8 {
        12.92 * c
    } else if c >= 1.0 {
        1.0
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// [`srgb_encode`] rounded to 8 bits, `round(255·encode(c))`, without a `powf` per channel: the
/// smallest linear value of each of the 255 steps is found once (bisection over the f32 bit
/// patterns of [0, 1], where both functions are monotonic) and a value's code is the number of
/// steps at or below it. Equal to the formula for every f32 (tested at and around every step).
#[inline]
pub fn srgb_encode_u8(c: f32) -> u8 {
    static STEPS: std::sync::OnceLock<[f32; 255]> = std::sync::OnceLock::new();
    let steps = STEPS.get_or_init(|| {
        let code = |c: f32| (srgb_encode(c) * 255.0 + 0.5) as u8;
        std::array::from_fn(|k| {
            // The first f32 in [0, 1] whose code exceeds k (non-negative floats order as bits).
            let (mut lo, mut hi) = (0u32, 1f32.to_bits());
            while lo < hi {
                let mid = lo + (hi - lo) / 2;
                if code(f32::from_bits(mid)) > k as u8 {
                    hi = mid;
                } else {
                    lo = mid + 1;
                }
            }
            f32::from_bits(lo)
        })
    });
    if c.is_nan() {
        return 0;
    }
    steps.partition_point(|&s| s <= c) as u8
}

/// Decodes an sRGB-encoded value in [0, 1] to linear.
#[inline]
pub fn srgb_decode(e: f32) -> f32 {
    let e = if e.is_nan() { 0.0 } else { e.clamp(0.0, 1.0) };
    if e <= 0.040_45 {
        e / 12.92
    } else {
        ((e + 0.055) / 1.055).powf(2.4)
    }
}

/// Rec. 709 luminance of a linear RGB colour.
#[inline]
pub fn luminance(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// A linear RGB image.
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    width: u32,
    height: u32,
    pixels: Vec<Vec3>,
}

impl Image {
    /// An image filled with `color`; at least 1×1 (a zero dimension becomes 1).
    pub fn filled(width: u32, height: u32, color: Vec3) -> Self {
        let (width, height) = (width.max(1), height.max(1));
        Self {
            width,
            height,
            pixels: vec![color; (width * height) as usize],
        }
    }

    /// Wraps a pixel buffer (row-major, top row first); fails if the length is not width·height.
    pub fn from_pixels(width: u32, height: u32, pixels: Vec<Vec3>) -> Result<Self, ImageError> {
        if width == 0 || height == 0 || pixels.len() != (width as usize) * (height as usize) {
            return Err(ImageError::BadSize {
                width,
                height,
                len: pixels.len(),
            });
        }
        Ok(Self {
            width,
            height,
            pixels,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// All pixels, row-major.
    pub fn pixels(&self) -> &[Vec3] {
        &self.pixels
    }

    /// Mutable pixels, row-major.
    pub fn pixels_mut(&mut self) -> &mut [Vec3] {
        &mut self.pixels
    }

    /// The pixel at (x, y), clamped to the image (never panics).
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> Vec3 {
        let x = x.min(self.width - 1);
        let y = y.min(self.height - 1);
        self.pixels[(y * self.width + x) as usize]
    }

    /// Sets the pixel at (x, y); ignored outside the image.
    pub fn set(&mut self, x: u32, y: u32, c: Vec3) {
        if x < self.width && y < self.height {
            self.pixels[(y * self.width + x) as usize] = c;
        }
    }

    /// Per-pixel luminance.
    pub fn luminance(&self) -> GrayImage {
        GrayImage {
            width: self.width,
            height: self.height,
            pixels: self.pixels.iter().map(|&c| luminance(c)).collect(),
        }
    }
}

/// A single-channel f32 image (data pictures, luminance).
#[derive(Debug, Clone, PartialEq)]
pub struct GrayImage {
    width: u32,
    height: u32,
    pixels: Vec<f32>,
}

impl GrayImage {
    /// Wraps a buffer (row-major); fails if the length is not width·height.
    pub fn from_pixels(width: u32, height: u32, pixels: Vec<f32>) -> Result<Self, ImageError> {
        if width == 0 || height == 0 || pixels.len() != (width as usize) * (height as usize) {
            return Err(ImageError::BadSize {
                width,
                height,
                len: pixels.len(),
            });
        }
        Ok(Self {
            width,
            height,
            pixels,
        })
    }

    /// The data-age picture (paper Fig. 3): brighter is younger. Age 0 → 1.0 (white),
    /// `max_age` or older → a floor of 0.1; pixels without data (NaN or negative age) → 0 (black).
    pub fn from_ages(
        width: u32,
        height: u32,
        ages: &[f32],
        max_age: f32,
    ) -> Result<Self, ImageError> {
        let max_age = if max_age.is_finite() && max_age > 0.0 {
            max_age
        } else {
            1.0
        };
        let pixels = ages
            .iter()
            .map(|&a| {
                if a.is_nan() || a < 0.0 {
                    0.0
                } else {
                    1.0 - 0.9 * (a / max_age).min(1.0)
                }
            })
            .collect();
        Self::from_pixels(width, height, pixels)
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// All values, row-major.
    pub fn pixels(&self) -> &[f32] {
        &self.pixels
    }

    /// The value at (x, y), clamped to the image.
    #[inline]
    pub fn get(&self, x: u32, y: u32) -> f32 {
        let x = x.min(self.width - 1);
        let y = y.min(self.height - 1);
        self.pixels[(y * self.width + x) as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_8_bit_encoder_equals_the_formula_everywhere() {
        let formula = |c: f32| (srgb_encode(c) * 255.0 + 0.5) as u8;
        let mut probes: Vec<f32> = (0..=200_000).map(|i| i as f32 / 200_000.0).collect();
        // 4096 floats either side of every step's analytic edge, and values outside [0, 1].
        for k in 0..255 {
            let edge = srgb_decode((k as f32 + 0.5) / 255.0);
            for d in -4096i64..=4096 {
                let bits = (edge.to_bits() as i64 + d).clamp(0, 1f32.to_bits() as i64);
                probes.push(f32::from_bits(bits as u32));
            }
        }
        probes.extend([-1.0, -0.0, 1.5, f32::INFINITY, f32::NEG_INFINITY, f32::NAN]);
        for c in probes {
            assert_eq!(
                srgb_encode_u8(c),
                formula(c),
                "at {c:e} ({:#x})",
                c.to_bits()
            );
        }
    }

    #[test]
    fn srgb_round_trips_and_hits_reference_values() {
        for k in 0..=100 {
            let c = k as f32 / 100.0;
            assert!((srgb_decode(srgb_encode(c)) - c).abs() < 1e-5);
        }
        assert!((srgb_encode(0.5) - 0.735_356_9).abs() < 1e-5);
        assert!((srgb_decode(0.5) - 0.214_041_1).abs() < 1e-5);
        assert_eq!(srgb_encode(f32::NAN), 0.0);
        assert_eq!(srgb_encode(2.0), 1.0);
    }

    #[test]
    fn sizes_are_checked() {
        assert!(Image::from_pixels(2, 2, vec![Vec3::ZERO; 3]).is_err());
        assert!(GrayImage::from_pixels(0, 2, vec![]).is_err());
        let mut img = Image::filled(0, 3, Vec3::ONE);
        assert_eq!((img.width(), img.height()), (1, 3));
        img.set(5, 5, Vec3::ZERO);
        assert_eq!(img.get(9, 9), Vec3::ONE);
    }

    #[test]
    fn age_picture_is_brighter_when_younger() {
        let g = GrayImage::from_ages(4, 1, &[0.0, 2.0, 100.0, f32::NAN], 4.0).unwrap();
        assert_eq!(g.get(0, 0), 1.0);
        assert!(g.get(1, 0) < 1.0 && g.get(1, 0) > g.get(2, 0));
        assert!((g.get(2, 0) - 0.1).abs() < 1e-6);
        assert_eq!(g.get(3, 0), 0.0);
    }
}
