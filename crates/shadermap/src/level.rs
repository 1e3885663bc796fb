//! Per-level read geometry of a registered map, computed once at registration (DESIGN.md §5
//! step 8): what a bilinear read of one level needs (sizes, wrap, tile shift and key), and the
//! pairs of adjacent levels a trilinear probe reads, as 4-wide vectors.
//!
//! A bilinear read at continuous texel coordinates (x, y) takes its first texel (i, j): on a
//! clamped axis `x` is first clamped to `[0, W − 1]` (beyond the edge the read is the edge
//! texel, exactly as clamping both taps), on a periodic one `i = ⌊x⌋ mod W`. Its 2×2 texels are
//! then (i, j), (i+1, j), (i, j+1), (i+1, j+1) of the tile holding (i, j), the next ones coming
//! from the tile's apron ([`crate::Tile`]): every read is one tile, one row stride and a lerp.

use crate::pyramid::{Pyramid, Wrap};
use crate::tile_id::TileId;
use wide::{f32x4, i32x4, CmpGt};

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
    /// The range a read's position is clamped to, per axis (u, v): `[0, W − 1]` on a clamped
    /// axis, `±10⁷` (where i32 arithmetic is exact) on a periodic one.
    lo: (f32, f32),
    hi: (f32, f32),
    pub(crate) log2_tile: u32,
    pub(crate) tile_mask: u32,
    /// Texels in one stored row of a tile of this level (its width plus the apron).
    pub(crate) stride: u32,
    /// `TileId::packed` of tile (0, 0) of this level; a tile's key adds `tx << 21 | ty`.
    key_base: u64,
}

/// A bilinear read's first texel (wrapped level indices) and fractional position.
#[derive(Clone, Copy)]
pub(crate) struct Read {
    pub(crate) i: u32,
    pub(crate) j: u32,
    pub(crate) fx: f32,
    pub(crate) fy: f32,
}

/// The clamp range of a read's position on an axis of `n` texels with `wrap` (see
/// [`LevelGeom`]'s `lo`, `hi`).
fn clamp_range(wrap: Wrap, n: u32) -> (f32, f32) {
    match wrap {
        Wrap::Clamp => (0.0, (n - 1) as f32),
        Wrap::Periodic => (-1.0e7, 1.0e7),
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
        let ((lu, hu), (lv, hv)) = (clamp_range(pyr.wrap_u, w), clamp_range(pyr.wrap_v, h));
        LevelGeom {
            map,
            level,
            wf: w as f32,
            hf: h as f32,
            wmax: w as i32 - 1,
            hmax: h as i32 - 1,
            lo: (lu, lv),
            hi: (hu, hv),
            log2_tile: t.trailing_zeros(),
            tile_mask: t - 1,
            stride: pyr.tile_extent(level).0 + 1,
            key_base: TileId {
                map,
                level,
                tx: 0,
                ty: 0,
            }
            .packed(),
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

    /// The read at continuous texel coordinates (x, y) (see the module note).
    #[inline(always)]
    pub(crate) fn read(&self, x: f32, y: f32) -> Read {
        let axis = |x: f32, lo: f32, hi: f32, max: i32| {
            let x = x.clamp(lo, hi);
            let i = floor_i32(x);
            ((i & max) as u32, x - i as f32)
        };
        let (i, fx) = axis(x, self.lo.0, self.hi.0, self.wmax);
        let (j, fy) = axis(y, self.lo.1, self.hi.1, self.hmax);
        Read { i, j, fx, fy }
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
        (((j & m) * self.stride + (i & m)) * channels as u32) as usize
    }

    /// Distance in a tile's data from a texel to the one below it.
    #[inline(always)]
    pub(crate) fn row(&self, channels: usize) -> usize {
        (self.stride * channels as u32) as usize
    }
}

/// The two levels of a trilinear probe as one vector of lanes (x, y) of the finer level, then
/// (x, y) of the coarser, so one pass of vector instructions does [`LevelGeom::read`] of both.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LevelPair {
    /// Texels across and down.
    scale: f32x4,
    /// Texels across and down, minus one.
    max: i32x4,
    /// Per lane, the range a position is clamped to: `[0, W − 1]` on a clamped axis,
    /// `±10⁷` on a periodic one.
    lo: f32x4,
    hi: f32x4,
}

/// Both levels' reads of one probe: lanes (x, y) of the finer level, then of the coarser.
pub(crate) struct PairReads {
    /// Fractional positions.
    pub(crate) frac: [f32; 4],
    /// First texels, wrapped.
    pub(crate) first: [u32; 4],
}

impl LevelPair {
    fn new(fine: &LevelGeom, coarse: &LevelGeom) -> Self {
        let lanes = |f: fn(&LevelGeom) -> (f32, f32)| {
            let (a, b) = (f(fine), f(coarse));
            f32x4::from([a.0, a.1, b.0, b.1])
        };
        LevelPair {
            scale: lanes(|l| (l.wf, l.hf)),
            max: i32x4::from([fine.wmax, fine.hmax, coarse.wmax, coarse.hmax]),
            lo: lanes(|l| l.lo),
            hi: lanes(|l| l.hi),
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
    /// the same first texels and fractions as [`LevelGeom::read`], four lanes at a time.
    #[inline(always)]
    pub(crate) fn reads(&self, x: f32x4) -> PairReads {
        // The positions the filters plan are never NaN, so max/min clamp exactly as
        // f32::clamp.
        let x = x.fast_max(self.lo).fast_min(self.hi);
        // floor: truncate, then step down where truncation rounded up (negative x).
        let t = x.fast_trunc_int().round_float();
        let floor = t - (t.cmp_gt(x) & f32x4::ONE);
        PairReads {
            frac: (x - floor).to_array(),
            first: (floor.fast_trunc_int() & self.max)
                .to_array()
                .map(|i| i as u32),
        }
    }
}

/// The coarser level's weight at fractional level `f` when levels blend over the fraction
/// `blend` of the interval: `clamp((f − (1 − blend)/2) / blend, 0, 1)`, a step at ½ for
/// `blend` 0, `f` itself for 1 (exactly: no arithmetic then).
#[inline(always)]
fn blended(f: f32, blend: f32) -> f32 {
    if blend >= 1.0 {
        f
    } else if blend > 0.0 {
        ((f - 0.5 * (1.0 - blend)) / blend).clamp(0.0, 1.0)
    } else if f >= 0.5 {
        1.0
    } else {
        0.0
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

    /// The levels a probe at `lod` reads (⌊lod⌋ and ⌊lod⌋+1, or one of them alone), blending
    /// them over the fraction `blend` of the interval ([`crate::FelineParams::level_blend`];
    /// 1: trilinear).
    #[inline(always)]
    pub(crate) fn probe(&self, lod: f32, blend: f32) -> ProbeLevels<'_> {
        let last = self.levels.len() - 1;
        // lod ≥ 0 from the plans; the max also maps NaN to 0. Below 2^20, so exact in u32.
        let mut level = (lod.max(0.0) as u32 as usize).min(last);
        let mut f = blended(lod.max(0.0) - level as f32, blend);
        if f >= 1.0 && level < last {
            (level, f) = (level + 1, 0.0);
        }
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
