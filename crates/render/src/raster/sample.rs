//! The visibility buffer's records: one [`VisSample`] per sample slot of a screen tile.
//!
//! Owns [`TileRect`], [`VisSample`], [`SurfaceHit`] and [`TileSamples`] (the buffer
//! [`super::FrameRaster::rasterize_tile`] fills, reusable across tiles without reallocating).
//!
//! Layout: slot `((y − y0)·width + (x − x0))·spp + k` holds sample `k` of pixel (x, y).
//! Every slot is present; an uncovered slot has `hit == None` and the film puts background there.
//!
//! Derivative convention (DESIGN.md §4): `duv_dx = (∂u/∂x, ∂v/∂x)`, `duv_dy = (∂u/∂y, ∂v/∂y)`
//! in raster pixel units, computed exactly from the perspective-correct barycentric gradients of
//! the triangle at the sample, then multiplied by the footprint scale `√shading_rate` (the
//! shading footprint's side in pixels, whatever the spp: RenderMan's `ShadingRate`).
//! `dpdx`, `dpdy` (world space) use the same scale.

use glam::{Vec2, Vec3};

/// A rectangle of pixels `[x0, x1) × [y0, y1)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TileRect {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl TileRect {
    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.x1 - self.x0
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.y1 - self.y0
    }

    /// Number of pixels.
    pub fn pixel_count(&self) -> usize {
        (self.width() * self.height()) as usize
    }
}

/// What a covered sample sees: the nearest surface after depth testing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceHit {
    /// Index of the object in the frame's object list.
    pub object: u32,
    /// Index of the triangle in the object's [`crate::surface::TriMesh`].
    pub triangle: u32,
    /// Surface parameters (u, v), perspective-correct.
    pub uv: Vec2,
    /// (∂u/∂x, ∂v/∂x) per pixel, scaled by `√shading_rate`.
    pub duv_dx: Vec2,
    /// (∂u/∂y, ∂v/∂y) per pixel, scaled by `√shading_rate`.
    pub duv_dy: Vec2,
    /// World-space position P.
    pub p: Vec3,
    /// ∂P/∂x (world space, per pixel, scaled by `√shading_rate`).
    pub dpdx: Vec3,
    /// ∂P/∂y (world space, per pixel, scaled by `√shading_rate`).
    pub dpdy: Vec3,
    /// Interpolated unit shading normal (world space), flipped on back faces.
    pub n: Vec3,
    /// Unit geometric (face) normal (world space), flipped on back faces.
    pub ng: Vec3,
    /// Incident vector `I = P − E` (world space, not normalized).
    pub i: Vec3,
    /// Depth: distance from the eye along the view axis (> near).
    pub depth: f32,
    /// Whether the triangle was seen from its back (only for two-sided objects); `n` and `ng`
    /// have been flipped to face the viewer.
    pub back_facing: bool,
}

/// One sample slot of the visibility buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VisSample {
    /// Pixel column.
    pub x: u32,
    /// Pixel row.
    pub y: u32,
    /// Sample index within the pixel, `0..spp`.
    pub index: u32,
    /// Film (raster) position of the sample.
    pub film: Vec2,
    /// The visible surface, or `None` for background.
    pub hit: Option<SurfaceHit>,
}

/// The visibility samples of one screen tile.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TileSamples {
    /// Which tile (index in [`super::FrameRaster::tiles`]).
    pub tile: usize,
    /// The tile's pixels.
    pub rect: Option<TileRect>,
    /// Samples per pixel.
    pub spp: u32,
    /// All sample slots, in slot order (see the module doc).
    pub samples: Vec<VisSample>,
    pub(crate) best_q: Vec<f64>,
    pub(crate) best_tri: Vec<u32>,
    pub(crate) positions: Vec<glam::DVec2>,
    /// The current pixel's triangles and their derivatives (see `FrameRaster::rasterize_tile`).
    pub(crate) pixel_derivatives: Vec<(u32, super::setup::Derivatives)>,
}

impl TileSamples {
    /// An empty buffer; [`super::FrameRaster::rasterize_tile`] sizes it.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of covered samples.
    pub fn covered(&self) -> usize {
        self.samples.iter().filter(|s| s.hit.is_some()).count()
    }

    /// The sample slot of sample `k` of pixel (x, y), if inside this tile.
    pub fn get(&self, x: u32, y: u32, k: u32) -> Option<&VisSample> {
        let r = self.rect?;
        if x < r.x0 || x >= r.x1 || y < r.y0 || y >= r.y1 || k >= self.spp {
            return None;
        }
        let slot = (((y - r.y0) * r.width() + (x - r.x0)) * self.spp + k) as usize;
        self.samples.get(slot)
    }
}
