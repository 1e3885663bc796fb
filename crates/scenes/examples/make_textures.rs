//! Generates the bowling pin's image textures, committed under `crates/scenes/data/textures/`:
//!
//! - `pin_label.png` (256×256 RGB): a red crown over two bars of "lettering" inside a thin red
//!   frame, on white — what the pin shader multiplies onto the body inside its label box;
//! - `pin_scratches.png` (256×256 grey): thin light scratches on black, seamlessly periodic in
//!   both directions (segments are drawn with toroidal distance), tiled around the pin;
//!
//! and the hallway's painting (`paintedplastic` in the `walking` scene):
//!
//! - `painting.png` (512×256 RGB): a landscape in a gilt frame — a sky graded from deep blue
//!   to a pale horizon, a sun with a halo, two ranges of sinusoidal hills, the near one green
//!   and the far one blue-grey.
//!
//! Shapes are given as signed coverage tests and antialiased by 4×4 supersampling; the scratch
//! layout comes from a fixed-seed linear congruential generator, so the files are reproducible.
//! Run: `cargo run -p render --example make_textures [-- OUT_DIR]`.

use glam::{Vec2, Vec3};
use render::image::Image;
use render::image_io::write_png;
use std::f32::consts::TAU;
use std::path::PathBuf;

/// Side of the pin's square textures.
const SIZE: u32 = 256;
/// The painting's size (2:1, the hallway's 1 m × 0.5 m canvas).
const PAINTING: (u32, u32) = (512, 256);
const SUPER: u32 = 4;

/// Averages `f(x, y)` (x, y in [0, 1), y down) over SUPER² points per pixel of a `w × h` image.
fn rasterize(w: u32, h: u32, f: impl Fn(f32, f32) -> Vec3) -> Image {
    let mut px = Vec::with_capacity((w * h) as usize);
    for j in 0..h {
        for i in 0..w {
            let mut sum = Vec3::ZERO;
            for b in 0..SUPER {
                for a in 0..SUPER {
                    let x = (i as f32 + (a as f32 + 0.5) / SUPER as f32) / w as f32;
                    let y = (j as f32 + (b as f32 + 0.5) / SUPER as f32) / h as f32;
                    sum += f(x, y);
                }
            }
            px.push(sum / (SUPER * SUPER) as f32);
        }
    }
    Image::from_pixels(w, h, px).expect("w·h pixels")
}

/// Whether (x, y) is on the label's red ink. y runs down the image (row 0 is the top).
fn label_ink(x: f32, y: f32) -> bool {
    // Thin frame.
    let frame = (0.04..0.96).contains(&x)
        && (0.04..0.96).contains(&y)
        && !((0.07..0.93).contains(&x) && (0.07..0.93).contains(&y));
    // Crown: a band with three triangular points above it.
    let (cx, cw) = (0.5, 0.26);
    let in_crown_x = (cx - cw..cx + cw).contains(&x);
    let band = in_crown_x && (0.36..0.44).contains(&y);
    let t = ((x - (cx - cw)) / (2.0 * cw) * 3.0).fract(); // three points
    let point_top = 0.14 + 0.22 * (2.0 * (t - 0.5)).abs();
    let points = in_crown_x && y < 0.36 && y > point_top;
    // Two bars of "lettering" with gaps between letters.
    let letters = |y0: f32, y1: f32, n: f32| {
        (y0..y1).contains(&y) && (0.15..0.85).contains(&x) && ((x - 0.15) / 0.7 * n).fract() < 0.72
    };
    frame || band || points || letters(0.55, 0.66, 7.0) || letters(0.74, 0.82, 10.0)
}

/// A tiny deterministic generator (Numerical Recipes LCG).
struct Lcg(u32);

impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
        (self.0 >> 8) as f32 / (1u32 << 24) as f32
    }
}

/// Distance from p to segment a→b on the unit torus (nearest periodic image of p).
fn torus_segment_distance(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let mut best = f32::INFINITY;
    for dy in -1..=1 {
        for dx in -1..=1 {
            let q = p + Vec2::new(dx as f32, dy as f32);
            let ab = b - a;
            let t = ((q - a).dot(ab) / ab.length_squared().max(1e-12)).clamp(0.0, 1.0);
            best = best.min((q - (a + ab * t)).length());
        }
    }
    best
}

/// Height (fraction of the image, y down) of a range of hills at x: a base line and two sines.
fn hill_line(x: f32, base: f32, amp: f32, freq: f32, phase: f32) -> f32 {
    base - amp * ((TAU * freq * x + phase).sin() + 0.5 * (TAU * 2.3 * freq * x + 2.0 * phase).sin())
}

/// The landscape inside the frame at (x, y) of the canvas (both in [0, 1), y down): two ranges
/// of hills over the sky.
fn landscape(x: f32, y: f32) -> Vec3 {
    let near = hill_line(x, 0.80, 0.06, 1.1, 0.4);
    let far = hill_line(x, 0.62, 0.07, 1.7, 2.1);
    if y > near {
        // Darker towards the bottom edge.
        return Vec3::new(0.16, 0.42, 0.12).lerp(Vec3::new(0.08, 0.24, 0.06), (y - near) / 0.3);
    }
    if y > far {
        return Vec3::new(0.33, 0.42, 0.52);
    }
    sky(x, y)
}

/// The sky at (x, y) of the landscape: graded from deep blue to a pale horizon, with a sun
/// (a disc) and its soft halo.
fn sky(x: f32, y: f32) -> Vec3 {
    let d = Vec2::new((x - 0.72) * 2.0, y - 0.28).length();
    if d < 0.08 {
        return Vec3::new(1.0, 0.85, 0.35);
    }
    let gradient =
        Vec3::new(0.10, 0.25, 0.65).lerp(Vec3::new(0.85, 0.80, 0.70), (y / 0.65).min(1.0));
    let halo = (1.0 - (d - 0.08) / 0.25).clamp(0.0, 1.0);
    gradient.lerp(Vec3::new(1.0, 0.80, 0.45), 0.6 * halo * halo)
}

/// The painting: the landscape inside a gilt frame `border` wide (of the height) with a dark
/// inner lip.
fn painting(x: f32, y: f32) -> Vec3 {
    let (w, h) = (PAINTING.0 as f32, PAINTING.1 as f32);
    let border = 0.07;
    // Distance to the nearest edge, in units of the height.
    let edge = (x.min(1.0 - x) * w / h).min(y.min(1.0 - y));
    if edge < border {
        return Vec3::new(0.55, 0.40, 0.12);
    }
    if edge < border + 0.015 {
        return Vec3::new(0.12, 0.08, 0.03);
    }
    let inner = border + 0.015;
    let (iw, ih) = (1.0 - 2.0 * inner * h / w, 1.0 - 2.0 * inner);
    landscape((x - inner * h / w) / iw, (y - inner) / ih)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/textures"));
    std::fs::create_dir_all(&dir)?;

    let red = Vec3::new(0.62, 0.02, 0.02);
    let label = rasterize(
        SIZE,
        SIZE,
        |x, y| if label_ink(x, y) { red } else { Vec3::ONE },
    );
    write_png(dir.join("pin_label.png"), &label)?;

    let mut rng = Lcg(20010812);
    let scratches: Vec<(Vec2, Vec2, f32, f32)> = (0..70)
        .map(|_| {
            let a = Vec2::new(rng.next(), rng.next());
            // Mostly horizontal (pins get scuffed going round), some random.
            let angle = (rng.next() - 0.5) * if rng.next() < 0.7 { 0.6 } else { 3.1 };
            let len = 0.03 + 0.15 * rng.next();
            let b = a + Vec2::new(angle.cos(), angle.sin()) * len;
            let width = 0.0015 + 0.003 * rng.next();
            let strength = 0.3 + 0.7 * rng.next();
            (a, b, width, strength)
        })
        .collect();
    let scratch = rasterize(SIZE, SIZE, |x, y| {
        let p = Vec2::new(x, y);
        let v = scratches
            .iter()
            .filter(|(a, b, w, _)| torus_segment_distance(p, *a, *b) < *w)
            .map(|s| s.3)
            .fold(0.0f32, f32::max);
        Vec3::splat(v)
    });
    write_png(dir.join("pin_scratches.png"), &scratch)?;

    write_png(
        dir.join("painting.png"),
        &rasterize(PAINTING.0, PAINTING.1, painting),
    )?;
    println!(
        "wrote {}/pin_label.png, pin_scratches.png and painting.png",
        dir.display()
    );
    Ok(())
}
