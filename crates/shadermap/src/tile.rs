//! One produced tile: its texels, the frame it was produced in, and its clock "used" bit.
//!
//! A tile of `nx × ny` texels stores `(nx + 1) × (ny + 1)`: its own, then an *apron* of one
//! column and one row holding the texels that follow it across its right and bottom edges,
//! wrapped or clamped as the level is (the next tile's first column and row, or at a level's
//! clamped edge its last texel again). So every bilinear read finds its 2×2 texels in the tile
//! of its first texel, at `at`, `at + channels`, `at + row` and `at + row + channels`, with no
//! edge or wrap to test (DESIGN.md §5). Texels are stored texel-major with channels
//! interleaved, so one texel's channels are contiguous for the filters:
//! `data[(y * (nx + 1) + x) * channels + c]`, in the map's [`crate::TexelPrecision`]. The data
//! ends with [`lane_padding`] zeros, so the fast path can load any texel's channels as whole
//! 4-wide vectors (the lanes past the texel's channels read its neighbour or the padding, and
//! are discarded).

use crate::texels::Texels;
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
    /// Texels per stored row: the tile's width plus its apron column.
    pub(crate) stride: u32,
    pub(crate) channels: usize,
    pub(crate) frame: u32,
    pub(crate) used: AtomicBool,
    pub(crate) data: Texels,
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

    /// Bytes of texel data, the apron included (the lane padding is not counted).
    pub fn bytes(&self) -> usize {
        self.data
            .bytes_of(self.data.len() - lane_padding(self.channels))
    }

    /// Where texel (`x`, `y`)'s channels start in the data.
    #[inline(always)]
    pub(crate) fn offset(&self, x: u32, y: u32) -> usize {
        // In u32 (a tile holds at most 64² texels of 64 channels), so that offset sums provably
        // do not overflow and their bounds checks fold.
        ((y * self.stride + x) * self.channels as u32) as usize
    }

    /// Mark the tile recently used (clock second chance).
    #[inline(always)]
    pub(crate) fn touch(&self) {
        if !self.used.load(Ordering::Relaxed) {
            self.used.store(true, Ordering::Relaxed);
        }
    }
}
