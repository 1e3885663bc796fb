//! Image-quality metrics for comparing renders against references (DESIGN.md §7).
//!
//! Owns [`psnr`], [`ssim`], [`mean_abs_diff`], [`difference_image`] and [`write_difference_png`].
//!
//! Definitions (all in f64, over every pixel):
//! - **PSNR** `= 10·log10(1 / MSE)` dB, MSE averaged over pixels and the R, G, B channels, with
//!   values clamped to [0, 1] (peak 1) in the chosen [`Space`]: `Linear` (the renderer's values)
//!   or `Srgb` (after the sRGB curve, closer to what a viewer sees). Identical images → +∞.
//! - **SSIM** (Wang et al. 2004) on the *display luma* `Y' = 0.2126R' + 0.7152G' + 0.0722B'` of
//!   the sRGB-encoded values, dynamic range L = 1, `C₁ = (0.01L)²`, `C₂ = (0.03L)²`, an 11 × 11
//!   Gaussian window with σ = 1.5 (normalized), evaluated at every window position fully inside
//!   the image (no padding) and averaged: `SSIM = mean[(2μₓμᵧ + C₁)(2σₓᵧ + C₂) /
//!   ((μₓ² + μᵧ² + C₁)(σₓ² + σᵧ² + C₂))]`. Needs images of at least 11 × 11.
//! - **Mean absolute difference** of linear values (unclamped), over pixels and channels.
//! - **Difference image**: `scale·|a − b|` per channel, linear (write it to PNG to look at it).

use std::path::Path;

use glam::Vec3;

use crate::error::{ImageError, MetricsError};
use crate::image::{srgb_encode, Image};
use crate::image_io::write_png;

/// Which values PSNR compares.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Space {
    /// Linear values clamped to [0, 1].
    Linear,
    /// sRGB-encoded values (of linear values clamped to [0, 1]).
    Srgb,
}

fn check_sizes(a: &Image, b: &Image) -> Result<(), MetricsError> {
    if a.width() != b.width() || a.height() != b.height() {
        return Err(MetricsError::SizeMismatch(
            a.width(),
            a.height(),
            b.width(),
            b.height(),
        ));
    }
    Ok(())
}

fn in_space(c: Vec3, space: Space) -> [f64; 3] {
    let f = |x: f32| -> f64 {
        match space {
            Space::Linear => f64::from(if x.is_nan() { 0.0 } else { x.clamp(0.0, 1.0) }),
            Space::Srgb => f64::from(srgb_encode(x)),
        }
    };
    [f(c.x), f(c.y), f(c.z)]
}

/// Peak signal-to-noise ratio in dB (see the module doc); `f64::INFINITY` for identical images.
pub fn psnr(a: &Image, b: &Image, space: Space) -> Result<f64, MetricsError> {
    check_sizes(a, b)?;
    let mut sum = 0.0;
    for (&ca, &cb) in a.pixels().iter().zip(b.pixels()) {
        let (x, y) = (in_space(ca, space), in_space(cb, space));
        sum += (0..3).map(|k| (x[k] - y[k]) * (x[k] - y[k])).sum::<f64>();
    }
    let mse = sum / (3 * a.pixels().len()) as f64;
    Ok(if mse == 0.0 {
        f64::INFINITY
    } else {
        -10.0 * mse.log10()
    })
}

/// Mean absolute difference of linear values over pixels and channels.
pub fn mean_abs_diff(a: &Image, b: &Image) -> Result<f64, MetricsError> {
    check_sizes(a, b)?;
    let sum: f64 = a
        .pixels()
        .iter()
        .zip(b.pixels())
        .map(|(&x, &y)| {
            let d = (x - y).abs();
            f64::from(d.x) + f64::from(d.y) + f64::from(d.z)
        })
        .sum();
    Ok(sum / (3 * a.pixels().len()) as f64)
}

const SSIM_WINDOW: usize = 11;
const SSIM_SIGMA: f64 = 1.5;

fn display_luma(img: &Image) -> Vec<f64> {
    img.pixels()
        .iter()
        .map(|c| {
            0.2126 * f64::from(srgb_encode(c.x))
                + 0.7152 * f64::from(srgb_encode(c.y))
                + 0.0722 * f64::from(srgb_encode(c.z))
        })
        .collect()
}

/// Separable "valid" Gaussian filtering of a `w × h` image: output `(w−10) × (h−10)`.
fn blur_valid(src: &[f64], w: usize, h: usize, kernel: &[f64; SSIM_WINDOW]) -> Vec<f64> {
    let (ow, oh) = (w + 1 - SSIM_WINDOW, h + 1 - SSIM_WINDOW);
    let mut rows = vec![0.0; ow * h];
    for y in 0..h {
        for x in 0..ow {
            rows[y * ow + x] = (0..SSIM_WINDOW)
                .map(|k| kernel[k] * src[y * w + x + k])
                .sum();
        }
    }
    let mut out = vec![0.0; ow * oh];
    for y in 0..oh {
        for x in 0..ow {
            out[y * ow + x] = (0..SSIM_WINDOW)
                .map(|k| kernel[k] * rows[(y + k) * ow + x])
                .sum();
        }
    }
    out
}

/// Mean structural similarity (see the module doc): 1 for identical images.
pub fn ssim(a: &Image, b: &Image) -> Result<f64, MetricsError> {
    check_sizes(a, b)?;
    let (w, h) = (a.width() as usize, a.height() as usize);
    if w < SSIM_WINDOW || h < SSIM_WINDOW {
        return Err(MetricsError::TooSmall(
            a.width(),
            a.height(),
            SSIM_WINDOW as u32,
        ));
    }
    let mut kernel = [0.0; SSIM_WINDOW];
    let half = (SSIM_WINDOW / 2) as f64;
    for (k, v) in kernel.iter_mut().enumerate() {
        let t = k as f64 - half;
        *v = (-t * t / (2.0 * SSIM_SIGMA * SSIM_SIGMA)).exp();
    }
    let norm: f64 = kernel.iter().sum();
    kernel.iter_mut().for_each(|v| *v /= norm);

    let (x, y) = (display_luma(a), display_luma(b));
    let xx: Vec<f64> = x.iter().map(|v| v * v).collect();
    let yy: Vec<f64> = y.iter().map(|v| v * v).collect();
    let xy: Vec<f64> = x.iter().zip(&y).map(|(p, q)| p * q).collect();
    let (mx, my) = (blur_valid(&x, w, h, &kernel), blur_valid(&y, w, h, &kernel));
    let (sxx, syy, sxy) = (
        blur_valid(&xx, w, h, &kernel),
        blur_valid(&yy, w, h, &kernel),
        blur_valid(&xy, w, h, &kernel),
    );
    let (c1, c2) = (0.01f64.powi(2), 0.03f64.powi(2));
    let mut total = 0.0;
    for i in 0..mx.len() {
        let (ux, uy) = (mx[i], my[i]);
        let vx = sxx[i] - ux * ux;
        let vy = syy[i] - uy * uy;
        let cov = sxy[i] - ux * uy;
        total +=
            ((2.0 * ux * uy + c1) * (2.0 * cov + c2)) / ((ux * ux + uy * uy + c1) * (vx + vy + c2));
    }
    Ok(total / mx.len() as f64)
}

/// `scale·|a − b|` per channel (linear).
pub fn difference_image(a: &Image, b: &Image, scale: f32) -> Result<Image, MetricsError> {
    check_sizes(a, b)?;
    let pixels = a
        .pixels()
        .iter()
        .zip(b.pixels())
        .map(|(&x, &y)| (x - y).abs() * scale)
        .collect();
    Image::from_pixels(a.width(), a.height(), pixels)
        .map_err(|_| MetricsError::SizeMismatch(a.width(), a.height(), b.width(), b.height()))
}

/// Errors of [`write_difference_png`].
#[derive(Debug, thiserror::Error)]
pub enum DifferenceError {
    /// The images cannot be compared.
    #[error(transparent)]
    Metrics(#[from] MetricsError),
    /// The PNG cannot be written.
    #[error(transparent)]
    Image(#[from] ImageError),
}

/// Writes `scale·|a − b|` as an sRGB PNG.
pub fn write_difference_png(
    path: impl AsRef<Path>,
    a: &Image,
    b: &Image,
    scale: f32,
) -> Result<(), DifferenceError> {
    let diff = difference_image(a, b, scale)?;
    write_png(path, &diff)?;
    Ok(())
}

/// NVIDIA's FLIP perceptual difference (mean of the error map, 0 = identical, 1 = maximal), via
/// the maintained `nv-flip` bindings, on sRGB 8-bit versions of the images at the default
/// viewing distance (67 pixels per degree).
pub fn flip(reference: &Image, test: &Image) -> Result<f64, MetricsError> {
    check_sizes(reference, test)?;
    let to8 = |img: &Image| {
        let data: Vec<u8> = img
            .pixels()
            .iter()
            .flat_map(|c| {
                c.to_array()
                    .map(|v| (crate::image::srgb_encode(v.clamp(0.0, 1.0)) * 255.0).round() as u8)
            })
            .collect();
        nv_flip::FlipImageRgb8::with_data(img.width(), img.height(), &data)
    };
    let map = nv_flip::flip(
        to8(reference),
        to8(test),
        nv_flip::DEFAULT_PIXELS_PER_DEGREE,
    );
    Ok(nv_flip::FlipPool::from_image(&map).mean() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn noise_image(w: u32, h: u32, amp: f32, seed: u32) -> Image {
        let mut img = Image::filled(w, h, Vec3::ZERO);
        for y in 0..h {
            for x in 0..w {
                let base = 0.3 + 0.4 * ((x as f32 * 0.3).sin() * (y as f32 * 0.2).cos()).abs();
                let n = crate::raster::jitter(x, y, seed, 5).x - 0.5;
                img.set(x, y, Vec3::splat(base + amp * n));
            }
        }
        img
    }

    #[test]
    fn identical_images() {
        let a = noise_image(20, 16, 0.0, 0);
        assert_eq!(psnr(&a, &a, Space::Linear).unwrap(), f64::INFINITY);
        assert!((ssim(&a, &a).unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(mean_abs_diff(&a, &a).unwrap(), 0.0);
        assert!(difference_image(&a, &a, 10.0)
            .unwrap()
            .pixels()
            .iter()
            .all(|c| *c == Vec3::ZERO));
    }

    #[test]
    fn psnr_of_a_known_offset() {
        let a = Image::filled(8, 8, Vec3::splat(0.5));
        let b = Image::filled(8, 8, Vec3::splat(0.6));
        assert!((psnr(&a, &b, Space::Linear).unwrap() - 20.0).abs() < 1e-3);
        assert!((mean_abs_diff(&a, &b).unwrap() - 0.1).abs() < 1e-6);
        let srgb = psnr(&a, &b, Space::Srgb).unwrap();
        let d = f64::from(srgb_encode(0.6) - srgb_encode(0.5));
        assert!((srgb - (-10.0 * (d * d).log10())).abs() < 1e-3);
    }

    #[test]
    fn ssim_of_flat_images_is_the_luminance_term() {
        let a = Image::filled(12, 12, Vec3::splat(0.2));
        let b = Image::filled(12, 12, Vec3::splat(0.4));
        let (x, y) = (f64::from(srgb_encode(0.2)), f64::from(srgb_encode(0.4)));
        let c1 = 1e-4;
        let expected = (2.0 * x * y + c1) / (x * x + y * y + c1);
        assert!((ssim(&a, &b).unwrap() - expected).abs() < 1e-6);
    }

    #[test]
    fn more_noise_is_worse_and_metrics_are_symmetric() {
        let clean = noise_image(32, 32, 0.0, 0);
        let light = noise_image(32, 32, 0.05, 1);
        let heavy = noise_image(32, 32, 0.3, 1);
        let (sl, sh) = (ssim(&clean, &light).unwrap(), ssim(&clean, &heavy).unwrap());
        assert!(sl > sh && sl < 1.0, "{sl} {sh}");
        assert!((ssim(&light, &clean).unwrap() - sl).abs() < 1e-12);
        assert!(
            psnr(&clean, &light, Space::Linear).unwrap()
                > psnr(&clean, &heavy, Space::Linear).unwrap()
        );
    }

    #[test]
    fn bad_sizes_are_errors() {
        let a = Image::filled(12, 12, Vec3::ZERO);
        let b = Image::filled(12, 13, Vec3::ZERO);
        assert!(matches!(
            psnr(&a, &b, Space::Linear),
            Err(MetricsError::SizeMismatch(..))
        ));
        assert!(matches!(ssim(&a, &b), Err(MetricsError::SizeMismatch(..))));
        assert!(matches!(
            mean_abs_diff(&a, &b),
            Err(MetricsError::SizeMismatch(..))
        ));
        let small = Image::filled(10, 12, Vec3::ZERO);
        assert!(matches!(
            ssim(&small, &small),
            Err(MetricsError::TooSmall(..))
        ));
        assert!(matches!(
            write_difference_png("/nonexistent-dir/d.png", &a, &a, 1.0),
            Err(DifferenceError::Image(ImageError::Io { .. }))
        ));
    }

    #[test]
    fn flip_is_zero_for_identical_images_and_grows_with_difference() {
        let a = Image::filled(32, 32, glam::Vec3::splat(0.5));
        let b = Image::filled(32, 32, glam::Vec3::splat(0.55));
        let c = Image::filled(32, 32, glam::Vec3::new(0.9, 0.1, 0.1));
        assert_eq!(flip(&a, &a).unwrap(), 0.0);
        let (ab, ac) = (flip(&a, &b).unwrap(), flip(&a, &c).unwrap());
        assert!(ab > 0.0 && ac > ab, "{ab} {ac}");
        assert!(flip(&a, &Image::filled(8, 8, glam::Vec3::ZERO)).is_err());
    }
}
