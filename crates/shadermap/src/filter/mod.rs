//! Reconstruction filters over the sparse pyramid: FELINE (the paper's), and trilinear, EWA and
//! point as references (DESIGN.md §5).
//!
//! A lookup takes a [`Footprint`] — (u, v) and the screen-space derivatives du/dx, dv/dx, du/dy,
//! dv/dy of one sample — and a [`Filter`]. The filters only decide *where* to read and with what
//! weight; the [`crate::Sampler`] reads texels across tile edges and accumulates.
//!
//! Architecture invariant: every filter's weights are non-negative and sum to one, so a constant
//! map returns the constant for any footprint, and any input (zero, parallel, huge or NaN
//! derivatives) reads finite positions.

mod approx;
pub mod ellipse;
pub mod ewa;
pub mod feline;
mod feline_lanes;

pub use ellipse::Ellipse;
pub use ewa::EwaParams;
pub use feline::{FelineParams, FelinePlan, ProbeSpacing, MAX_PROBES};

/// One sample's (u, v) and screen-space derivatives (per pixel, or per sample footprint).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Footprint {
    /// u of the sample.
    pub u: f32,
    /// v of the sample.
    pub v: f32,
    /// ∂u/∂x.
    pub dudx: f32,
    /// ∂v/∂x.
    pub dvdx: f32,
    /// ∂u/∂y.
    pub dudy: f32,
    /// ∂v/∂y.
    pub dvdy: f32,
}

impl Footprint {
    /// A footprint from (u, v) and the four derivatives.
    pub fn new(u: f32, v: f32, dudx: f32, dvdx: f32, dudy: f32, dvdy: f32) -> Self {
        Footprint {
            u,
            v,
            dudx,
            dvdx,
            dudy,
            dvdy,
        }
    }

    /// (u, v) with non-finite coordinates replaced by 0, so every filter reads somewhere.
    #[inline(always)]
    pub(crate) fn finite_uv(&self) -> (f32, f32) {
        let f = |x: f32| if x.is_finite() { x } else { 0.0 };
        (f(self.u), f(self.v))
    }

    /// The derivatives in level-0 texels: (ux, vx, uy, vy) = (W0·du/dx, H0·dv/dx, W0·du/dy,
    /// H0·dv/dy).
    #[inline(always)]
    pub(crate) fn texel_jacobian(&self, w0: f32, h0: f32) -> [f32; 4] {
        [
            w0 * self.dudx,
            h0 * self.dvdx,
            w0 * self.dudy,
            h0 * self.dvdy,
        ]
    }
}

/// Which reconstruction filter a lookup uses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Filter {
    /// The nearest level-0 texel: no filtering (tests only).
    Point,
    /// One trilinear probe, level from the major axis: isotropic, blurs along the minor axis.
    Trilinear,
    /// FELINE: trilinear probes along the major axis, level from the minor axis.
    Feline(FelineParams),
    /// Elliptical weighted average over every texel of the ellipse: the quality reference.
    Ewa(EwaParams),
}

impl Default for Filter {
    fn default() -> Self {
        Filter::Feline(FelineParams::default())
    }
}
