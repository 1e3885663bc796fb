//! The film: shaded sample colours → filtered pixels.
//!
//! Owns [`Film`], [`FilmBand`] and [`PixelFilter`]. The film keeps every sample slot of the frame (position and
//! colour, `width·height·spp` slots, slot `(y·width + x)·spp + k`), initialized to the
//! background colour at stratum centres, so a slot nobody shades shows background. Colours are
//! planar per pixel (the pixel's reds, then its greens, then its blues), so the gather weighs
//! four samples of a channel with one vector operation.
//!
//! Reconstruction ([`Film::resolve`]) is a *gather*: pixel (x, y) with centre `c = (x+½, y+½)`
//! sums the samples of itself and of its neighbours within the filter radius,
//! `pixel = Σ w(s − c)·colour(s) / Σ w(s − c)`, visiting neighbours and samples in a fixed order,
//! so the result is deterministic and independent of how tiles were shaded or how many threads
//! resolve. Filters:
//! - [`PixelFilter::Box`]: weight 1 for the pixel's own samples only (the mean of its samples);
//! - [`PixelFilter::Gaussian`]: separable, truncated and shifted to reach 0 at the radius:
//!   `w(d) = g(dx)·g(dy)`, `g(t) = max(0, exp(−t²/2σ²) − exp(−r²/2σ²))` (pbrt's form);
//!   default r = 1.5 px, σ = 0.5 px. Every pixel's own samples lie within ½ px < r, so Σ w > 0.
//!   A sample belongs to the square of its pixel: its taps are a function of its offset in
//!   `[0, 1]²` there (a position outside is clamped into it), tabulated at 1024 offsets per
//!   axis with every tap's `g` in one row and linearly interpolated (error ≈ 10⁻⁶). The gather
//!   takes a pixel's samples four at a time into four partial sums per channel and of the
//!   weights (sample `k` into sum `k mod 4`; the samples past the last four into sum 0 first).
//!
//! Non-finite sample colours are replaced by black and counted ([`Film::nonfinite_samples`]).
//!
//! Samples are stored one by one ([`Film::set_sample`]) or, from many threads, in bands of
//! pixel rows ([`Film::write_bands`], [`FilmBand`]: the renderer writes each row of screen tiles
//! from one thread); every slot belongs to one band, so the film is the same either way. A
//! screen tile can be shaded into a [`FilmBlock`] first: its slots in the film's own layout,
//! starting as background at stratum centres, copied in row by row
//! ([`FilmBand::write_block`]), so the film needs no clearing where blocks cover it.
//!
//! A film is meant to be kept across frames ([`Film::clear`] between them): it keeps its slots
//! and the Gaussian's records, so a frame allocates (and page-faults) nothing.

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use crate::error::FilmError;
use crate::image::Image;
use crate::raster::{sample_position, stratum_count, TileRect, TileSamples, VisSample};

/// Pixel columns (and rows) a sample of a Gaussian of `radius` reaches: 2·reach + 1.
fn gaussian_taps(radius: f32) -> usize {
    2 * (radius - 0.5).ceil().max(0.0) as usize + 1
}

/// One pixel's planar colours (`spp` reds, greens, blues) all `background`.
fn background_pixel(background: Vec3, spp: u32) -> Vec<f32> {
    let spp = spp as usize;
    [background.x, background.y, background.z]
        .iter()
        .flat_map(|&c| std::iter::repeat_n(c, spp))
        .collect()
}

/// The shape of a Gaussian resolve: samples per pixel and taps per axis, constants for the
/// default (4 spp, radius 1.5: [`Default4x3`]), so the loops over a pixel's samples and taps
/// unroll, or any ([`AnyShape`]). Each pass's closure asks the shape itself: a count captured
/// as a variable would be a load there, not a constant.
trait GaussianShape: Copy + Send + Sync {
    fn spp(self) -> usize;
    fn taps(self) -> usize;

    /// Floats in a pixel's record: its samples' taps across and down, then its colours.
    #[inline(always)]
    fn record(self) -> usize {
        (2 * self.taps() + 3) * self.spp()
    }
}

/// 4 samples per pixel and 3 taps per axis: the default film.
#[derive(Clone, Copy)]
struct Default4x3;

impl GaussianShape for Default4x3 {
    #[inline(always)]
    fn spp(self) -> usize {
        4
    }
    #[inline(always)]
    fn taps(self) -> usize {
        3
    }
}

/// Any sample count and tap count.
#[derive(Clone, Copy)]
struct AnyShape {
    spp: usize,
    taps: usize,
}

impl GaussianShape for AnyShape {
    #[inline(always)]
    fn spp(self) -> usize {
        self.spp
    }
    #[inline(always)]
    fn taps(self) -> usize {
        self.taps
    }
}

/// The pixel reconstruction filter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PixelFilter {
    /// Mean of the pixel's own samples.
    Box,
    /// Truncated separable Gaussian across neighbouring pixels' samples.
    Gaussian {
        /// Support radius in pixels (0, 8].
        radius: f32,
        /// Standard deviation in pixels.
        sigma: f32,
    },
}

impl PixelFilter {
    /// The default Gaussian: radius 1.5 px, σ = 0.5 px.
    pub const GAUSSIAN: Self = Self::Gaussian {
        radius: 1.5,
        sigma: 0.5,
    };
}

/// Accumulates shaded samples of one frame and resolves them to an image.
#[derive(Debug, Clone)]
pub struct Film {
    width: u32,
    height: u32,
    spp: u32,
    filter: PixelFilter,
    background: Vec3,
    positions: Vec<Vec2>,
    /// Every slot's stratum centre, where [`Film::clear`] puts it back.
    centres: Vec<Vec2>,
    /// Colours, planar per pixel: pixel `p`'s reds at `colors[3·spp·p..][..spp]`, then its
    /// greens, then its blues.
    colors: Vec<f32>,
    /// The Gaussian's per-pixel records (its samples' tap weights and colours), kept between
    /// resolves.
    records: Vec<f32>,
    nonfinite: usize,
}

/// Pixel rows `y0..y0 + rows` of a [`Film`], written by one thread ([`Film::write_bands`]).
pub struct FilmBand<'a> {
    width: u32,
    spp: u32,
    y0: u32,
    rows: u32,
    positions: &'a mut [Vec2],
    colors: &'a mut [f32],
    nonfinite: usize,
}

/// A screen tile's sample slots in the film's layout (see the module doc): for each of its
/// pixels, row by row, the `spp` positions, then the planar colours. Made by
/// [`Film::block`] with every slot background at its stratum centre, filled by one thread
/// ([`FilmBlock::set`]), stored by [`FilmBand::write_block`].
#[derive(Debug, Clone, Default)]
pub struct FilmBlock {
    rect: Option<TileRect>,
    spp: usize,
    positions: Vec<Vec2>,
    colors: Vec<f32>,
    nonfinite: usize,
}

impl FilmBlock {
    /// Bytes a slot of a block holds: its position and its three colour floats.
    pub const SLOT_BYTES: usize = std::mem::size_of::<Vec2>() + 3 * std::mem::size_of::<f32>();

    /// Store sample `k` of pixel (x, y): its position and colour (a non-finite colour is
    /// stored black and counted). Returns `false` (and stores nothing) if the tile has no such
    /// sample.
    #[inline]
    pub fn set_sample(&mut self, x: u32, y: u32, k: u32, film: Vec2, color: Vec3) -> bool {
        let Some(r) = self.rect else {
            return false;
        };
        if !(r.x0..r.x1).contains(&x) || !(r.y0..r.y1).contains(&y) || k as usize >= self.spp {
            return false;
        }
        let pixel = ((y - r.y0) * r.width() + (x - r.x0)) as usize;
        let (positions, colors) = (&mut self.positions, &mut self.colors);
        let nonfinite = store_slot(positions, colors, self.spp, pixel, k as usize, film, color);
        self.nonfinite += usize::from(nonfinite);
        true
    }
}

/// Store sample `k` of pixel `pixel` in the film's layout (`positions` a slot per sample,
/// `colors` planar per pixel): the position where it is finite, the colour, or black for a
/// non-finite one. Returns whether the colour was non-finite. The slot is one of
/// `positions`'. (Pixel and sample, not the slot: a slot's pixel would take a division per
/// sample.)
#[inline(always)]
fn store_slot(
    positions: &mut [Vec2],
    colors: &mut [f32],
    spp: usize,
    pixel: usize,
    k: usize,
    film: Vec2,
    color: Vec3,
) -> bool {
    if film.is_finite() {
        positions[pixel * spp + k] = film;
    }
    let finite = color.is_finite();
    let color = if finite { color } else { Vec3::ZERO };
    let at = 3 * spp * pixel + k;
    let c = &mut colors[at..=at + 2 * spp];
    (c[0], c[spp], c[2 * spp]) = (color.x, color.y, color.z);
    !finite
}

impl FilmBand<'_> {
    /// Store a tile's block: its rows that lie in this band, whole (the rest of the band is
    /// untouched). A block of another film's width or spp is not stored (returns `false`).
    pub fn write_block(&mut self, block: &FilmBlock) -> bool {
        let Some(r) = block.rect else {
            return true;
        };
        let spp = self.spp as usize;
        if block.spp != spp || r.x1 > self.width || r.x0 >= r.x1 {
            return false;
        }
        let w = r.width() as usize;
        let rows = r.y0.max(self.y0)..r.y1.min(self.y0 + self.rows);
        for y in rows {
            let from = (y - r.y0) as usize * w;
            let to = ((y - self.y0) * self.width + r.x0) as usize;
            self.positions[to * spp..(to + w) * spp]
                .copy_from_slice(&block.positions[from * spp..(from + w) * spp]);
            self.colors[3 * spp * to..3 * spp * (to + w)]
                .copy_from_slice(&block.colors[3 * spp * from..3 * spp * (from + w)]);
        }
        self.nonfinite += block.nonfinite;
        true
    }

    /// [`Film::set_sample`] within this band: `false` (and nothing stored) for a slot
    /// outside it.
    #[inline]
    pub fn set_sample(&mut self, x: u32, y: u32, k: u32, film: Vec2, color: Vec3) -> bool {
        if x >= self.width || !(self.y0..self.y0 + self.rows).contains(&y) || k >= self.spp {
            return false;
        }
        let (pixel, spp) = (((y - self.y0) * self.width + x) as usize, self.spp as usize);
        let nonfinite = store_slot(
            self.positions,
            self.colors,
            spp,
            pixel,
            k as usize,
            film,
            color,
        );
        self.nonfinite += usize::from(nonfinite);
        true
    }
}

impl Film {
    /// Check a film's settings without allocating it: size at least 1×1, `spp` a perfect square
    /// in 1..=256, a Gaussian's radius in (0, 8] and σ positive.
    pub fn check(width: u32, height: u32, spp: u32, filter: PixelFilter) -> Result<(), FilmError> {
        if width == 0 || height == 0 {
            return Err(FilmError::EmptyImage { width, height });
        }
        stratum_count(spp).ok_or(FilmError::BadSpp(spp))?;
        if let PixelFilter::Gaussian { radius, sigma } = filter {
            if !(radius.is_finite() && radius > 0.0 && radius <= 8.0) {
                return Err(FilmError::BadFilterRadius(radius));
            }
            if !(sigma.is_finite() && sigma > 0.0) {
                return Err(FilmError::BadFilterRadius(sigma));
            }
        }
        Ok(())
    }

    /// Bytes a film of these settings holds at its peak (while [`resolve`](Self::resolve)
    /// runs): per sample slot its position, stratum centre and colour, and for the Gaussian
    /// its record (filter weights and a copy of the colour), per pixel the image.
    pub fn peak_bytes(width: u32, height: u32, spp: u32, filter: PixelFilter) -> u64 {
        let pixels = width as u64 * height as u64;
        let record = match filter {
            PixelFilter::Box => 0,
            PixelFilter::Gaussian { radius, .. } => (2 * gaussian_taps(radius) as u64 + 3) * 4,
        };
        let slot = (2 * std::mem::size_of::<Vec2>() + std::mem::size_of::<Vec3>()) as u64 + record;
        pixels * (spp as u64 * slot + std::mem::size_of::<Vec3>() as u64)
    }

    /// A film of `width × height` pixels with `spp` samples each (see [`check`](Self::check)).
    pub fn new(
        width: u32,
        height: u32,
        spp: u32,
        filter: PixelFilter,
        background: Vec3,
    ) -> Result<Self, FilmError> {
        Self::check(width, height, spp, filter)?;
        let strata = stratum_count(spp).ok_or(FilmError::BadSpp(spp))?;
        let background = if background.is_finite() {
            background
        } else {
            Vec3::ZERO
        };
        let slots = (width as usize) * (height as usize) * spp as usize;
        let mut positions = Vec::with_capacity(slots);
        for y in 0..height {
            for x in 0..width {
                for k in 0..spp {
                    positions.push(sample_position(x, y, k, strata, 0, false));
                }
            }
        }
        Ok(Self {
            width,
            height,
            spp,
            filter,
            background,
            centres: positions.clone(),
            positions,
            colors: background_pixel(background, spp).repeat((width * height) as usize),
            records: Vec::new(),
            nonfinite: 0,
        })
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Samples per pixel.
    pub fn spp(&self) -> u32 {
        self.spp
    }

    /// The background colour.
    pub fn background(&self) -> Vec3 {
        self.background
    }

    /// Number of non-finite colours replaced by black so far.
    pub fn nonfinite_samples(&self) -> usize {
        self.nonfinite
    }

    /// A block for the tile `rect` (clamped to the film), every slot background at its
    /// stratum centre.
    pub fn block(&self, rect: TileRect) -> FilmBlock {
        let rect = TileRect {
            x1: rect.x1.min(self.width),
            y1: rect.y1.min(self.height),
            ..rect
        };
        if rect.x0 >= rect.x1 || rect.y0 >= rect.y1 {
            return FilmBlock::default();
        }
        let (spp, w) = (self.spp as usize, rect.width() as usize);
        let mut positions = Vec::with_capacity(rect.pixel_count() * spp);
        for y in rect.y0..rect.y1 {
            let at = (y * self.width + rect.x0) as usize * spp;
            positions.extend_from_slice(&self.centres[at..at + w * spp]);
        }
        FilmBlock {
            rect: Some(rect),
            spp,
            positions,
            colors: background_pixel(self.background, self.spp).repeat(rect.pixel_count()),
            nonfinite: 0,
        }
    }

    /// Resets every slot to background at its stratum centre.
    pub fn clear(&mut self) {
        let bg = background_pixel(self.background, self.spp);
        self.colors
            .chunks_exact_mut(bg.len())
            .for_each(|c| c.copy_from_slice(&bg));
        self.positions.copy_from_slice(&self.centres);
        self.nonfinite = 0;
    }

    /// Stores the colour of sample `k` of pixel (x, y) at film position `film`.
    /// Returns `false` (and stores nothing) if the slot does not exist.
    #[inline]
    pub fn set_sample(&mut self, x: u32, y: u32, k: u32, film: Vec2, color: Vec3) -> bool {
        let (width, spp) = (self.width, self.spp);
        let mut band = FilmBand {
            width,
            spp,
            y0: 0,
            rows: self.height,
            positions: &mut self.positions,
            colors: &mut self.colors,
            nonfinite: 0,
        };
        let stored = band.set_sample(x, y, k, film, color);
        self.nonfinite += band.nonfinite;
        stored
    }

    /// Writes the film in parallel, in bands of `rows` pixel rows (the last may be shorter):
    /// `write(b, band)` is called once for band `b` (rows `b·rows..`), each band from one
    /// thread. Slots are disjoint between bands, so the result does not depend on the order.
    pub fn write_bands(&mut self, rows: u32, write: impl Fn(usize, &mut FilmBand<'_>) + Sync) {
        let (width, height, spp) = (self.width, self.height, self.spp);
        let rows = rows.max(1);
        let slots = (width * rows * spp) as usize;
        self.nonfinite += self
            .positions
            .par_chunks_mut(slots)
            .zip(self.colors.par_chunks_mut(3 * slots))
            .enumerate()
            .map(|(b, (positions, colors))| {
                let y0 = b as u32 * rows;
                let mut band = FilmBand {
                    width,
                    spp,
                    y0,
                    rows: rows.min(height - y0),
                    positions,
                    colors,
                    nonfinite: 0,
                };
                write(b, &mut band);
                band.nonfinite
            })
            .sum::<usize>();
    }

    /// Stores a whole tile: `colors[i]` is the colour of `tile.samples[i]`. Uncovered samples
    /// (`hit == None`) get the background regardless of `colors`. Extra colours are ignored;
    /// missing ones leave their slots unchanged.
    pub fn add_tile(&mut self, tile: &TileSamples, colors: &[Vec3]) {
        for (s, &c) in tile.samples.iter().zip(colors) {
            let c = if s.hit.is_some() { c } else { self.background };
            self.set_sample(s.x, s.y, s.index, s.film, c);
        }
    }

    /// Stores a whole tile, colouring covered samples with `shade` and the rest with background.
    pub fn add_tile_with(&mut self, tile: &TileSamples, mut shade: impl FnMut(&VisSample) -> Vec3) {
        for s in &tile.samples {
            let c = if s.hit.is_some() {
                shade(s)
            } else {
                self.background
            };
            self.set_sample(s.x, s.y, s.index, s.film, c);
        }
    }

    /// Reconstructs the image with the pixel filter (deterministic gather, parallel over rows).
    pub fn resolve(&mut self) -> Image {
        let (w, h) = (self.width as usize, self.height as usize);
        let spp = self.spp as usize;
        let mut pixels = vec![Vec3::ZERO; w * h];
        match self.filter {
            PixelFilter::Box => {
                let sum = |c: &[f32]| c.iter().fold(0.0, |s, &v| s + v);
                pixels.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
                    let colors = self.colors[3 * spp * y * w..].chunks_exact(3 * spp);
                    for (out, c) in row.iter_mut().zip(colors) {
                        let (r, g, b) = (&c[..spp], &c[spp..2 * spp], &c[2 * spp..]);
                        *out = Vec3::new(sum(r), sum(g), sum(b)) / spp as f32;
                    }
                });
            }
            // The default shape as constants, so its loops unroll.
            PixelFilter::Gaussian { radius, sigma } => match (spp, gaussian_taps(radius)) {
                (4, 3) => self.resolve_gaussian(Default4x3, radius, sigma, &mut pixels),
                (spp, taps) => {
                    let shape = AnyShape { spp, taps };
                    self.resolve_gaussian(shape, radius, sigma, &mut pixels)
                }
            },
        }
        // Length is width·height by construction.
        Image::from_pixels(self.width, self.height, pixels)
            .unwrap_or_else(|_| Image::filled(1, 1, self.background))
    }

    /// [`Film::resolve`] with the Gaussian, for a film of this `shape` (see the module doc).
    fn resolve_gaussian(
        &mut self,
        shape: impl GaussianShape,
        radius: f32,
        sigma: f32,
        pixels: &mut [Vec3],
    ) {
        let (w, h) = (self.width as usize, self.height as usize);
        let (spp, taps) = (shape.spp(), shape.taps());
        // Pass 1: each pixel's record: its samples' separable weights towards the pixel
        // columns and rows they reach (2·reach + 1 taps per axis), so pass 2 needs no
        // exp(), then its planar colours. A sample lies in its own pixel, so its taps
        // are a function of its offset f ∈ [0, 1] there: `rows[j]` holds every tap's g
        // at f = j/TABLE, and one index and lerp per axis gives them all (error ~1e-6).
        const TABLE: usize = 1024;
        let (reach, record) = (taps / 2, shape.record());
        let inv = -0.5 / (sigma * sigma);
        let floor = (radius * radius * inv).exp();
        let g = |t: f32| {
            if t.abs() < radius {
                ((t * t * inv).exp() - floor).max(0.0)
            } else {
                0.0
            }
        };
        let table: Vec<f32> = (0..=TABLE)
            .flat_map(|j| {
                let f = j as f32 / TABLE as f32;
                (0..taps).map(move |t| g(f - (t as f32 - reach as f32 + 0.5)))
            })
            .collect();
        // The two table rows about offset `offset` and the lerp between them.
        let table = table.as_slice();
        let rows = move |offset: f32| {
            let taps = shape.taps();
            let x = offset.clamp(0.0, 1.0) * TABLE as f32;
            let i = (x as u32).min(TABLE as u32 - 1) as usize;
            let (a, b) = table[i * taps..(i + 2) * taps].split_at(taps);
            (a, b, x - i as f32)
        };
        let mut records = std::mem::take(&mut self.records);
        records.resize(w * h * record, 0.0);
        records
            .par_chunks_mut(w * record)
            .zip(self.positions.par_chunks(w * spp))
            .zip(self.colors.par_chunks(w * 3 * spp))
            .enumerate()
            .for_each(|(y, ((row, positions), colors))| {
                let (spp, taps, record) = (shape.spp(), shape.taps(), shape.record());
                let py = y as f32;
                let pixels = row.chunks_exact_mut(record).zip(
                    positions
                        .chunks_exact(spp)
                        .zip(colors.chunks_exact(3 * spp)),
                );
                for (x, (rec, (positions, colors))) in pixels.enumerate() {
                    let px = x as f32;
                    let (wx, rest) = rec.split_at_mut(taps * spp);
                    let (wy, c) = rest.split_at_mut(taps * spp);
                    for (k, p) in positions.iter().enumerate() {
                        let ((ax, bx, fx), (ay, by, fy)) = (rows(p.x - px), rows(p.y - py));
                        for t in 0..taps {
                            wx[t * spp + k] = ax[t] + (bx[t] - ax[t]) * fx;
                            wy[t * spp + k] = ay[t] + (by[t] - ay[t]) * fy;
                        }
                    }
                    c.copy_from_slice(colors);
                }
            });
        // Pass 2: gather, neighbours and samples in a fixed order. The neighbours of one
        // row are contiguous records; a sample's weight towards this pixel is its tap
        // `tx` across times its tap `ty` down, four samples at a time into four partial
        // sums per channel (`part[c]`, lane `k mod 4`) and of the weights (`part[3]`).
        let hsum = |v: Vec4| (v.x + v.y) + (v.z + v.w);
        let gather = |part: &mut [Vec4; 4], rec: &[f32], tx: usize, ty: usize| {
            let (spp, taps) = (shape.spp(), shape.taps());
            let (wx, wy) = (&rec[tx * spp..][..spp], &rec[ty * spp..][..spp]);
            let c = &rec[2 * taps * spp..][..3 * spp];
            let (r, g, b) = (&c[..spp], &c[spp..2 * spp], &c[2 * spp..]);
            fn q(s: &[f32]) -> std::slice::ChunksExact<'_, f32> {
                s.chunks_exact(4)
            }
            let quads = q(wx).zip(q(wy)).zip(q(r).zip(q(g)).zip(q(b)));
            let rest = q(wx).remainder().iter().zip(q(wy).remainder());
            let rest_c = q(r)
                .remainder()
                .iter()
                .zip(q(g).remainder())
                .zip(q(b).remainder());
            for ((a, b), ((r, g), bl)) in rest.zip(rest_c) {
                let wgt = a * b;
                part[0].x += r * wgt;
                part[1].x += g * wgt;
                part[2].x += bl * wgt;
                part[3].x += wgt;
            }
            for ((a, b), ((r, g), bl)) in quads {
                let wgt = Vec4::from_slice(a) * Vec4::from_slice(b);
                part[0] += Vec4::from_slice(r) * wgt;
                part[1] += Vec4::from_slice(g) * wgt;
                part[2] += Vec4::from_slice(bl) * wgt;
                part[3] += wgt;
            }
        };
        pixels.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
            let (taps, record) = (shape.taps(), shape.record());
            let reach = taps / 2;
            for (x, out) in row.iter_mut().enumerate() {
                let (x0, x1) = (x.saturating_sub(reach), (x + reach).min(w - 1));
                let mut part = [Vec4::ZERO; 4];
                for ny in y.saturating_sub(reach)..=(y + reach).min(h - 1) {
                    let ty = taps + y + reach - ny;
                    let (p0, p1) = (ny * w + x0, ny * w + x1 + 1);
                    let recs = records[p0 * record..p1 * record].chunks_exact(record);
                    for (nx, rec) in (x0..).zip(recs) {
                        // Taps of pixel (x, y) as seen from the samples of (nx, ny).
                        gather(&mut part, rec, x + reach - nx, ty);
                    }
                }
                let weight = hsum(part[3]);
                *out = if weight > 0.0 {
                    Vec3::new(hsum(part[0]), hsum(part[1]), hsum(part[2])) / weight
                } else {
                    self.background
                };
            }
        });
        self.records = records;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_samples_give_a_constant_image_for_every_filter() {
        for filter in [
            PixelFilter::Box,
            PixelFilter::GAUSSIAN,
            PixelFilter::Gaussian {
                radius: 2.5,
                sigma: 1.0,
            },
        ] {
            let mut film = Film::new(9, 7, 4, filter, Vec3::new(0.2, 0.4, 0.6)).unwrap();
            let img = film.resolve();
            assert!(img
                .pixels()
                .iter()
                .all(|c| (*c - Vec3::new(0.2, 0.4, 0.6)).length() < 1e-5));
            for y in 0..7 {
                for x in 0..9 {
                    for k in 0..4 {
                        let p = sample_position(x, y, k, 2, 3, true);
                        assert!(film.set_sample(x, y, k, p, Vec3::ONE));
                    }
                }
            }
            assert!(film
                .resolve()
                .pixels()
                .iter()
                .all(|c| (*c - Vec3::ONE).length() < 1e-5));
        }
    }

    #[test]
    fn box_is_the_mean_and_gaussian_spreads_to_neighbours() {
        let mut film = Film::new(5, 5, 4, PixelFilter::Box, Vec3::ZERO).unwrap();
        film.set_sample(2, 2, 0, Vec2::new(2.25, 2.25), Vec3::ONE * 4.0);
        let img = film.resolve();
        assert!((img.get(2, 2) - Vec3::ONE).length() < 1e-6);
        assert_eq!(img.get(1, 2), Vec3::ZERO);

        let mut film = Film::new(5, 5, 4, PixelFilter::GAUSSIAN, Vec3::ZERO).unwrap();
        film.set_sample(2, 2, 0, Vec2::new(2.25, 2.25), Vec3::ONE);
        let img = film.resolve();
        assert!(img.get(1, 2).x > 0.0 && img.get(1, 2).x < img.get(2, 2).x);
        // Symmetric neighbours see the same weight (the sample is at (2.25, 2.25)).
        assert!((img.get(1, 2) - img.get(2, 1)).length() < 1e-6);
        assert_eq!(img.get(4, 2), Vec3::ZERO);
    }

    #[test]
    fn invalid_input_is_rejected_or_ignored() {
        assert!(Film::new(0, 4, 4, PixelFilter::Box, Vec3::ZERO).is_err());
        assert!(Film::new(4, 4, 5, PixelFilter::Box, Vec3::ZERO).is_err());
        assert!(Film::new(
            4,
            4,
            4,
            PixelFilter::Gaussian {
                radius: 0.0,
                sigma: 0.5
            },
            Vec3::ZERO
        )
        .is_err());
        let mut film = Film::new(2, 2, 1, PixelFilter::Box, Vec3::ZERO).unwrap();
        assert!(!film.set_sample(2, 0, 0, Vec2::ZERO, Vec3::ONE));
        assert!(!film.set_sample(0, 0, 1, Vec2::ZERO, Vec3::ONE));
        assert!(film.set_sample(0, 0, 0, Vec2::new(0.5, 0.5), Vec3::NAN));
        assert_eq!(film.nonfinite_samples(), 1);
        assert_eq!(film.resolve().get(0, 0), Vec3::ZERO);
        film.clear();
        assert_eq!(film.nonfinite_samples(), 0);
    }

    #[test]
    fn bands_write_what_set_sample_writes() {
        // 7 rows in bands of 3 (the last short), one sample non-finite, one out of its band.
        let (w, h, spp) = (5u32, 7u32, 4u32);
        let sample = |x: u32, y: u32, k: u32| {
            let c = Vec3::new(x as f32, y as f32, k as f32);
            let c = if (x, y, k) == (2, 4, 1) { Vec3::NAN } else { c };
            (sample_position(x, y, k, 2, 3, true), c)
        };
        let mut one = Film::new(w, h, spp, PixelFilter::GAUSSIAN, Vec3::ONE).unwrap();
        let mut banded = one.clone();
        for (y, x, k) in
            (0..h).flat_map(|y| (0..w).flat_map(move |x| (0..spp).map(move |k| (y, x, k))))
        {
            let (p, c) = sample(x, y, k);
            assert!(one.set_sample(x, y, k, p, c));
        }
        banded.write_bands(3, |b, band| {
            let rows = b as u32 * 3..(b as u32 * 3 + 3).min(h);
            for (y, x, k) in
                rows.flat_map(|y| (0..w).flat_map(move |x| (0..spp).map(move |k| (y, x, k))))
            {
                let (p, c) = sample(x, y, k);
                assert!(band.set_sample(x, y, k, p, c));
            }
            // A row of another band is refused.
            assert!(!band.set_sample(0, (b as u32 * 3 + 3) % h, 0, Vec2::ZERO, Vec3::ZERO));
        });
        assert_eq!(banded.nonfinite_samples(), 1);
        assert_eq!(one.nonfinite_samples(), 1);
        assert_eq!(banded.resolve(), one.resolve());
    }

    #[test]
    fn blocks_write_what_set_sample_writes_on_a_cleared_film() {
        // 11×7 pixels in tiles of 4 (edge tiles clipped), bands of 4 rows; every third slot
        // shaded, one of them non-finite; the film written before, so only blocks clear it.
        let (w, h, spp, ts) = (11u32, 7u32, 4u32, 4u32);
        let shaded = |x: u32, y: u32, k: u32| {
            let p = sample_position(x, y, k, 2, 5, true);
            let c = Vec3::new(x as f32, y as f32 * 0.5, k as f32 * 0.25);
            let c = if (x, y, k) == (9, 5, 2) { Vec3::NAN } else { c };
            ((x + 2 * y + k) % 3 == 0).then_some((p, c))
        };
        let bg = Vec3::new(0.3, 0.2, 0.1);
        let mut one = Film::new(w, h, spp, PixelFilter::GAUSSIAN, bg).unwrap();
        let mut blocked = one.clone();
        for film in [&mut one, &mut blocked] {
            for (x, y) in (0..h).flat_map(|y| (0..w).map(move |x| (x, y))) {
                film.set_sample(x, y, 0, Vec2::new(x as f32, y as f32), Vec3::splat(9.0));
            }
        }
        one.clear();
        let mut blocks = Vec::new();
        for ty in 0..h.div_ceil(ts) {
            for tx in 0..w.div_ceil(ts) {
                let rect = TileRect {
                    x0: tx * ts,
                    y0: ty * ts,
                    x1: (tx + 1) * ts,
                    y1: (ty + 1) * ts,
                };
                let mut b = blocked.block(rect);
                let (x1, y1) = (((tx + 1) * ts).min(w), ((ty + 1) * ts).min(h));
                for (y, x) in (rect.y0..y1).flat_map(|y| (rect.x0..x1).map(move |x| (y, x))) {
                    for k in 0..spp {
                        if let Some((p, c)) = shaded(x, y, k) {
                            assert!(b.set_sample(x, y, k, p, c));
                            assert!(one.set_sample(x, y, k, p, c));
                        }
                    }
                }
                // Outside the tile (past the film's edge too), and past its samples.
                assert!(!b.set_sample(x1, rect.y0, 0, Vec2::ZERO, bg));
                assert!(!b.set_sample(rect.x0, y1, 0, Vec2::ZERO, bg));
                assert!(!b.set_sample(rect.x0, rect.y0, spp, Vec2::ZERO, bg));
                blocks.push(b);
            }
        }
        let per_row = w.div_ceil(ts) as usize;
        blocked.write_bands(ts, |b, band| {
            for block in blocks.chunks(per_row).nth(b).unwrap_or_default() {
                assert!(band.write_block(block));
            }
        });
        assert_eq!(blocked.nonfinite_samples(), 1);
        assert_eq!(blocked.positions, one.positions);
        assert_eq!(blocked.colors, one.colors);
        assert_eq!(blocked.resolve(), one.resolve());
    }

    #[test]
    fn a_cleared_film_resolves_like_a_new_one() {
        // The renderer keeps one film across frames: a frame must not see the one before.
        let filter = PixelFilter::GAUSSIAN;
        let bg = Vec3::new(0.1, 0.2, 0.3);
        let mut kept = Film::new(13, 6, 4, filter, bg).unwrap();
        let shade = |film: &mut Film, seed: u64, every: u32| {
            for y in 0..6 {
                for x in 0..13 {
                    for k in (0..4).filter(|k| (x + y + k) % every == 0) {
                        let p = sample_position(x, y, k, 2, seed, true);
                        film.set_sample(x, y, k, p, Vec3::new(p.x * 0.1, p.y * 0.2, k as f32));
                    }
                }
            }
        };
        shade(&mut kept, 1, 1);
        let _ = kept.resolve();
        kept.clear();
        shade(&mut kept, 2, 3);
        let mut fresh = Film::new(13, 6, 4, filter, bg).unwrap();
        shade(&mut fresh, 2, 3);
        assert_eq!(kept.resolve(), fresh.resolve());
    }

    /// Direct evaluation of the filter formula for one pixel (the reference for `resolve`).
    fn reference_pixel(film: &Film, x: u32, y: u32, radius: f32, sigma: f32) -> Vec3 {
        let g = |t: f32| {
            let e = |d: f32| (-d * d / (2.0 * sigma * sigma)).exp();
            (e(t) - e(radius)).max(0.0)
        };
        let centre = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
        let (mut sum, mut weight) = (Vec3::ZERO, 0.0);
        let spp = film.spp as usize;
        for (slot, p) in film.positions.iter().enumerate() {
            let d = *p - centre;
            if d.x.abs() < radius && d.y.abs() < radius {
                let w = g(d.x) * g(d.y);
                let c = &film.colors[3 * (slot - slot % spp) + slot % spp..];
                sum += Vec3::new(c[0], c[spp], c[2 * spp]) * w;
                weight += w;
            }
        }
        sum / weight
    }

    /// For every sample count, with and without samples past the last four of a pixel, and
    /// both shapes: the default (4 spp, radius 1.5: constants in the passes) and any other.
    #[test]
    fn gaussian_resolve_matches_the_direct_formula_and_ignores_threads() {
        for spp in [1, 4, 9, 16] {
            for (radius, sigma) in [(1.5, 0.5), (2.2, 0.8)] {
                gaussian_resolve_matches_the_direct_formula(spp, radius, sigma);
            }
        }
    }

    fn gaussian_resolve_matches_the_direct_formula(spp: u32, radius: f32, sigma: f32) {
        let filter = PixelFilter::Gaussian { radius, sigma };
        let mut film = Film::new(11, 9, spp, filter, Vec3::ZERO).unwrap();
        let strata = stratum_count(spp).unwrap();
        for y in 0..9 {
            for x in 0..11 {
                for k in 0..spp {
                    let p = sample_position(x, y, k, strata, 9, true);
                    let c = Vec3::new(
                        p.x.sin().abs(),
                        (p.y * 0.7).cos().abs(),
                        ((x + y + k) % 3) as f32,
                    );
                    film.set_sample(x, y, k, p, c);
                }
            }
        }
        let img = film.resolve();
        for (x, y) in (0..9).flat_map(|y| (0..11).map(move |x| (x, y))) {
            let r = reference_pixel(&film, x, y, radius, sigma);
            assert!(
                (img.get(x, y) - r).length() < 1e-5,
                "spp {spp} radius {radius} ({x},{y}): {} vs {r}",
                img.get(x, y)
            );
        }
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        assert_eq!(one.install(|| film.resolve()), img);
    }
}
