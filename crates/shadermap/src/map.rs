//! Shadermap registration: a name, a channel layout, a pyramid and a producer (paper §3.4).
//!
//! The producer is where a renderer plugs its static phase in. It fills one whole tile per call
//! (a batch, never one call per texel), given the tile's texel-centre (u, v) grid and the texel
//! spacing `du = 1/W_L`, `dv = 1/H_L` of its level, which the static phase uses to band-limit
//! itself (paper §3.6). Output is texel-major with channels interleaved:
//! `out[(y * nx + x) * channels + c]`.
//!
//! A producer may declare itself *pointwise* ([`Producer::pointwise`]): each texel's channels are a
//! function of that texel alone (its level and index), not of the tile around it — true of a
//! static phase that band-limits itself by the texel spacing, false of one that differences
//! neighbouring grid points (RSL's `Du`, `area`). The cache then copies the texels a tile shares
//! with resident neighbours produced in earlier frames (its first column and row are their
//! aprons, its apron their first column and row) and asks the producer for the rest alone
//! ([`Producer::produce_texels`]).
//!
//! Architecture invariant: a tile's content is a pure function of (producer, level, tx, ty); the
//! cache may call the producer for any tile at any time, on any thread, again after eviction. For
//! a pointwise producer a texel's content is a pure function of (producer, level, i, j), so a
//! texel copied from a neighbour is the texel the producer would have written, to the bit.

use crate::error::{Error, ProducerError};
use crate::pyramid::Pyramid;
use crate::texels::TexelPrecision;

/// Most channels one shadermap can carry.
pub const MAX_CHANNELS: usize = 64;

/// Names of a map's f32 channels, in storage order (e.g. `dist, Ci.r, Ci.g, Ci.b`).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ChannelLayout {
    names: Vec<String>,
}

impl ChannelLayout {
    /// A layout from channel names; names must be non-empty and distinct.
    pub fn new<I, S>(names: I) -> Result<Self, Error>
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        let names: Vec<String> = names.into_iter().map(Into::into).collect();
        if names.is_empty() || names.len() > MAX_CHANNELS {
            return Err(Error::InvalidChannels(format!(
                "{} channels (1 to {MAX_CHANNELS} allowed)",
                names.len()
            )));
        }
        for (k, n) in names.iter().enumerate() {
            if n.is_empty() {
                return Err(Error::InvalidChannels(format!("channel {k} has no name")));
            }
            if names[..k].contains(n) {
                return Err(Error::InvalidChannels(format!("channel `{n}` repeated")));
            }
        }
        Ok(ChannelLayout { names })
    }

    /// Number of channels.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// Never true: a layout has at least one channel.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Channel names in storage order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Storage index of a channel by name.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}

/// Everything about a shadermap except its producer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShadermapDesc {
    /// Name the dynamic phase refers to the map by.
    pub name: String,
    /// Channel layout.
    pub channels: ChannelLayout,
    /// Pyramid geometry.
    pub pyramid: Pyramid,
    /// How its tiles store their texels.
    pub precision: TexelPrecision,
}

/// The texel grid of one tile, handed to the producer: the tile's texels and, as its last
/// column and row, its apron (the texels that follow it across its right and bottom edges,
/// wrapped or clamped as the level is; see [`crate::Tile`]). Producers place texels by
/// [`TileGrid::i`] and [`TileGrid::j`] (or [`TileGrid::u`], [`TileGrid::v`],
/// [`TileGrid::centres`]), never by `x0 + x`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TileGrid {
    /// Pyramid level.
    pub level: u32,
    /// Level texel index of the tile's first column.
    pub x0: u32,
    /// Level texel index of the tile's first row.
    pub y0: u32,
    /// Texels across, the apron column included.
    pub nx: u32,
    /// Texels down, the apron row included.
    pub ny: u32,
    /// Level texel indices of the apron column and row.
    pub apron: (u32, u32),
    /// Texel spacing in u at this level, `1/W_L`.
    pub du: f32,
    /// Texel spacing in v at this level, `1/H_L`.
    pub dv: f32,
    /// Channels per texel in the output buffer.
    pub channels: usize,
}

impl TileGrid {
    /// The grid of tile (`tx`, `ty`) of `level` of `pyr`, apron included, for `channels`
    /// channels.
    pub fn of_tile(pyr: &Pyramid, level: u32, (tx, ty): (u32, u32), channels: usize) -> Self {
        let (nx, ny) = pyr.tile_extent(level);
        let t = pyr.tile_size();
        let (x0, y0) = (tx * t, ty * t);
        let (w, h) = (pyr.width(level), pyr.height(level));
        TileGrid {
            level,
            x0,
            y0,
            nx: nx + 1,
            ny: ny + 1,
            apron: (
                pyr.wrap_u.apply((x0 + nx) as i32, w),
                pyr.wrap_v.apply((y0 + ny) as i32, h),
            ),
            du: 1.0 / w as f32,
            dv: 1.0 / h as f32,
            channels,
        }
    }

    /// The grid column and row holding level texel (`i`, `j`), if the grid holds it: its own
    /// column before the apron's (at a clamped edge the apron repeats the last column).
    #[inline]
    pub fn position(&self, i: u32, j: u32) -> Option<(u32, u32)> {
        let at = |k: u32, first: u32, n: u32, apron: u32| {
            if k >= first && k - first + 1 < n {
                Some(k - first)
            } else if k == apron {
                Some(n - 1)
            } else {
                None
            }
        };
        Some((
            at(i, self.x0, self.nx, self.apron.0)?,
            at(j, self.y0, self.ny, self.apron.1)?,
        ))
    }

    /// Level texel index of tile column `x` (the last column is the apron's).
    #[inline(always)]
    pub fn i(&self, x: u32) -> u32 {
        if x + 1 == self.nx {
            self.apron.0
        } else {
            self.x0 + x
        }
    }

    /// Level texel index of tile row `y` (the last row is the apron's).
    #[inline(always)]
    pub fn j(&self, y: u32) -> u32 {
        if y + 1 == self.ny {
            self.apron.1
        } else {
            self.y0 + y
        }
    }

    /// u of the centre of tile column `x`.
    #[inline(always)]
    pub fn u(&self, x: u32) -> f32 {
        self.i(x) as f32 * self.du + 0.5 * self.du
    }

    /// v of the centre of tile row `y`.
    #[inline(always)]
    pub fn v(&self, y: u32) -> f32 {
        self.j(y) as f32 * self.dv + 0.5 * self.dv
    }

    /// Number of texels in the grid (the apron's included).
    pub fn texels(&self) -> usize {
        self.nx as usize * self.ny as usize
    }

    /// Texel centres in storage order (row by row), for producers that batch over a list.
    pub fn centres(&self) -> impl Iterator<Item = (f32, f32)> + '_ {
        (0..self.ny).flat_map(move |y| (0..self.nx).map(move |x| (self.u(x), self.v(y))))
    }
}

/// Fills one tile of a shadermap: the static phase, batched over a tile.
pub trait Producer: Send + Sync {
    /// Write `grid.texels() * grid.channels` values into `out` (texel-major, channels
    /// interleaved). `out` arrives zeroed.
    fn produce(&self, grid: &TileGrid, out: &mut [f32]) -> Result<(), ProducerError>;

    /// Whether each texel's channels depend on that texel alone, not on the grid around it
    /// (see the module docs): the cache may then copy texels it already holds. `false` unless
    /// a producer says so.
    fn pointwise(&self) -> bool {
        false
    }

    /// Write the channels of the grid texels `texels` (indices `y * nx + x` into `grid`) alone,
    /// compactly: texel `texels[k]` at `out[k * channels..]`. `out` arrives zeroed. Called only
    /// on a [`Producer::pointwise`] producer, so the default — the whole grid, then the texels
    /// asked for — is right for any producer, and a pointwise one overrides it to skip the
    /// rest.
    fn produce_texels(
        &self,
        grid: &TileGrid,
        texels: &[u32],
        out: &mut [f32],
    ) -> Result<(), ProducerError> {
        let c = grid.channels;
        let mut all = vec![0.0; grid.texels() * c];
        self.produce(grid, &mut all)?;
        for (o, &t) in out.chunks_exact_mut(c).zip(texels) {
            o.copy_from_slice(&all[t as usize * c..][..c]);
        }
        Ok(())
    }
}

impl<F> Producer for F
where
    F: Fn(&TileGrid, &mut [f32]) -> Result<(), ProducerError> + Send + Sync,
{
    fn produce(&self, grid: &TileGrid, out: &mut [f32]) -> Result<(), ProducerError> {
        self(grid, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layouts_need_distinct_names() {
        assert!(ChannelLayout::new(["dist", "r", "g", "b"]).is_ok());
        assert!(ChannelLayout::new(Vec::<String>::new()).is_err());
        assert!(ChannelLayout::new(["a", "a"]).is_err());
        assert!(ChannelLayout::new(["a", ""]).is_err());
        let l = ChannelLayout::new(["dist", "r"]).unwrap();
        assert_eq!(l.index_of("r"), Some(1));
        assert_eq!(l.index_of("x"), None);
    }

    #[test]
    fn grid_centres_are_texel_centres_and_the_apron_is_wrapped() {
        // The last tile of a 64-wide periodic level (apron column: texel 0) that is not the
        // last in v (apron row: the next texel down).
        let g = TileGrid {
            level: 2,
            x0: 62,
            y0: 8,
            nx: 3,
            ny: 3,
            apron: (0, 10),
            du: 1.0 / 64.0,
            dv: 1.0 / 32.0,
            channels: 1,
        };
        let c: Vec<_> = g.centres().collect();
        assert_eq!(c.len(), 9);
        assert_eq!(c[0], (62.5 / 64.0, 8.5 / 32.0));
        assert_eq!(c[1], (63.5 / 64.0, 8.5 / 32.0));
        assert_eq!(c[2], (0.5 / 64.0, 8.5 / 32.0));
        assert_eq!(c[8], (0.5 / 64.0, 10.5 / 32.0));
        assert_eq!((g.i(1), g.i(2), g.j(2)), (63, 0, 10));
    }
}
