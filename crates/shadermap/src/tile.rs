//! One produced tile: its texels, the frame it was produced in, and its clock "used" bit.
//!
//! Texels are stored texel-major with channels interleaved, so one texel's channels are
//! contiguous for the filters: `data[(y * nx + x) * channels + c]`.

use crate::tile_id::TileId;
use std::sync::atomic::{AtomicBool, Ordering};

/// A resident tile. Shared as `Arc<Tile>`; a strong count above one means "in use".
#[derive(Debug)]
pub struct Tile {
    pub(crate) id: TileId,
    pub(crate) nx: u32,
    pub(crate) channels: usize,
    pub(crate) frame: u32,
    pub(crate) used: AtomicBool,
    pub(crate) data: Box<[f32]>,
}

impl Tile {
    /// The tile's key.
    pub fn id(&self) -> TileId {
        self.id
    }

    /// The frame in which the tile was produced (for the data-age picture).
    pub fn frame(&self) -> u32 {
        self.frame
    }

    /// Bytes of texel data.
    pub fn bytes(&self) -> usize {
        std::mem::size_of_val(&*self.data)
    }

    /// The channels of texel (`x`, `y`) of the tile.
    #[inline(always)]
    pub fn texel(&self, x: u32, y: u32) -> &[f32] {
        let at = (y as usize * self.nx as usize + x as usize) * self.channels;
        &self.data[at..at + self.channels]
    }

    /// Mark the tile recently used (clock second chance).
    #[inline(always)]
    pub(crate) fn touch(&self) {
        if !self.used.load(Ordering::Relaxed) {
            self.used.store(true, Ordering::Relaxed);
        }
    }
}
