//! The key of one tile, [`TileId`], packed into one `u64` for the micro-cache, and the limits
//! that packing sets: level-0 sides up to 2^[`MAX_LOG2_RESOLUTION`] (so at most
//! [`MAX_LEVELS`] levels and 2^20 / 8 tiles a side) and [`MAX_MAPS`] maps per cache.
//!
//! It depends on nothing else in the crate, so errors and geometry can both name tiles.

/// Largest supported level-0 side, as a power of two (2^20 texels a side).
pub const MAX_LOG2_RESOLUTION: u32 = 20;
/// Most levels a pyramid can have (`MAX_LOG2_RESOLUTION + 1`).
pub const MAX_LEVELS: usize = MAX_LOG2_RESOLUTION as usize + 1;

/// The key of one tile: which map, which level, which tile of that level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TileId {
    /// Index of the map in its cache.
    pub map: u32,
    /// Pyramid level (0 = finest).
    pub level: u32,
    /// Tile column.
    pub tx: u32,
    /// Tile row.
    pub ty: u32,
}

/// Most maps one cache can hold (the map index takes 16 bits of [`TileId::packed`]).
pub const MAX_MAPS: usize = 1 << 16;

impl TileId {
    /// The id in one integer: map (16 bits), level (5), tx (21), ty (21). Injective for every
    /// valid id (levels ≤ 20, at most 2^20 / 8 tiles a side, fewer than [`MAX_MAPS`] maps).
    #[inline(always)]
    pub fn packed(&self) -> u64 {
        Self::packed_in(
            ((self.map as u64) << 47) | ((self.level as u64 & 31) << 42),
            self.tx,
            self.ty,
        )
    }

    /// The packed id of tile (`tx`, `ty`) whose map and level are packed in `base` (the packed
    /// id of tile (0, 0) of that map and level): how a sampler keys its micro-cache without
    /// building a `TileId`.
    #[inline(always)]
    pub fn packed_in(base: u64, tx: u32, ty: u32) -> u64 {
        base | ((tx as u64 & 0x1F_FFFF) << 21) | (ty as u64 & 0x1F_FFFF)
    }
}

impl std::fmt::Display for TileId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "L{}({},{})", self.level, self.tx, self.ty)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn packed_tile_ids_are_injective(
            a in (0u32..(1 << 16), 0u32..21, 0u32..(1 << 17), 0u32..(1 << 17)),
            b in (0u32..(1 << 16), 0u32..21, 0u32..(1 << 17), 0u32..(1 << 17)),
        ) {
            let id = |(map, level, tx, ty)| TileId { map, level, tx, ty };
            let (x, y) = (id(a), id(b));
            prop_assert_eq!(x == y, x.packed() == y.packed());
            prop_assert_ne!(x.packed(), u64::MAX);
        }
    }
}
