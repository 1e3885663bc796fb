//! # shadermap — sparse on-demand shadermaps with FELINE reconstruction
//!
//! The data structure of Jones, Perry and Callahan, "Shadermaps: A Method For Accelerating
//! Procedural Shading" (SIGGRAPH 2001), as a renderer-agnostic library (the paper's
//! "reconstruction accelerator"). A *shadermap* is a sparse, tiled mipmap over a surface's (u, v)
//! holding the output of a shader's static phase. Tiles are produced on demand, a whole tile per
//! call, by a [`Producer`] (where the renderer plugs its static phase in), kept in a concurrent
//! [`TileCache`] across frames, and read back by the dynamic phase through FELINE anisotropic
//! filtering ([`Filter::Feline`]).
//!
//! ```
//! use shadermap::*;
//! let mut cache = TileCache::new(CacheConfig::default());
//! let pyramid = Pyramid::new(1024, 1024, 16, Wrap::Periodic, Wrap::Clamp)?;
//! let desc = ShadermapDesc {
//!     name: "rings".into(),
//!     channels: ChannelLayout::new(["dist", "r", "g", "b"])?,
//!     pyramid,
//!     precision: TexelPrecision::Float,
//! };
//! let map = cache.register(desc, |grid: &TileGrid, out: &mut [f32]| {
//!     for (k, (u, v)) in grid.centres().enumerate() {
//!         out[k * 4..k * 4 + 4].copy_from_slice(&[u, v, 0.5, 1.0]);
//!     }
//!     Ok(())
//! })?;
//! let mut sampler = cache.sampler();
//! let mut out = [0.0f32; 4];
//! let fp = Footprint::new(0.25, 0.5, 4e-3, 0.0, 0.0, 1e-3);
//! sampler.lookup(map, &Filter::default(), &fp, &mut out);
//! assert!(sampler.take_error().is_none());
//! assert!((out[3] - 1.0).abs() < 1e-6);
//! drop(sampler);
//! println!("{}", cache.stats());
//! # Ok::<(), shadermap::Error>(())
//! ```

mod cache;
mod error;
pub mod filter;
mod level;
mod map;
mod pyramid;
mod sampler;
mod share;
mod stats;
mod texels;
mod tile;
mod tile_id;

pub use cache::{CacheConfig, MapId, TileCache};
pub use error::{Error, ProducerError};
pub use filter::{EwaParams, FelineParams, FelinePlan, Filter, Footprint, ProbeSpacing};
pub use map::{ChannelLayout, Producer, ShadermapDesc, TileGrid, MAX_CHANNELS};
pub use pyramid::{Pyramid, Texel, Wrap};
pub use sampler::{Sampler, MICRO_CACHE_TILES};
pub use stats::{CacheStats, Stats};
pub use texels::TexelPrecision;
pub use tile::Tile;
pub use tile_id::{TileId, MAX_LEVELS, MAX_LOG2_RESOLUTION};
