//! One frame's rasterization: transform and set up every object's triangles, bin them to screen
//! tiles, and rasterize any tile independently into a visibility buffer.
//!
//! Owns [`FrameRaster`], [`RasterObject`], [`RasterConfig`] and [`FrameStats`].
//!
//! Pipeline: `FrameRaster::new` or, for the next frame, `set_up` (parallel over runs of
//! triangles; `set_up` refills the last frame's buffers) → `rasterize_tile`
//! (per tile, allocation-free once the [`TileSamples`] buffer has grown, callable from many
//! threads at once).
//! 1. Each object's [`TriMesh`] is taken to world space by its `world_from_object`, then to camera
//!    space; triangles are clipped against the near plane and set up ([`super::setup`]).
//! 2. Screen triangles are binned to square tiles by bounding box, in global order (object order,
//!    then triangle order).
//! 3. `rasterize_tile` tests each sample of each binned triangle (coverage with the top-left
//!    rule, z-test on inverse depth keeping the nearest; equal depth keeps the earlier triangle),
//!    in each row only the pixels of the row's conservative span (`span::RowSpans`: the pixels
//!    it leaves out would be rejected), two samples at a time on SSE2 lanes without a branch
//!    per edge (`setup::PairCover`, the scalar test's arithmetic lane for lane), storing only
//!    (triangle, q) per sample — a visibility buffer. Then it resolves the winning triangle of
//!    every covered sample into a [`SurfaceHit`] with exact derivatives, taken at the pixel's
//!    first sample on that triangle: the samples of one pixel on one triangle share the
//!    pixel's footprint (DESIGN.md §4), bit for bit, so their lookups share a filter plan.
//!
//! Invariant: the samples of a tile are a pure function of (scene, camera, config, tile): they
//! never depend on which other tiles were rasterized, in what order, or on how many threads.

use glam::{DVec2, DVec3, Vec3};
use rayon::prelude::*;
use std::ops::Range;
use wide::{f64x2, CmpGt};

use super::sample::{SurfaceHit, TileRect, TileSamples, VisSample};
use super::sampling::{pixel_sample_positions, stratum_count};
use super::setup::{
    setup_triangle, Derivatives, Interpolated, ScreenTriangle, SetupOutcome, SetupVertex,
};
use super::span::RowSpans;
use crate::camera::CameraFrame;
use crate::error::RasterError;
use crate::surface::{Sidedness, TriMesh};
use crate::transform::Transform;

/// Sampling and tiling parameters of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RasterConfig {
    /// Samples per pixel: a perfect square, 1..=256 (1, 4, 16, 64 typical).
    pub spp: u32,
    /// RenderMan's `ShadingRate`: the area in pixels of the shading footprint (1: the pixel),
    /// independent of `spp`; derivatives are scaled by its square root. In (0, 1024].
    pub shading_rate: f32,
    /// Frame seed for the jitter hash (vary per frame for temporally varying patterns).
    pub seed: u64,
    /// Jitter within strata (`false`: stratum centres, useful for tests).
    pub jitter: bool,
    /// Tile side in pixels, 4..=256 (16 or 32 typical).
    pub tile_size: u32,
}

impl Default for RasterConfig {
    fn default() -> Self {
        Self {
            spp: 4,
            shading_rate: 1.0,
            seed: 0,
            jitter: true,
            tile_size: 16,
        }
    }
}

impl RasterConfig {
    /// The derivative scale `√shading_rate`: the side of the shading footprint in pixels
    /// (DESIGN.md §4: the pixel's footprint, never the sample's).
    pub fn footprint_scale(&self) -> f32 {
        self.shading_rate.sqrt()
    }
}

/// An object to rasterize: a tessellation in object space and its pose this frame.
#[derive(Debug, Clone, Copy)]
pub struct RasterObject<'a> {
    /// Tessellated surface (object space, reference pose).
    pub mesh: &'a TriMesh,
    /// Object pose at this frame's time.
    pub world_from_object: Transform,
    /// Back faces of closed objects are culled; two-sided ones get flipped normals.
    pub sidedness: Sidedness,
}

/// Counts from frame setup.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FrameStats {
    /// Input triangles over all objects.
    pub triangles_in: usize,
    /// Back faces of closed objects culled.
    pub culled_back: usize,
    /// Input triangles cut by the near plane.
    pub clipped_near: usize,
    /// Input triangles rejected (behind the near plane, off screen, degenerate).
    pub rejected: usize,
    /// Screen triangles after clipping.
    pub screen_triangles: usize,
    /// Sum over tiles of triangles binned to them.
    pub bin_entries: usize,
}

impl std::ops::AddAssign for FrameStats {
    fn add_assign(&mut self, o: Self) {
        self.triangles_in += o.triangles_in;
        self.culled_back += o.culled_back;
        self.clipped_near += o.clipped_near;
        self.rejected += o.rejected;
        self.screen_triangles += o.screen_triangles;
        self.bin_entries += o.bin_entries;
    }
}

/// A frame prepared for tile-parallel rasterization.
#[derive(Debug, Clone)]
pub struct FrameRaster {
    camera: CameraFrame,
    config: RasterConfig,
    strata: u32,
    triangles: Vec<ScreenTriangle>,
    tiles: Vec<TileRect>,
    tiles_x: u32,
    bins: Vec<Vec<u32>>,
    stats: FrameStats,
    scratch: SetupScratch,
}

/// Set-up's intermediate buffers, kept for the next frame's [`FrameRaster::set_up`].
#[derive(Debug, Clone, Default)]
struct SetupScratch {
    /// Each object's posed vertices.
    posed: Vec<PosedMesh>,
    /// Each run's screen triangles and counts, in object then triangle order.
    runs: Vec<(Vec<ScreenTriangle>, FrameStats)>,
}

const NO_TRIANGLE: u32 = u32::MAX;

/// Per `move_mask` of two lanes, the bits of a u64 that hold those lanes' u32s (low: lane 0).
const LANE_MASKS: [u64; 4] = [0, 0xffff_ffff, 0xffff_ffff << 32, u64::MAX];

/// Largest shading rate accepted (a 32×32-pixel footprint).
pub const MAX_SHADING_RATE: f32 = 1024.0;

impl FrameRaster {
    /// Sets up a frame: transforms, clips, projects and bins all objects' triangles.
    pub fn new(
        camera: &CameraFrame,
        objects: &[RasterObject<'_>],
        config: RasterConfig,
    ) -> Result<Self, RasterError> {
        let mut frame = Self {
            camera: *camera,
            config,
            strata: 1,
            triangles: Vec::new(),
            tiles: Vec::new(),
            tiles_x: 0,
            bins: Vec::new(),
            stats: FrameStats::default(),
            scratch: SetupScratch::default(),
        };
        frame.set_up(camera, objects, config)?;
        Ok(frame)
    }

    /// Sets up the next frame in place: as [`FrameRaster::new`], into the buffers of the last
    /// (an animation's frames need about the same sizes, so once grown they are not allocated
    /// again, nor their pages faulted in afresh). On an error the frame is left empty.
    pub fn set_up(
        &mut self,
        camera: &CameraFrame,
        objects: &[RasterObject<'_>],
        config: RasterConfig,
    ) -> Result<(), RasterError> {
        self.triangles.clear();
        self.tiles.clear();
        // The bins keep their buffers too: emptied, not dropped.
        self.bins.iter_mut().for_each(Vec::clear);
        self.stats = FrameStats::default();
        self.camera = *camera;
        self.config = config;
        self.strata = stratum_count(config.spp).ok_or(RasterError::BadSpp(config.spp))?;
        let rate = config.shading_rate;
        if !(rate > 0.0 && rate <= MAX_SHADING_RATE) {
            return Err(RasterError::BadShadingRate(rate));
        }
        if !(4..=256).contains(&config.tile_size) {
            return Err(RasterError::BadTileSize(config.tile_size));
        }
        // Objects' vertices, then runs of their triangles, in parallel; the runs are merged in
        // object then triangle order, so the triangle list is the serial loop's whatever the
        // thread count.
        let SetupScratch { posed, runs } = &mut self.scratch;
        posed.resize_with(objects.len(), PosedMesh::default);
        posed
            .par_iter_mut()
            .zip(objects)
            .enumerate()
            .try_for_each(|(index, (posed, obj))| pose_mesh(camera, index, obj, posed))?;
        let jobs: Vec<(usize, Range<usize>)> = objects
            .iter()
            .enumerate()
            .flat_map(|(index, obj)| {
                let n = obj.mesh.triangles.len();
                (0..n.div_ceil(SETUP_RUN))
                    .map(move |r| (index, r * SETUP_RUN..((r + 1) * SETUP_RUN).min(n)))
            })
            .collect();
        runs.resize_with(jobs.len(), Default::default);
        runs.par_iter_mut()
            .zip(&jobs)
            .for_each(|((out, stats), (index, run))| {
                let (obj, posed) = (&objects[*index], &posed[*index]);
                *stats = setup_run(camera, *index, obj, posed, run.clone(), out);
            });
        // Where each run starts in the merged list; the copy is parallel too.
        let mut starts = Vec::with_capacity(runs.len());
        let mut total = 0;
        let mut stats = FrameStats::default();
        for (out, s) in runs.iter() {
            starts.push(total);
            total += out.len();
            stats += *s;
        }
        let runs = &*runs;
        (0..total)
            .into_par_iter()
            .with_min_len(SETUP_RUN)
            .map(|k| {
                let r = starts.partition_point(|&s| s <= k) - 1;
                runs[r].0[k - starts[r]]
            })
            .collect_into_vec(&mut self.triangles);
        stats.screen_triangles = self.triangles.len();

        let ts = config.tile_size;
        let tiles_x = camera.width.div_ceil(ts);
        let tiles_y = camera.height.div_ceil(ts);
        for ty in 0..tiles_y {
            for tx in 0..tiles_x {
                self.tiles.push(TileRect {
                    x0: tx * ts,
                    y0: ty * ts,
                    x1: ((tx + 1) * ts).min(camera.width),
                    y1: ((ty + 1) * ts).min(camera.height),
                });
            }
        }
        self.bins.resize_with(self.tiles.len(), Vec::new);
        for (k, t) in self.triangles.iter().enumerate() {
            let [x0, y0, x1, y1] = t.bbox;
            if x1 <= x0 || y1 <= y0 {
                continue;
            }
            for ty in y0 / ts..=(y1 - 1) / ts {
                for tx in x0 / ts..=(x1 - 1) / ts {
                    self.bins[(ty * tiles_x + tx) as usize].push(k as u32);
                    stats.bin_entries += 1;
                }
            }
        }
        self.tiles_x = tiles_x;
        self.stats = stats;
        Ok(())
    }

    /// The camera of this frame.
    pub fn camera(&self) -> &CameraFrame {
        &self.camera
    }

    /// The sampling configuration.
    pub fn config(&self) -> &RasterConfig {
        &self.config
    }

    /// Screen tiles, row-major (`index = ty·tiles_x + tx`).
    pub fn tiles(&self) -> &[TileRect] {
        &self.tiles
    }

    /// Number of tiles per row.
    pub fn tiles_x(&self) -> u32 {
        self.tiles_x
    }

    /// Setup counters.
    pub fn stats(&self) -> &FrameStats {
        &self.stats
    }

    /// Rasterizes tile `tile` into `out` (resized as needed; reuse it across tiles to avoid
    /// allocation). An out-of-range tile index leaves `out` empty with `rect == None`.
    pub fn rasterize_tile(&self, tile: usize, out: &mut TileSamples) {
        out.tile = tile;
        out.spp = self.config.spp;
        out.samples.clear();
        out.best_q.clear();
        out.best_tri.clear();
        out.positions.clear();
        let Some(&rect) = self.tiles.get(tile) else {
            out.rect = None;
            return;
        };
        out.rect = Some(rect);
        let spp = self.config.spp;
        let slots = rect.pixel_count() * spp as usize;
        out.best_q.resize(slots, 0.0);
        out.best_tri.resize(slots, NO_TRIANGLE);
        // Sample positions in a compact array (the coverage loop reads them many times).
        let (seed, jittered) = (self.config.seed, self.config.jitter);
        for y in rect.y0..rect.y1 {
            for x in rect.x0..rect.x1 {
                let pixel = pixel_sample_positions(x, y, self.strata, seed, jittered);
                out.positions.extend(pixel.map(|film| film.as_dvec2()));
            }
        }

        // Visibility: nearest triangle per sample.
        let width = rect.width();
        for &ti in &self.bins[tile] {
            let t = &self.triangles[ti as usize];
            let pair = t.pair_cover();
            let pair_ti = u64::from(ti) * 0x1_0000_0001;
            let spans = RowSpans::new(t, self.camera.width, self.camera.height);
            let x0 = t.bbox[0].max(rect.x0);
            let y0 = t.bbox[1].max(rect.y0);
            let x1 = t.bbox[2].min(rect.x1);
            let y1 = t.bbox[3].min(rect.y1);
            for y in y0..y1 {
                let (x0, x1) = spans.row(y, x0, x1);
                if x0 >= x1 {
                    continue;
                }
                let row = ((y - rect.y0) * width) as usize;
                let first = (row + (x0 - rect.x0) as usize) * spp as usize;
                let last = (row + (x1 - rect.x0) as usize) * spp as usize;
                let (positions, best_q, best_tri) = (
                    &out.positions[first..last],
                    &mut out.best_q[first..last],
                    &mut out.best_tri[first..last],
                );
                // Two slots at a time (`PairCover`), then the odd one of an odd spp.
                let pairs = positions
                    .chunks_exact(2)
                    .zip(best_q.chunks_exact_mut(2))
                    .zip(best_tri.chunks_exact_mut(2));
                for ((pos, best_q), best_tri) in pairs {
                    let x = f64x2::new([pos[0].x, pos[1].x]);
                    let y = f64x2::new([pos[0].y, pos[1].y]);
                    let (q, rejected) = pair.test(x, y);
                    let best = f64x2::new([best_q[0], best_q[1]]);
                    // Nearer where covered: q > best (false for NaN), as `cover`'s callers.
                    let nearer = q.cmp_gt(best) & !rejected;
                    let [q0, q1] = nearer.blend(q, best).to_array();
                    (best_q[0], best_q[1]) = (q0, q1);
                    // The triangle too, both lanes as one u64 without a branch.
                    let take = LANE_MASKS[nearer.move_mask() as usize & 3];
                    let old = u64::from(best_tri[0]) | (u64::from(best_tri[1]) << 32);
                    let new = (pair_ti & take) | (old & !take);
                    (best_tri[0], best_tri[1]) = (new as u32, (new >> 32) as u32);
                }
                let odd = positions.len() & !1;
                let rest = positions[odd..]
                    .iter()
                    .zip(&mut best_q[odd..])
                    .zip(&mut best_tri[odd..]);
                for ((&pos, best_q), best_tri) in rest {
                    if let Some(q) = t.cover(pos) {
                        if q > *best_q {
                            *best_q = q;
                            *best_tri = ti;
                        }
                    }
                }
            }
        }

        // Resolve: attributes of the visible triangle at each covered sample, derivatives at
        // the pixel's first sample on that triangle (the pixel's footprint).
        let scale = self.config.footprint_scale();
        let eye = self.camera.eye();
        let mut slot = 0;
        for y in rect.y0..rect.y1 {
            for x in rect.x0..rect.x1 {
                out.pixel_derivatives.clear();
                for k in 0..spp {
                    let pos = out.positions[slot];
                    let ti = out.best_tri[slot];
                    let hit = (ti != NO_TRIANGLE).then(|| {
                        let t = &self.triangles[ti as usize];
                        let (a, d) = pixel_sample(&mut out.pixel_derivatives, ti, t, pos);
                        resolve(t, &a, d, scale, eye)
                    });
                    out.samples.push(VisSample {
                        x,
                        y,
                        index: k,
                        film: pos.as_vec2(),
                        hit,
                    });
                    slot += 1;
                }
            }
        }
    }

    /// Rasterizes every tile in parallel (rayon), in tile order.
    pub fn rasterize_all(&self) -> Vec<TileSamples> {
        (0..self.tiles.len())
            .into_par_iter()
            .map(|tile| {
                let mut out = TileSamples::new();
                self.rasterize_tile(tile, &mut out);
                out
            })
            .collect()
    }
}

/// An object's vertices this frame: in world space, and in camera space (f64), and its vertex
/// normals in world space.
#[derive(Debug, Clone, Default)]
struct PosedMesh {
    world: Vec<Vec3>,
    cam: Vec<DVec3>,
    normals: Vec<Vec3>,
}

/// Triangles set up per parallel task of frame setup.
const SETUP_RUN: usize = 2048;

/// Object `index`'s mesh, checked, with its vertices in world and camera space, into `posed`.
fn pose_mesh(
    camera: &CameraFrame,
    index: usize,
    obj: &RasterObject<'_>,
    posed: &mut PosedMesh,
) -> Result<(), RasterError> {
    obj.mesh
        .validate()
        .map_err(|message| RasterError::BadMesh {
            object: index,
            message,
        })?;
    let PosedMesh {
        world,
        cam,
        normals,
    } = posed;
    obj.mesh
        .positions
        .par_iter()
        .with_min_len(SETUP_RUN)
        .map(|&p| obj.world_from_object.transform_point(p))
        .collect_into_vec(world);
    world
        .par_iter()
        .with_min_len(SETUP_RUN)
        .map(|&p| camera.camera_from_world.transform_point(p).as_dvec3())
        .collect_into_vec(cam);
    obj.mesh
        .normals
        .par_iter()
        .with_min_len(SETUP_RUN)
        .map(|&n| obj.world_from_object.transform_normal(n))
        .collect_into_vec(normals);
    Ok(())
}

/// Screen triangles of the triangles `run` of object `index` (posed as `posed`), in order, into
/// `out` (emptied first), and their counts.
fn setup_run(
    camera: &CameraFrame,
    index: usize,
    obj: &RasterObject<'_>,
    posed: &PosedMesh,
    run: Range<usize>,
    out: &mut Vec<ScreenTriangle>,
) -> FrameStats {
    let (world, cam, normals) = (&posed.world, &posed.cam, &posed.normals);
    let cull = obj.sidedness == Sidedness::Closed;
    out.clear();
    let mut stats = FrameStats::default();
    for t in run {
        let tri = obj.mesh.triangles[t];
        stats.triangles_in += 1;
        let idx = tri.map(|i| i as usize);
        let verts = idx.map(|i| SetupVertex {
            cam: cam[i],
            uv: obj.mesh.uvs[i],
            p: world[i],
            n: normals[i],
        });
        // Geometric normal; a sliver too thin for f32 falls back to the vertex normals so that
        // every hit carries unit normals.
        let ng = (world[idx[1]] - world[idx[0]])
            .cross(world[idx[2]] - world[idx[0]])
            .try_normalize()
            .or_else(|| (verts[0].n + verts[1].n + verts[2].n).try_normalize())
            .unwrap_or(Vec3::Z);
        match setup_triangle(camera, index as u32, t as u32, verts, ng, cull, out) {
            SetupOutcome::Emitted { clipped, .. } => stats.clipped_near += usize::from(clipped),
            SetupOutcome::Culled => stats.culled_back += 1,
            SetupOutcome::Rejected => stats.rejected += 1,
        }
    }
    stats
}

/// Triangle `ti`'s attributes at `pos` and its derivatives for the current pixel, whose
/// triangles so far are in `seen`: those of the pixel's first sample on it (computed only
/// there). Every sample of a pixel on one triangle so gets the same footprint, the pixel's
/// (DESIGN.md §4), and lookups can share their filter plan.
fn pixel_sample(
    seen: &mut Vec<(u32, Derivatives)>,
    ti: u32,
    t: &ScreenTriangle,
    pos: DVec2,
) -> (Interpolated, Derivatives) {
    match seen.iter().find(|(k, _)| *k == ti) {
        Some(&(_, first)) => (t.interpolate_with::<false>(pos), first),
        None => {
            let a = t.interpolate(pos);
            seen.push((ti, a.d));
            (a, a.d)
        }
    }
}

/// Builds the hit record of triangle `t` from its attributes `a` at a sample, with the pixel's
/// derivatives `d`.
fn resolve(
    t: &ScreenTriangle,
    a: &Interpolated,
    d: Derivatives,
    scale: f32,
    eye: Vec3,
) -> SurfaceHit {
    let flip = if t.back_facing { -1.0 } else { 1.0 };
    SurfaceHit {
        object: t.object,
        triangle: t.triangle,
        uv: a.uv,
        duv_dx: d.duv_dx * scale,
        duv_dy: d.duv_dy * scale,
        p: a.p,
        dpdx: d.dpdx * scale,
        dpdy: d.dpdy * scale,
        n: a.n * flip,
        ng: t.ng * flip,
        i: a.p - eye,
        depth: a.depth as f32,
        back_facing: t.back_facing,
    }
}
