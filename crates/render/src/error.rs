//! Typed errors of the `render` crate, one enum per concern.
//!
//! Owns: [`AnimationError`], [`CameraError`], [`SurfaceError`], [`RasterError`], [`FilmError`],
//! [`ImageError`], [`MetricsError`], [`LightError`], [`LayoutMismatch`] and the renderer's [`RenderError`] (which wraps the others a
//! render can meet, the shadermap library's errors and shader and light failures).
//!
//! Invariant: every fallible constructor or I/O function of this crate returns one of these; hot
//! per-sample functions (surface evaluation, rasterization of a tile, film sample writes) never
//! return a `Result` and never panic — they clamp or ignore bad input instead, as documented on
//! each function.

use std::path::PathBuf;

/// Errors building an animation curve.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum AnimationError {
    /// A keyframed curve needs at least one key.
    #[error("keyframed animation needs at least one key")]
    NoKeys,
    /// Key times must be finite and strictly increasing.
    #[error("key {index} has time {time}, which is not finite or not after the previous key")]
    BadKeyTime {
        /// Index of the offending key.
        index: usize,
        /// Its time.
        time: f32,
    },
}

/// Errors building a camera.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum CameraError {
    /// Image size must be at least 1×1.
    #[error("image size {width}x{height} is empty")]
    EmptyImage {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// Vertical field of view must lie in (0, 180) degrees.
    #[error("vertical field of view {0} degrees is outside (0, 180)")]
    BadFov(f32),
    /// The near plane distance must be finite and positive.
    #[error("near plane distance {0} is not finite and positive")]
    BadNear(f32),
    /// Eye, target and up do not define an orientation (coincident or parallel, or non-finite).
    #[error("eye, target and up vectors do not define a camera orientation")]
    DegenerateLookAt,
}

/// Errors building a surface or loading surface data.
#[derive(Debug, thiserror::Error)]
pub enum SurfaceError {
    /// A text data file could not be parsed.
    #[error("{source_name}:{line}: {message}")]
    Parse {
        /// File name or other description of the input.
        source_name: String,
        /// One-based line number.
        line: usize,
        /// What was wrong.
        message: String,
    },
    /// A data file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Surface parameters are invalid (non-finite, too few profile points, bad indices...).
    #[error("invalid surface: {0}")]
    Invalid(String),
}

/// Errors preparing a frame for rasterization.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum RasterError {
    /// Samples per pixel must be a perfect square between 1 and 256 (1, 4, 16, 64 are typical).
    #[error("samples per pixel {0} is not a perfect square in 1..=256")]
    BadSpp(u32),
    /// Tile size must lie in 4..=256 pixels.
    #[error("tile size {0} is outside 4..=256")]
    BadTileSize(u32),
    /// The shading rate (footprint area in pixels) must be positive and at most 1024.
    #[error("shading rate {0} is not in (0, 1024]")]
    BadShadingRate(f32),
    /// A mesh references a vertex that does not exist or has mismatched attribute arrays.
    #[error("object {object}: {message}")]
    BadMesh {
        /// Index of the object in the frame's object list.
        object: usize,
        /// What was wrong.
        message: String,
    },
}

/// Errors building a film.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum FilmError {
    /// Image size must be at least 1×1.
    #[error("film size {width}x{height} is empty")]
    EmptyImage {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
    },
    /// Samples per pixel must be a perfect square between 1 and 256.
    #[error("samples per pixel {0} is not a perfect square in 1..=256")]
    BadSpp(u32),
    /// Gaussian filter radius must be finite and in (0, 8] pixels.
    #[error("pixel filter radius {0} is outside (0, 8]")]
    BadFilterRadius(f32),
}

/// Errors reading or writing images.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    /// The file could not be created, opened, read or written.
    #[error("cannot access {path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// PNG encoding failed.
    #[error("cannot encode PNG {path}: {message}")]
    PngEncode {
        /// The path.
        path: PathBuf,
        /// Encoder message.
        message: String,
    },
    /// PNG decoding failed or the PNG has an unsupported layout.
    #[error("cannot decode PNG {path}: {message}")]
    PngDecode {
        /// The path.
        path: PathBuf,
        /// Decoder message.
        message: String,
    },
    /// OpenEXR writing failed.
    #[error("cannot write OpenEXR {path}: {message}")]
    Exr {
        /// The path.
        path: PathBuf,
        /// Library message.
        message: String,
    },
    /// Pixel buffer length does not match width × height, or the image is empty.
    #[error("image buffer has {len} pixels, expected {width}x{height}")]
    BadSize {
        /// Width.
        width: u32,
        /// Height.
        height: u32,
        /// Actual buffer length.
        len: usize,
    },
}

/// Errors comparing images.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum MetricsError {
    /// The two images differ in size.
    #[error("image sizes differ: {0}x{1} vs {2}x{3}")]
    SizeMismatch(u32, u32, u32, u32),
    /// The image is smaller than the metric's window (SSIM needs 11×11).
    #[error("image {0}x{1} is smaller than the {2}x{2} window")]
    TooSmall(u32, u32, u32),
}

/// What can stop a render.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The camera is invalid at some time.
    #[error("camera: {0}")]
    Camera(#[from] CameraError),
    /// Rasterizer setup failed.
    #[error("rasterizer: {0}")]
    Raster(#[from] RasterError),
    /// Film settings are invalid.
    #[error("film: {0}")]
    Film(#[from] FilmError),
    /// A shadermap could not be set up or read.
    #[error("shadermap: {0}")]
    Shadermap(#[from] shadermap::Error),
    /// An object's static and dynamic phases disagree on the channels between them.
    #[error("object `{object}`: static phase `{static_phase}` writes {written} channels but dynamic phase `{dynamic_phase}` reads {read}")]
    ChannelMismatch {
        /// Object name.
        object: String,
        /// Static phase name.
        static_phase: String,
        /// Dynamic phase name.
        dynamic_phase: String,
        /// Channels written.
        written: usize,
        /// Channels read.
        read: usize,
    },
    /// The phases agree on the float count but not on a channel's width or position (a colour
    /// read as a float, channels in another order).
    #[error(transparent)]
    ChannelLayoutMismatch(Box<LayoutMismatch>),
    /// A shader failed at run time at a sample (direct-mode static phase or dynamic phase); a
    /// failing static phase in shadermap mode fails its tile and surfaces as `Shadermap`.
    #[error("object `{object}`: shader `{shader}` failed: {source}")]
    Shading {
        /// Object name.
        object: String,
        /// Shader (phase) name.
        shader: String,
        /// What went wrong.
        #[source]
        source: crate::shading::ShadingError,
    },
    /// An SL light shader failed at run time.
    #[error(transparent)]
    Light(#[from] LightError),
    /// A frame would need more memory than [`MAX_FRAME_BYTES`](crate::renderer::MAX_FRAME_BYTES)
    /// (estimated before anything is allocated).
    #[error(
        "a {width}x{height} frame at {spp} spp needs about {:.1} GiB of memory, over the limit of {:.0} GiB",
        *needed as f64 / (1u64 << 30) as f64,
        *limit as f64 / (1u64 << 30) as f64
    )]
    FrameTooBig {
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
        /// Samples per pixel.
        spp: u32,
        /// Estimated peak bytes.
        needed: u64,
        /// The limit.
        limit: u64,
    },
    /// A frame outside the animation.
    #[error("frame {frame} is outside the animation (frames 0..{frames})")]
    BadFrame {
        /// Requested frame.
        frame: u32,
        /// Frames in the scene.
        frames: u32,
    },
}

/// Where an object's static and dynamic phases disagree on a channel
/// ([`RenderError::ChannelLayoutMismatch`]).
#[derive(Debug, thiserror::Error)]
#[error("object `{object}`: static phase `{static_phase}` writes channel {channel} as {written} but dynamic phase `{dynamic_phase}` reads it as {read}")]
pub struct LayoutMismatch {
    /// Object name.
    pub object: String,
    /// Static phase name.
    pub static_phase: String,
    /// Dynamic phase name.
    pub dynamic_phase: String,
    /// The first channel (position in the layout) that differs.
    pub channel: usize,
    /// What the static phase writes there.
    pub written: String,
    /// What the dynamic phase reads there.
    pub read: String,
}

/// A light shader that failed at run time (e.g. an SL light out of fuel).
#[derive(Debug, thiserror::Error)]
#[error("light `{light}` failed: {source}")]
pub struct LightError {
    /// The light's name.
    pub light: String,
    /// What went wrong.
    #[source]
    pub source: crate::shading::ShadingError,
}
