//! tmp
pub mod animation;
pub mod camera;
pub mod error;
pub mod film;
pub mod image;
pub mod image_io;
pub mod raster;
pub mod surface;
pub mod transform;
