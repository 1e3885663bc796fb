//! Conservative row spans: the pixels of one row of a triangle's bounding box that can hold a
//! covered sample, so that the coverage loop tests only those.
//!
//! Owns [`RowSpans`]. A pixel is left out only where some edge function is provably negative at
//! every position of the pixel, as the coverage test computes it: the sample's `λₖ < 0` rejects it
//! whatever the top-left rule says, so the visibility buffer is the same, bit for bit, as testing
//! every pixel of the bounding box.
//!
//! Bound. Over pixel `px` of row `y` (positions in `[px, px+1] × [y, y+1]`, corners included),
//! `λ = a·x + b·y + c ≤ a·x̂ + b·ŷ + c`, with `ŷ` the row's bottom if `b > 0` else its top, and
//! `x̂` the pixel's right side if `a > 0` else its left. With `n = −m − b·ŷ − c` the pixel is out
//! if `a·x̂ < n`: for `a > 0`, `px + 1 < t`; for `a < 0`, `px > t`, where `t = n/a`, made per row
//! as `p + q·ŷ` with `p = (−m − c)/a` and `q = −b/a`; for `a = 0`, if `n > 0`, the whole row.
//! The margin `m = 10⁻⁹·(|a|·(W+1) + |b|·(H+1) + |c|)` (W×H the image) exceeds, by six orders
//! of magnitude, the f64 rounding both of the coverage test's `λ` at any position in the image
//! and of `a·t` here, so a pixel left out has `λ < 0` as computed, at each of its samples. A NaN
//! bound (from an overflowing margin) leaves the span as it is.

use super::setup::ScreenTriangle;

/// Relative margin of the bound over the f64 rounding of `λ` (see the module doc).
const MARGIN: f64 = 1e-9;

/// Which end of a row an edge bounds: the sign of its `a`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Side {
    /// `a > 0`: pixels with `px + 1 < t` are out.
    Left,
    /// `a < 0`: pixels with `px > t` are out.
    Right,
    /// `a = 0`: the whole row is out if `t > 0` (here `t = n`).
    Flat,
}

/// One edge's bound `t = p + q·ŷ` (see the module doc).
#[derive(Debug, Clone, Copy)]
struct EdgeBound {
    side: Side,
    p: f64,
    q: f64,
    /// `ŷ` is the row's bottom (`b > 0`), else its top.
    bottom: bool,
}

/// A triangle's edges, ready to bound its rows (made once per triangle and tile).
#[derive(Debug, Clone, Copy)]
pub(crate) struct RowSpans {
    edges: [EdgeBound; 3],
}

impl RowSpans {
    /// The bounds of triangle `t`'s edges in an image of `width × height` pixels.
    pub(crate) fn new(t: &ScreenTriangle, width: u32, height: u32) -> Self {
        let (w, h) = (f64::from(width) + 1.0, f64::from(height) + 1.0);
        Self {
            edges: t.lambda.map(|l| {
                let (a, b, c) = (l.x, l.y, l.z);
                let m = MARGIN * (a.abs() * w + b.abs() * h + c.abs());
                let (side, divisor) = if a > 0.0 {
                    (Side::Left, a)
                } else if a < 0.0 {
                    (Side::Right, a)
                } else {
                    (Side::Flat, 1.0)
                };
                EdgeBound {
                    side,
                    p: (-m - c) / divisor,
                    q: -b / divisor,
                    bottom: b > 0.0,
                }
            }),
        }
    }

    /// The pixels `[lo, hi)` of `x0..x1` in row `y` that may hold a covered sample (`lo ≥ hi`:
    /// none).
    #[inline]
    pub(crate) fn row(&self, y: u32, x0: u32, x1: u32) -> (u32, u32) {
        let (mut lo, mut hi) = (i64::from(x0), i64::from(x1));
        for e in &self.edges {
            let t = e.p + e.q * f64::from(if e.bottom { y + 1 } else { y });
            // Each test is false for a NaN `t`; clamped, `t` is small and the integer
            // conversions below are exact floors and ceilings.
            match e.side {
                Side::Left if t > (lo + 1) as f64 => lo = ceil(t.min((hi + 1) as f64)) - 1,
                Side::Right if t < (hi - 1) as f64 => hi = floor(t.max((lo - 1) as f64)) + 1,
                Side::Flat if t > 0.0 => hi = lo,
                _ => {}
            }
        }
        let clamp = |v: i64| v.clamp(i64::from(x0), i64::from(x1)) as u32;
        (clamp(lo), clamp(hi))
    }
}

/// `⌈v⌉` for a finite `v` well inside the i64 range.
#[inline]
fn ceil(v: f64) -> i64 {
    let i = v as i64;
    i + i64::from((i as f64) < v)
}

/// `⌊v⌋` for a finite `v` well inside the i64 range.
#[inline]
fn floor(v: f64) -> i64 {
    let i = v as i64;
    i - i64::from((i as f64) > v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::setup::setup_triangle;
    use crate::raster::setup::tests::{camera, grid_random, vert};
    use glam::{DVec2, DVec3, Vec2, Vec3};

    #[test]
    fn pixels_outside_a_span_have_no_covered_position() {
        // Vertices on a coarse grid, so that edges pass exactly through pixel corners and
        // sample positions; positions tried include every pixel's corners and edge midpoints.
        let camera = camera();
        let mut next = grid_random(11);
        let (mut tested, mut bbox, mut covered) = (0usize, 0usize, 0usize);
        let mut out = Vec::new();
        for _ in 0..300 {
            let v = [0; 3].map(|_| {
                let (x, y) = (next(17) as f64 - 8.0, next(17) as f64 - 8.0);
                vert(
                    DVec3::new(x * 0.125, y * 0.125, -1.0 - next(3) as f64),
                    Vec2::ZERO,
                )
            });
            out.clear();
            setup_triangle(&camera, 0, 0, v, Vec3::Z, false, &mut out);
            for t in &out {
                let spans = RowSpans::new(t, camera.width, camera.height);
                let [x0, y0, x1, y1] = t.bbox;
                for y in y0..y1 {
                    let (lo, hi) = spans.row(y, x0, x1);
                    tested += hi.saturating_sub(lo) as usize;
                    bbox += (x1 - x0) as usize;
                    for x in x0..x1 {
                        let inside = (lo..hi).contains(&x);
                        for (i, j) in (0..=4).flat_map(|i| (0..=4).map(move |j| (i, j))) {
                            let pos = DVec2::new(
                                f64::from(x) + f64::from(i) * 0.25,
                                f64::from(y) + f64::from(j) * 0.25,
                            );
                            let hit = t.cover(pos).is_some();
                            covered += usize::from(hit);
                            assert!(inside || !hit, "{x} {y} outside [{lo}, {hi})");
                        }
                    }
                }
            }
        }
        // The spans do leave pixels out, and the triangles do cover positions.
        assert!(
            tested * 10 < bbox * 8 && covered > 1000,
            "{tested} {bbox} {covered}"
        );
    }
}
