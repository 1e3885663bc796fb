//! The per-thread sampler: micro-cache, counters, texel reads across tile edges, and the filters'
//! execution (DESIGN.md §5–6).
//!
//! Every thread that looks up shadermaps owns a [`Sampler`] (like OpenImageIO's `Perthread`). It
//! keeps the last few tiles it touched (FELINE's probes along one line almost always hit), counts
//! into its own plain counters, and adds them into the cache when dropped or flushed. Lookups
//! return nothing: a failure is kept as a sticky error (see [`crate::Error`]) and the unreadable
//! texels contribute zero.
//!
//! Two paths execute the probed filters (FELINE and trilinear): the fast path in [`simd`] (1 to 8
//! channels as 4-wide vectors, per-level tile slots, the one-tile bilinear without bounds checks
//! beyond one per texel), used by [`Sampler::lookup`], and the scalar *reference* here, used by
//! [`Sampler::lookup_reference`], for more than 8 channels, and for EWA and point. The fast path
//! is tested against the reference; for 1 to 4 channels it does the same arithmetic in the same
//! order, so the two agree to the bit.
//!
//! Architecture invariant: the lookup path allocates nothing and takes a lock only on a
//! micro-cache miss. The tiles held by the micro-cache are "in use" and cannot be evicted.

use crate::cache::{MapId, TileCache};
use crate::error::Error;
use crate::filter::ewa::EwaEllipse;
use crate::filter::{EwaParams, FelineParams, FelinePlan, Filter, Footprint};
use crate::map::MAX_CHANNELS;
use crate::pyramid::{Pyramid, Wrap};
use crate::stats::Stats;
use crate::tile::Tile;
use crate::tile_id::TileId;
use std::sync::Arc;

mod simd;

use simd::Lanes;

/// Tiles a sampler keeps at hand.
pub const MICRO_CACHE_TILES: usize = 8;

/// Key of an empty micro-cache slot (no packed [`TileId`] has all bits set).
const EMPTY: u64 = u64::MAX;

/// A running weighted sum of texels. Fixed channel counts keep the sum in registers (the output
/// slice may alias nothing, but the compiler cannot know that); other counts use a stack array.
trait Sum: Copy {
    fn zero(channels: usize) -> Self;
    fn cleared(&self) -> Self;
    /// Add the texel starting at `at` in `data`, weighted `w`.
    fn add_at(&mut self, data: &[f32], at: usize, w: f32);
    /// Add the four texels of a bilinear footprint starting at `at` in `data`, weighted `w`.
    fn add4(&mut self, data: &[f32], at: [usize; 4], w: [f32; 4]);
    fn add_scaled(&mut self, other: &Self, scale: f32);
    fn write(&self, out: &mut [f32]);
}

#[derive(Clone, Copy)]
struct Fixed<const N: usize>([f32; N]);

impl<const N: usize> Sum for Fixed<N> {
    #[inline(always)]
    fn zero(_: usize) -> Self {
        Fixed([0.0; N])
    }
    #[inline(always)]
    fn cleared(&self) -> Self {
        Fixed([0.0; N])
    }
    #[inline(always)]
    fn add_at(&mut self, data: &[f32], at: usize, w: f32) {
        for (s, &t) in self.0.iter_mut().zip(&data[at..at + N]) {
            *s += w * t;
        }
    }
    #[inline(always)]
    fn add4(&mut self, data: &[f32], at: [usize; 4], w: [f32; 4]) {
        let (a, b) = (&data[at[0]..at[0] + N], &data[at[1]..at[1] + N]);
        let (c, d) = (&data[at[2]..at[2] + N], &data[at[3]..at[3] + N]);
        for k in 0..N {
            self.0[k] += w[0] * a[k] + w[1] * b[k] + w[2] * c[k] + w[3] * d[k];
        }
    }
    #[inline(always)]
    fn add_scaled(&mut self, other: &Self, scale: f32) {
        for (s, &o) in self.0.iter_mut().zip(&other.0) {
            *s += scale * o;
        }
    }
    #[inline(always)]
    fn write(&self, out: &mut [f32]) {
        out.copy_from_slice(&self.0);
    }
}

#[derive(Clone, Copy)]
struct Dynamic {
    sum: [f32; MAX_CHANNELS],
    channels: usize,
}

impl Sum for Dynamic {
    fn zero(channels: usize) -> Self {
        Dynamic {
            sum: [0.0; MAX_CHANNELS],
            channels,
        }
    }
    fn cleared(&self) -> Self {
        Dynamic::zero(self.channels)
    }
    #[inline(always)]
    fn add_at(&mut self, data: &[f32], at: usize, w: f32) {
        let texel = &data[at..at + self.channels];
        for (s, &t) in self.sum[..self.channels].iter_mut().zip(texel) {
            *s += w * t;
        }
    }
    fn add4(&mut self, data: &[f32], at: [usize; 4], w: [f32; 4]) {
        for (&a, &w) in at.iter().zip(&w) {
            self.add_at(data, a, w);
        }
    }
    fn add_scaled(&mut self, other: &Self, scale: f32) {
        for (s, &o) in self.sum.iter_mut().zip(&other.sum) {
            *s += scale * o;
        }
    }
    fn write(&self, out: &mut [f32]) {
        out.copy_from_slice(&self.sum[..self.channels]);
    }
}

/// What one lookup accumulates: the channels and, if `AGE`, the weighted data age.
#[derive(Clone, Copy)]
struct Accum<S, const AGE: bool> {
    sum: S,
    age: f32,
    now: u32,
}

impl<S: Sum, const AGE: bool> Accum<S, AGE> {
    #[inline(always)]
    fn new(channels: usize, now: u32) -> Self {
        Accum {
            sum: S::zero(channels),
            age: 0.0,
            now,
        }
    }

    /// Add one texel with weight `w` (its age separately, see [`Accum::add_age`]).
    #[inline(always)]
    fn add(&mut self, tile: &Tile, x: u32, y: u32, w: f32) {
        self.sum.add_at(&tile.data, tile.offset(x, y), w);
    }

    /// Add weight `w` of data from `tile` to the age (once per tile read, not per texel).
    #[inline(always)]
    fn add_age(&mut self, tile: &Tile, w: f32) {
        if AGE {
            self.age += w * self.now.saturating_sub(tile.frame) as f32;
        }
    }
}

/// `floor(x)` as an integer without a libm call; `x` is within ±1e7.
#[inline(always)]
fn floor_i32(x: f32) -> i32 {
    let i = x as i32;
    i - ((i as f32) > x) as i32
}

/// Geometry of the map being read, copied out of the cache once per lookup.
#[derive(Clone, Copy)]
struct MapGeom {
    map: u32,
    pyr: Pyramid,
}

/// One level's geometry, computed once per lookup and shared by all its probes.
#[derive(Clone, Copy)]
struct LevelGeom {
    level: u32,
    /// Texels across and down, as floats.
    wf: f32,
    hf: f32,
    /// Texels across and down, minus one (masks for periodic wrap, bounds for clamp).
    wmax: i32,
    hmax: i32,
    periodic_u: bool,
    periodic_v: bool,
    log2_tile: u32,
    tile_mask: u32,
    /// `TileId::packed` of tile (0, 0) of this level; a tile's key adds `tx << 21 | ty`.
    key_base: u64,
}

impl LevelGeom {
    #[inline(always)]
    fn new(g: &MapGeom, level: u32) -> Self {
        let (w, h) = (g.pyr.width(level), g.pyr.height(level));
        let t = g.pyr.tile_size();
        LevelGeom {
            level,
            wf: w as f32,
            hf: h as f32,
            wmax: w as i32 - 1,
            hmax: h as i32 - 1,
            periodic_u: g.pyr.wrap_u == Wrap::Periodic,
            periodic_v: g.pyr.wrap_v == Wrap::Periodic,
            log2_tile: t.trailing_zeros(),
            tile_mask: t - 1,
            key_base: TileId {
                map: g.map,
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

    /// The taps of a bilinear read at (u, v) with weight `w`.
    #[inline(always)]
    fn taps(&self, u: f32, v: f32, w: f32) -> Taps {
        // Continuous texel coordinates, kept in a range where i32 arithmetic is exact.
        let x = (u * self.wf - 0.5).clamp(-1.0e7, 1.0e7);
        let y = (v * self.hf - 0.5).clamp(-1.0e7, 1.0e7);
        let (i0, j0) = (floor_i32(x), floor_i32(y));
        let (fx, fy) = (x - i0 as f32, y - j0 as f32);
        Taps {
            i: (
                Self::wrap(i0, self.wmax, self.periodic_u),
                Self::wrap(i0 + 1, self.wmax, self.periodic_u),
            ),
            j: (
                Self::wrap(j0, self.hmax, self.periodic_v),
                Self::wrap(j0 + 1, self.hmax, self.periodic_v),
            ),
            w: Taps::weights(w, fx, fy),
        }
    }

    /// The tile (tx, ty) holding all four taps, if one does (the common case).
    #[inline(always)]
    fn one_tile(&self, t: &Taps) -> Option<(u32, u32)> {
        let s = self.log2_tile;
        let (a, b) = ((t.i.0 >> s, t.j.0 >> s), (t.i.1 >> s, t.j.1 >> s));
        (a == b).then_some(a)
    }

    /// `TileId::packed` of tile (`tx`, `ty`) of this level.
    #[inline(always)]
    fn key(&self, tx: u32, ty: u32) -> u64 {
        self.key_base | ((tx as u64) << 21) | ty as u64
    }

    #[inline(always)]
    fn tile_id(&self, g: &MapGeom, tx: u32, ty: u32) -> TileId {
        TileId {
            map: g.map,
            level: self.level,
            tx,
            ty,
        }
    }

    /// Offsets in `tile.data` of the four taps, all in `tile`.
    #[inline(always)]
    fn offsets(&self, t: &Taps, tile: &Tile) -> [usize; 4] {
        let m = self.tile_mask;
        let at = |x: u32, y: u32| tile.offset(x & m, y & m);
        [
            at(t.i.0, t.j.0),
            at(t.i.1, t.j.0),
            at(t.i.0, t.j.1),
            at(t.i.1, t.j.1),
        ]
    }
}

/// Where a run of reads of one level expects its next tile in the micro-cache (the slot of its
/// last tile), and how many reads found it there (added to `micro_hits` at the end of the run).
struct Hint {
    slot: usize,
    hits: u64,
}

impl Hint {
    #[inline(always)]
    fn new(slot: usize) -> Self {
        Hint { slot, hits: 0 }
    }
}

/// The four texels of a bilinear read (wrapped level indices) and their weights, in the order
/// (i0, j0), (i1, j0), (i0, j1), (i1, j1).
#[derive(Clone, Copy)]
struct Taps {
    i: (u32, u32),
    j: (u32, u32),
    w: [f32; 4],
}

impl Taps {
    /// Bilinear weights, times `w`, of the four taps at fractional position (`fx`, `fy`).
    #[inline(always)]
    fn weights(w: f32, fx: f32, fy: f32) -> [f32; 4] {
        [
            w * (1.0 - fx) * (1.0 - fy),
            w * fx * (1.0 - fy),
            w * (1.0 - fx) * fy,
            w * fx * fy,
        ]
    }
}

/// A per-thread reader of a [`TileCache`].
pub struct Sampler<'c> {
    cache: &'c TileCache,
    micro: [Option<Arc<Tile>>; MICRO_CACHE_TILES],
    micro_keys: [u64; MICRO_CACHE_TILES],
    /// Next micro-cache slot to replace (round robin).
    victim: usize,
    /// Slot of the last tile read (checked first).
    last: usize,
    stats: Vec<Stats>,
    error: Option<Error>,
}

impl Drop for Sampler<'_> {
    fn drop(&mut self) {
        self.flush_stats();
    }
}

impl TileCache {
    /// A per-thread sampler with its own micro-cache and counters.
    pub fn sampler(&self) -> Sampler<'_> {
        Sampler::new(self)
    }
}

impl<'c> Sampler<'c> {
    fn new(cache: &'c TileCache) -> Self {
        Sampler {
            cache,
            micro: Default::default(),
            micro_keys: [EMPTY; MICRO_CACHE_TILES],
            victim: 0,
            last: 0,
            stats: vec![Stats::default(); cache.map_count()],
            error: None,
        }
    }

    /// The cache this sampler reads.
    pub fn cache(&self) -> &'c TileCache {
        self.cache
    }

    /// This sampler's counters for `map` since the last flush.
    pub fn stats(&self, map: MapId) -> Option<&Stats> {
        self.stats.get(map.index())
    }

    /// Add this sampler's counters into the cache's and reset them.
    pub fn flush_stats(&mut self) {
        self.cache.merge_stats(&self.stats);
        self.stats.iter_mut().for_each(|s| *s = Stats::default());
    }

    /// The first error since the last call, if any lookup failed.
    pub fn take_error(&mut self) -> Option<Error> {
        self.error.take()
    }

    /// Drop the tiles this sampler holds, so they can be evicted.
    pub fn release_tiles(&mut self) {
        self.micro = Default::default();
        self.micro_keys = [EMPTY; MICRO_CACHE_TILES];
    }

    fn fail(&mut self, e: Error) {
        self.error.get_or_insert(e);
    }

    /// Filter `map` over footprint `fp` into `out` (one value per channel).
    #[inline]
    pub fn lookup(&mut self, map: MapId, filter: &Filter, fp: &Footprint, out: &mut [f32]) {
        self.lookup_impl::<false, true>(map, filter, fp, out);
    }

    /// As [`Sampler::lookup`], also returning the weighted mean age, in frames, of the data read.
    #[inline]
    pub fn lookup_with_age(
        &mut self,
        map: MapId,
        filter: &Filter,
        fp: &Footprint,
        out: &mut [f32],
    ) -> f32 {
        self.lookup_impl::<true, true>(map, filter, fp, out)
    }

    /// As [`Sampler::lookup_with_age`] on the scalar reference path: what the fast path is
    /// tested against (and measured beside). Same reads, same counters, slower.
    pub fn lookup_reference(
        &mut self,
        map: MapId,
        filter: &Filter,
        fp: &Footprint,
        out: &mut [f32],
    ) -> f32 {
        self.lookup_impl::<true, false>(map, filter, fp, out)
    }

    /// A lookup on the fast path if `FAST` and the fast path serves the filter and channel count,
    /// else on the reference path.
    #[inline]
    fn lookup_impl<const AGE: bool, const FAST: bool>(
        &mut self,
        map: MapId,
        filter: &Filter,
        fp: &Footprint,
        out: &mut [f32],
    ) -> f32 {
        out.iter_mut().for_each(|o| *o = 0.0);
        let Some(entry) = self.cache.maps.get(map.index()) else {
            self.fail(Error::InvalidMapId(map.0));
            return 0.0;
        };
        let channels = entry.desc.channels.len();
        if out.len() != channels {
            self.fail(Error::ChannelMismatch {
                map: entry.desc.name.clone(),
                expected: channels,
                got: out.len(),
            });
            return 0.0;
        }
        let g = MapGeom {
            map: map.0,
            pyr: entry.desc.pyramid,
        };
        let now = self.cache.frame();
        let (probes, age) = match channels {
            1..=4 if FAST => self.run::<Lanes<1>, AGE, true>(&g, filter, fp, now, out),
            5..=8 if FAST => self.run::<Lanes<2>, AGE, true>(&g, filter, fp, now, out),
            1 => self.run::<Fixed<1>, AGE, false>(&g, filter, fp, now, out),
            2 => self.run::<Fixed<2>, AGE, false>(&g, filter, fp, now, out),
            3 => self.run::<Fixed<3>, AGE, false>(&g, filter, fp, now, out),
            4 => self.run::<Fixed<4>, AGE, false>(&g, filter, fp, now, out),
            _ => self.run::<Dynamic, AGE, false>(&g, filter, fp, now, out),
        };
        let s = &mut self.stats[map.index()];
        s.lookups += 1;
        s.probes += probes as u64;
        age
    }

    /// Run `filter` with accumulator `S`, probing FELINE and trilinear on the fast path if
    /// `FAST`; returns (probes, age).
    #[inline(always)]
    fn run<S: Sum, const AGE: bool, const FAST: bool>(
        &mut self,
        g: &MapGeom,
        filter: &Filter,
        fp: &Footprint,
        now: u32,
        out: &mut [f32],
    ) -> (u32, f32) {
        let mut acc = Accum::<S, AGE>::new(out.len(), now);
        let probes = match filter {
            Filter::Point => self.point(g, fp, &mut acc),
            Filter::Trilinear if FAST => self.trilinear_fast(g, fp, &mut acc),
            Filter::Trilinear => self.trilinear(g, fp, &mut acc),
            Filter::Feline(p) if FAST => self.feline_fast(g, fp, p, &mut acc),
            Filter::Feline(p) => self.feline(g, fp, p, &mut acc),
            Filter::Ewa(p) => self.ewa(g, fp, p, &mut acc),
        };
        acc.sum.write(out);
        (probes, acc.age)
    }

    /// The tile `id`, from the micro-cache or the shared cache.
    #[inline(always)]
    fn tile(&mut self, id: TileId) -> Option<&Tile> {
        self.tile_keyed(id, id.packed())
    }

    /// [`Sampler::tile`] with the packed key already computed.
    #[inline(always)]
    fn tile_keyed(&mut self, id: TileId, key: u64) -> Option<&Tile> {
        let slot = self.slot_keyed(id, key)?;
        self.micro[slot].as_deref()
    }

    /// The micro-cache slot holding tile `id` (packed `key`), fetching it on a miss; `None` if
    /// the tile cannot be produced (the error is recorded).
    #[inline(always)]
    fn slot_keyed(&mut self, id: TileId, key: u64) -> Option<usize> {
        // Packed keys are kept beside the tiles so a hit compares integers without touching
        // tile memory; the slot of the last hit is tried first.
        let hit = if self.micro_keys[self.last] == key {
            Some(self.last)
        } else {
            self.micro_keys.iter().position(|&k| k == key)
        };
        let slot = match hit {
            Some(k) => {
                self.stats[id.map as usize].micro_hits += 1;
                k
            }
            None => self.fetch(id)?,
        };
        self.last = slot;
        Some(slot)
    }

    /// Bring tile `id` from the shared cache into the micro-cache; returns its slot.
    #[inline(never)]
    fn fetch(&mut self, id: TileId) -> Option<usize> {
        match self.cache.get(id, &mut self.stats) {
            Ok(t) => {
                let slot = self.victim;
                self.victim = (slot + 1) % MICRO_CACHE_TILES;
                self.micro[slot] = Some(t);
                self.micro_keys[slot] = id.packed();
                Some(slot)
            }
            Err(e) => {
                if self.error.is_none() {
                    self.error = Some(Error::clone(&e));
                }
                None
            }
        }
    }

    /// Add texel (`i`, `j`) (already wrapped) of `level` with weight `w`.
    #[inline(always)]
    fn texel<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        level: u32,
        i: u32,
        j: u32,
        w: f32,
        acc: &mut Accum<S, AGE>,
    ) {
        let ((tx, ty), (x, y)) = g.pyr.tile_of(i, j);
        let id = TileId {
            map: g.map,
            level,
            tx,
            ty,
        };
        if let Some(tile) = self.tile(id) {
            acc.add(tile, x, y, w);
            acc.add_age(tile, w);
        }
    }

    /// Bilinear read of level `lg` at (u, v) with weight `w`, across tile edges.
    #[inline(always)]
    fn bilinear<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        lg: &LevelGeom,
        (u, v): (f32, f32),
        w: f32,
        acc: &mut Accum<S, AGE>,
    ) {
        let taps = lg.taps(u, v, w);
        if let Some((tx, ty)) = lg.one_tile(&taps) {
            if let Some(tile) = self.tile_keyed(lg.tile_id(g, tx, ty), lg.key(tx, ty)) {
                acc.sum.add4(&tile.data, lg.offsets(&taps, tile), taps.w);
                acc.add_age(tile, w);
            }
        } else {
            let mut hint = Hint::new(self.last);
            self.bilinear_edge(g, lg, &taps, &mut hint, acc);
            self.stats[g.map as usize].micro_hits += hint.hits;
        }
    }

    /// A bilinear read whose texels lie in more than one tile: one tile read per row when the
    /// row stays in one tile.
    #[inline(never)]
    fn bilinear_edge<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        lg: &LevelGeom,
        t: &Taps,
        hint: &mut Hint,
        acc: &mut Accum<S, AGE>,
    ) {
        self.bilinear_row(g, lg, t.i, t.j.0, (t.w[0], t.w[1]), hint, acc);
        self.bilinear_row(g, lg, t.i, t.j.1, (t.w[2], t.w[3]), hint, acc);
    }

    /// Texels (`ia`, `j`) and (`ib`, `j`) of level `lg` with weights `w`.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn bilinear_row<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        lg: &LevelGeom,
        (ia, ib): (u32, u32),
        j: u32,
        (wa, wb): (f32, f32),
        hint: &mut Hint,
        acc: &mut Accum<S, AGE>,
    ) {
        let (ta, tb, ty) = (ia >> lg.log2_tile, ib >> lg.log2_tile, j >> lg.log2_tile);
        let m = lg.tile_mask;
        if ta == tb {
            if let Some(tile) = self.tile_hinted(g, lg, (ta, ty), hint) {
                acc.add(tile, ia & m, j & m, wa);
                acc.add(tile, ib & m, j & m, wb);
                acc.add_age(tile, wa + wb);
            }
        } else {
            for (i, t, w) in [(ia, ta, wa), (ib, tb, wb)] {
                if let Some(tile) = self.tile_hinted(g, lg, (t, ty), hint) {
                    acc.add(tile, i & m, j & m, w);
                    acc.add_age(tile, w);
                }
            }
        }
    }

    /// Tile (`tx`, `ty`) of level `lg`, trying the `hint`ed micro-cache slot first.
    #[inline(always)]
    fn tile_hinted(
        &mut self,
        g: &MapGeom,
        lg: &LevelGeom,
        (tx, ty): (u32, u32),
        hint: &mut Hint,
    ) -> Option<&Tile> {
        let key = lg.key(tx, ty);
        if self.micro_keys[hint.slot] == key {
            hint.hits += 1;
        } else {
            hint.slot = self.slot_keyed(lg.tile_id(g, tx, ty), key)?;
        }
        self.micro[hint.slot].as_deref()
    }

    /// The levels a trilinear probe at `lod` reads (⌊lod⌋ and ⌊lod⌋+1, or the coarsest alone)
    /// and the weight of the finer one.
    #[inline(always)]
    fn probe_levels(g: &MapGeom, lod: f32) -> (LevelGeom, Option<LevelGeom>, f32) {
        let coarsest = g.pyr.coarsest();
        let lod = lod.clamp(0.0, coarsest as f32);
        let level = floor_i32(lod) as u32;
        if level >= coarsest {
            return (LevelGeom::new(g, coarsest), None, 1.0);
        }
        let f = lod - level as f32;
        let coarser = (f > 0.0).then(|| LevelGeom::new(g, level + 1));
        (LevelGeom::new(g, level), coarser, 1.0 - f)
    }

    /// One trilinear probe: bilinear at the fine level with weight `w·fine`, and at the coarser
    /// level (if any) with the rest.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn probe<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        levels: &(LevelGeom, Option<LevelGeom>, f32),
        (u, v): (f32, f32),
        w: f32,
        acc: &mut Accum<S, AGE>,
    ) {
        let (fine, coarser, wf) = levels;
        self.bilinear(g, fine, (u, v), w * wf, acc);
        if let Some(c) = coarser {
            self.bilinear(g, c, (u, v), w * (1.0 - wf), acc);
        }
    }

    fn point<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        fp: &Footprint,
        acc: &mut Accum<S, AGE>,
    ) -> u32 {
        let (u, v) = fp.finite_uv();
        let t = g
            .pyr
            .texel_at(0, u.clamp(-1.0e6, 1.0e6), v.clamp(-1.0e6, 1.0e6));
        self.texel(g, 0, t.i, t.j, 1.0, acc);
        1
    }

    fn trilinear<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        fp: &Footprint,
        acc: &mut Accum<S, AGE>,
    ) -> u32 {
        let lod = Self::trilinear_lod(g, fp);
        self.probe(g, &Self::probe_levels(g, lod), fp.finite_uv(), 1.0, acc);
        1
    }

    /// The level of a trilinear lookup: log2 of the major radius (the coarsest level for
    /// non-finite derivatives).
    #[inline(always)]
    fn trilinear_lod(g: &MapGeom, fp: &Footprint) -> f32 {
        let (w0, h0) = (g.pyr.width0() as f32, g.pyr.height0() as f32);
        crate::filter::Ellipse::from_jacobian(fp.texel_jacobian(w0, h0))
            .map(|e| e.major.max(1.0).log2())
            .filter(|l| l.is_finite())
            .unwrap_or(g.pyr.coarsest() as f32)
    }

    #[inline]
    fn feline<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        fp: &Footprint,
        params: &FelineParams,
        acc: &mut Accum<S, AGE>,
    ) -> u32 {
        let plan = FelinePlan::new(&g.pyr, fp, params);
        let levels = Self::probe_levels(g, plan.lod);
        for k in 0..plan.probes {
            self.probe(g, &levels, plan.position(k), plan.weights[k as usize], acc);
        }
        plan.probes
    }

    fn ewa<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        fp: &Footprint,
        params: &EwaParams,
        acc: &mut Accum<S, AGE>,
    ) -> u32 {
        let (w0, h0) = (g.pyr.width0() as f32, g.pyr.height0() as f32);
        let coarsest = g.pyr.coarsest();
        let Some(ellipse) = EwaEllipse::new(fp.texel_jacobian(w0, h0), params) else {
            let levels = Self::probe_levels(g, coarsest as f32);
            self.probe(g, &levels, fp.finite_uv(), 1.0, acc);
            return 1;
        };
        let l0 = ellipse.lod.floor();
        if l0 >= coarsest as f32 {
            return self.ewa_level(g, &ellipse, coarsest, 1.0, fp, params.alpha(), acc);
        }
        let f = ellipse.lod - l0;
        let level = l0 as u32;
        let mut texels = self.ewa_level(g, &ellipse, level, 1.0 - f, fp, params.alpha(), acc);
        if f > 0.0 {
            texels += self.ewa_level(g, &ellipse, level + 1, f, fp, params.alpha(), acc);
        }
        texels
    }

    /// EWA over one level, normalized, added with weight `wl`; returns the texels read.
    #[allow(clippy::too_many_arguments)]
    fn ewa_level<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        ellipse: &EwaEllipse,
        level: u32,
        wl: f32,
        fp: &Footprint,
        alpha: f32,
        acc: &mut Accum<S, AGE>,
    ) -> u32 {
        let (wlv, hlv) = (g.pyr.width(level), g.pyr.height(level));
        let sx = wlv as f64 / g.pyr.width0() as f64;
        let sy = hlv as f64 / g.pyr.height0() as f64;
        let ([qa, qb, qc], [ex, ey]) = ellipse.at_level(sx, sy);
        // A footprint larger than the whole level (beyond the coarsest LOD) reads each texel of
        // the level about once instead of looping over its repeats.
        let (ex, ey) = (ex.min(wlv as f64 + 1.0), ey.min(hlv as f64 + 1.0));
        let (u, v) = fp.finite_uv();
        let xc = (u as f64 * wlv as f64 - 0.5).clamp(-1.0e7, 1.0e7);
        let yc = (v as f64 * hlv as f64 - 0.5).clamp(-1.0e7, 1.0e7);
        let mut level_acc = Accum::<S, AGE> {
            sum: acc.sum.cleared(),
            age: 0.0,
            now: acc.now,
        };
        let mut sum = 0.0f64;
        let mut texels = 0;
        for j in (yc - ey).ceil() as i32..=(yc + ey).floor() as i32 {
            let dy = j as f64 - yc;
            for i in (xc - ex).ceil() as i32..=(xc + ex).floor() as i32 {
                let dx = i as f64 - xc;
                let q = qa * dx * dx + 2.0 * qb * dx * dy + qc * dy * dy;
                if q >= 1.0 {
                    continue;
                }
                let w = (-(alpha as f64) * q).exp();
                sum += w;
                texels += 1;
                let (wi, wj) = g.pyr.wrap(level, i, j);
                self.texel(g, level, wi, wj, w as f32, &mut level_acc);
            }
        }
        // The centre always lies inside its own ellipse, so sum > 0.
        let scale = (wl as f64 / sum) as f32;
        acc.sum.add_scaled(&level_acc.sum, scale);
        if AGE {
            acc.age += scale * level_acc.age;
        }
        texels
    }
}
