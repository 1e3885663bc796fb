//! The rasterizer: per frame, objects' tessellations → visibility samples with exact derivatives.
//!
//! Owns the stages, one file each: [`sampling`] (stratified jittered sample positions from a
//! deterministic hash), [`setup`] (near-plane clipping, projection, perspective-correct planes
//! and analytic derivatives), `span` (the conservative pixel span of a triangle's row that the
//! coverage loop tests), [`frame`] ([`FrameRaster`]: transform, set up, bin to tiles, rasterize
//! a tile), [`sample`] (the visibility-buffer records).
//!
//! Driving a frame: build [`RasterObject`]s from each object's [`crate::surface::TriMesh`] and
//! its `world_from_object(t)`, call [`FrameRaster::new`] with the [`crate::camera::CameraFrame`]
//! at t, then call [`FrameRaster::rasterize_tile`] for each tile (e.g. inside a rayon
//! `par_iter` over `0..tiles().len()`, reusing one [`TileSamples`] per worker) and shade its
//! samples. Results are identical for any tile order or thread count.

pub mod frame;
pub mod sample;
pub mod sampling;
pub mod setup;
mod span;

#[cfg(test)]
mod tests;

pub use frame::{FrameRaster, FrameStats, RasterConfig, RasterObject, MAX_SHADING_RATE};
pub use sample::{SurfaceHit, TileRect, TileSamples, VisSample};
pub use sampling::{jitter, sample_position, stratum_count};
pub use setup::ScreenTriangle;
