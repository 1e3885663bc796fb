//! Per-level read geometry of a registered map, computed once at registration (DESIGN.md §5
//! step 8): what a bilinear read of one level needs (sizes, wrap, tile shift and key), and the
//! pairs of adjacent levels a trilinear probe reads, as 4-wide vectors.
//!
//! A bilinear read is *interior* when its 2×2 texels are (i, j), (i+1, j), (i, j+1),
//! (i+1, j+1) of one tile after wrapping: no wrap or clamp touches them and no tile edge splits
//! them. Interior reads (nearly all) take one tile, one row stride and a lerp; the others take
//! the four wrapped taps one by one.

use crate::pyramid::{Pyramid, Wrap};
use crate::tile_id::TileId;
use wide::{f32x4, i32x4, CmpEq, CmpGt};

/// One level's geometry.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LevelGeom {
    pub(crate) map: u32,
    pub(crate) level: u32,
    /// Texels across and down, as floats.
    pub(crate) wf: f32,
    pub(crate) hf: f32,
    /// Texels across and down, minus one (masks for periodic wrap, bounds for clamp).
    pub(crate) wmax: i32,
    pub(crate) hmax: i32,
    pub(crate) periodic_u: bool,
    pub(crate) periodic_v: bool,
    pub(crate) log2_tile: u32,
    pub(crate) tile_mask: u32,
    /// Texels in one row of a tile of this level.
    pub(crate) tile_nx: u32,
    /// `TileId::packed` of tile (0, 0) of this level; a tile's key adds `tx << 21 | ty`.
    key_base: u64,
}

/// The four texels of a bilinear read (wrapped level indices) and their weights, in the order
/// (i0, j0), (i1, j0), (i0, j1), (i1, j1), and the fractional position (fx, fy).
#[derive(Clone, Copy)]
pub(crate) struct Taps {
    pub(crate) i: (u32, u32),
    pub(crate) j: (u32, u32),
    pub(crate) w: [f32; 4],
    pub(crate) f: (f32, f32),
}

impl Taps {
    /// Bilinear weights, times `w`, of the four taps at fractional position (`fx`, `fy`).
    #[inline(always)]
    pub(crate) fn new(i: (u32, u32), j: (u32, u32), w: f32, (fx, fy): (f32, f32)) -> Self {
        Taps {
            i,
            j,
            w: [
                w * (1.0 - fx) * (1.0 - fy),
                w * fx * (1.0 - fy),
                w * (1.0 - fx) * fy,
                w * fx * fy,
            ],
            f: (fx, fy),
        }
    }
}

/// `floor(x)` as an integer without a libm call; `x` is within ±1e7.
#[inline(always)]
fn floor_i32(x: f32) -> i32 {
    let i = x as i32;
    i - ((i as f32) > x) as i32
}

impl LevelGeom {
    fn new(map: u32, pyr: &Pyramid, level: u32) -> Self {
        let (w, h) = (pyr.width(level), pyr.height(level));
        let t = pyr.tile_size();
        LevelGeom {
            map,
            level,
            wf: w as f32,
            hf: h as f32,
            wmax: w as i32 - 1,
            hmax: h as i32 - 1,
            periodic_u: pyr.wrap_u == Wrap::Periodic,
            periodic_v: pyr.wrap_v == Wrap::Periodic,
            log2_tile: t.trailing_zeros(),
            tile_mask: t - 1,
            tile_nx: pyr.tile_extent(level).0,
            key_base: TileId {
                map,
                level,
                tx: 0,
                ty: 0,
            }
            .packed(),
        }
    }

    #[inline(always)]
    fn wrap(i: i32, max: i32, periodic: bool) -> u32 {
        if periodic {
            (i & max) as u32
        } else {
            i.clamp(0, max) as u32
        }
    }

    /// Where a run of `n` probes from `centre` by `step` (in uv) starts in this level's
    /// continuous texel coordinates, and the step between probes: `x0 = (u·W − 0.5) + t0·dx`,
    /// `dx = step·W`, `t0 = −(n−1)/2` (probe `k` is then at `x0 + dx + … + dx`, summed in order).
    #[inline(always)]
    pub(crate) fn start(&self, centre: (f32, f32), step: (f32, f32), n: u32) -> [f32; 4] {
        let t0 = -0.5 * (n - 1) as f32;
        let (dx, dy) = (step.0 * self.wf, step.1 * self.hf);
        [
            (centre.0 * self.wf - 0.5) + t0 * dx,
            (centre.1 * self.hf - 0.5) + t0 * dy,
            dx,
            dy,
        ]
    }

    /// The taps of a bilinear read at continuous texel coordinates (x, y) with weight `w`.
    #[inline(always)]
    pub(crate) fn taps(&self, x: f32, y: f32, w: f32) -> Taps {
        // Kept in a range where i32 arithmetic is exact.
        let x = x.clamp(-1.0e7, 1.0e7);
        let y = y.clamp(-1.0e7, 1.0e7);
        let (i0, j0) = (floor_i32(x), floor_i32(y));
        let f = (x - i0 as f32, y - j0 as f32);
        let (wu, wv) = (self.periodic_u, self.periodic_v);
        Taps::new(
            (
                Self::wrap(i0, self.wmax, wu),
                Self::wrap(i0 + 1, self.wmax, wu),
            ),
            (
                Self::wrap(j0, self.hmax, wv),
                Self::wrap(j0 + 1, self.hmax, wv),
            ),
            w,
            f,
        )
    }

    /// The tile (tx, ty) holding all four taps, if one does.
    #[inline(always)]
    pub(crate) fn one_tile(&self, t: &Taps) -> Option<(u32, u32)> {
        let s = self.log2_tile;
        let (a, b) = ((t.i.0 >> s, t.j.0 >> s), (t.i.1 >> s, t.j.1 >> s));
        (a == b).then_some(a)
    }

    /// Whether the read is interior (see the module note).
    #[inline(always)]
    pub(crate) fn interior(&self, t: &Taps) -> bool {
        t.i.1 == t.i.0.wrapping_add(1)
            && t.j.1 == t.j.0.wrapping_add(1)
            && self.one_tile(t).is_some()
    }

    /// `TileId::packed` of tile (`tx`, `ty`) of this level.
    #[inline(always)]
    pub(crate) fn key(&self, tx: u32, ty: u32) -> u64 {
        TileId::packed_in(self.key_base, tx, ty)
    }

    #[inline(always)]
    pub(crate) fn tile_id(&self, tx: u32, ty: u32) -> TileId {
        TileId {
            map: self.map,
            level: self.level,
            tx,
            ty,
        }
    }

    /// Offset in a tile's data of wrapped level texel (`i`, `j`) of that tile.
    #[inline(always)]
    pub(crate) fn offset(&self, i: u32, j: u32, channels: usize) -> usize {
        // In u32 (a tile holds at most 64² texels of 64 channels), so that offset sums provably
        // do not overflow and their bounds checks fold.
        let m = self.tile_mask;
        (((j & m) * self.tile_nx + (i & m)) * channels as u32) as usize
    }

    /// Distance in a tile's data from a texel to the one below it.
    #[inline(always)]
    pub(crate) fn row(&self, channels: usize) -> usize {
        (self.tile_nx * channels as u32) as usize
    }
}

/// The two levels of a trilinear probe as one vector of lanes (x, y) of the finer level, then
/// (x, y) of the coarser, so one pass of vector instructions does [`LevelGeom::taps`] and
/// [`LevelGeom::interior`] of both.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LevelPair {
    /// Texels across and down.
    scale: f32x4,
    /// Texels across and down, minus one.
    max: i32x4,
    /// Per lane, the index (in its tile) of a tile's last texel: `min(T, W_L) − 1`.
    last: i32x4,
    /// Per lane, `!max` on a clamped axis, 0 on a periodic one.
    outside: i32x4,
}

/// Both levels' bilinear reads of one probe, as far as an interior read needs them.
pub(crate) struct PairTaps {
    /// Fractional positions (fx, fy) of the finer level, then of the coarser.
    pub(crate) frac: [f32; 4],
    /// (i0, j0) wrapped as if periodic, in the same lanes: the read's first texel when the
    /// read is interior.
    pub(crate) first: [u32; 4],
    /// Bit 0: the finer read is interior; bit 1: the coarser read is.
    pub(crate) interior: u32,
}

impl LevelPair {
    fn new(fine: &LevelGeom, coarse: &LevelGeom) -> Self {
        let lanes = |f: fn(&LevelGeom) -> (i32, i32)| {
            let (a, b) = (f(fine), f(coarse));
            i32x4::from([a.0, a.1, b.0, b.1])
        };
        LevelPair {
            scale: f32x4::from([fine.wf, fine.hf, coarse.wf, coarse.hf]),
            max: lanes(|l| (l.wmax, l.hmax)),
            // The last texel of a tile, or of the level if it is smaller than a tile.
            last: lanes(|l| {
                let t = l.tile_mask as i32;
                (t.min(l.wmax), t.min(l.hmax))
            }),
            // Bits that put a clamped axis's index outside the level.
            outside: lanes(|l| {
                let out = |max: i32, periodic: bool| if periodic { 0 } else { !max };
                (out(l.wmax, l.periodic_u), out(l.hmax, l.periodic_v))
            }),
        }
    }

    /// [`LevelGeom::start`] of both levels, lane by lane: (x0, y0) of the finer level, then of
    /// the coarser, and the same lanes of the step.
    #[inline(always)]
    pub(crate) fn start(&self, centre: (f32, f32), step: (f32, f32), n: u32) -> (f32x4, f32x4) {
        let t0 = f32x4::splat(-0.5 * (n - 1) as f32);
        let d = f32x4::from([step.0, step.1, step.0, step.1]) * self.scale;
        let c = f32x4::from([centre.0, centre.1, centre.0, centre.1]) * self.scale;
        ((c - f32x4::splat(0.5)) + t0 * d, d)
    }

    /// Both levels' reads at continuous texel coordinates `x` (lanes as [`LevelPair::start`]):
    /// the same taps as [`LevelGeom::taps`] and the same verdict as [`LevelGeom::interior`],
    /// four lanes at a time. A read is interior exactly when, per axis, a clamped index lies
    /// in the level (`i0 & outside == 0`) and the periodically wrapped `a = i0 & max` is not
    /// the last texel of its tile or level (so the next texel is `a + 1`, in the same tile).
    #[inline(always)]
    pub(crate) fn taps(&self, x: f32x4) -> PairTaps {
        // Clamped where i32 arithmetic is exact (the positions the filters plan are never
        // NaN, so max/min clamp exactly as f32::clamp).
        let x = x
            .fast_max(f32x4::splat(-1.0e7))
            .fast_min(f32x4::splat(1.0e7));
        // floor: truncate, then step down where truncation rounded up (negative x).
        let t = x.fast_trunc_int().round_float();
        let floor = t - (t.cmp_gt(x) & f32x4::ONE);
        let i0 = floor.fast_trunc_int();
        let a = i0 & self.max;
        let edge = (a & self.last).cmp_eq(self.last);
        let inside = (i0 & self.outside).cmp_eq(i32x4::ZERO);
        let m = (inside & !edge).move_mask() as u32;
        PairTaps {
            frac: (x - floor).to_array(),
            first: a.to_array().map(|i| i as u32),
            interior: (m & 0b11 == 0b11) as u32 | ((m & 0b1100 == 0b1100) as u32) << 1,
        }
    }
}

/// The read geometry of every level of one map.
pub(crate) struct MapLevels {
    levels: Box<[LevelGeom]>,
    /// `pairs[l]`: levels `l` and `l + 1` (the coarsest level with itself).
    pairs: Box<[LevelPair]>,
}

/// The levels a trilinear probe reads, and the finer one's weight.
#[derive(Clone, Copy)]
pub(crate) struct ProbeLevels<'a> {
    pub(crate) fine: &'a LevelGeom,
    /// The next coarser level, if its weight is not zero.
    pub(crate) coarse: Option<&'a LevelGeom>,
    pub(crate) pair: &'a LevelPair,
    /// Weight of the finer level.
    pub(crate) wf: f32,
}

impl MapLevels {
    pub(crate) fn new(map: u32, pyr: &Pyramid) -> Self {
        let levels: Box<[LevelGeom]> = (0..pyr.levels())
            .map(|l| LevelGeom::new(map, pyr, l))
            .collect();
        let last = levels.len() - 1;
        let pairs = (0..levels.len())
            .map(|l| LevelPair::new(&levels[l], &levels[(l + 1).min(last)]))
            .collect();
        MapLevels { levels, pairs }
    }

    /// The levels a trilinear probe at `lod` reads (⌊lod⌋ and ⌊lod⌋+1, or the coarsest alone).
    #[inline(always)]
    pub(crate) fn probe(&self, lod: f32) -> ProbeLevels<'_> {
        let last = self.levels.len() - 1;
        // lod ≥ 0 from the plans; the max also maps NaN to 0. Below 2^20, so exact in u32.
        let level = (lod.max(0.0) as u32 as usize).min(last);
        let f = lod.max(0.0) - level as f32;
        let (fine, pair) = (&self.levels[level], &self.pairs[level]);
        match self.levels.get(level + 1) {
            Some(coarse) if f > 0.0 => ProbeLevels {
                fine,
                coarse: Some(coarse),
                pair,
                wf: 1.0 - f,
            },
            _ => ProbeLevels {
                fine,
                coarse: None,
                pair,
                wf: 1.0,
            },
        }
    }
}
