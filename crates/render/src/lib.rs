//! tmp
pub mod animation;
pub mod camera;
pub mod error;
pub mod raster;
pub mod surface;
pub mod transform;
