//! One produced tile: its texels, the frame it was produced in, and its clock "used" bit.
//!
//! Texels are stored texel-major with channels interleaved, so one texel's channels are
//! contiguous for the filters: `data[(y * nx + x) * channels + c]`. The data ends with
//! [`lane_padding`] zeros, so the fast path can load any texel's channels as whole 4-wide vectors
//! (the lanes past the texel's channels read its neighbour or the padding, and are discarded).

use crate::tile_id::TileId;
use std::sync::atomic::{AtomicBool, Ordering};

/// Zeros after a tile's texels: enough that a load of `channels` rounded up to a multiple of 4
/// from any texel stays inside the data.
#[inline(always)]
pub(crate) const fn lane_padding(channels: usize) -> usize {
    channels.next_multiple_of(4) - channels
}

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

    /// Bytes of texel data (the lane padding is not counted).
    pub fn bytes(&self) -> usize {
        (self.data.len() - lane_padding(self.channels)) * std::mem::size_of::<f32>()
    }

    /// The channels of texel (`x`, `y`) of the tile.
    #[inline(always)]
    pub fn texel(&self, x: u32, y: u32) -> &[f32] {
        let at = self.offset(x, y);
        &self.data[at..at + self.channels]
    }

    /// Where texel (`x`, `y`)'s channels start in the data.
    #[inline(always)]
    pub(crate) fn offset(&self, x: u32, y: u32) -> usize {
        // In u32 (a tile holds at most 64² texels of 64 channels), so that offset sums provably
        // do not overflow and their bounds checks fold.
        ((y * self.nx + x) * self.channels as u32) as usize
    }

    /// Mark the tile recently used (clock second chance).
    #[inline(always)]
    pub(crate) fn touch(&self) {
        if !self.used.load(Ordering::Relaxed) {
            self.used.store(true, Ordering::Relaxed);
        }
    }
}
