//! How a scene is rendered: the [`Mode`] (direct or shadermap), the [`LookupRate`] and the
//! [`RenderSettings`].

use crate::film::PixelFilter;
use crate::scene::Binding;
use shadermap::{Filter, TexelPrecision};

/// Screen tile side in pixels (the shading batch).
pub const SCREEN_TILE: u32 = 16;

/// How the static phase reaches the dynamic phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Unfactored: static then dynamic phase at every sample.
    Direct,
    /// Static phase stored in shadermaps, read through a filter.
    Shadermap,
}

impl Mode {
    /// Lower-case name (`direct`, `shadermap`).
    pub fn name(self) -> &'static str {
        match self {
            Mode::Direct => "direct",
            Mode::Shadermap => "shadermap",
        }
    }
}

/// How often shadermap lookups filter an object's static channels: the dynamic phase runs at
/// every sample either way.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LookupRate {
    /// Once per pixel and stretch of surface — its covered samples on one triangle, or on
    /// neighbouring triangles of the object whose (u, v) lie within the first sample's
    /// footprint (never across a seam) — at their (u, v) centroid, shared by those samples:
    /// the footprint is the pixel's (the shading rate's), so its samples would filter nearly
    /// the same area (multisampling's once-per-pixel shading, Reyes's one shading sample per
    /// micropolygon).
    #[default]
    Pixel,
    /// At every sample (the paper's renderer).
    Sample,
}

impl LookupRate {
    /// Lower-case name (`pixel`, `sample`).
    pub fn name(self) -> &'static str {
        match self {
            LookupRate::Pixel => "pixel",
            LookupRate::Sample => "sample",
        }
    }
}

/// How to render a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderSettings {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel (1, 4, 16, 64, …: a perfect square).
    pub spp: u32,
    /// RenderMan `ShadingRate`: the footprint area in pixels that lookups and direct-mode
    /// band-limiting filter over (1: the pixel), independent of `spp`.
    pub shading_rate: f32,
    /// How often shadermap lookups run (direct mode's static phase runs at every sample).
    pub lookup_rate: LookupRate,
    /// Direct or shadermap shading.
    pub mode: Mode,
    /// Reconstruction filter for shadermap lookups.
    pub filter: Filter,
    /// Override every object's shadermap tile size.
    pub tile_size: Option<u32>,
    /// Override how every shadermap's tiles store their texels (`None`: each static phase's
    /// own, [`crate::shading::StaticPhase::texel_precision`]).
    pub texel_precision: Option<TexelPrecision>,
    /// Shadermap memory budget in bytes (`None`: unlimited).
    pub cache_budget_bytes: Option<usize>,
    /// Pixel filter.
    pub pixel_filter: PixelFilter,
    /// Override every object's binding (`None`: each object's own).
    pub binding: Option<Binding>,
}

impl RenderSettings {
    /// `width × height` at `spp` in `mode`, with the defaults a user gets from the command line:
    /// shading rate 1, lookups per pixel, FELINE with default parameters, each object's own
    /// tile size and binding, no memory budget, the Gaussian pixel filter.
    pub fn new(width: u32, height: u32, spp: u32, mode: Mode) -> Self {
        RenderSettings {
            width,
            height,
            spp,
            shading_rate: 1.0,
            lookup_rate: LookupRate::Pixel,
            mode,
            filter: Filter::default(),
            tile_size: None,
            texel_precision: None,
            cache_budget_bytes: None,
            pixel_filter: PixelFilter::GAUSSIAN,
            binding: None,
        }
    }
}

/// A texel-precision override as the command line and the reports name it: `auto` (`None`:
/// each static phase's own), `float` or `half`.
pub fn texel_precision_name(precision: Option<TexelPrecision>) -> &'static str {
    precision.map_or("auto", TexelPrecision::name)
}
