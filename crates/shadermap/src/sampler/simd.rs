//! The sampler's fast path (DESIGN.md §5 steps 6–8): 1 to 8 channels as one or two 4-wide SIMD
//! vectors ([`Lanes`]), and a probe loop for FELINE and trilinear that computes both levels'
//! texel positions in one pass of vector instructions ([`crate::level::LevelPair`], geometry
//! precomputed per map), keeps one micro-cache slot per level, and sums each level into its own
//! accumulator held in registers. Every read (its 2×2 texels in one tile, thanks to the tile's
//! apron) costs a key compare, two row slices and a vector bilinear lerp per level.
//!
//! The arithmetic is the reference's, lane for lane and in the same order (each vector lane is an
//! IEEE single, no fused multiply-add), so for 1 to 8 channels the fast path returns the same
//! bits as the scalar reference in `sampler.rs` (`tests/fast_path.rs`). Counters are the
//! reference's too: the same tiles are asked for in the same order, and hits on a level's slot
//! are added to `micro_hits` once per lookup.

use super::{Accum, Hint, LevelGeom, MapGeom, ProbeLevels, ProbeLine, Sampler, Sum};
use crate::level::PairReads;
use crate::texels::{Storage, Texels};
use std::marker::PhantomData;
use wide::f32x4;

/// A running weighted sum of up to `4 * G` channels, in `G` vectors, read through storage `P`.
/// The lanes past the map's channels carry whatever a 4-wide load read beyond the texel (its
/// neighbour, or the tile's lane padding), and are never written out.
#[derive(Clone, Copy)]
pub(super) struct Lanes<const G: usize, P>([f32x4; G], PhantomData<P>);

impl<const G: usize, P: Storage> Sum for Lanes<G, P> {
    #[inline(always)]
    fn zero(_: usize) -> Self {
        Lanes([f32x4::ZERO; G], PhantomData)
    }
    #[inline(always)]
    fn cleared(&self) -> Self {
        Self::zero(4 * G)
    }
    #[inline(always)]
    fn add_at(&mut self, t: &Texels, at: usize, w: f32) {
        let Some(v) = P::values(t) else { return };
        let w = f32x4::splat(w);
        for (g, s) in self.0.iter_mut().enumerate() {
            *s += w * P::load4(v, at + 4 * g);
        }
    }
    #[inline(always)]
    fn bilerp(&mut self, t: &Texels, at: usize, row: usize, ch: usize, fx: f32, fy: f32, w: f32) {
        let Some(v) = P::values(t) else { return };
        // One bounds check for both rows; the rows and the loads inside are within it.
        let both = &v[at..at + row + ch + 4 * G];
        let (r0, r1) = (&both[..ch + 4 * G], &both[row..]);
        let (fx, fy, w) = (f32x4::splat(fx), f32x4::splat(fy), f32x4::splat(w));
        for (g, s) in self.0.iter_mut().enumerate() {
            let (a, b) = (P::load4(r0, 4 * g), P::load4(r0, ch + 4 * g));
            let (c, d) = (P::load4(r1, 4 * g), P::load4(r1, ch + 4 * g));
            let top = a + fx * (b - a);
            let bottom = c + fx * (d - c);
            *s += w * (top + fy * (bottom - top));
        }
    }
    #[inline(always)]
    fn add_scaled(&mut self, other: &Self, scale: f32) {
        let scale = f32x4::splat(scale);
        for (s, &o) in self.0.iter_mut().zip(&other.0) {
            *s += scale * o;
        }
    }
    #[inline(always)]
    fn write(&self, out: &mut [f32]) {
        for (o, v) in out.chunks_mut(4).zip(&self.0) {
            match <&mut [f32; 4]>::try_from(&mut *o) {
                // A whole vector: one store, not a copy of a length known only at run time.
                Ok(whole) => *whole = v.to_array(),
                Err(_) => o.copy_from_slice(&v.as_array_ref()[..o.len()]),
            }
        }
    }
}

impl Sampler<'_> {
    /// The probes of `line` (its weights in the sampler's lane `lane`) at `levels`: per probe,
    /// both levels' positions in one vector pass, then each level's read (hinted tile and
    /// lerp); returns both levels' sums.
    #[inline(always)]
    pub(super) fn probes_fast<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        levels: &ProbeLevels,
        line: &ProbeLine,
        lane: usize,
        empty: Accum<S, AGE>,
    ) -> (Accum<S, AGE>, Accum<S, AGE>) {
        let (mut fine, mut coarse) = (empty, empty);
        // The finer level starts at the last tile read, the coarser at the slot the coarser
        // level of the previous lookup ended on (neighbouring lookups share levels and tiles).
        let mut hints = [
            Hint::new(self.last),
            Hint {
                slot: self.coarse_slot,
                other: self.last,
                hits: 0,
            },
        ];
        let (mut x, dx) = levels.pair.start(line.centre, line.step, line.probes);
        for k in 0..line.probes {
            if k > 0 {
                x += dx;
            }
            let w = line.weight(&self.halves[lane], k);
            let reads = levels.pair.reads(x);
            let [hf, hc] = &mut hints;
            fine = self.read_fast(g, levels.fine, &reads, 0, w, hf, fine);
            if let Some(c) = levels.coarse {
                coarse = self.read_fast(g, c, &reads, 1, w, hc, coarse);
            }
        }
        self.stats[g.map as usize].micro_hits += hints[0].hits + hints[1].hits;
        self.coarse_slot = hints[1].slot;
        (fine, coarse)
    }

    /// Level `lg`'s read (`l`: 0 finer, 1 coarser) of the probe with `reads` and weight `w`,
    /// trying the level's `hint`ed micro-cache slot first. Takes and returns the sum by value,
    /// so that it stays in registers.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn read_fast<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        lg: &LevelGeom,
        reads: &PairReads,
        l: usize,
        w: f32,
        hint: &mut Hint,
        mut acc: Accum<S, AGE>,
    ) -> Accum<S, AGE> {
        let (i, j) = (reads.first[2 * l], reads.first[2 * l + 1]);
        let (fx, fy) = (reads.frac[2 * l], reads.frac[2 * l + 1]);
        let s = lg.log2_tile;
        if let Some(tile) = self.tile_hinted(lg, (i >> s, j >> s), hint) {
            let ch = g.channels;
            acc.sum
                .bilerp(&tile.data, lg.offset(i, j, ch), lg.row(ch), ch, fx, fy, w);
            // The slot's age is its tile's (`Sampler::micro_ages`), without reading the tile.
            acc.add_age_frames(self.micro_ages[hint.slot], w);
        }
        acc
    }
}
