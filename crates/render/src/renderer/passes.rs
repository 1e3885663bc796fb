//! Shading one screen tile: rasterize it, then two passes over its covered samples — pass 1
//! reads the static channels (shadermap lookups, or the static phase itself for objects shaded
//! directly: all of them in direct mode),
//! pass 2 runs the dynamic phases — so each is timed without a clock read per sample.
//! Lookups run once per pixel and stretch of surface at the default [`LookupRate::Pixel`]
//! ([`pixel_lookups`]): the pixel's samples there copy the lookup's channels.
//!
//! Both passes call shaders once per run of consecutive samples on one object
//! ([`object_runs`]): a shader with per-batch setup (an interpreter run, a texture sampler) pays
//! it once per run, and each run is timed once for the per-object report. A run's static
//! channels are one row of its object's channel count per sample ([`Run::statics`]), written
//! by pass 1 before pass 2 reads them, so the buffer is never cleared. Pass 2 samples every
//! light over the run into one flat buffer first. Each batch's results are scanned once for
//! non-finite values (counted per object, never per sample inside a shader call).

use super::{LookupRate, Renderer};
use crate::camera::CameraFrame;
use crate::error::RenderError;
use crate::film::FilmBlock;
use crate::light::sample_lights;
use crate::raster::{FrameRaster, SurfaceHit, TileSamples};
use crate::scene::Object;
use crate::shading::{nonfinite_rows, DynamicInputs, StaticInputs};
use glam::{Vec2, Vec3};
use shadermap::{Footprint, MapId, Sampler};
use sl::stdlib::LightSample;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Per-thread working memory for shading screen tiles.
#[derive(Default)]
pub(super) struct TileWork {
    samples: TileSamples,
    statics: Vec<f32>,
    inputs: Vec<StaticInputs>,
    /// The positions of a dynamic batch's samples.
    points: Vec<Vec3>,
    /// Every light's sample at each of `points` (point-major).
    lights: Vec<LightSample>,
    /// A dynamic batch's colours.
    colors: Vec<Vec3>,
    /// The covered samples: (slot in `samples`, hit).
    hits: Vec<(u32, SurfaceHit)>,
    /// Their runs of one object (both passes' batches).
    runs: Vec<Run>,
    /// A lookup run's footprints (one per pixel and stretch of surface), the data age each lookup
    /// read, and the channels it reconstructed (a row per lookup).
    footprints: Vec<Footprint>,
    lookup_ages: Vec<f32>,
    lookup_statics: Vec<f32>,
    /// The lookup of each of the run's samples (an index into `footprints`).
    lookup_of: Vec<u32>,
    /// Per lookup: the samples it serves.
    centroids: Vec<Centroid>,
}

/// A run of consecutive covered samples on one object: a batch of both passes.
#[derive(Debug, Clone, PartialEq)]
struct Run {
    object: usize,
    /// Its samples in `TileWork::hits`.
    hits: Range<usize>,
    /// Its static channels in `TileWork::statics`: a row of the object's channel count per
    /// sample.
    statics: Range<usize>,
}

/// Nanoseconds and evaluations of one object within one screen tile.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct ObjectTileTally {
    pub dynamic_evals: u64,
    /// Static-phase evaluations at samples (objects shaded directly).
    pub direct_static_evals: u64,
    pub static_ns: u64,
    pub lookup_ns: u64,
    pub dynamic_ns: u64,
    /// Static-phase evaluations at samples with a non-finite channel.
    pub static_nonfinite: u64,
    /// Dynamic-phase evaluations with a non-finite colour.
    pub dynamic_nonfinite: u64,
    /// Sum over lookups of the data age read, in frames (paper Fig. 3, per object).
    pub age_sum: f64,
}

impl ObjectTileTally {
    /// Add another tally.
    pub fn merge(&mut self, o: &ObjectTileTally) {
        self.dynamic_evals += o.dynamic_evals;
        self.direct_static_evals += o.direct_static_evals;
        self.static_ns += o.static_ns;
        self.lookup_ns += o.lookup_ns;
        self.dynamic_ns += o.dynamic_ns;
        self.static_nonfinite += o.static_nonfinite;
        self.dynamic_nonfinite += o.dynamic_nonfinite;
        self.age_sum += o.age_sum;
    }
}

/// (pixel index, data age, samples): a lookup's data age, read for that many of the pixel's
/// samples.
pub(super) type PixelAge = (u32, f32, u32);

/// What shading one screen tile produced.
#[derive(Default)]
pub(super) struct TileShading {
    /// The tile's slots on their way to the film: shaded, or background.
    pub block: FilmBlock,
    /// Per shadermap lookup, its pixel's age: the pixel's is the mean over its samples.
    pub ages: Vec<PixelAge>,
    pub per_object: Vec<ObjectTileTally>,
    pub raster_ns: u64,
    /// The failure that stopped the tile (the frame is then an error).
    pub error: Option<RenderError>,
}

/// One frame's shared, read-only state for the parallel tile loop.
pub(super) struct ShadeFrame<'a> {
    pub renderer: &'a Renderer,
    pub raster: &'a FrameRaster,
    pub camera: &'a CameraFrame,
    /// Set when a tile failed: the frame is an error, so later tiles are skipped.
    pub failed: AtomicBool,
}

impl ShadeFrame<'_> {
    /// Rasterize and shade screen tile `index`.
    pub fn tile(
        &self,
        index: usize,
        sampler: &mut Sampler<'_>,
        work: &mut TileWork,
    ) -> TileShading {
        let objects = &self.renderer.scene.objects;
        let mut out = TileShading {
            per_object: vec![ObjectTileTally::default(); objects.len()],
            ..TileShading::default()
        };
        if self.failed.load(Ordering::Relaxed) {
            return out;
        }
        let t0 = Instant::now();
        self.raster.rasterize_tile(index, &mut work.samples);
        work.hits.clear();
        for (slot, s) in work.samples.samples.iter().enumerate() {
            if let Some(h) = &s.hit {
                work.hits.push((slot as u32, *h));
            }
        }
        out.raster_ns = t0.elapsed().as_nanos() as u64;
        if let Some(rect) = work.samples.rect {
            out.block = self.renderer.film.block(rect);
        }
        // Every covered sample makes at most one lookup.
        out.ages.reserve_exact(work.hits.len());

        // The runs of one object, found once for both passes, and where their channels go.
        let mut runs = std::mem::take(&mut work.runs);
        runs.clear();
        let mut end = 0;
        runs.extend(object_runs(&work.hits).map(|(object, hits)| {
            let channels = objects[object]
                .binding
                .shader
                .dynamic_phase
                .static_channels();
            let start = end;
            end += hits.len() * channels;
            Run {
                object,
                hits,
                statics: start..end,
            }
        }));
        // Every float of the runs' rows is written in pass 1 before pass 2 reads it.
        if work.statics.len() < end {
            work.statics.resize(end, 0.0);
        }
        let pass1 = self.static_channels(&runs, sampler, work, &mut out);
        let pass2 = pass1.and_then(|()| self.dynamic_phases(&runs, work, &mut out));
        work.runs = runs;
        if let Err(e) = pass2 {
            out.error = Some(e);
            self.failed.store(true, Ordering::Relaxed);
        }
        out
    }

    /// Pass 1: every covered sample's static channels, run by run: reconstructed from the
    /// object's shadermap, or the static phase itself for objects shaded directly.
    fn static_channels(
        &self,
        runs: &[Run],
        sampler: &mut Sampler<'_>,
        work: &mut TileWork,
        out: &mut TileShading,
    ) -> Result<(), RenderError> {
        runs.iter().try_for_each(|run| {
            if self.renderer.decisions[run.object].direct {
                self.direct_run(run, work, out)
            } else {
                self.lookup_run(run, sampler, work, out)
            }
        })
    }

    /// The static channels of a run reconstructed from its object's shadermap (tiles produced
    /// on demand; production time is the producer's, not ours).
    fn lookup_run(
        &self,
        run: &Run,
        sampler: &mut Sampler<'_>,
        work: &mut TileWork,
        out: &mut TileShading,
    ) -> Result<(), RenderError> {
        let (o, r) = (run.object, self.renderer);
        let width = r.settings.width;
        let map = r.maps[o];
        let filter = r.decisions[o].filter(&r.settings.filter);
        let start = Instant::now();
        let produced_before = produce_ns(sampler, map);
        let hits = &work.hits[run.hits.clone()];
        let per_pixel = r.settings.lookup_rate == LookupRate::Pixel;
        let spp = if per_pixel { work.samples.spp } else { 1 };
        pixel_lookups(hits, spp, &mut work.centroids, &mut work.lookup_of);
        work.footprints.clear();
        work.footprints.extend(work.centroids.iter().map(|c| {
            // The first sample's derivatives: its triangle's samples in the pixel share them to
            // the bit; a neighbouring triangle's differ by the surface's bend over the pixel.
            let h = &hits[c.first].1;
            let uv = c.uv_sum / c.samples as f32;
            Footprint::new(uv.x, uv.y, h.duv_dx.x, h.duv_dx.y, h.duv_dy.x, h.duv_dy.y)
        }));
        let lookups = work.footprints.len();
        let statics = &mut work.statics[run.statics.clone()];
        let stride = statics.len().checked_div(hits.len()).unwrap_or(0);
        // The batch writes every float of its lookups' rows and ages (zeros past a failure),
        // so the buffers only grow, never cleared.
        if work.lookup_ages.len() < lookups {
            work.lookup_ages.resize(lookups, 0.0);
        }
        if work.lookup_statics.len() < lookups * stride {
            work.lookup_statics.resize(lookups * stride, 0.0);
        }
        let (ages, rows) = (
            &mut work.lookup_ages[..lookups],
            &mut work.lookup_statics[..lookups * stride],
        );
        sampler.lookup_batch_with_age(map, &filter, &work.footprints, rows, stride, ages);
        // A failed tile fails the frame.
        if let Some(e) = sampler.take_error() {
            return Err(e.into());
        }
        // Each sample's row and data age are its lookup's.
        spread_rows(statics, &work.lookup_statics, &work.lookup_of, stride);
        for (c, &age) in work.centroids.iter().zip(&work.lookup_ages[..lookups]) {
            let s = &work.samples.samples[hits[c.first].0 as usize];
            out.ages.push((s.y * width + s.x, age, c.samples));
        }
        let finite = work.lookup_ages[..lookups].iter().filter(|a| a.is_finite());
        out.per_object[o].age_sum += finite.map(|&a| f64::from(a)).sum::<f64>();
        let produced = produce_ns(sampler, map) - produced_before;
        out.per_object[o].lookup_ns += (start.elapsed().as_nanos() as u64).saturating_sub(produced);
        Ok(())
    }

    /// The static channels of a run from the static phase itself at every sample (one batch).
    fn direct_run(
        &self,
        run: &Run,
        work: &mut TileWork,
        out: &mut TileShading,
    ) -> Result<(), RenderError> {
        let start = Instant::now();
        let obj = &self.renderer.scene.objects[run.object];
        let st = &obj.binding.shader.static_phase;
        let n = st.channels().len();
        work.inputs.clear();
        work.inputs.extend(
            work.hits[run.hits.clone()]
                .iter()
                .map(|(_, h)| direct_static_inputs(obj, h)),
        );
        // The run's rows have the static phase's channel count (checked at registration);
        // cleared, so a phase that leaves a channel unwritten leaves it zero.
        let statics = &mut work.statics[run.statics.clone()];
        statics.fill(0.0);
        st.try_eval_batch(&work.inputs, statics)
            .map_err(|source| RenderError::Shading {
                object: obj.name.clone(),
                shader: st.name().into(),
                source,
            })?;
        let evals = run.hits.len() as u64;
        let tally = &mut out.per_object[run.object];
        tally.static_nonfinite += nonfinite_rows(statics, n);
        tally.direct_static_evals += evals;
        tally.static_ns += start.elapsed().as_nanos() as u64;
        Ok(())
    }

    /// Pass 2: the dynamic phase, one batch per run, with every light sampled over the batch.
    fn dynamic_phases(
        &self,
        runs: &[Run],
        work: &mut TileWork,
        out: &mut TileShading,
    ) -> Result<(), RenderError> {
        let objects = &self.renderer.scene.objects;
        let eye = self.camera.eye();
        let lights = &self.renderer.scene.lights;
        let nl = lights.len();
        for run in runs {
            let (o, start) = (run.object, Instant::now());
            let hits = &work.hits[run.hits.clone()];
            work.points.clear();
            work.points.extend(hits.iter().map(|(_, h)| h.p));
            sample_lights(lights, &work.points, &mut work.lights)?;
            let xs: Vec<DynamicInputs> = hits
                .iter()
                .enumerate()
                .map(|(k, (_, h))| DynamicInputs {
                    p: h.p,
                    n: h.n,
                    ng: h.ng,
                    i: h.p - eye,
                    uv: h.uv,
                    lights: &work.lights[k * nl..(k + 1) * nl],
                    seed: self.raster.config().seed,
                })
                .collect();
            work.colors.clear();
            work.colors.resize(hits.len(), Vec3::ZERO);
            let dy = &objects[o].binding.shader.dynamic_phase;
            let statics = &work.statics[run.statics.clone()];
            dy.try_shade_batch(&xs, statics, &mut work.colors)
                .map_err(|source| RenderError::Shading {
                    object: objects[o].name.clone(),
                    shader: dy.name().into(),
                    source,
                })?;
            for ((slot, _), &color) in hits.iter().zip(&work.colors) {
                let s = &work.samples.samples[*slot as usize];
                out.block.set_sample(s.x, s.y, s.index, s.film, color);
            }
            let tally = &mut out.per_object[o];
            tally.dynamic_nonfinite += work.colors.iter().filter(|c| !c.is_finite()).count() as u64;
            tally.dynamic_evals += hits.len() as u64;
            tally.dynamic_ns += start.elapsed().as_nanos() as u64;
        }
        Ok(())
    }
}

/// The runs of consecutive hits on one object, as (object index, range of hits): the batches of
/// both passes.
fn object_runs(hits: &[(u32, SurfaceHit)]) -> impl Iterator<Item = (usize, Range<usize>)> + '_ {
    let mut start = 0;
    std::iter::from_fn(move || {
        let o = hits.get(start)?.1.object;
        let end = start
            + hits[start..]
                .iter()
                .take_while(|(_, h)| h.object == o)
                .count();
        let run = start..end;
        start = end;
        Some((o as usize, run))
    })
}

/// The samples of a run that one lookup serves: a pixel's on one stretch of its object's
/// surface.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Centroid {
    /// The first of them, in the run's hits: its derivatives are the lookup's.
    first: usize,
    /// The sum of their (u, v).
    uv_sum: Vec2,
    samples: u32,
}

/// Whether `h`, a sample of the same pixel as `first`, shares `first`'s lookup: on the same
/// triangle, or on a neighbouring one of the same surface — its (u, v) within `first`'s
/// footprint reach `(|∂u/∂x| + |∂u/∂y|, |∂v/∂x| + |∂v/∂y|)`, how far (u, v) moves within one
/// pixel, which (u, v) jumping across a seam (a sphere's u from 1 back to 0) never is.
fn shares_lookup(first: &SurfaceHit, h: &SurfaceHit) -> bool {
    let d = (h.uv - first.uv).abs();
    let reach = first.duv_dx.abs() + first.duv_dy.abs();
    h.triangle == first.triangle || (d.x <= reach.x && d.y <= reach.y)
}

/// One lookup per pixel and stretch of surface ([`LookupRate::Pixel`]): `centroids` gets each
/// lookup's samples, in order of first sample, and `lookup_of` each hit's lookup. Hits are in
/// slot order, so a pixel's samples are consecutive, `spp` slots per pixel; `spp` 1 gives one
/// lookup per sample.
fn pixel_lookups(
    hits: &[(u32, SurfaceHit)],
    spp: u32,
    centroids: &mut Vec<Centroid>,
    lookup_of: &mut Vec<u32>,
) {
    centroids.clear();
    lookup_of.clear();
    // The slots past the current pixel's, so that a pixel costs one division, not a sample.
    let (mut pixel_end, mut pixel_first) = (0, 0);
    for (i, (slot, h)) in hits.iter().enumerate() {
        if *slot >= pixel_end {
            pixel_end = (slot / spp + 1) * spp;
            pixel_first = centroids.len();
        }
        let same = centroids[pixel_first..]
            .iter()
            .position(|c| shares_lookup(&hits[c.first].1, h));
        let k = match same {
            Some(j) => {
                let c = &mut centroids[pixel_first + j];
                c.uv_sum += h.uv;
                c.samples += 1;
                pixel_first + j
            }
            None => {
                centroids.push(Centroid {
                    first: i,
                    uv_sum: h.uv,
                    samples: 1,
                });
                centroids.len() - 1
            }
        };
        lookup_of.push(k as u32);
    }
}

/// Row `of[i]` of `from` into row `i` of `to`, for each row of `to` (rows of `stride` floats):
/// a lookup's channels to each sample it serves. The shaders' widths (1 to 5 channels) are
/// copied at a width the compiler knows, a register move or two, not a call to `memcpy` per
/// sample.
fn spread_rows(to: &mut [f32], from: &[f32], of: &[u32], stride: usize) {
    #[inline(always)]
    fn rows(to: &mut [f32], from: &[f32], of: &[u32], n: usize) {
        for (row, &k) in to.chunks_exact_mut(n).zip(of) {
            row.copy_from_slice(&from[k as usize * n..][..n]);
        }
    }
    match stride {
        0 => {}
        1 => rows(to, from, of, 1),
        2 => rows(to, from, of, 2),
        3 => rows(to, from, of, 3),
        4 => rows(to, from, of, 4),
        5 => rows(to, from, of, 5),
        n => rows(to, from, of, n),
    }
}

/// Producer time this sampler has seen on `map`.
fn produce_ns(sampler: &Sampler<'_>, map: MapId) -> u64 {
    sampler.stats(map).map_or(0, |s| s.produce_ns)
}

/// The static phase's inputs at a rasterized sample (direct mode): the exact surface at the
/// sample's (u, v), band-limited to its footprint `du = |∂u/∂x| + |∂u/∂y|`, `dv` likewise.
fn direct_static_inputs(obj: &Object, h: &SurfaceHit) -> StaticInputs {
    let (dudx, dvdx, dudy, dvdy) = (h.duv_dx.x, h.duv_dx.y, h.duv_dy.x, h.duv_dy.y);
    StaticInputs::on_surface(
        &*obj.surface,
        &obj.binding.shader_from_object,
        (h.uv.x, h.uv.y),
        (dudx.abs() + dudy.abs(), dvdx.abs() + dvdy.abs()),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::MAX_STATIC_CHANNELS;

    fn hit(object: u32) -> (u32, SurfaceHit) {
        let hit = SurfaceHit {
            object,
            triangle: 0,
            uv: Vec2::ZERO,
            duv_dx: Vec2::ZERO,
            duv_dy: Vec2::ZERO,
            p: Vec3::ZERO,
            dpdx: Vec3::ZERO,
            dpdy: Vec3::ZERO,
            n: Vec3::Z,
            ng: Vec3::Z,
            i: -Vec3::Z,
            depth: 1.0,
            back_facing: false,
        };
        (0, hit)
    }

    /// A hit in slot `slot` on `triangle` at (u, v) = (`u`, 0).
    fn on(slot: u32, triangle: u32, u: f32) -> (u32, SurfaceHit) {
        let (_, mut h) = hit(0);
        h.triangle = triangle;
        h.uv = Vec2::new(u, 0.0);
        (slot, h)
    }

    #[test]
    fn one_lookup_per_pixel_and_triangle_at_its_samples_centroid() {
        // No footprint (zero derivatives): only a triangle's own samples share a lookup.
        // Pixel 0 (slots 0–3): triangles 7, 7, 9, 7; pixel 1: slot 5 missing, 6 and 7 on 7.
        let hits = [
            on(0, 7, 0.0),
            on(1, 7, 1.0),
            on(2, 9, 5.0),
            on(3, 7, 2.0),
            on(6, 7, 4.0),
            on(7, 7, 6.0),
        ];
        let (mut centroids, mut lookup_of) = (Vec::new(), Vec::new());
        pixel_lookups(&hits, 4, &mut centroids, &mut lookup_of);
        assert_eq!(lookup_of, [0, 0, 1, 0, 2, 2]);
        let seen: Vec<_> = centroids
            .iter()
            .map(|c| {
                (
                    hits[c.first].1.triangle,
                    c.first,
                    c.uv_sum.x / c.samples as f32,
                    c.samples,
                )
            })
            .collect();
        assert_eq!(seen, [(7, 0, 1.0, 3), (9, 2, 5.0, 1), (7, 4, 5.0, 2)]);
        // One slot per "pixel": a lookup per sample, each at its own (u, v).
        pixel_lookups(&hits, 1, &mut centroids, &mut lookup_of);
        assert_eq!(lookup_of, [0, 1, 2, 3, 4, 5]);
        assert!(centroids
            .iter()
            .zip(&hits)
            .all(|(c, (_, h))| c.samples == 1 && c.uv_sum == h.uv));
    }

    #[test]
    fn neighbouring_triangles_share_a_lookup_but_not_across_a_seam() {
        // A footprint reaching 0.01 + 0.01 in u: triangle 8 at Δu 0.015 shares triangle 7's
        // lookup; triangle 9 across a seam (u 0.995 against 0.005) does not, nor does a
        // sample Δu 0.03 away, whatever its triangle.
        let with_reach = |(slot, mut h): (u32, SurfaceHit)| {
            h.duv_dx = Vec2::new(0.01, 0.01);
            h.duv_dy = Vec2::new(-0.01, 0.01);
            (slot, h)
        };
        let hits = [
            on(0, 7, 0.005),
            on(1, 8, 0.02),
            on(2, 9, 0.995),
            on(3, 10, 0.035),
        ]
        .map(with_reach);
        let (mut centroids, mut lookup_of) = (Vec::new(), Vec::new());
        pixel_lookups(&hits, 4, &mut centroids, &mut lookup_of);
        assert_eq!(lookup_of, [0, 0, 1, 2]);
        assert_eq!(centroids[0].samples, 2);
        assert!((centroids[0].uv_sum.x / 2.0 - 0.0125).abs() < 1e-7);
    }

    #[test]
    fn object_runs_are_maximal_runs_of_one_object() {
        let hits: Vec<_> = [2, 2, 0, 0, 0, 2, 1].into_iter().map(hit).collect();
        let runs: Vec<_> = object_runs(&hits).collect();
        assert_eq!(runs, [(2, 0..2), (0, 2..5), (2, 5..6), (1, 6..7)]);
        assert_eq!(object_runs(&[]).count(), 0);
    }

    #[test]
    fn each_sample_gets_its_lookups_row_at_every_width() {
        let of = [2, 0, 0, 1, 2, 2];
        for stride in 0..=MAX_STATIC_CHANNELS {
            let from: Vec<f32> = (0..3 * stride).map(|i| i as f32 + 0.5).collect();
            let mut to = vec![f32::NAN; of.len() * stride];
            spread_rows(&mut to, &from, &of, stride);
            let expected: Vec<f32> = of
                .iter()
                .flat_map(|&k| &from[k as usize * stride..][..stride])
                .copied()
                .collect();
            assert_eq!(to, expected, "stride {stride}");
        }
    }
}
