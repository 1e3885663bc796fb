//! Typed errors of the shadermap library.
//!
//! Every fallible public entry point returns [`Error`]. Lookups on the hot path never return a
//! `Result`: a failure during a lookup (a producer that failed or panicked, a channel-count
//! mismatch) is recorded as a *sticky* error on the [`crate::Sampler`], which writes zeros for the
//! data it could not read, and the caller collects it with [`crate::Sampler::take_error`] after a
//! batch — the way OpenImageIO's `geterror` works.

use crate::tile_id::TileId;

/// What a producer returns when it cannot fill a tile.
pub type ProducerError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// Everything that can go wrong in the shadermap library.
#[derive(Debug, Clone, thiserror::Error, PartialEq, Eq)]
pub enum Error {
    /// Tile size outside {8, 16, 32, 64}.
    #[error("invalid tile size {0}: must be 8, 16, 32 or 64")]
    InvalidTileSize(u32),
    /// Level-0 resolution zero, not a power of two, or too large.
    #[error("invalid shadermap resolution {width}x{height}: each side must be a power of two between 1 and 2^{max_log2}", max_log2 = crate::tile_id::MAX_LOG2_RESOLUTION)]
    InvalidResolution {
        /// Requested level-0 width.
        width: u32,
        /// Requested level-0 height.
        height: u32,
    },
    /// A channel layout with no channels, too many, or an empty or repeated name.
    #[error("invalid channel layout: {0}")]
    InvalidChannels(String),
    /// A buffer whose length does not match the map's channel count.
    #[error("shadermap `{map}` has {expected} channels but {got} were requested")]
    ChannelMismatch {
        /// Name of the map.
        map: String,
        /// Its channel count.
        expected: usize,
        /// The caller's buffer length.
        got: usize,
    },
    /// A batch of lookups whose output buffers do not hold one output per footprint.
    #[error("a batch of {footprints} lookups at stride {stride} needs {need} outputs and {footprints} ages, got {out} and {ages}", need = footprints.saturating_mul(*stride))]
    BatchLayout {
        /// Footprints in the batch.
        footprints: usize,
        /// Floats from one lookup's output to the next.
        stride: usize,
        /// Length of the output buffer.
        out: usize,
        /// Length of the age buffer.
        ages: usize,
    },
    /// A map name that was never registered.
    #[error("unknown shadermap `{0}`")]
    UnknownMap(String),
    /// A second map registered under an existing name.
    #[error("shadermap `{0}` is already registered")]
    DuplicateMap(String),
    /// More maps than one cache can hold.
    #[error("a tile cache holds at most {0} shadermaps")]
    TooManyMaps(usize),
    /// A map handle that does not belong to this cache.
    #[error("shadermap handle {0} does not belong to this cache")]
    InvalidMapId(u32),
    /// The producer failed (returned an error or panicked) for one tile.
    #[error("producing tile {tile} of shadermap `{map}` failed: {message}")]
    ProducerFailed {
        /// Name of the map.
        map: String,
        /// The tile whose request is poisoned.
        tile: TileId,
        /// The producer's error message, or the panic payload.
        message: String,
    },
    /// Filter parameters out of range.
    #[error("invalid filter parameters: {0}")]
    InvalidFilter(String),
}
