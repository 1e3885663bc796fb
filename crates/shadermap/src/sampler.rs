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
//! order, so the two agree to the bit. Both read tiles of either precision through a
//! [`Storage`] (`texels.rs`); on a CPU with F16C the fast path reads half tiles in code
//! compiled for it ([`Sampler::dispatch_f16c`]).
//!
//! Architecture invariant: the lookup path allocates nothing and takes a lock only on a
//! micro-cache miss. The tiles held by the micro-cache are "in use" and cannot be evicted.

use crate::cache::{MapId, TileCache};
use crate::error::Error;
use crate::filter::ewa::EwaEllipse;
use crate::filter::feline::{ProbeLine, HALF_PROBES};
use crate::filter::{EwaParams, FelineParams, Filter, Footprint, ProbeSpacing};
use crate::level::{LevelGeom, MapLevels, ProbeLevels};
use crate::map::MAX_CHANNELS;
use crate::pyramid::Pyramid;
use crate::stats::Stats;
#[cfg(target_arch = "x86_64")]
use crate::texels::HalfF16c;
use crate::texels::{Float, Half, Storage, TexelPrecision, Texels};
use crate::tile::Tile;
use crate::tile_id::TileId;
use std::marker::PhantomData;
use std::sync::Arc;

mod simd;

use simd::Lanes;

/// Tiles a sampler keeps at hand.
pub const MICRO_CACHE_TILES: usize = 8;

/// Key of an empty micro-cache slot (no packed [`TileId`] has all bits set).
const EMPTY: u64 = u64::MAX;

/// A running weighted sum of texels read through a [`Storage`]. Fixed channel counts
/// keep the sum in registers (the output slice may alias nothing, but the compiler cannot know
/// that); other counts use a stack array. A tile of another precision than the sum's storage
/// (never: every tile has its map's) adds nothing.
trait Sum: Copy {
    fn zero(channels: usize) -> Self;
    fn cleared(&self) -> Self;
    /// Add the texel starting at `at` in `t`, weighted `w`.
    fn add_at(&mut self, t: &Texels, at: usize, w: f32);
    /// Add, weighted `w`, the bilinear lerp at (`fx`, `fy`) of the texels at `at`, `at + ch`
    /// (the next one across), `at + row` and `at + row + ch` of `t` (`ch` channels each):
    /// per channel `top = a + fx·(b − a)`, `bottom = c + fx·(d − c)`,
    /// `sum += w·(top + fy·(bottom − top))`, in that order on every implementation.
    #[allow(clippy::too_many_arguments)]
    fn bilerp(&mut self, t: &Texels, at: usize, row: usize, ch: usize, fx: f32, fy: f32, w: f32);
    fn add_scaled(&mut self, other: &Self, scale: f32);
    fn write(&self, out: &mut [f32]);
}

#[derive(Clone, Copy)]
struct Fixed<const N: usize, P>([f32; N], PhantomData<P>);

impl<const N: usize, P: Storage> Sum for Fixed<N, P> {
    #[inline(always)]
    fn zero(_: usize) -> Self {
        Fixed([0.0; N], PhantomData)
    }
    #[inline(always)]
    fn cleared(&self) -> Self {
        Self::zero(N)
    }
    #[inline(always)]
    fn add_at(&mut self, t: &Texels, at: usize, w: f32) {
        let Some(v) = P::values(t) else { return };
        let texel = &v[at..at + N];
        for (k, s) in self.0.iter_mut().enumerate() {
            *s += w * P::get(texel, k);
        }
    }
    #[inline(always)]
    fn bilerp(&mut self, t: &Texels, at: usize, row: usize, ch: usize, fx: f32, fy: f32, w: f32) {
        let Some(v) = P::values(t) else { return };
        let (r0, r1) = (&v[at..at + ch + N], &v[at + row..at + row + ch + N]);
        for k in 0..N {
            let (a, b) = (P::get(r0, k), P::get(r0, ch + k));
            let (c, d) = (P::get(r1, k), P::get(r1, ch + k));
            self.0[k] += w * bilerp(a, b, c, d, fx, fy);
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
struct Dynamic<P> {
    sum: [f32; MAX_CHANNELS],
    channels: usize,
    storage: PhantomData<P>,
}

impl<P: Storage> Sum for Dynamic<P> {
    fn zero(channels: usize) -> Self {
        Dynamic {
            sum: [0.0; MAX_CHANNELS],
            channels,
            storage: PhantomData,
        }
    }
    fn cleared(&self) -> Self {
        Dynamic::zero(self.channels)
    }
    #[inline(always)]
    fn add_at(&mut self, t: &Texels, at: usize, w: f32) {
        let Some(v) = P::values(t) else { return };
        let texel = &v[at..at + self.channels];
        for (k, s) in self.sum[..self.channels].iter_mut().enumerate() {
            *s += w * P::get(texel, k);
        }
    }
    fn bilerp(&mut self, t: &Texels, at: usize, row: usize, ch: usize, fx: f32, fy: f32, w: f32) {
        let Some(v) = P::values(t) else { return };
        let (r0, r1) = (&v[at..at + 2 * ch], &v[at + row..at + row + 2 * ch]);
        for (k, s) in self.sum[..ch].iter_mut().enumerate() {
            let (a, b) = (P::get(r0, k), P::get(r0, ch + k));
            let (c, d) = (P::get(r1, k), P::get(r1, ch + k));
            *s += w * bilerp(a, b, c, d, fx, fy);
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

    /// An empty accumulator like this one.
    #[inline(always)]
    fn cleared(&self) -> Self {
        Accum {
            sum: self.sum.cleared(),
            age: 0.0,
            now: self.now,
        }
    }

    /// Add `scale` times `other`.
    #[inline(always)]
    fn add_scaled(&mut self, other: &Self, scale: f32) {
        self.sum.add_scaled(&other.sum, scale);
        if AGE {
            self.age += scale * other.age;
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
        self.add_age_frames(age_frames(self.now, tile), w);
    }

    /// Add weight `w` of data `age` frames old ([`age_frames`]) to the age.
    #[inline(always)]
    fn add_age_frames(&mut self, age: f32, w: f32) {
        if AGE {
            self.age += w * age;
        }
    }
}

/// The age in frames, at frame `now`, of `tile`'s data.
#[inline(always)]
fn age_frames(now: u32, tile: &Tile) -> f32 {
    now.saturating_sub(tile.frame) as f32
}

/// One texel's bilinear lerp at (`fx`, `fy`) of `a` (i, j), `b` (i+1, j), `c` (i, j+1), `d`
/// (i+1, j+1): the scalar form of [`Sum::bilerp`].
#[inline(always)]
fn bilerp(a: f32, b: f32, c: f32, d: f32, fx: f32, fy: f32) -> f32 {
    let top = a + fx * (b - a);
    let bottom = c + fx * (d - c);
    top + fy * (bottom - top)
}

/// The map being read, from the cache, once per lookup or batch (by reference: a copy of the
/// pyramid, read back at once in wider loads than it was written in, stalls store forwarding).
#[derive(Clone, Copy)]
struct MapGeom<'c> {
    map: u32,
    pyr: &'c Pyramid,
    channels: usize,
    precision: TexelPrecision,
    levels: &'c MapLevels,
}

/// A FELINE plan, the levels its probes read, and what both are a pure function of: the map
/// (its pyramid and levels), the parameters and the derivatives' bits. Everything in a
/// [`ProbeLine`] but its centre depends on those alone, and the levels on its level of detail
/// and the level blend, so a plan reused for an equal key is the plan that would be computed,
/// to the bit.
#[derive(Clone, Copy)]
struct PlanMemo<'c> {
    key: PlanKey,
    line: ProbeLine,
    levels: ProbeLevels<'c>,
}

/// (derivative bits, map, max probes, α bits, spacing, level blend bits): the derivatives
/// first, the part that differs between the lookups of one batch, so a miss is found by the
/// first compare.
type PlanKey = ([u32; 4], u32, u32, u32, ProbeSpacing, u32);

impl PlanMemo<'_> {
    #[inline(always)]
    fn key(map: u32, fp: &Footprint, p: &FelineParams) -> PlanKey {
        let d = [fp.dudx, fp.dvdx, fp.dudy, fp.dvdy].map(f32::to_bits);
        let (alpha, blend) = (p.alpha().to_bits(), p.level_blend().to_bits());
        (d, map, p.max_probes(), alpha, p.spacing(), blend)
    }
}

/// A batch of lookups: footprints, and where lookup `k` writes its channels
/// (`out[k·stride..]`) and its data age (`ages[k]`); the buffers are checked to fit.
struct Batch<'b> {
    fps: &'b [Footprint],
    out: &'b mut [f32],
    stride: usize,
    ages: &'b mut [f32],
}

/// One lookup: its footprint, where its channels go and where its data age goes.
struct Single<'b> {
    fp: &'b Footprint,
    out: &'b mut [f32],
    age: &'b mut f32,
}

/// Lookups that [`Sampler::dispatch`] runs with the accumulator their map's channel count
/// takes: one ([`Single`], with no batch loop around it) or a [`Batch`].
trait Lookups {
    fn run<'c, S: Sum, const AGE: bool, const FAST: bool>(
        self,
        sampler: &mut Sampler<'c>,
        g: &MapGeom<'c>,
        filter: &Filter,
    );
}

impl Lookups for Single<'_> {
    #[inline(always)]
    fn run<'c, S: Sum, const AGE: bool, const FAST: bool>(
        self,
        sampler: &mut Sampler<'c>,
        g: &MapGeom<'c>,
        filter: &Filter,
    ) {
        let now = sampler.at_frame();
        let (probes, age) = sampler.run::<S, AGE, FAST>(g, filter, self.fp, now, self.out);
        *self.age = age;
        let s = &mut sampler.stats[g.map as usize];
        s.lookups += 1;
        s.probes += u64::from(probes);
    }
}

impl Lookups for Batch<'_> {
    /// In order, until one fails; counted once. On the fast path FELINE plans four lookups at
    /// a time ([`ProbeLine::feline_lanes`]: the scalar plans to the bit).
    #[inline(always)]
    fn run<'c, S: Sum, const AGE: bool, const FAST: bool>(
        self,
        sampler: &mut Sampler<'c>,
        g: &MapGeom<'c>,
        filter: &Filter,
    ) {
        let now = sampler.at_frame();
        let failed_before = sampler.error.is_some();
        let (n, stride) = (self.fps.len(), self.stride);
        let mut probes = 0u64;
        let mut done = 0;
        let mut finish = |sampler: &Sampler<'c>, (p, a): (u32, f32), age: &mut f32| {
            probes += u64::from(p);
            *age = a;
            done += 1;
            failed_before || sampler.error.is_none()
        };
        match filter {
            Filter::Feline(params) if FAST => {
                // The batch's plans take the weights the memo's plan left in lane 0.
                sampler.memo = None;
                'batch: for first in (0..n).step_by(4) {
                    let group = &self.fps[first..(first + 4).min(n)];
                    let lanes = std::array::from_fn(|k| &group[k.min(group.len() - 1)]);
                    let lines = ProbeLine::feline_lanes(g.pyr, lanes, params, &mut sampler.halves);
                    for (k, line) in lines.iter().enumerate().take(group.len()) {
                        let levels = g.levels.probe(line.lod, params.level_blend());
                        let i = first + k;
                        let out = &mut self.out[i * stride..][..g.channels];
                        let r = sampler.run_line::<S, AGE, FAST>(g, line, &levels, k, now, out);
                        if !finish(sampler, r, &mut self.ages[i]) {
                            break 'batch;
                        }
                    }
                }
            }
            _ => {
                let outs = self.out.chunks_mut(stride).zip(self.ages.iter_mut());
                for (fp, (out, age)) in self.fps.iter().zip(outs) {
                    let out = &mut out[..g.channels];
                    let r = sampler.run::<S, AGE, FAST>(g, filter, fp, now, out);
                    if !finish(sampler, r, age) {
                        break;
                    }
                }
            }
        }
        // The buffers hold `n` lookups (checked), so the lookups that did not run are in them.
        zero(
            &mut self.out[done * stride..n * stride],
            &mut self.ages[done..n],
        );
        let s = &mut sampler.stats[g.map as usize];
        s.lookups += n as u64;
        s.probes += probes;
    }
}

/// Zero a batch's outputs and ages (what lookups that did not run write).
fn zero(out: &mut [f32], ages: &mut [f32]) {
    out.iter_mut().chain(ages).for_each(|x| *x = 0.0);
}

/// Where a run of reads of one level expects its next tile in the micro-cache (the slots of its
/// last two distinct tiles: reads across a tile edge alternate between two), and how many reads
/// found it there (added to `micro_hits` at the end of the run).
struct Hint {
    slot: usize,
    other: usize,
    hits: u64,
}

impl Hint {
    #[inline(always)]
    fn new(slot: usize) -> Self {
        Hint {
            slot,
            other: slot,
            hits: 0,
        }
    }
}

/// A per-thread reader of a [`TileCache`].
pub struct Sampler<'c> {
    cache: &'c TileCache,
    micro: [Option<Arc<Tile>>; MICRO_CACHE_TILES],
    micro_keys: [u64; MICRO_CACHE_TILES],
    /// The age of each micro-cache tile's data at frame `ages_at` ([`age_frames`]): what the
    /// fast path adds per read instead of reading the tile's frame.
    micro_ages: [f32; MICRO_CACHE_TILES],
    ages_at: u32,
    /// Next micro-cache slot to replace (round robin).
    victim: usize,
    /// Slot of the last tile read (checked first).
    last: usize,
    /// The distinct probe weights ([`ProbeLine`]) of the current lookup (lane 0), or of a
    /// batch's four lookups planned together (lanes 0 to 3), written in place.
    halves: [[f32; HALF_PROBES]; 4],
    /// The last FELINE plan, for the next lookup of the same map and filter with the same
    /// derivatives ([`PlanMemo`]); its weights are those in lane 0 of `halves`.
    memo: Option<PlanMemo<'c>>,
    /// Slot of the fast path's last read of a coarser level: where the next lookup's coarser
    /// reads look first (checked by key, like every hint).
    coarse_slot: usize,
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
            micro_ages: [0.0; MICRO_CACHE_TILES],
            ages_at: 0,
            victim: 0,
            last: 0,
            halves: [[0.0; HALF_PROBES]; 4],
            memo: None,
            coarse_slot: 0,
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

    /// The cache's frame, for the lookups about to run: the micro-cache tiles' ages are
    /// brought to it first.
    #[inline(always)]
    fn at_frame(&mut self) -> u32 {
        let now = self.cache.frame();
        if now != self.ages_at {
            self.ages_at = now;
            for (age, tile) in self.micro_ages.iter_mut().zip(&self.micro) {
                *age = tile.as_deref().map_or(0.0, |t| age_frames(now, t));
            }
        }
        now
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

    /// [`Sampler::lookup_with_age`] at every footprint of `fps`, in order: lookup `k` writes
    /// its channels to `out[k·stride..][..channels]` and its data age to `ages[k]`; the floats
    /// of a stride past the channels are left as they are. Values, ages and counters are those
    /// of the lookups one by one; the map, the buffers and the channel count are checked once,
    /// for the batch (a renderer's run of samples on one object). A lookup that fails (a tile
    /// that cannot be produced) ends the batch: the error is kept as for one lookup, and the
    /// lookups after it write zeros. A batch refused as a whole (no such map, buffers that do
    /// not fit) writes zeros everywhere.
    pub fn lookup_batch_with_age(
        &mut self,
        map: MapId,
        filter: &Filter,
        fps: &[Footprint],
        out: &mut [f32],
        stride: usize,
        ages: &mut [f32],
    ) {
        let needed = fps.len().checked_mul(stride);
        if needed.is_none_or(|n| out.len() < n) || ages.len() < fps.len() {
            self.fail(Error::BatchLayout {
                footprints: fps.len(),
                stride,
                out: out.len(),
                ages: ages.len(),
            });
            zero(out, ages);
            return;
        }
        let Some(g) = self.geom(map, stride, |ch, stride| stride >= ch) else {
            zero(out, ages);
            return;
        };
        let b = Batch {
            fps,
            out,
            stride,
            ages,
        };
        self.dispatch::<true, true, _>(&g, filter, b);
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
        let mut age = 0.0;
        if let Some(g) = self.geom(map, out.len(), |ch, len| len == ch) {
            let one = Single {
                fp,
                out,
                age: &mut age,
            };
            self.dispatch::<AGE, FAST, _>(&g, filter, one);
        }
        age
    }

    /// The geometry of `map`, for outputs of `width` floats per lookup that `fits` its channel
    /// count (`fits(channels, width)`); `None`, with the error recorded, if there is no such
    /// map or the outputs do not fit.
    #[inline(always)]
    fn geom(
        &mut self,
        map: MapId,
        width: usize,
        fits: impl Fn(usize, usize) -> bool,
    ) -> Option<MapGeom<'c>> {
        let cache = self.cache;
        let Some(entry) = cache.maps.get(map.index()) else {
            self.fail(Error::InvalidMapId(map.0));
            return None;
        };
        let channels = entry.desc.channels.len();
        if !fits(channels, width) {
            self.fail(Error::ChannelMismatch {
                map: entry.desc.name.clone(),
                expected: channels,
                got: width,
            });
            return None;
        }
        Some(MapGeom {
            map: map.0,
            pyr: &entry.desc.pyramid,
            channels,
            precision: entry.desc.precision,
            levels: &entry.levels,
        })
    }

    /// The lookups `l` on map `g` with the accumulator its channel count and texel precision
    /// take; half tiles on the fast path go through [`Sampler::dispatch_f16c`] on CPUs with
    /// F16C.
    #[inline(always)]
    // The one call that needs it: into code compiled for F16C, after detecting F16C.
    #[allow(unsafe_code)]
    fn dispatch<const AGE: bool, const FAST: bool, L: Lookups>(
        &mut self,
        g: &MapGeom<'c>,
        filter: &Filter,
        l: L,
    ) {
        match g.precision {
            TexelPrecision::Float => self.dispatch_in::<Float, AGE, FAST, L>(g, filter, l),
            #[cfg(target_arch = "x86_64")]
            TexelPrecision::Half if FAST && std::arch::is_x86_feature_detected!("f16c") => {
                // SAFETY: `dispatch_f16c` is compiled for F16C and the AVX it implies; the
                // detection reports F16C only where the CPU has it and the OS enables AVX.
                unsafe { self.dispatch_f16c::<AGE, L>(g, filter, l) }
            }
            TexelPrecision::Half => self.dispatch_in::<Half, AGE, FAST, L>(g, filter, l),
        }
    }

    /// [`Sampler::dispatch_in`] on the fast path for half tiles, compiled for F16C so that
    /// [`HalfF16c`]'s widening is one instruction in the inlined probe loop.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "f16c")]
    fn dispatch_f16c<const AGE: bool, L: Lookups>(
        &mut self,
        g: &MapGeom<'c>,
        filter: &Filter,
        l: L,
    ) {
        self.dispatch_in::<HalfF16c, AGE, true, L>(g, filter, l)
    }

    /// The lookups `l` with storage `P` and the accumulator `g`'s channel count takes.
    #[inline(always)]
    fn dispatch_in<P: Storage, const AGE: bool, const FAST: bool, L: Lookups>(
        &mut self,
        g: &MapGeom<'c>,
        filter: &Filter,
        l: L,
    ) {
        match g.channels {
            1..=4 if FAST => l.run::<Lanes<1, P>, AGE, true>(self, g, filter),
            5..=8 if FAST => l.run::<Lanes<2, P>, AGE, true>(self, g, filter),
            1 => l.run::<Fixed<1, P>, AGE, false>(self, g, filter),
            2 => l.run::<Fixed<2, P>, AGE, false>(self, g, filter),
            3 => l.run::<Fixed<3, P>, AGE, false>(self, g, filter),
            4 => l.run::<Fixed<4, P>, AGE, false>(self, g, filter),
            _ => l.run::<Dynamic<P>, AGE, false>(self, g, filter),
        }
    }

    /// Run `filter` with accumulator `S`, probing FELINE and trilinear on the fast path if
    /// `FAST`; returns (probes, age).
    #[inline(always)]
    fn run<S: Sum, const AGE: bool, const FAST: bool>(
        &mut self,
        g: &MapGeom<'c>,
        filter: &Filter,
        fp: &Footprint,
        now: u32,
        out: &mut [f32],
    ) -> (u32, f32) {
        let mut acc = Accum::<S, AGE>::new(out.len(), now);
        let probes = match filter {
            Filter::Point => self.point(g, fp, &mut acc),
            Filter::Trilinear => {
                self.memo = None;
                let line = ProbeLine::trilinear(g.pyr, fp, &mut self.halves[0]);
                let levels = g.levels.probe(line.lod, 1.0);
                self.probe_line::<S, AGE, FAST>(g, &line, &levels, 0, &mut acc)
            }
            Filter::Feline(p) => {
                let (line, levels) = self.feline_plan(g, fp, p);
                self.probe_line::<S, AGE, FAST>(g, &line, &levels, 0, &mut acc)
            }
            Filter::Ewa(p) => self.ewa(g, fp, p, &mut acc),
        };
        acc.sum.write(out);
        (probes, acc.age)
    }

    /// The probes of a planned `line` at `levels`, its weights in lane `lane`, into `out`;
    /// returns (probes, age): a batched lookup planned with three others.
    #[inline(always)]
    fn run_line<S: Sum, const AGE: bool, const FAST: bool>(
        &mut self,
        g: &MapGeom<'c>,
        line: &ProbeLine,
        levels: &ProbeLevels<'c>,
        lane: usize,
        now: u32,
        out: &mut [f32],
    ) -> (u32, f32) {
        let mut acc = Accum::<S, AGE>::new(out.len(), now);
        let probes = self.probe_line::<S, AGE, FAST>(g, line, levels, lane, &mut acc);
        acc.sum.write(out);
        (probes, acc.age)
    }

    /// FELINE's plan of `fp` on map `g` and the levels its probes read: the last plan moved
    /// to `fp`'s centre when the map, the parameters and the derivatives are the last
    /// lookup's (the samples of one pixel on one triangle share the pixel's derivatives), else
    /// planned afresh.
    #[inline(always)]
    fn feline_plan(
        &mut self,
        g: &MapGeom<'c>,
        fp: &Footprint,
        p: &FelineParams,
    ) -> (ProbeLine, ProbeLevels<'c>) {
        let key = PlanMemo::key(g.map, fp, p);
        if let Some(m) = &self.memo {
            if m.key == key {
                let line = ProbeLine {
                    centre: fp.finite_uv(),
                    ..m.line
                };
                return (line, m.levels);
            }
        }
        let line = ProbeLine::feline(g.pyr, fp, p, &mut self.halves[0]);
        let levels = g.levels.probe(line.lod, p.level_blend());
        self.memo = Some(PlanMemo { key, line, levels });
        (line, levels)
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
                self.micro_ages[slot] = age_frames(self.ages_at, &t);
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

    /// Bilinear read of level `lg` at continuous texel coordinates (x, y) with weight `w`: one
    /// tile, whose apron holds the texels past its edges.
    #[inline(always)]
    fn bilinear<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        lg: &LevelGeom,
        (x, y): (f32, f32),
        w: f32,
        acc: &mut Accum<S, AGE>,
    ) {
        let r = lg.read(x, y);
        let s = lg.log2_tile;
        let (tx, ty) = (r.i >> s, r.j >> s);
        if let Some(tile) = self.tile_keyed(lg.tile_id(tx, ty), lg.key(tx, ty)) {
            let at = lg.offset(r.i, r.j, g.channels);
            acc.sum.bilerp(
                &tile.data,
                at,
                lg.row(g.channels),
                g.channels,
                r.fx,
                r.fy,
                w,
            );
            acc.add_age(tile, w);
        }
    }

    /// Tile (`tx`, `ty`) of level `lg`, trying the `hint`ed micro-cache slot first.
    #[inline(always)]
    fn tile_hinted(
        &mut self,
        lg: &LevelGeom,
        (tx, ty): (u32, u32),
        hint: &mut Hint,
    ) -> Option<&Tile> {
        let key = lg.key(tx, ty);
        // The masks keep the indices provably in bounds (slots are always below the size).
        hint.slot &= MICRO_CACHE_TILES - 1;
        hint.other &= MICRO_CACHE_TILES - 1;
        if self.micro_keys[hint.slot] == key {
            hint.hits += 1;
        } else if self.micro_keys[hint.other] == key {
            hint.hits += 1;
            std::mem::swap(&mut hint.slot, &mut hint.other);
        } else {
            hint.other = hint.slot;
            hint.slot = self.slot_keyed(lg.tile_id(tx, ty), key)?;
        }
        self.micro[hint.slot].as_deref()
    }

    /// Run the probes of `line` at `levels` (on the fast path if `FAST`) into `acc`; returns
    /// the probes. Each level's reads sum into their own accumulator with the probes'
    /// unnormalized weights; the level lerp and the normalization are applied once, at the end.
    #[inline(always)]
    fn probe_line<S: Sum, const AGE: bool, const FAST: bool>(
        &mut self,
        g: &MapGeom,
        line: &ProbeLine,
        levels: &ProbeLevels,
        lane: usize,
        acc: &mut Accum<S, AGE>,
    ) -> u32 {
        let (fine, coarse) = if FAST {
            self.probes_fast(g, levels, line, lane, acc.cleared())
        } else {
            self.probes_reference(g, levels, line, lane, acc.cleared())
        };
        acc.add_scaled(&fine, levels.wf * line.inv_sum);
        acc.add_scaled(&coarse, (1.0 - levels.wf) * line.inv_sum);
        line.probes
    }

    /// The reference probe loop: per probe, the finer level's bilinear read, then the
    /// coarser's; returns both levels' sums.
    fn probes_reference<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        levels: &ProbeLevels,
        line: &ProbeLine,
        lane: usize,
        empty: Accum<S, AGE>,
    ) -> (Accum<S, AGE>, Accum<S, AGE>) {
        let (mut fine, mut coarse) = (empty, empty);
        let (n, coarse_level) = (line.probes, levels.coarse.unwrap_or(levels.fine));
        let [mut xf, mut yf, dxf, dyf] = levels.fine.start(line.centre, line.step, n);
        let [mut xc, mut yc, dxc, dyc] = coarse_level.start(line.centre, line.step, n);
        for k in 0..n {
            if k > 0 {
                (xf, yf, xc, yc) = (xf + dxf, yf + dyf, xc + dxc, yc + dyc);
            }
            let w = line.weight(&self.halves[lane], k);
            self.bilinear(g, levels.fine, (xf, yf), w, &mut fine);
            if let Some(c) = levels.coarse {
                self.bilinear(g, c, (xc, yc), w, &mut coarse);
            }
        }
        (fine, coarse)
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
            self.memo = None;
            let line = ProbeLine::single(fp, coarsest as f32, &mut self.halves[0]);
            let levels = g.levels.probe(line.lod, 1.0);
            return self.probe_line::<S, AGE, false>(g, &line, &levels, 0, acc);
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
        let mut level_acc = acc.cleared();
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
        acc.add_scaled(&level_acc, scale);
        texels
    }
}
