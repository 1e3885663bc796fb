//! The sampler's fast path (DESIGN.md §5 steps 6–8): 1 to 8 channels as one or two 4-wide SIMD
//! vectors ([`Lanes`]), and a probe loop for FELINE and trilinear that shares the per-lookup
//! geometry (both levels computed once) and keeps one micro-cache slot per level, so that a
//! probe whose four texels lie in one tile (nearly all of them) costs a key compare and four
//! vector loads per level, with no call into the micro-cache search.
//!
//! The arithmetic is the reference's, lane for lane and in the same order (each vector lane is an
//! IEEE single, no fused multiply-add), so for 1 to 4 channels the fast path returns the same
//! bits as the scalar reference in `sampler.rs`. For 5 to 8 channels the reference sums the four
//! texels of a tap in another order, so the two agree to rounding (the property test's bound).
//! Counters are the reference's too: the same tiles are asked for in the same order, and hits
//! on a level's slot are added to `micro_hits` once per lookup.

use super::{Accum, FelinePlan, Footprint, Hint, LevelGeom, MapGeom, Sampler, Sum, Taps};
use crate::filter::FelineParams;
use wide::{f32x4, i32x4, CmpEq, CmpGt};

/// A running weighted sum of up to `4 * G` channels, in `G` vectors. The lanes past the map's
/// channels carry whatever a 4-wide load read beyond the texel (its neighbour, or the tile's
/// lane padding), and are never written out.
#[derive(Clone, Copy)]
pub(super) struct Lanes<const G: usize>([f32x4; G]);

impl<const G: usize> Lanes<G> {
    /// The 4-wide vector at `data[at..at + 4]`; the tile's lane padding keeps it in bounds.
    #[inline(always)]
    fn load(data: &[f32], at: usize) -> f32x4 {
        let v: [f32; 4] = data[at..at + 4].try_into().unwrap_or([0.0; 4]);
        f32x4::from(v)
    }
}

impl<const G: usize> Sum for Lanes<G> {
    #[inline(always)]
    fn zero(_: usize) -> Self {
        Lanes([f32x4::ZERO; G])
    }
    #[inline(always)]
    fn cleared(&self) -> Self {
        Lanes([f32x4::ZERO; G])
    }
    #[inline(always)]
    fn add_at(&mut self, data: &[f32], at: usize, w: f32) {
        let w = f32x4::splat(w);
        for (g, s) in self.0.iter_mut().enumerate() {
            *s += w * Self::load(data, at + 4 * g);
        }
    }
    #[inline(always)]
    fn add4(&mut self, data: &[f32], at: [usize; 4], w: [f32; 4]) {
        let [w0, w1, w2, w3] = w.map(f32x4::splat);
        for (g, s) in self.0.iter_mut().enumerate() {
            let ld = |k: usize| Self::load(data, at[k] + 4 * g);
            *s += w0 * ld(0) + w1 * ld(1) + w2 * ld(2) + w3 * ld(3);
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
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.0[k / 4].as_array_ref()[k % 4];
        }
    }
}

impl Sampler<'_> {
    /// A trilinear lookup on the fast path.
    #[inline(always)]
    pub(super) fn trilinear_fast<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        fp: &Footprint,
        acc: &mut Accum<S, AGE>,
    ) -> u32 {
        let lod = Self::trilinear_lod(g, fp);
        self.probes_fast(g, lod, 1, |_| (fp.finite_uv(), 1.0), acc);
        1
    }

    /// A FELINE lookup on the fast path.
    #[inline(always)]
    pub(super) fn feline_fast<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        fp: &Footprint,
        params: &FelineParams,
        acc: &mut Accum<S, AGE>,
    ) -> u32 {
        let plan = FelinePlan::new(&g.pyr, fp, params);
        let probe = |k: u32| (plan.position(k), plan.weights[k as usize]);
        self.probes_fast(g, plan.lod, plan.probes, probe, acc);
        plan.probes
    }

    /// `n` trilinear probes at `lod`; probe `k` at `probe(k).0` with weight `probe(k).1`.
    #[inline(always)]
    fn probes_fast<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        lod: f32,
        n: u32,
        probe: impl Fn(u32) -> ((f32, f32), f32),
        acc: &mut Accum<S, AGE>,
    ) {
        let (fine, coarser, wf) = Self::probe_levels(g, lod);
        let pair = LevelPair::new(&fine, coarser.as_ref().unwrap_or(&fine));
        let mut hints = [Hint::new(self.last), Hint::new(self.last)];
        for k in 0..n {
            let ((u, v), w) = probe(k);
            let (w_fine, w_coarse) = (w * wf, w * (1.0 - wf));
            let (taps, one_tile) = pair.taps(u, v, [w_fine, w_coarse]);
            let [hf, hc] = &mut hints;
            self.bilinear_fast(g, &fine, &taps[0], one_tile[0], hf, w_fine, acc);
            if let Some(c) = &coarser {
                self.bilinear_fast(g, c, &taps[1], one_tile[1], hc, w_coarse, acc);
            }
        }
        self.stats[g.map as usize].micro_hits += hints[0].hits + hints[1].hits;
    }

    /// [`Sampler::bilinear`] of `taps` (all in one tile if `one_tile`, weights summing to `w`),
    /// trying the level's `hint`ed micro-cache slot first.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn bilinear_fast<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        lg: &LevelGeom,
        taps: &Taps,
        one_tile: bool,
        hint: &mut Hint,
        w: f32,
        acc: &mut Accum<S, AGE>,
    ) {
        if !one_tile {
            *acc = self.bilinear_edge_by_value(g, lg, taps, hint, *acc);
            return;
        }
        let tile_xy = (taps.i.0 >> lg.log2_tile, taps.j.0 >> lg.log2_tile);
        if let Some(tile) = self.tile_hinted(g, lg, tile_xy, hint) {
            acc.sum.add4(&tile.data, lg.offsets(taps, tile), taps.w);
            acc.add_age(tile, w);
        }
    }
}

impl Sampler<'_> {
    /// [`Sampler::bilinear_edge`] taking and returning the sum, so that the hot path's sum
    /// never has its address taken and stays in registers.
    #[inline(never)]
    fn bilinear_edge_by_value<S: Sum, const AGE: bool>(
        &mut self,
        g: &MapGeom,
        lg: &LevelGeom,
        taps: &Taps,
        hint: &mut Hint,
        mut acc: Accum<S, AGE>,
    ) -> Accum<S, AGE> {
        self.bilinear_edge(g, lg, taps, hint, &mut acc);
        acc
    }
}

/// The two levels of a trilinear probe as one vector of lanes (x, y) of the finer level, then
/// (x, y) of the coarser, so one pass of vector instructions computes [`LevelGeom::taps`] of both.
struct LevelPair {
    /// Texels across and down.
    scale: f32x4,
    /// Texels across and down, minus one.
    max: i32x4,
    /// All ones in the lanes whose axis wraps periodically.
    periodic: i32x4,
    log2_tile: u32,
}

impl LevelPair {
    #[inline(always)]
    fn new(fine: &LevelGeom, coarse: &LevelGeom) -> Self {
        let mask = |p: bool| if p { -1 } else { 0 };
        LevelPair {
            scale: f32x4::from([fine.wf, fine.hf, coarse.wf, coarse.hf]),
            max: i32x4::from([fine.wmax, fine.hmax, coarse.wmax, coarse.hmax]),
            periodic: i32x4::from([
                mask(fine.periodic_u),
                mask(fine.periodic_v),
                mask(coarse.periodic_u),
                mask(coarse.periodic_v),
            ]),
            log2_tile: fine.log2_tile,
        }
    }

    /// The taps of both levels at (u, v) with weights `w` (finer, coarser), and whether each
    /// level's taps lie in one tile. The same operations as [`LevelGeom::taps`] and
    /// [`LevelGeom::one_tile`], four lanes at a time.
    #[inline(always)]
    fn taps(&self, u: f32, v: f32, w: [f32; 2]) -> ([Taps; 2], [bool; 2]) {
        // Continuous texel coordinates, clamped where i32 arithmetic is exact (the positions
        // FELINE plans are never NaN, so max/min clamp exactly as f32::clamp).
        let x = (f32x4::from([u, v, u, v]) * self.scale - f32x4::splat(0.5))
            .fast_max(f32x4::splat(-1.0e7))
            .fast_min(f32x4::splat(1.0e7));
        // floor: truncate, then step down where truncation rounded up (negative x).
        let t = x.fast_trunc_int().round_float();
        let floor = t - (t.cmp_gt(x) & f32x4::ONE);
        let (i0, frac) = (floor.fast_trunc_int(), (x - floor).to_array());
        let wrap = |i: i32x4| {
            let clamped = i.max(i32x4::ZERO).min(self.max);
            self.periodic.blend(i & self.max, clamped)
        };
        let (a, b) = (wrap(i0), wrap(i0 + i32x4::ONE));
        let one_tile = (a >> self.log2_tile)
            .cmp_eq(b >> self.log2_tile)
            .move_mask();
        let (a, b) = (
            a.to_array().map(|i| i as u32),
            b.to_array().map(|i| i as u32),
        );
        let level = |l: usize| Taps {
            i: (a[2 * l], b[2 * l]),
            j: (a[2 * l + 1], b[2 * l + 1]),
            w: Taps::weights(w[l], frac[2 * l], frac[2 * l + 1]),
        };
        let both = |l: usize| one_tile & (0b11 << (2 * l)) == 0b11 << (2 * l);
        ([level(0), level(1)], [both(0), both(1)])
    }
}
