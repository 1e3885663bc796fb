//! Colour-space conversions for RSL `ctransform` and colour variation in native shaders.
//!
//! All colours are `Vec3`. RGB is linear. HSV and HSL store hue in [0, 1) (a full turn is 1, as
//! in RSL), saturation and value/lightness in [0, 1] for RGB inside the unit cube. Conversions
//! are exact inverses (up to rounding) for RGB in [0, 1]³; for other input they still return
//! finite values for finite input. Luminance uses the Rec. 709 weights of linear RGB.
//!
//! Invariant: pure, allocation-free, no panics.

use std::ops::Not;

use glam::Vec3;
use thiserror::Error;

/// Rec. 709 luminance weights of linear RGB.
pub const LUMINANCE_WEIGHTS: Vec3 = Vec3::new(0.2126, 0.7152, 0.0722);

/// A colour space RSL names in `ctransform` / `color "space" (…)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ColorSpace {
    /// Linear RGB, the working space.
    Rgb,
    /// Hue, saturation, value.
    Hsv,
    /// Hue, saturation, lightness.
    Hsl,
}

/// A colour space name that is not supported.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("unknown colour space \"{0}\" (expected rgb, hsv or hsl)")]
pub struct UnknownColorSpace(pub String);

impl ColorSpace {
    /// The space for an RSL name (case-insensitive).
    pub fn from_name(name: &str) -> Result<Self, UnknownColorSpace> {
        match name.to_ascii_lowercase().as_str() {
            "rgb" => Ok(Self::Rgb),
            "hsv" => Ok(Self::Hsv),
            "hsl" => Ok(Self::Hsl),
            _ => Err(UnknownColorSpace(name.to_owned())),
        }
    }

    /// Converts a colour from this space to RGB.
    #[inline]
    pub fn to_rgb(self, c: Vec3) -> Vec3 {
        match self {
            Self::Rgb => c,
            Self::Hsv => hsv_to_rgb(c),
            Self::Hsl => hsl_to_rgb(c),
        }
    }

    /// Converts an RGB colour into this space.
    #[inline]
    pub fn from_rgb(self, c: Vec3) -> Vec3 {
        match self {
            Self::Rgb => c,
            Self::Hsv => rgb_to_hsv(c),
            Self::Hsl => rgb_to_hsl(c),
        }
    }
}

/// RSL `ctransform(from, to, c)`.
#[inline]
pub fn ctransform(from: ColorSpace, to: ColorSpace, c: Vec3) -> Vec3 {
    to.from_rgb(from.to_rgb(c))
}

/// Linear-RGB luminance.
#[inline]
pub fn luminance(c: Vec3) -> f32 {
    c.dot(LUMINANCE_WEIGHTS)
}

/// Hue in [0, 1) of an RGB colour with the given max, min and chroma (0 for greys).
#[inline]
fn hue(c: Vec3, max: f32, chroma: f32) -> f32 {
    if (chroma > 0.0).not() {
        return 0.0;
    }
    let h = if max == c.x {
        (c.y - c.z) / chroma
    } else if max == c.y {
        (c.z - c.x) / chroma + 2.0
    } else {
        (c.x - c.y) / chroma + 4.0
    };
    let h = h / 6.0;
    let h = h - h.floor();
    if h >= 1.0 {
        0.0
    } else {
        h
    }
}

/// RGB from hue, chroma and the offset added to every channel.
#[inline]
fn from_hue(h: f32, chroma: f32, m: f32) -> Vec3 {
    let h6 = (h - h.floor()) * 6.0;
    let x = chroma * (1.0 - ((h6 % 2.0) - 1.0).abs());
    let rgb = match h6 as u32 {
        0 => Vec3::new(chroma, x, 0.0),
        1 => Vec3::new(x, chroma, 0.0),
        2 => Vec3::new(0.0, chroma, x),
        3 => Vec3::new(0.0, x, chroma),
        4 => Vec3::new(x, 0.0, chroma),
        _ => Vec3::new(chroma, 0.0, x),
    };
    rgb + Vec3::splat(m)
}

/// RGB → HSV.
#[inline]
pub fn rgb_to_hsv(c: Vec3) -> Vec3 {
    let max = c.max_element();
    let min = c.min_element();
    let chroma = max - min;
    let s = if max > 0.0 { chroma / max } else { 0.0 };
    Vec3::new(hue(c, max, chroma), s, max)
}

/// HSV → RGB.
#[inline]
pub fn hsv_to_rgb(c: Vec3) -> Vec3 {
    let chroma = c.z * c.y;
    from_hue(c.x, chroma, c.z - chroma)
}

/// RGB → HSL.
#[inline]
pub fn rgb_to_hsl(c: Vec3) -> Vec3 {
    let max = c.max_element();
    let min = c.min_element();
    let chroma = max - min;
    let l = 0.5 * (max + min);
    let denom = 1.0 - (2.0 * l - 1.0).abs();
    let s = if denom > 0.0 && chroma > 0.0 {
        chroma / denom
    } else {
        0.0
    };
    Vec3::new(hue(c, max, chroma), s, l)
}

/// HSL → RGB.
#[inline]
pub fn hsl_to_rgb(c: Vec3) -> Vec3 {
    let chroma = (1.0 - (2.0 * c.z - 1.0).abs()) * c.y;
    from_hue(c.x, chroma, c.z - 0.5 * chroma)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn known_values() {
        let red = Vec3::new(1.0, 0.0, 0.0);
        assert_eq!(rgb_to_hsv(red), Vec3::new(0.0, 1.0, 1.0));
        assert_eq!(rgb_to_hsl(red), Vec3::new(0.0, 1.0, 0.5));
        let cyan = hsv_to_rgb(Vec3::new(0.5, 1.0, 1.0));
        assert!((cyan - Vec3::new(0.0, 1.0, 1.0)).length() < 1e-6);
        assert_eq!(rgb_to_hsv(Vec3::splat(0.5)), Vec3::new(0.0, 0.0, 0.5));
        assert!((luminance(Vec3::ONE) - 1.0).abs() < 1e-6);
        assert_eq!(ColorSpace::from_name("HSV"), Ok(ColorSpace::Hsv));
        assert!(ColorSpace::from_name("xyz").is_err());
    }

    proptest! {
        #[test]
        fn round_trips(r in 0.0f32..1.0, g in 0.0f32..1.0, b in 0.0f32..1.0) {
            let c = Vec3::new(r, g, b);
            prop_assert!((hsv_to_rgb(rgb_to_hsv(c)) - c).abs().max_element() < 1e-4);
            prop_assert!((hsl_to_rgb(rgb_to_hsl(c)) - c).abs().max_element() < 1e-4);
            let h = ctransform(ColorSpace::Rgb, ColorSpace::Hsl, c);
            prop_assert!((0.0..1.0).contains(&h.x));
            prop_assert!((ctransform(ColorSpace::Hsl, ColorSpace::Rgb, h) - c).abs().max_element() < 1e-4);
        }
    }
}
