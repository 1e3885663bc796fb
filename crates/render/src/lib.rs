//! # render — the shadermaps engine
//!
//! The lower layer of the renderer (ARCHITECTURE.md, "The layers"): everything between a scene
//! description and shaded pixels except any particular shader or scene, which live above it in
//! the `scenes` crate. Animated rigid transforms, a perspective camera, parametric surfaces in
//! their reference pose (what the shadermap static phase evaluates), a tile-parallel rasterizer
//! that produces visibility samples with **exact** screen-space derivatives of (u, v) scaled to
//! the pixel's footprint by the shading rate (DESIGN.md §4), the shading contract (static and
//! dynamic phases, light shaders), the renderer in both modes with its run report, the film,
//! image files and image-quality metrics.
//!
//! | module | owns |
//! |---|---|
//! | [`transform`] | [`Transform`]: similarity transforms named `a_from_b` |
//! | [`animation`] | [`Animated<T>`]: constant, keyframed (lerp / slerp) or a closure of t |
//! | [`camera`] | [`Camera`] (animated) and [`CameraFrame`] (snapshot): raster ↔ camera ↔ world, eye E |
//! | [`surface`] | the [`Surface`] trait (`eval(u, v)`, `tessellate`, sidedness) and the surfaces: bilinear patch, sphere, surface of revolution, bicubic Bézier, the Utah teapot, uv-indexed triangle mesh |
//! | [`raster`] | [`FrameRaster`]: clip, project, bin to tiles, `rasterize_tile` → [`TileSamples`] of [`VisSample`]s |
//! | [`film`] | [`Film`]: sample colours → pixels with a box or Gaussian filter (deterministic gather) |
//! | [`image`], [`image_io`] | linear [`Image`] / [`GrayImage`]; sRGB PNG and linear OpenEXR files |
//! | [`metrics`] | PSNR, SSIM, mean absolute difference, difference images |
//! | [`shading`] | the contract: [`StaticPhase`](shading::StaticPhase), [`DynamicPhase`](shading::DynamicPhase), their inputs, the channel limit |
//! | [`light`] | [`Light`](light::Light): standard lights and [`LightShader`](light::LightShader)s, sampled per batch |
//! | [`scene`] | [`Scene`](scene::Scene), objects, shader bindings and their shadermap settings |
//! | [`renderer`] | [`Renderer`](renderer::Renderer): both modes, per-object binding, [`RunReport`](renderer::RunReport) |
//! | [`error`] | every typed error of the engine, one enum per concern |
//!
//! Driving one frame (the shading code does this; the closure given to `add_tile_with` stands in
//! for its dynamic phase):
//!
//! ```
//! use glam::Vec3;
//! use render::{raster::*, surface::*, Camera, Film, PixelFilter, Transform};
//! let teapot: Vec<TriMesh> = tessellate_patch_set(&teapot_patches()?, TessQuality::default());
//! let camera = Camera::look_at(Vec3::new(0.0, -8.0, 3.0), Vec3::new(0.0, 0.0, 1.2), Vec3::Z, 40.0, 64, 48)?;
//! let t = 0.5; // time of this frame
//! let pose = Transform::from_axis_angle(Vec3::Z, t); // world_from_object(t)
//! let objects: Vec<RasterObject> = teapot.iter()
//!     .map(|mesh| RasterObject { mesh, world_from_object: pose, sidedness: Sidedness::TwoSided })
//!     .collect();
//! let config = RasterConfig { spp: 4, shading_rate: 1.0, seed: 7, jitter: true, tile_size: 16 };
//! let frame = FrameRaster::new(&camera.at(t)?, &objects, config)?;
//! let mut film = Film::new(64, 48, 4, PixelFilter::GAUSSIAN, Vec3::splat(0.1))?;
//! let mut tile = TileSamples::new(); // one per worker thread in a rayon loop
//! for index in 0..frame.tiles().len() {
//!     frame.rasterize_tile(index, &mut tile);
//!     film.add_tile_with(&tile, |s| s.hit.map_or(Vec3::ZERO, |hit| hit.n * 0.5 + 0.5));
//! }
//! let image = film.resolve(); // then render::image_io::write_png(path, &image)
//! assert_eq!(image.width(), 64);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Crate invariants: no `unsafe`; hot per-sample / per-texel functions (`Surface::eval`,
//! `FrameRaster::rasterize_tile` once its buffer has grown, `Film::set_sample`) neither allocate
//! nor return `Result` nor panic on bad input; results never depend on thread count or tile order.

pub mod animation;
pub mod camera;
pub mod complexity;
pub mod error;
pub mod film;
pub mod image;
pub mod image_io;
pub mod light;
pub mod metrics;
pub mod raster;
pub mod renderer;
pub mod scene;
pub mod shading;
pub mod surface;
pub mod transform;

pub use animation::{Animated, Interpolate, Keyframes};
pub use camera::{Camera, CameraFrame, CameraPose};
pub use error::{
    AnimationError, CameraError, FilmError, ImageError, LightError, MetricsError, RasterError,
    RenderError, SurfaceError,
};
pub use film::{Film, FilmBand, FilmBlock, PixelFilter};
pub use image::{GrayImage, Image};
pub use raster::{FrameRaster, RasterConfig, RasterObject, SurfaceHit, TileSamples, VisSample};
pub use surface::{Sidedness, Surface, SurfacePoint, TessQuality, TriMesh};
pub use transform::Transform;
