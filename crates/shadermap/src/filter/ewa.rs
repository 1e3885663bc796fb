//! EWA: Heckbert/Greene elliptical weighted average, the quality reference beside FELINE.
//!
//! The footprint ellipse (radii `M`, `m`, clamped like FELINE: `m ≥ 1`, anisotropy at most
//! `max_anisotropy` by lengthening the minor axis) is evaluated at the two levels around
//! `log2(m) − 1` — one level finer than FELINE, so the minor axis spans 2–4 texels and the sum
//! approaches the continuous integral — and blended. At level `L` the ellipse covariance
//! `Σ = S·R·diag(M², m²)·Rᵀ·S` (`S` = level-0 → level-`L` texel scale) is widened by
//! [`RECONSTRUCTION`] texels² (so a footprint smaller than a texel still covers one), and every
//! texel centre `d` with `q = dᵀ·Σ⁻¹·d < 1` is weighted `exp(−α·q)` — the same Gaussian FELINE
//! samples along its major axis. Weights are normalized per level.

use super::Ellipse;
use crate::error::Error;

/// Variance, in texels², added to the ellipse at each level (the reconstruction prefilter).
pub const RECONSTRUCTION: f64 = 0.5;

/// EWA's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EwaParams {
    alpha: f32,
    max_anisotropy: f32,
}

impl Default for EwaParams {
    /// α = 2 (as FELINE), anisotropy up to 64.
    fn default() -> Self {
        EwaParams {
            alpha: 2.0,
            max_anisotropy: 64.0,
        }
    }
}

impl EwaParams {
    /// Parameters with Gaussian falloff `alpha` (finite, ≥ 0) and anisotropy clamp
    /// `max_anisotropy` (1 to 256).
    pub fn new(alpha: f32, max_anisotropy: f32) -> Result<Self, Error> {
        if !(alpha.is_finite() && alpha >= 0.0) {
            return Err(Error::InvalidFilter(format!("EWA alpha {alpha}")));
        }
        if !(1.0..=256.0).contains(&max_anisotropy) {
            return Err(Error::InvalidFilter(format!(
                "EWA max anisotropy {max_anisotropy} outside 1..=256"
            )));
        }
        Ok(EwaParams {
            alpha,
            max_anisotropy,
        })
    }

    /// Gaussian falloff α.
    pub fn alpha(&self) -> f32 {
        self.alpha
    }
}

/// The clamped ellipse of one EWA lookup: its level of detail and level-0 covariance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct EwaEllipse {
    /// `log2(m) − 1` after clamping, at least 0.
    pub lod: f32,
    /// Level-0 covariance `[Σxx, Σxy, Σyy]`.
    pub sigma: [f64; 3],
}

impl EwaEllipse {
    /// `None` for non-finite derivatives (the sampler then reads the coarsest level).
    pub fn new(jacobian: [f32; 4], params: &EwaParams) -> Option<EwaEllipse> {
        let e = Ellipse::from_jacobian(jacobian)?;
        let mut m = e.minor.max(1.0) as f64;
        let major = (e.major as f64).max(m);
        m = m.max(major / params.max_anisotropy as f64);
        let [dx, dy] = [e.dir[0] as f64, e.dir[1] as f64];
        let (mm, nn) = (major * major, m * m);
        // R·diag(M², m²)·Rᵀ with R's columns (dx, dy) and (−dy, dx).
        let sigma = [
            mm * dx * dx + nn * dy * dy,
            (mm - nn) * dx * dy,
            mm * dy * dy + nn * dx * dx,
        ];
        let lod = (m.log2() - 1.0).max(0.0) as f32;
        lod.is_finite().then_some(EwaEllipse { lod, sigma })
    }

    /// The inverse covariance `[Qxx, Qxy, Qyy]` and half-extents at a level whose texels are
    /// `(sx, sy)` level-0 texels' reciprocals (`W_L/W0`, `H_L/H0`).
    pub fn at_level(&self, sx: f64, sy: f64) -> ([f64; 3], [f64; 2]) {
        let [a, b, c] = self.sigma;
        let (a, b, c) = (
            a * sx * sx + RECONSTRUCTION,
            b * sx * sy,
            c * sy * sy + RECONSTRUCTION,
        );
        let det = a * c - b * b;
        ([c / det, -b / det, a / det], [a.sqrt(), c.sqrt()])
    }
}
