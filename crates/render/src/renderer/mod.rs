//! The frame loop: rasterize, shade in batches per screen tile (in parallel), film, statistics.
//!
//! Two modes on the same factored shader (paper §3.4, Fig. 1):
//! - [`Mode::Direct`] — the unfactored, traditional shader: the static phase and then the dynamic
//!   phase at every sample; the static phase band-limits itself to the sample's footprint in
//!   (u, v): `du = |∂u/∂x| + |∂u/∂y|`, `dv = |∂v/∂x| + |∂v/∂y|`. Its P, N, dPdu, dPdv come from
//!   the exact surface at the sample's (u, v), as in shadermap mode: the tessellation only decides
//!   visibility, so both modes shade the same surface (a solid texture on interpolated triangle
//!   positions would differ from the true surface by the chord error, visibly on the teapot at
//!   1280×720). That surface evaluation is counted in direct mode's static time;
//! - [`Mode::Shadermap`] — the dynamic phase reads the static channels through a filtered lookup
//!   into the object's shadermap; missing tiles are produced on demand by the static phase over the
//!   tile's texel grid (the surface evaluated at each texel centre in its reference pose: the
//!   paper's "overhead"), and kept across frames.
//!
//! | module | owns |
//! |---|---|
//! | [`settings`] | [`Mode`], [`RenderSettings`] |
//! | [`binding`] | each object's binding resolved to a [`BindingDecision`] (auto: from exact counts and FLOPs) |
//! | `producer` | the tile producer: an object's static phase over a tile, timed as G and O |
//! | `passes` | one screen tile: rasterize, pass 1 (static channels, one function per mode), pass 2 (dynamic phases) |
//! | [`report`] | [`RunReport`]: counts and times per object, per group, in total |
//! | `stream` | changes between frames for scenes read frame by frame (RIB): camera, lights, poses, objects added and hidden |
//!
//! Shaders that can fail (SL ones) are called through `try_eval_batch` / `try_shade_batch`: a
//! failure ends the frame with a typed error (a failed tile in shadermap mode,
//! [`RenderError::Shading`] otherwise, [`RenderError::Light`] for a light shader); a screen tile
//! stops at its first failure and later screen tiles are skipped.
//!
//! Architecture invariant: a frame's image never depends on the thread count or the cache budget:
//! screen tiles are independent, sample positions are a hash of (pixel, sample, frame), tile
//! contents are pure, and samples reach the film in a fixed order.

pub mod binding;
mod passes;
mod producer;
pub mod report;
pub mod settings;
mod stream;

pub use crate::error::RenderError;
pub use binding::BindingDecision;
pub use report::{
    CacheSummary, Costs, GroupReport, NonfiniteResults, ObjectCounts, ObjectReport, PhaseSeconds,
    RunReport, Tally, Timing,
};
pub use settings::{LookupRate, Mode, RenderSettings, SCREEN_TILE};

use crate::camera::Camera;
use crate::film::{Film, FilmBlock};
use crate::image::Image;
use crate::raster::{FrameRaster, RasterConfig, RasterObject};
use crate::scene::{Binding, Object, Scene};
use crate::shading::{first_layout_difference, MAX_STATIC_CHANNELS};
use crate::surface::TriMesh;
use crate::transform::Transform;
use passes::{ObjectTileTally, PixelAge, ShadeFrame, TileShading, TileWork};
use producer::{ProducerClock, StaticProducer};
use rayon::prelude::*;
use shadermap::{CacheConfig, ChannelLayout, MapId, Pyramid, ShadermapDesc, TileCache};
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Instant;

/// The most memory one frame may need, by [`frame_bytes`]' estimate: 16 GiB (a fixed,
/// documented cap rather than the machine's memory, so a render is accepted or refused the same
/// everywhere).
pub const MAX_FRAME_BYTES: u64 = 16 << 30;

/// The bytes a frame of `settings` needs at its peak, estimated before allocating: the film's
/// ([`Film::peak_bytes`]), per sample slot its position, colour and data age on their way to
/// the film (the tiles' blocks), per pixel the age sums, counts and mean.
pub fn frame_bytes(settings: &RenderSettings) -> u64 {
    let s = settings;
    let pixels = s.width as u64 * s.height as u64;
    let per_slot = (FilmBlock::SLOT_BYTES + std::mem::size_of::<PixelAge>()) as u64;
    Film::peak_bytes(s.width, s.height, s.spp, s.pixel_filter)
        + pixels * s.spp as u64 * per_slot
        + pixels * 12
}

/// One rendered frame.
#[derive(Debug, Clone)]
pub struct FrameOutput {
    /// Frame number.
    pub frame: u32,
    /// The image (linear).
    pub image: Image,
    /// Per-pixel mean age in frames of the shadermap data read (NaN: none), shadermap mode.
    pub ages: Option<Vec<f32>>,
}

/// Renders one scene, frame after frame, keeping its shadermaps across frames.
pub struct Renderer {
    scene: Scene,
    settings: RenderSettings,
    camera: Camera,
    meshes: Vec<TriMesh>,
    /// Per object: left out of the raster (a streamed scene's object that is gone).
    hidden: Vec<bool>,
    /// The mesh a hidden object is rasterized with (no triangles).
    empty: TriMesh,
    cache: TileCache,
    maps: Vec<MapId>,
    clocks: Vec<Arc<ProducerClock>>,
    /// Per object: evaluations and times of the screen-tile passes (production is in `clocks`).
    tallies: Vec<ObjectTileTally>,
    /// Per object: shaded directly or through its shadermap, and why.
    decisions: Vec<BindingDecision>,
    /// Per object: the counts its `auto` decision is judged since — those at the end of the
    /// first frame it was looked up in (the cold start, which the decisions leave out), or at
    /// the frame its probe spacing changed; `None` before its first frame.
    judged_since: Vec<Option<ObjectCounts>>,
    /// The film, kept across frames (cleared at each) so that a frame allocates none of it.
    film: Film,
    /// The last frame's set-up, whose buffers the next frame refills (`None` before the first
    /// frame and after a frame that failed).
    raster: Option<FrameRaster>,
    timing: Timing,
    frames_rendered: u32,
}

impl Renderer {
    /// Prepare a scene: tessellate, register one shadermap per object, validate settings.
    pub fn new(scene: Scene, settings: RenderSettings) -> Result<Self, RenderError> {
        let camera = scene.camera.resized(settings.width, settings.height)?;
        // Validate spp and pixel filter up front, and refuse a frame too big for memory before
        // allocating any of it.
        Film::check(
            settings.width,
            settings.height,
            settings.spp,
            settings.pixel_filter,
        )?;
        let needed = frame_bytes(&settings);
        if needed > MAX_FRAME_BYTES {
            return Err(RenderError::FrameTooBig {
                width: settings.width,
                height: settings.height,
                spp: settings.spp,
                needed,
                limit: MAX_FRAME_BYTES,
            });
        }
        let film = Film::new(
            settings.width,
            settings.height,
            settings.spp,
            settings.pixel_filter,
            scene.background,
        )?;
        let mut cache = TileCache::new(CacheConfig {
            budget_bytes: settings.cache_budget_bytes,
        });
        let mut maps = Vec::new();
        let mut clocks = Vec::new();
        for o in &scene.objects {
            let (map, clock) = register(&mut cache, &settings, o)?;
            maps.push(map);
            clocks.push(clock);
        }
        let meshes = scene
            .objects
            .iter()
            .map(|o| match &o.mesh {
                Some(mesh) => mesh.as_ref().clone(),
                None => o.surface.tessellate(o.tessellation),
            })
            .collect();
        Ok(Renderer {
            tallies: vec![ObjectTileTally::default(); scene.objects.len()],
            decisions: scene
                .objects
                .iter()
                .map(|o| BindingDecision::initial(policy(&settings, o), settings.mode))
                .collect(),
            judged_since: vec![None; scene.objects.len()],
            hidden: vec![false; scene.objects.len()],
            scene,
            settings,
            camera,
            empty: TriMesh::default(),
            meshes,
            cache,
            maps,
            clocks,
            film,
            raster: None,
            timing: Timing::default(),
            frames_rendered: 0,
        })
    }

    /// The scene being rendered.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The settings.
    pub fn settings(&self) -> &RenderSettings {
        &self.settings
    }

    /// The shadermap cache (statistics, residency).
    pub fn cache(&self) -> &TileCache {
        &self.cache
    }

    /// Each object's shadermap, in object order.
    pub fn maps(&self) -> &[MapId] {
        &self.maps
    }

    /// Frames rendered so far.
    pub fn frames_rendered(&self) -> u32 {
        self.frames_rendered
    }

    /// Raster and wall time so far (the cheap part of [`report`](Self::report)).
    pub fn timing(&self) -> Timing {
        self.timing
    }

    /// Everything measured so far: counts and times per object, per group and in total.
    pub fn report(&self) -> RunReport {
        let stats = self.cache.stats();
        let s = &self.settings;
        let objects: Vec<ObjectReport> = self
            .scene
            .objects
            .iter()
            .enumerate()
            .map(|(k, o)| {
                let m = &stats.per_map[self.maps[k].index()];
                let t = &self.tallies[k];
                let (g, overhead) = self.clocks[k].seconds();
                let ns = |n: u64| n as f64 * 1e-9;
                let st = &o.binding.shader.static_phase;
                let desc = self
                    .cache
                    .desc(self.maps[k])
                    .expect("every object's map is registered");
                ObjectReport {
                    name: o.name.clone(),
                    group: o.group.clone(),
                    static_phase: st.name().into(),
                    dynamic_phase: o.binding.shader.dynamic_phase.name().into(),
                    channels: st.channels().len(),
                    pyramid: desc.pyramid,
                    precision: desc.precision,
                    finest_level: m
                        .tiles_produced
                        .iter()
                        .position(|&n| n > 0)
                        .map(|l| l as u32),
                    binding: policy(&self.settings, &self.scene.objects[k]),
                    decision: self.decisions[k].clone(),
                    tally: Tally {
                        counts: self.counts_of(k, m),
                        seconds: PhaseSeconds {
                            static_s: g + ns(t.static_ns),
                            overhead_s: overhead,
                            reconstruct_s: ns(t.lookup_ns),
                            dynamic_s: ns(t.dynamic_ns),
                        },
                        age_frames: t.age_sum,
                    },
                }
            })
            .collect();
        let total = &stats.total;
        RunReport {
            scene: self.scene.name.clone(),
            mode: s.mode,
            width: s.width,
            height: s.height,
            spp: s.spp,
            shading_rate: s.shading_rate,
            frames: self.frames_rendered,
            groups: RunReport::group(&objects),
            objects,
            timing: self.timing,
            cache: CacheSummary {
                peak_bytes: stats.peak_bytes,
                current_bytes: stats.current_bytes,
                evictions: total.evictions,
                reproductions: total.reproductions,
                micro_hit_rate: total.micro_hits as f64 / total.tile_requests().max(1) as f64,
                waits: total.waits,
                wait_s: total.wait_time().as_secs_f64(),
                texels_shared: total.texels_shared,
                half_overflows: total.half_overflows,
            },
        }
    }

    /// Object `k`'s exact counts so far, given its map's cache statistics `m`: static
    /// evaluations are the texels produced plus the samples shaded directly.
    fn counts_of(&self, k: usize, m: &shadermap::Stats) -> ObjectCounts {
        let t = &self.tallies[k];
        ObjectCounts {
            dynamic_evals: t.dynamic_evals,
            static_evals: m.texels() + t.direct_static_evals,
            tiles_produced: m.tiles(),
            lookups: m.lookups,
            probes: m.probes,
            static_nonfinite: self.clocks[k].nonfinite() + t.static_nonfinite,
            dynamic_nonfinite: t.dynamic_nonfinite,
        }
    }

    /// After a frame: revise the decisions of the `Auto` objects still read from their
    /// shadermaps, one decision per report group (the paper's objects: the 32 teapot patches
    /// are one teapot), from the group's counts since each object's cold start (the first frame
    /// it was seen in, every tile new, which any animation pays once) or since `auto` changed
    /// its probe spacing.
    fn revise_bindings(&mut self) {
        let stats = self.cache.stats();
        let n = self.scene.objects.len();
        let now: Vec<ObjectCounts> = (0..n)
            .map(|k| self.counts_of(k, &stats.per_map[self.maps[k].index()]))
            .collect();
        let mut judged: Vec<Option<ObjectCounts>> = vec![None; n];
        for k in 0..n {
            let auto = policy(&self.settings, &self.scene.objects[k]) == Binding::Auto;
            if !auto || self.decisions[k].direct {
                continue;
            }
            match self.judged_since[k] {
                None if now[k].lookups > 0 => self.judged_since[k] = Some(now[k]),
                None => {}
                Some(since) => judged[k] = Some(now[k].since(&since)),
            }
        }
        for group in self.scene.groups() {
            let members: Vec<usize> = (0..n)
                .filter(|&k| self.scene.objects[k].group == group && judged[k].is_some())
                .collect();
            let mut counts = ObjectCounts::default();
            members
                .iter()
                .for_each(|&k| counts.merge(&judged[k].unwrap_or_default()));
            let Some(&first) = members.first() else {
                continue;
            };
            if counts.lookups == 0 {
                continue;
            }
            let b = &self.scene.objects[first].binding;
            let decision = self.decisions[first].revise(
                b.static_flops,
                b.shader.static_phase.channels().len(),
                &counts,
                &self.settings.filter,
            );
            // A new spacing is judged from the counts read with it.
            let respaced = decision.spacing != self.decisions[first].spacing;
            for &k in &members {
                if respaced {
                    self.judged_since[k] = Some(now[k]);
                }
                self.decisions[k] = decision.clone();
            }
        }
    }

    /// Render frame `frame` of the animation.
    pub fn render_frame(&mut self, frame: u32) -> Result<FrameOutput, RenderError> {
        if frame >= self.scene.frames {
            return Err(RenderError::BadFrame {
                frame,
                frames: self.scene.frames,
            });
        }
        let wall = Instant::now();
        let t = self.scene.time(frame);
        self.cache.set_frame(frame);
        let camera = self.camera.at(t)?;
        let poses: Vec<Transform> = self
            .scene
            .objects
            .iter()
            .map(|o| o.world_from_object.at(t))
            .collect();
        let objects: Vec<RasterObject> = self
            .scene
            .objects
            .iter()
            .zip(&self.meshes)
            .zip(&poses)
            .zip(&self.hidden)
            .map(|(((o, mesh), &world_from_object), &hidden)| RasterObject {
                mesh: if hidden { &self.empty } else { mesh },
                world_from_object,
                sidedness: o.surface.sidedness(),
            })
            .collect();
        let setup = Instant::now();
        let config = RasterConfig {
            spp: self.settings.spp,
            shading_rate: self.settings.shading_rate,
            seed: frame as u64,
            jitter: true,
            tile_size: SCREEN_TILE,
        };
        let raster = match self.raster.take() {
            Some(mut raster) => raster.set_up(&camera, &objects, config).map(|()| raster),
            None => FrameRaster::new(&camera, &objects, config),
        }?;
        let setup_s = setup.elapsed().as_secs_f64();

        let shade = ShadeFrame {
            renderer: self,
            raster: &raster,
            camera: &camera,
            failed: AtomicBool::new(false),
        };
        let mut results: Vec<TileShading> = (0..raster.tiles().len())
            .into_par_iter()
            .map_init(
                || (self.cache.sampler(), TileWork::default()),
                |(sampler, work), index| shade.tile(index, sampler, work),
            )
            .collect();

        // Counts first, tile by tile (the first failed tile fails the frame); then samples and
        // data ages in parallel by rows of screen tiles: a pixel belongs to one tile, so each
        // slot and age sum is written by one band, in its tile's order.
        self.timing.raster_s += setup_s;
        for r in &mut results {
            if let Some(e) = r.error.take() {
                return Err(e);
            }
            for (sum, t) in self.tallies.iter_mut().zip(&r.per_object) {
                sum.merge(t);
            }
            self.timing.raster_s += r.raster_ns as f64 * 1e-9;
        }
        let s = &self.settings;
        let tiles_x = raster.tiles_x() as usize;
        // The tiles' blocks cover the film, so it needs no clearing.
        let film = &mut self.film;
        film.write_bands(SCREEN_TILE, |b, band| {
            for r in results.chunks(tiles_x).nth(b).unwrap_or_default() {
                band.write_block(&r.block);
            }
        });
        let pixels = (s.width * s.height) as usize;
        let band_pixels = (s.width * SCREEN_TILE) as usize;
        let mut age_sum = vec![0.0f32; pixels];
        let mut age_count = vec![0u32; pixels];
        age_sum
            .par_chunks_mut(band_pixels)
            .zip(age_count.par_chunks_mut(band_pixels))
            .zip(results.par_chunks(tiles_x))
            .enumerate()
            .for_each(|(b, ((sums, counts), row))| {
                let first = b * band_pixels;
                for &(pixel, age, samples) in row.iter().flat_map(|r| &r.ages) {
                    let i = pixel as usize - first;
                    sums[i] += age * samples as f32;
                    counts[i] += samples;
                }
            });
        let ages = (s.mode == Mode::Shadermap).then(|| {
            age_sum
                .iter()
                .zip(&age_count)
                .map(|(&a, &n)| if n == 0 { f32::NAN } else { a / n as f32 })
                .collect()
        });
        let image = film.resolve();
        self.raster = Some(raster);
        self.revise_bindings();
        self.frames_rendered += 1;
        self.timing.wall_s += wall.elapsed().as_secs_f64();
        Ok(FrameOutput { frame, image, ages })
    }
}

/// Checks `o`'s channels and registers its shadermap in `cache`, with the clock its producer
/// times G and O on.
fn register(
    cache: &mut TileCache,
    settings: &RenderSettings,
    o: &Object,
) -> Result<(MapId, Arc<ProducerClock>), RenderError> {
    check_channels(o)?;
    let st = &o.binding.shader.static_phase;
    let sm = o.binding.shadermap;
    let tile = settings.tile_size.unwrap_or(sm.tile_size);
    let desc = ShadermapDesc {
        name: o.name.clone(),
        channels: ChannelLayout::new(st.channels().iter().copied())?,
        pyramid: Pyramid::new(sm.width, sm.height, tile, sm.wrap_u, sm.wrap_v)?,
        precision: settings
            .texel_precision
            .unwrap_or_else(|| st.texel_precision()),
    };
    let clock = Arc::new(ProducerClock::default());
    let producer = StaticProducer {
        surface: o.surface.clone(),
        phase: st.clone(),
        shader_from_object: o.binding.shader_from_object,
        clock: clock.clone(),
    };
    Ok((cache.register(desc, producer)?, clock))
}

/// An object's binding: the settings' override, or its own.
fn policy(settings: &RenderSettings, o: &Object) -> Binding {
    settings.binding.unwrap_or(o.binding.binding)
}

/// The channels between an object's phases agree: as many floats as the dynamic phase reads
/// (and no more than the renderer passes), each channel of the width and at the position it
/// expects where it names them.
fn check_channels(o: &Object) -> Result<(), RenderError> {
    let (st, dy) = (
        &o.binding.shader.static_phase,
        &o.binding.shader.dynamic_phase,
    );
    let written = st.channels().len();
    if written != dy.static_channels() || written > MAX_STATIC_CHANNELS {
        return Err(RenderError::ChannelMismatch {
            object: o.name.clone(),
            static_phase: st.name().into(),
            dynamic_phase: dy.name().into(),
            written,
            read: dy.static_channels(),
        });
    }
    let layout = dy
        .expected_channels()
        .and_then(|read| first_layout_difference(st.channels(), read));
    if let Some((channel, written, read)) = layout {
        return Err(RenderError::ChannelLayoutMismatch(Box::new(
            crate::error::LayoutMismatch {
                object: o.name.clone(),
                static_phase: st.name().into(),
                dynamic_phase: dy.name().into(),
                channel,
                written,
                read,
            },
        )));
    }
    Ok(())
}
