//! Typed errors of the content layer, in one place: building an image texture
//! ([`TextureError`]), resolving and reading one from a shader ([`TextureLookupError`]), and
//! using a shading-language shader as a phase or light ([`SlError`]), and turning a RIB frame
//! into the engine's scene ([`RibSceneError`]).

use sl::interp::RuntimeError;
use sl::ir::analysis::LayoutError;
use std::path::PathBuf;

/// What can go wrong building a texture.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// Width or height is not a power of two.
    #[error("texture `{name}` is {width}×{height}; sides must be powers of two")]
    NotPowerOfTwo {
        /// Texture name.
        name: String,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
    },
    /// One or three channels only.
    #[error("texture `{name}`: {channels} channels requested (1 or 3 allowed)")]
    Channels {
        /// Texture name.
        name: String,
        /// Requested channels.
        channels: usize,
    },
    /// The image could not be read.
    #[error(transparent)]
    Image(#[from] render::error::ImageError),
    /// The map could not be registered.
    #[error(transparent)]
    Shadermap(#[from] shadermap::Error),
}

/// Why a `texture()` lookup failed.
#[derive(Debug, thiserror::Error)]
pub enum TextureLookupError {
    /// A cube face was asked of an image that is not six square faces side by side.
    #[error("environment \"{name}\" is {width}×{height}, not a cube map (width = 6 × height)")]
    NotCube {
        /// The name as written.
        name: String,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
    },
    /// The name is absolute or climbs out of the search path.
    #[error(
        "texture \"{name}\": absolute paths and `..` are not allowed (names resolve on the \
         texture search path)"
    )]
    OutsidePath {
        /// The name as written.
        name: String,
    },
    /// No directory of the path holds the file.
    #[error("texture \"{name}\" not found in the texture search path ({searched})")]
    NotFound {
        /// The name as written.
        name: String,
        /// The directories searched, `:`-separated (empty: no path was given).
        searched: String,
    },
    /// The file exists but cannot be a texture.
    #[error("texture \"{name}\" ({}): {source}", path.display())]
    Load {
        /// The name as written.
        name: String,
        /// The resolved file.
        path: PathBuf,
        /// Why.
        #[source]
        source: TextureError,
    },
    /// More channels than the texture has.
    #[error("texture \"{name}\": channels {first}..{} requested, it has {has}", first + count)]
    Channels {
        /// The name as written.
        name: String,
        /// First channel.
        first: usize,
        /// Channels read.
        count: usize,
        /// Channels it has.
        has: usize,
    },
    /// The set is full.
    #[error("texture \"{name}\": more than {max} textures")]
    TooMany {
        /// The name as written.
        name: String,
        /// The most a scene's texture set holds.
        max: usize,
    },
    /// The filter could not read the texture's tiles.
    #[error("texture \"{name}\": {source}")]
    Sample {
        /// The name as written.
        name: String,
        /// Why.
        #[source]
        source: shadermap::Error,
    },
}

/// Why an SL shader cannot be used as a static or dynamic phase.
#[derive(Debug, thiserror::Error)]
pub enum SlError {
    /// No file of that name on the search path.
    #[error("shader `{file}` not found in the shader path ({searched})")]
    NotFound {
        /// File name looked for (`rings_static.sl`).
        file: String,
        /// The directories searched, `:`-separated.
        searched: String,
    },
    /// The shader does not compile; `diagnostics` is the rendered report.
    #[error("shader `{}` does not compile:\n{diagnostics}", path.display())]
    Compile {
        /// The file.
        path: PathBuf,
        /// `Diagnostics::render_to_string()`.
        diagnostics: String,
    },
    /// The shader is of the wrong kind for the phase.
    #[error("shader `{shader}` is not a {expected}")]
    WrongKind {
        /// Shader name.
        shader: String,
        /// What the phase needs (`shadermap_shader`, `surface shader`).
        expected: &'static str,
    },
    /// The shadermap layout cannot be derived.
    #[error("shader `{shader}`: {source}")]
    Layout {
        /// Shader name.
        shader: String,
        /// Why.
        #[source]
        source: LayoutError,
    },
    /// A phase must write (or read) exactly one shadermap.
    #[error("shader `{shader}` uses {maps} shadermaps; a phase must use exactly one")]
    MapCount {
        /// Shader name.
        shader: String,
        /// How many it uses.
        maps: usize,
    },
    /// More static floats than the renderer passes between phases.
    #[error("shader `{shader}` stores {floats} floats; at most {max} are supported")]
    TooManyChannels {
        /// Shader name.
        shader: String,
        /// Floats per texel.
        floats: usize,
        /// The renderer's limit.
        max: usize,
    },
    /// Bad parameter values.
    #[error(transparent)]
    Runtime(#[from] RuntimeError),
    /// Automatic factoring failed (`--shaders sl-auto`).
    #[error(transparent)]
    Factor(#[from] sl::factor::FactorError),
}

/// Why a RIB frame cannot become a scene: the reader's error, or a request that is well formed
/// RIB but cannot be rendered here, each located in the RIB text.
#[derive(Debug, thiserror::Error)]
pub enum RibSceneError {
    /// The RIB reader's error (already located).
    #[error(transparent)]
    Rib(#[from] rib::RibError),
    /// A request we cannot render, at its location.
    #[error("{at}: {message}")]
    At {
        /// Where.
        at: rib::Location,
        /// What (one line).
        message: String,
    },
    /// A shader named by a request cannot be used.
    #[error("{at}: {source}")]
    Shader {
        /// The `Surface` or `LightSource` request.
        at: rib::Location,
        /// Why.
        #[source]
        source: SlError,
    },
    /// The engine refused the scene (e.g. channel layouts that disagree).
    #[error(transparent)]
    Render(#[from] render::error::RenderError),
}

impl RibSceneError {
    /// An error at `at`.
    pub fn at(at: &rib::Location, message: impl Into<String>) -> Self {
        RibSceneError::At {
            at: at.clone(),
            message: message.into(),
        }
    }
}

/// Why a scene cannot be written as RIB that renders the same images.
#[derive(Debug, thiserror::Error)]
pub enum RibExportError {
    /// Something of the scene has no exact RIB form here.
    #[error("{object}: {what} cannot be written as RIB")]
    Unsupported {
        /// The object (or camera, light).
        object: String,
        /// What.
        what: String,
    },
    /// Writing failed.
    #[error("cannot write the RIB: {0}")]
    Io(#[source] std::io::Error),
}
