//! Pyramid geometry: the virtual mipmap behind every shadermap (DESIGN.md §4).
//!
//! Level 0 is the finest, `W0 × H0` texels (powers of two, not necessarily square); level `L` has
//! `max(1, W0 >> L) × max(1, H0 >> L)` texels, down to a 1×1 level. Each level is cut into square
//! tiles of `T` texels a side (`T` ∈ {8, 16, 32, 64}); at levels smaller than a tile, the single
//! tile is as small as the level. Texel `(i, j)` of level `L` has its centre at
//! `((i + 0.5) / W_L, (j + 0.5) / H_L)`; a continuous texel coordinate is `x = u·W_L − 0.5`.
//! Wrap modes act on integer texel indices, before texel indices map to tiles, so filters read
//! across tile edges and tiles carry no border texels.
//!
//! Architecture invariant: every texel index a filter hands to [`Pyramid::tile_of`] has already
//! been wrapped into `[0, W_L) × [0, H_L)`, so `(tile, texel-in-tile)` is always valid.

use crate::error::Error;
use crate::texels::TexelPrecision;
use crate::tile_id::MAX_LOG2_RESOLUTION;

/// How texel indices outside `[0, W_L)` are brought back into the level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Wrap {
    /// Repeat the edge texel.
    #[default]
    Clamp,
    /// Tile the level periodically (a sphere's longitude, a repeating floor).
    Periodic,
}

impl Wrap {
    /// Wrap integer texel index `i` into `[0, n)`; `n` is a power of two.
    #[inline(always)]
    pub fn apply(self, i: i32, n: u32) -> u32 {
        match self {
            Wrap::Clamp => i.clamp(0, n as i32 - 1) as u32,
            Wrap::Periodic => (i & (n as i32 - 1)) as u32,
        }
    }
}

/// A texel addressed by level and integer index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Texel {
    /// Pyramid level.
    pub level: u32,
    /// Column at that level.
    pub i: u32,
    /// Row at that level.
    pub j: u32,
}

/// Geometry of one virtual mipmap: resolution, tile size, wrap modes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Pyramid {
    log2_w0: u32,
    log2_h0: u32,
    log2_tile: u32,
    /// Wrap mode along u.
    pub wrap_u: Wrap,
    /// Wrap mode along v.
    pub wrap_v: Wrap,
}

impl Pyramid {
    /// A pyramid of `width × height` texels at level 0 with `tile_size`-texel tiles.
    pub fn new(
        width: u32,
        height: u32,
        tile_size: u32,
        wrap_u: Wrap,
        wrap_v: Wrap,
    ) -> Result<Self, Error> {
        let valid = |n: u32| n.is_power_of_two() && n.trailing_zeros() <= MAX_LOG2_RESOLUTION;
        if !valid(width) || !valid(height) {
            return Err(Error::InvalidResolution { width, height });
        }
        if !matches!(tile_size, 8 | 16 | 32 | 64) {
            return Err(Error::InvalidTileSize(tile_size));
        }
        Ok(Pyramid {
            log2_w0: width.trailing_zeros(),
            log2_h0: height.trailing_zeros(),
            log2_tile: tile_size.trailing_zeros(),
            wrap_u,
            wrap_v,
        })
    }

    /// Level-0 width `W0`.
    #[inline(always)]
    pub fn width0(&self) -> u32 {
        1 << self.log2_w0
    }

    /// Level-0 height `H0`.
    #[inline(always)]
    pub fn height0(&self) -> u32 {
        1 << self.log2_h0
    }

    /// Tile side `T` in texels.
    #[inline(always)]
    pub fn tile_size(&self) -> u32 {
        1 << self.log2_tile
    }

    /// Number of levels, from `W0 × H0` down to 1×1.
    #[inline(always)]
    pub fn levels(&self) -> u32 {
        self.log2_w0.max(self.log2_h0) + 1
    }

    /// Index of the coarsest (1×1) level.
    #[inline(always)]
    pub fn coarsest(&self) -> u32 {
        self.levels() - 1
    }

    /// Width of level `level`: `max(1, W0 >> level)`.
    #[inline(always)]
    pub fn width(&self, level: u32) -> u32 {
        1 << self.log2_w0.saturating_sub(level)
    }

    /// Height of level `level`: `max(1, H0 >> level)`.
    #[inline(always)]
    pub fn height(&self, level: u32) -> u32 {
        1 << self.log2_h0.saturating_sub(level)
    }

    /// Tiles across and down at `level`.
    pub fn tiles(&self, level: u32) -> (u32, u32) {
        let t = self.tile_size();
        (
            self.width(level).div_ceil(t),
            self.height(level).div_ceil(t),
        )
    }

    /// Texels across and down in tile (`tx`, `ty`) of `level` (smaller than `T` only when the
    /// whole level is smaller than one tile).
    #[inline(always)]
    pub fn tile_extent(&self, level: u32) -> (u32, u32) {
        let t = self.tile_size();
        (self.width(level).min(t), self.height(level).min(t))
    }

    /// Bytes of one full tile of `channels` channels stored in `precision` at `level`, its
    /// apron included (one more column and row: see [`crate::Tile`]).
    pub fn tile_bytes(&self, level: u32, channels: usize, precision: TexelPrecision) -> usize {
        let (nx, ny) = self.tile_extent(level);
        (nx as usize + 1) * (ny as usize + 1) * channels * precision.bytes()
    }

    /// The texel of `level` whose cell contains `(u, v)`, after wrapping.
    pub fn texel_at(&self, level: u32, u: f32, v: f32) -> Texel {
        let (w, h) = (self.width(level), self.height(level));
        let i = (u * w as f32).floor() as i32;
        let j = (v * h as f32).floor() as i32;
        Texel {
            level,
            i: self.wrap_u.apply(i, w),
            j: self.wrap_v.apply(j, h),
        }
    }

    /// Wrap a raw texel index pair of `level` into the level.
    #[inline(always)]
    pub fn wrap(&self, level: u32, i: i32, j: i32) -> (u32, u32) {
        (
            self.wrap_u.apply(i, self.width(level)),
            self.wrap_v.apply(j, self.height(level)),
        )
    }

    /// The (u, v) of a texel's centre.
    pub fn texel_center(&self, t: Texel) -> (f32, f32) {
        (
            (t.i as f32 + 0.5) / self.width(t.level) as f32,
            (t.j as f32 + 0.5) / self.height(t.level) as f32,
        )
    }

    /// Tile (`tx`, `ty`) and texel-in-tile (`x`, `y`) of a wrapped texel.
    #[inline(always)]
    pub fn tile_of(&self, i: u32, j: u32) -> ((u32, u32), (u32, u32)) {
        let mask = self.tile_size() - 1;
        (
            (i >> self.log2_tile, j >> self.log2_tile),
            (i & mask, j & mask),
        )
    }

    /// Inverse of [`Pyramid::tile_of`]: the level texel index of a texel inside a tile.
    pub fn texel_of(&self, tile: (u32, u32), in_tile: (u32, u32)) -> (u32, u32) {
        (
            (tile.0 << self.log2_tile) + in_tile.0,
            (tile.1 << self.log2_tile) + in_tile.1,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn pyramid(w: u32, h: u32, t: u32) -> Pyramid {
        Pyramid::new(w, h, t, Wrap::Clamp, Wrap::Periodic).unwrap()
    }

    #[test]
    fn rejects_bad_geometry() {
        assert_eq!(
            Pyramid::new(0, 8, 16, Wrap::Clamp, Wrap::Clamp),
            Err(Error::InvalidResolution {
                width: 0,
                height: 8
            })
        );
        assert!(Pyramid::new(100, 64, 16, Wrap::Clamp, Wrap::Clamp).is_err());
        assert!(Pyramid::new(1 << 21, 64, 16, Wrap::Clamp, Wrap::Clamp).is_err());
        assert_eq!(
            Pyramid::new(64, 64, 12, Wrap::Clamp, Wrap::Clamp),
            Err(Error::InvalidTileSize(12))
        );
        assert!(Pyramid::new(1 << 16, 1 << 16, 64, Wrap::Clamp, Wrap::Clamp).is_ok());
    }

    #[test]
    fn non_square_levels_shrink_to_one() {
        let p = pyramid(1024, 64, 16);
        assert_eq!(p.levels(), 11);
        assert_eq!((p.width(6), p.height(6)), (16, 1));
        assert_eq!((p.width(10), p.height(10)), (1, 1));
        assert_eq!(p.tiles(0), (64, 4));
        assert_eq!(p.tile_extent(6), (16, 1));
        assert_eq!(p.tile_extent(9), (2, 1));
    }

    #[test]
    fn wrap_modes_at_the_edges() {
        assert_eq!(Wrap::Clamp.apply(-1, 8), 0);
        assert_eq!(Wrap::Clamp.apply(8, 8), 7);
        assert_eq!(Wrap::Periodic.apply(-1, 8), 7);
        assert_eq!(Wrap::Periodic.apply(8, 8), 0);
        assert_eq!(Wrap::Periodic.apply(-17, 8), 7);
        let p = pyramid(16, 16, 8);
        // u clamps, v wraps.
        assert_eq!(
            p.texel_at(0, -0.2, -0.01),
            Texel {
                level: 0,
                i: 0,
                j: 15
            }
        );
        assert_eq!(
            p.texel_at(0, 1.3, 1.01),
            Texel {
                level: 0,
                i: 15,
                j: 0
            }
        );
    }

    proptest! {
        #[test]
        fn uv_level_tile_texel_round_trip(
            lw in 0u32..17, lh in 0u32..17, lt in 3u32..7,
            level_frac in 0.0f32..1.0, u in 0.0f32..1.0, v in 0.0f32..1.0,
        ) {
            let p = pyramid(1 << lw, 1 << lh, 1 << lt);
            let level = ((p.levels() as f32) * level_frac) as u32 % p.levels();
            let t = p.texel_at(level, u, v);
            prop_assert!(t.i < p.width(level) && t.j < p.height(level));
            let (tile, inner) = p.tile_of(t.i, t.j);
            let (ntx, nty) = p.tiles(level);
            prop_assert!(tile.0 < ntx && tile.1 < nty);
            let (ex, ey) = p.tile_extent(level);
            prop_assert!(inner.0 < ex && inner.1 < ey);
            prop_assert_eq!(p.texel_of(tile, inner), (t.i, t.j));
            // The texel centre maps back to the same texel and lies within half a texel of uv.
            let (cu, cv) = p.texel_center(t);
            prop_assert_eq!(p.texel_at(level, cu, cv), t);
            prop_assert!((cu - u).abs() <= 0.5 / p.width(level) as f32 + 1e-6);
            prop_assert!((cv - v).abs() <= 0.5 / p.height(level) as f32 + 1e-6);
        }
    }
}
