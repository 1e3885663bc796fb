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
//! A screen tile is shaded in two passes — all static reads (lookups or direct static phase),
//! then all dynamic phases — so each is timed without a clock read per sample. Both passes call
//! shaders once per run of consecutive samples on one object (`object_runs`); pass 2 samples
//! every light over the run into one flat buffer first.
//!
//! Shaders that can fail (SL ones) are called through `try_eval_batch` / `try_shade_batch`: a
//! failure ends the frame with a typed error (a failed tile in shadermap mode,
//! [`RenderError::Shading`] otherwise, [`RenderError::Light`] for a light shader); a screen tile stops at its first failure — failed tiles are not cached, so later
//! lookups would retry them — and later screen tiles are skipped.
//!
//! Architecture invariant: a frame's image never depends on the thread count or the cache budget:
//! screen tiles are independent, sample positions are a hash of (pixel, sample, frame), tile
//! contents are pure, and samples reach the film in a fixed order.

use crate::camera::{Camera, CameraFrame};
use crate::error::{CameraError, FilmError, RasterError};
use crate::film::{Film, PixelFilter};
use crate::image::Image;
use crate::light::{sample_lights, LightError};
use crate::raster::{FrameRaster, RasterConfig, RasterObject, SurfaceHit, TileSamples};
use crate::scene::{Object, Scene};
use crate::shading::{DynamicInputs, ShadingError, StaticInputs, StaticPhase, MAX_STATIC_CHANNELS};
use crate::surface::{Surface, TriMesh};
use crate::transform::Transform;
use glam::{Vec2, Vec3};
use rayon::prelude::*;
use shadermap::{
    CacheConfig, CacheStats, ChannelLayout, Filter, Footprint, MapId, Producer, ProducerError,
    Pyramid, ShadermapDesc, TileCache, TileGrid,
};
use sl::stdlib::LightSample;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Screen tile side in pixels (the shading batch).
pub const SCREEN_TILE: u32 = 16;

/// How the static phase reaches the dynamic phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Unfactored: static then dynamic phase at every sample.
    Direct,
    /// Static phase stored in shadermaps, read through a filter.
    Shadermap,
}

impl Mode {
    /// Lower-case name (`direct`, `shadermap`).
    pub fn name(self) -> &'static str {
        match self {
            Mode::Direct => "direct",
            Mode::Shadermap => "shadermap",
        }
    }
}

/// How to render a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RenderSettings {
    /// Image width.
    pub width: u32,
    /// Image height.
    pub height: u32,
    /// Samples per pixel (1, 4, 16, 64, …: a perfect square).
    pub spp: u32,
    /// Direct or shadermap shading.
    pub mode: Mode,
    /// Reconstruction filter for shadermap lookups.
    pub filter: Filter,
    /// Override every object's shadermap tile size.
    pub tile_size: Option<u32>,
    /// Shadermap memory budget in bytes (`None`: unlimited).
    pub cache_budget_bytes: Option<usize>,
    /// Pixel filter.
    pub pixel_filter: PixelFilter,
}

impl RenderSettings {
    /// `width × height` at `spp` in `mode`, with the defaults a user gets from the command line:
    /// FELINE with default parameters, each object's own tile size, no memory budget, the
    /// Gaussian pixel filter.
    pub fn new(width: u32, height: u32, spp: u32, mode: Mode) -> Self {
        RenderSettings {
            width,
            height,
            spp,
            mode,
            filter: Filter::default(),
            tile_size: None,
            cache_budget_bytes: None,
            pixel_filter: PixelFilter::GAUSSIAN,
        }
    }
}

/// What can stop a render.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// The camera is invalid at some time.
    #[error("camera: {0}")]
    Camera(#[from] CameraError),
    /// Rasterizer setup failed.
    #[error("rasterizer: {0}")]
    Raster(#[from] RasterError),
    /// Film settings are invalid.
    #[error("film: {0}")]
    Film(#[from] FilmError),
    /// A shadermap could not be set up or read.
    #[error("shadermap: {0}")]
    Shadermap(#[from] shadermap::Error),
    /// An object's static and dynamic phases disagree on the channels between them.
    #[error("object `{object}`: static phase `{static_phase}` writes {written} channels but dynamic phase `{dynamic_phase}` reads {read}")]
    ChannelMismatch {
        /// Object name.
        object: String,
        /// Static phase name.
        static_phase: String,
        /// Dynamic phase name.
        dynamic_phase: String,
        /// Channels written.
        written: usize,
        /// Channels read.
        read: usize,
    },
    /// A shader failed at run time at a sample (direct-mode static phase or dynamic phase); a
    /// failing static phase in shadermap mode fails its tile and surfaces as `Shadermap`.
    #[error("object `{object}`: shader `{shader}` failed: {source}")]
    Shading {
        /// Object name.
        object: String,
        /// Shader (phase) name.
        shader: String,
        /// What went wrong.
        #[source]
        source: ShadingError,
    },
    /// An SL light shader failed at run time.
    #[error(transparent)]
    Light(#[from] LightError),
    /// A frame outside the animation.
    #[error("frame {frame} is outside the animation (frames 0..{frames})")]
    BadFrame {
        /// Requested frame.
        frame: u32,
        /// Frames in the scene.
        frames: u32,
    },
}

/// Time spent in the static phase of one object's shadermap, split as the paper's Table 2.
#[derive(Debug, Default)]
struct ProducerClock {
    /// Evaluating the surface at texel centres (factoring overhead O).
    overhead_ns: AtomicU64,
    /// Running the static phase (G).
    static_ns: AtomicU64,
}

/// The producer of one object's shadermap: its static phase over a tile's texel grid.
struct StaticProducer {
    surface: Arc<dyn Surface>,
    phase: Arc<dyn StaticPhase>,
    shader_from_object: Transform,
    clock: Arc<ProducerClock>,
}

impl Producer for StaticProducer {
    fn produce(&self, g: &TileGrid, out: &mut [f32]) -> Result<(), ProducerError> {
        let t0 = Instant::now();
        let xs: Vec<StaticInputs> = g
            .centres()
            .map(|(u, v)| {
                StaticInputs::on_surface(
                    &*self.surface,
                    &self.shader_from_object,
                    (u, v),
                    (g.du, g.dv),
                )
            })
            .collect();
        let t1 = Instant::now();
        let result = self.phase.try_eval_batch(&xs, out);
        let t2 = Instant::now();
        let ns = |d: std::time::Duration| d.as_nanos() as u64;
        self.clock
            .overhead_ns
            .fetch_add(ns(t1 - t0), Ordering::Relaxed);
        self.clock
            .static_ns
            .fetch_add(ns(t2 - t1), Ordering::Relaxed);
        result
    }
}

/// Exact counts for one object over the frames rendered so far.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ObjectCounts {
    /// Dynamic-phase evaluations (shaded samples): the paper's "shader evaluations".
    pub dynamic_evals: u64,
    /// Static-phase evaluations: texels produced (shadermap) or shaded samples (direct).
    pub static_evals: u64,
    /// Shadermap tiles produced.
    pub tiles_produced: u64,
    /// Shadermap lookups.
    pub lookups: u64,
    /// Trilinear probes over all lookups (mean anisotropy A = probes / lookups).
    pub probes: u64,
}

impl ObjectCounts {
    /// Reuse ratio U = dynamic / static evaluations (0 without static evaluations).
    pub fn ratio(&self) -> f64 {
        if self.static_evals == 0 {
            0.0
        } else {
            self.dynamic_evals as f64 / self.static_evals as f64
        }
    }

    /// Mean probes per lookup (A).
    pub fn mean_probes(&self) -> f64 {
        if self.lookups == 0 {
            0.0
        } else {
            self.probes as f64 / self.lookups as f64
        }
    }

    /// Add another object's counts.
    pub fn merge(&mut self, o: &ObjectCounts) {
        self.dynamic_evals += o.dynamic_evals;
        self.static_evals += o.static_evals;
        self.tiles_produced += o.tiles_produced;
        self.lookups += o.lookups;
        self.probes += o.probes;
    }
}

/// Where the time went, in seconds, summed over frames (shading parts are summed over threads).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Timing {
    /// Frame setup and rasterization (summed over threads for the tile part).
    pub raster_s: f64,
    /// Static phase: direct evaluation at samples, or tile production (G).
    pub static_s: f64,
    /// Factoring overhead: surface evaluation at texel centres (O), shadermap mode only.
    pub overhead_s: f64,
    /// Reconstruction: shadermap lookups, production excluded (R·A).
    pub reconstruct_s: f64,
    /// Dynamic phase.
    pub dynamic_s: f64,
    /// Wall-clock time of whole frames.
    pub wall_s: f64,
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

/// Per-thread working memory for shading screen tiles.
struct TileWork {
    samples: TileSamples,
    statics: Vec<f32>,
    inputs: Vec<StaticInputs>,
    batch_out: Vec<f32>,
    /// The positions of a dynamic batch's samples.
    points: Vec<Vec3>,
    /// Every light's sample at each of `points` (point-major).
    lights: Vec<LightSample>,
    /// A dynamic batch's colours.
    colors: Vec<Vec3>,
    hits: Vec<(u32, SurfaceHit)>,
}

/// What shading one screen tile produced.
#[derive(Default)]
struct TileResult {
    colors: Vec<(u32, u32, u32, Vec2, Vec3)>,
    ages: Vec<(u32, f32)>,
    dynamic_evals: Vec<u64>,
    raster_ns: u64,
    static_ns: u64,
    lookup_ns: u64,
    dynamic_ns: u64,
    error: Option<shadermap::Error>,
    /// The shader failure that stopped the tile (the frame is then an error).
    shading_error: Option<RenderError>,
}

/// Renders one scene, frame after frame, keeping its shadermaps across frames.
pub struct Renderer {
    scene: Scene,
    settings: RenderSettings,
    camera: Camera,
    meshes: Vec<TriMesh>,
    cache: TileCache,
    maps: Vec<MapId>,
    clocks: Vec<Arc<ProducerClock>>,
    dynamic_evals: Vec<u64>,
    timing: Timing,
    frames_rendered: u32,
}

impl Renderer {
    /// Prepare a scene: tessellate, register one shadermap per object, validate settings.
    pub fn new(scene: Scene, settings: RenderSettings) -> Result<Self, RenderError> {
        let camera = scene.camera.resized(settings.width, settings.height)?;
        // Validate spp and pixel filter up front.
        Film::new(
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
            let sm = o.binding.shadermap;
            let tile = settings.tile_size.unwrap_or(sm.tile_size);
            let desc = ShadermapDesc {
                name: o.name.clone(),
                channels: ChannelLayout::new(st.channels().iter().copied())?,
                pyramid: Pyramid::new(sm.width, sm.height, tile, sm.wrap_u, sm.wrap_v)?,
            };
            let clock = Arc::new(ProducerClock::default());
            let producer = StaticProducer {
                surface: o.surface.clone(),
                phase: st.clone(),
                shader_from_object: o.binding.shader_from_object,
                clock: clock.clone(),
            };
            maps.push(cache.register(desc, producer)?);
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
            dynamic_evals: vec![0; scene.objects.len()],
            scene,
            settings,
            camera,
            meshes,
            cache,
            maps,
            clocks,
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

    /// Seconds each object's shadermap producer spent in the static phase (G) and in surface
    /// evaluation (the factoring overhead O), in object order.
    pub fn production_seconds(&self) -> Vec<(f64, f64)> {
        self.clocks
            .iter()
            .map(|c| {
                (
                    c.static_ns.load(Ordering::Relaxed) as f64 * 1e-9,
                    c.overhead_ns.load(Ordering::Relaxed) as f64 * 1e-9,
                )
            })
            .collect()
    }

    /// Each object's shadermap, in object order.
    pub fn maps(&self) -> &[MapId] {
        &self.maps
    }

    /// Frames rendered so far.
    pub fn frames_rendered(&self) -> u32 {
        self.frames_rendered
    }

    /// Where the time went so far.
    pub fn timing(&self) -> Timing {
        let mut t = self.timing;
        let ns = |f: fn(&ProducerClock) -> &AtomicU64| {
            self.clocks
                .iter()
                .map(|c| f(c).load(Ordering::Relaxed))
                .sum::<u64>() as f64
                * 1e-9
        };
        if self.settings.mode == Mode::Shadermap {
            t.static_s = ns(|c| &c.static_ns);
            t.overhead_s = ns(|c| &c.overhead_ns);
        }
        t
    }

    /// Exact counts per object so far.
    pub fn counts(&self) -> Vec<ObjectCounts> {
        let stats: CacheStats = self.cache.stats();
        self.maps
            .iter()
            .zip(&self.dynamic_evals)
            .map(|(map, &dynamic_evals)| {
                let s = &stats.per_map[map.index()];
                ObjectCounts {
                    dynamic_evals,
                    static_evals: match self.settings.mode {
                        Mode::Direct => dynamic_evals,
                        Mode::Shadermap => s.texels(),
                    },
                    tiles_produced: s.tiles(),
                    lookups: s.lookups,
                    probes: s.probes,
                }
            })
            .collect()
    }

    /// Counts added up per report group, in the scene's group order.
    pub fn group_counts(&self) -> Vec<(String, ObjectCounts)> {
        let counts = self.counts();
        self.scene
            .groups()
            .into_iter()
            .map(|g| {
                let mut sum = ObjectCounts::default();
                for (o, c) in self.scene.objects.iter().zip(&counts) {
                    if o.group == g {
                        sum.merge(c);
                    }
                }
                (g, sum)
            })
            .collect()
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
            .map(|((o, mesh), &world_from_object)| RasterObject {
                mesh,
                world_from_object,
                sidedness: o.surface.sidedness(),
            })
            .collect();
        let setup = Instant::now();
        let config = RasterConfig {
            spp: self.settings.spp,
            seed: frame as u64,
            jitter: true,
            tile_size: SCREEN_TILE,
        };
        let raster = FrameRaster::new(&camera, &objects, config)?;
        let setup_s = setup.elapsed().as_secs_f64();

        let shade = ShadeFrame {
            renderer: self,
            raster: &raster,
            camera: &camera,
            failed: AtomicBool::new(false),
        };
        let results: Vec<TileResult> = (0..raster.tiles().len())
            .into_par_iter()
            .map_init(
                || {
                    (
                        self.cache.sampler(),
                        TileWork {
                            samples: TileSamples::new(),
                            statics: Vec::new(),
                            inputs: Vec::new(),
                            batch_out: Vec::new(),
                            points: Vec::new(),
                            lights: Vec::new(),
                            colors: Vec::new(),
                            hits: Vec::new(),
                        },
                    )
                },
                |(sampler, work), index| shade.tile(index, sampler, work),
            )
            .collect();

        let s = &self.settings;
        let mut film = Film::new(
            s.width,
            s.height,
            s.spp,
            s.pixel_filter,
            self.scene.background,
        )?;
        let pixels = (s.width * s.height) as usize;
        let mut age_sum = vec![0.0f32; pixels];
        let mut age_count = vec![0u32; pixels];
        self.timing.raster_s += setup_s;
        for r in results {
            if let Some(e) = r.error {
                return Err(e.into());
            }
            if let Some(e) = r.shading_error {
                return Err(e);
            }
            for (x, y, k, pos, c) in r.colors {
                film.set_sample(x, y, k, pos, c);
            }
            for (pixel, age) in r.ages {
                age_sum[pixel as usize] += age;
                age_count[pixel as usize] += 1;
            }
            for (d, n) in self.dynamic_evals.iter_mut().zip(&r.dynamic_evals) {
                *d += n;
            }
            self.timing.raster_s += r.raster_ns as f64 * 1e-9;
            self.timing.static_s += r.static_ns as f64 * 1e-9;
            self.timing.reconstruct_s += r.lookup_ns as f64 * 1e-9;
            self.timing.dynamic_s += r.dynamic_ns as f64 * 1e-9;
        }
        let ages = (s.mode == Mode::Shadermap).then(|| {
            age_sum
                .iter()
                .zip(&age_count)
                .map(|(&a, &n)| if n == 0 { f32::NAN } else { a / n as f32 })
                .collect()
        });
        let image = film.resolve();
        self.frames_rendered += 1;
        self.timing.wall_s += wall.elapsed().as_secs_f64();
        Ok(FrameOutput { frame, image, ages })
    }
}

/// One frame's shared, read-only state for the parallel tile loop.
struct ShadeFrame<'a> {
    renderer: &'a Renderer,
    raster: &'a FrameRaster,
    camera: &'a CameraFrame,
    /// Set when a tile failed: the frame is an error, so later tiles are skipped.
    failed: AtomicBool,
}

impl ShadeFrame<'_> {
    /// Rasterize and shade screen tile `index`.
    fn tile(
        &self,
        index: usize,
        sampler: &mut shadermap::Sampler<'_>,
        work: &mut TileWork,
    ) -> TileResult {
        let r = self.renderer;
        let objects = &r.scene.objects;
        let mut out = TileResult {
            dynamic_evals: vec![0; objects.len()],
            ..TileResult::default()
        };
        if self.failed.load(Ordering::Relaxed) {
            return out;
        }
        let t0 = Instant::now();
        self.raster.rasterize_tile(index, &mut work.samples);
        work.hits.clear();
        work.hits.extend(
            work.samples
                .samples
                .iter()
                .enumerate()
                .filter_map(|(slot, s)| s.hit.map(|h| (slot as u32, h))),
        );
        let t1 = Instant::now();
        out.raster_ns = (t1 - t0).as_nanos() as u64;

        // Pass 1: the static channels of every covered sample.
        let stride = MAX_STATIC_CHANNELS;
        work.statics.clear();
        work.statics.resize(work.hits.len() * stride, 0.0);
        let width = r.settings.width;
        let produce_before = produce_ns(sampler, &r.maps);
        match r.settings.mode {
            Mode::Shadermap => {
                for (k, (slot, h)) in work.hits.iter().enumerate() {
                    let o = h.object as usize;
                    let n = objects[o].binding.shader.static_phase.channels().len();
                    let fp = Footprint::new(
                        h.uv.x, h.uv.y, h.duv_dx.x, h.duv_dx.y, h.duv_dy.x, h.duv_dy.y,
                    );
                    let dst = &mut work.statics[k * stride..k * stride + n];
                    let age = sampler.lookup_with_age(r.maps[o], &r.settings.filter, &fp, dst);
                    let s = &work.samples.samples[*slot as usize];
                    out.ages.push((s.y * width + s.x, age));
                    // A failed tile is not cached, so stop before every later lookup retries it.
                    if let Some(e) = sampler.take_error() {
                        out.error = Some(e);
                        break;
                    }
                }
            }
            Mode::Direct => {
                // One batch per run of consecutive samples on one object.
                for (o, run) in object_runs(&work.hits) {
                    let obj = &objects[o];
                    let st = &obj.binding.shader.static_phase;
                    let n = st.channels().len();
                    work.inputs.clear();
                    work.inputs.extend(
                        work.hits[run.clone()]
                            .iter()
                            .map(|(_, h)| direct_static_inputs(obj, h)),
                    );
                    work.batch_out.clear();
                    work.batch_out.resize(work.inputs.len() * n, 0.0);
                    if let Err(e) = st.try_eval_batch(&work.inputs, &mut work.batch_out) {
                        out.shading_error = Some(RenderError::Shading {
                            object: obj.name.clone(),
                            shader: st.name().into(),
                            source: e,
                        });
                        break;
                    }
                    for (k, values) in run.zip(work.batch_out.chunks_exact(n)) {
                        work.statics[k * stride..k * stride + n].copy_from_slice(values);
                    }
                }
            }
        }
        let t2 = Instant::now();
        let produced = produce_ns(sampler, &r.maps) - produce_before;
        match r.settings.mode {
            Mode::Shadermap => {
                out.lookup_ns = ((t2 - t1).as_nanos() as u64).saturating_sub(produced)
            }
            Mode::Direct => out.static_ns = (t2 - t1).as_nanos() as u64,
        }
        if out.error.is_none() {
            out.error = sampler.take_error();
        }
        if out.error.is_some() || out.shading_error.is_some() {
            self.failed.store(true, Ordering::Relaxed);
            return out;
        }

        // Pass 2: the dynamic phase, one batch per run of consecutive samples on one object,
        // with every light sampled over the batch at once.
        let eye = self.camera.eye();
        let lights = &r.scene.lights;
        let nl = lights.len();
        for (o, run) in object_runs(&work.hits) {
            let hits = &work.hits[run.clone()];
            work.points.clear();
            work.points.extend(hits.iter().map(|(_, h)| h.p));
            if let Err(e) = sample_lights(lights, &work.points, &mut work.lights) {
                out.shading_error = Some(e.into());
                self.failed.store(true, Ordering::Relaxed);
                break;
            }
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
                })
                .collect();
            work.colors.clear();
            work.colors.resize(hits.len(), Vec3::ZERO);
            let dy = &objects[o].binding.shader.dynamic_phase;
            let statics = &work.statics[run.start * stride..run.end * stride];
            if let Err(e) = dy.try_shade_batch(&xs, statics, &mut work.colors) {
                out.shading_error = Some(RenderError::Shading {
                    object: objects[o].name.clone(),
                    shader: dy.name().into(),
                    source: e,
                });
                self.failed.store(true, Ordering::Relaxed);
                break;
            }
            out.dynamic_evals[o] += hits.len() as u64;
            for ((slot, _), &c) in hits.iter().zip(&work.colors) {
                let s = &work.samples.samples[*slot as usize];
                out.colors.push((s.x, s.y, s.index, s.film, c));
            }
        }
        out.dynamic_ns = t2.elapsed().as_nanos() as u64;
        out
    }
}

/// The runs of consecutive hits on one object, as (object index, range of hits): the batches of
/// both passes, so a shader with per-batch setup (an interpreter run, a texture sampler) pays it
/// once per run, not per sample.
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

/// Producer time this sampler has seen, over all maps.
fn produce_ns(sampler: &shadermap::Sampler<'_>, maps: &[MapId]) -> u64 {
    maps.iter()
        .filter_map(|&m| sampler.stats(m))
        .map(|s| s.produce_ns)
        .sum()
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

    #[test]
    fn object_runs_are_maximal_runs_of_one_object() {
        let hits: Vec<_> = [2, 2, 0, 0, 0, 2, 1].into_iter().map(hit).collect();
        let runs: Vec<_> = object_runs(&hits).collect();
        assert_eq!(runs, [(2, 0..2), (0, 2..5), (2, 5..6), (1, 6..7)]);
        assert_eq!(object_runs(&[]).count(), 0);
    }
}
