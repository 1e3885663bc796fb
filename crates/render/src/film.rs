//! The film: shaded sample colours → filtered pixels.
//!
//! Owns [`Film`], [`FilmBand`] and [`PixelFilter`]. The film keeps every sample slot of the frame (position and
//! colour, `width·height·spp` slots, slot `(y·width + x)·spp + k`), initialized to the
//! background colour at stratum centres, so a slot nobody shades shows background.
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
//!   takes a pixel's samples four at a time into four partial sums.
//!
//! Non-finite sample colours are replaced by black and counted ([`Film::nonfinite_samples`]).
//!
//! Samples are stored one by one ([`Film::set_sample`]) or, from many threads, in bands of
//! pixel rows ([`Film::write_bands`], [`FilmBand`]: the renderer writes each row of screen tiles
//! from one thread); every slot belongs to one band, so the film is the same either way.
//!
//! A film is meant to be kept across frames ([`Film::clear`] between them): it keeps its slots
//! and the Gaussian's weight scratch, so a frame allocates (and page-faults) nothing.

use glam::{Vec2, Vec3, Vec4};
use rayon::prelude::*;

use crate::error::FilmError;
use crate::image::Image;
use crate::raster::{sample_position, stratum_count, TileSamples, VisSample};

/// Pixel columns (and rows) a sample of a Gaussian of `radius` reaches: 2·reach + 1.
fn gaussian_taps(radius: f32) -> usize {
    2 * (radius - 0.5).ceil().max(0.0) as usize + 1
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
    /// Colours as `(r, g, b, 1)`: a weighted sum of them carries its weight sum in `w`.
    colors: Vec<Vec4>,
    /// The Gaussian's per-slot weights, kept between resolves.
    weights: Vec<f32>,
    nonfinite: usize,
}

/// Pixel rows `y0..y0 + rows` of a [`Film`], written by one thread ([`Film::write_bands`]).
pub struct FilmBand<'a> {
    width: u32,
    spp: u32,
    y0: u32,
    rows: u32,
    positions: &'a mut [Vec2],
    colors: &'a mut [Vec4],
    nonfinite: usize,
}

impl FilmBand<'_> {
    /// [`Film::set_sample`] within this band: `false` (and nothing stored) for a slot
    /// outside it.
    #[inline]
    pub fn set_sample(&mut self, x: u32, y: u32, k: u32, film: Vec2, color: Vec3) -> bool {
        if x >= self.width || !(self.y0..self.y0 + self.rows).contains(&y) || k >= self.spp {
            return false;
        }
        let slot = (((y - self.y0) * self.width + x) * self.spp + k) as usize;
        if film.is_finite() {
            self.positions[slot] = film;
        }
        self.colors[slot] = if color.is_finite() {
            color.extend(1.0)
        } else {
            self.nonfinite += 1;
            Vec4::W
        };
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
    /// runs): per sample slot its position, stratum centre, colour and filter weights, per
    /// pixel the image.
    pub fn peak_bytes(width: u32, height: u32, spp: u32, filter: PixelFilter) -> u64 {
        let pixels = width as u64 * height as u64;
        let weights = match filter {
            PixelFilter::Box => 0,
            PixelFilter::Gaussian { radius, .. } => 2 * gaussian_taps(radius) as u64 * 4,
        };
        let slot = (2 * std::mem::size_of::<Vec2>() + std::mem::size_of::<Vec4>()) as u64 + weights;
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
            colors: vec![background.extend(1.0); slots],
            weights: Vec::new(),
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

    /// Resets every slot to background at its stratum centre.
    pub fn clear(&mut self) {
        let bg = self.background.extend(1.0);
        self.colors.iter_mut().for_each(|c| *c = bg);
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
            .zip(self.colors.par_chunks_mut(slots))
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
                pixels.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
                    for (x, out) in row.iter_mut().enumerate() {
                        let base = (y * w + x) * spp;
                        let sum: Vec4 = self.colors[base..base + spp].iter().copied().sum();
                        *out = sum.truncate() / spp as f32;
                    }
                });
            }
            PixelFilter::Gaussian { radius, sigma } => {
                // Pass 1: each sample's separable weights towards the pixel columns and rows it
                // reaches (2·reach + 1 taps per axis), so pass 2 needs no exp(). A sample lies
                // in its own pixel, so its taps are a function of its offset f ∈ [0, 1] there:
                // `rows[j]` holds every tap's g at f = j/TABLE, and one index and lerp per axis
                // gives them all (error ~1e-6).
                const TABLE: usize = 1024;
                let taps = gaussian_taps(radius);
                let reach = taps / 2;
                let stride = 2 * taps;
                let inv = -0.5 / (sigma * sigma);
                let floor = (radius * radius * inv).exp();
                let g = |t: f32| {
                    if t.abs() < radius {
                        ((t * t * inv).exp() - floor).max(0.0)
                    } else {
                        0.0
                    }
                };
                let rows: Vec<f32> = (0..=TABLE)
                    .flat_map(|j| {
                        let f = j as f32 / TABLE as f32;
                        (0..taps).map(move |t| g(f - (t as f32 - reach as f32 + 0.5)))
                    })
                    .collect();
                // Writes sample k's taps at offset `offset` into `out[t·spp + k]`.
                let lerp_taps = |offset: f32, out: &mut [f32], k: usize| {
                    let x = offset.clamp(0.0, 1.0) * TABLE as f32;
                    let i = (x as usize).min(TABLE - 1);
                    let f = x - i as f32;
                    let (a, b) = (&rows[i * taps..][..taps], &rows[(i + 1) * taps..][..taps]);
                    for t in 0..taps {
                        out[t * spp + k] = a[t] + (b[t] - a[t]) * f;
                    }
                };
                let mut weights = std::mem::take(&mut self.weights);
                weights.resize(self.positions.len() * stride, 0.0);
                weights
                    .par_chunks_mut(w * spp * stride)
                    .zip(self.positions.par_chunks(w * spp))
                    .enumerate()
                    .for_each(|(y, (row, positions))| {
                        let py = y as f32;
                        let pixels = row
                            .chunks_exact_mut(spp * stride)
                            .zip(positions.chunks_exact(spp));
                        for (x, (block, positions)) in pixels.enumerate() {
                            let px = x as f32;
                            let (wx, wy) = block.split_at_mut(taps * spp);
                            for (k, p) in positions.iter().enumerate() {
                                lerp_taps(p.x - px, wx, k);
                                lerp_taps(p.y - py, wy, k);
                            }
                        }
                    });
                // Pass 2: gather, neighbours and samples in a fixed order. The neighbours of one
                // row are contiguous slots; a sample's weight towards this pixel is its tap
                // `tx` across times its tap `ty` down, four samples at a time into four partial
                // sums (the sum's `w` is the weight sum).
                pixels.par_chunks_mut(w).enumerate().for_each(|(y, row)| {
                    for (x, out) in row.iter_mut().enumerate() {
                        let (x0, x1) = (x.saturating_sub(reach), (x + reach).min(w - 1));
                        let mut part = [Vec4::ZERO; 4];
                        for ny in y.saturating_sub(reach)..=(y + reach).min(h - 1) {
                            let ty = taps + y + reach - ny;
                            let (s0, s1) = ((ny * w + x0) * spp, (ny * w + x1 + 1) * spp);
                            let blocks =
                                weights[s0 * stride..s1 * stride].chunks_exact(spp * stride);
                            let colors = self.colors[s0..s1].chunks_exact(spp);
                            for (nx, (block, colors)) in (x0..).zip(blocks.zip(colors)) {
                                // Taps of pixel (x, y) as seen from the samples of (nx, ny).
                                let tx = x + reach - nx;
                                let wx = block[tx * spp..][..spp].chunks_exact(4);
                                let wy = block[ty * spp..][..spp].chunks_exact(4);
                                let c4 = colors.chunks_exact(4);
                                let rest = wx.remainder().iter().zip(wy.remainder());
                                for (c, (a, b)) in c4.remainder().iter().zip(rest) {
                                    part[0] += *c * (a * b);
                                }
                                for (c, (a, b)) in c4.zip(wx.zip(wy)) {
                                    let wgt = Vec4::from_slice(a) * Vec4::from_slice(b);
                                    part[0] += c[0] * wgt.x;
                                    part[1] += c[1] * wgt.y;
                                    part[2] += c[2] * wgt.z;
                                    part[3] += c[3] * wgt.w;
                                }
                            }
                        }
                        let sum = (part[0] + part[1]) + (part[2] + part[3]);
                        *out = if sum.w > 0.0 {
                            sum.truncate() / sum.w
                        } else {
                            self.background
                        };
                    }
                });
                self.weights = weights;
            }
        }
        // Length is width·height by construction.
        Image::from_pixels(self.width, self.height, pixels)
            .unwrap_or_else(|_| Image::filled(1, 1, self.background))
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
        for (p, c) in film.positions.iter().zip(&film.colors) {
            let d = *p - centre;
            if d.x.abs() < radius && d.y.abs() < radius {
                let w = g(d.x) * g(d.y);
                sum += c.truncate() * w;
                weight += w;
            }
        }
        sum / weight
    }

    #[test]
    fn gaussian_resolve_matches_the_direct_formula_and_ignores_threads() {
        let (radius, sigma) = (2.2, 0.8);
        let filter = PixelFilter::Gaussian { radius, sigma };
        let mut film = Film::new(11, 9, 4, filter, Vec3::ZERO).unwrap();
        for y in 0..9 {
            for x in 0..11 {
                for k in 0..4 {
                    let p = sample_position(x, y, k, 2, 9, true);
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
                "({x},{y}): {} vs {r}",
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
