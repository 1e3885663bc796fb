//! Golden images (vello style): small renders compared with committed PNGs under a per-test
//! tolerance (8-bit channel threshold + count of differing pixels). A failure writes
//! `expected | diff | actual` to `target/golden-failures/`. `SHADERMAPS_BLESS=1` re-blesses
//! (never edit goldens by hand).

use glam::Vec3;
use render::image::{srgb_encode, Image};
use render::image_io::{read_png, write_png};
use render::renderer::{Mode, RenderSettings, Renderer};
use std::path::PathBuf;

/// Allowed difference: channels may differ by `threshold` (8-bit sRGB) on at most `max_pixels`.
struct Tolerance {
    threshold: u8,
    max_pixels: usize,
}

fn to8(c: f32) -> u8 {
    (srgb_encode(c.clamp(0.0, 1.0)) * 255.0).round() as u8
}

fn check(name: &str, actual: &Image, tol: Tolerance) {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let path = dir.join(format!("{name}.png"));
    if std::env::var_os("SHADERMAPS_BLESS").is_some() {
        write_png(&path, actual).unwrap();
        return;
    }
    let expected =
        read_png(&path).unwrap_or_else(|e| panic!("{name}: {e} (bless with SHADERMAPS_BLESS=1)"));
    assert_eq!(
        (expected.width(), expected.height()),
        (actual.width(), actual.height())
    );
    let (w, h) = (actual.width(), actual.height());
    let mut differing = 0;
    let mut side = Image::filled(3 * w, h, Vec3::ZERO);
    for y in 0..h {
        for x in 0..w {
            let (e, a) = (expected.get(x, y), actual.get(x, y));
            let d = (0..3).map(|c| to8(e[c]).abs_diff(to8(a[c]))).max().unwrap();
            if d > tol.threshold {
                differing += 1;
            }
            side.set(x, y, e);
            side.set(w + x, y, Vec3::splat(d as f32 / 32.0));
            side.set(2 * w + x, y, a);
        }
    }
    if differing > tol.max_pixels {
        let out = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/golden-failures");
        std::fs::create_dir_all(&out).unwrap();
        write_png(out.join(format!("{name}.png")), &side).unwrap();
        panic!(
            "{name}: {differing} pixels differ by more than {} (allowed {}); see target/golden-failures/{name}.png",
            tol.threshold, tol.max_pixels
        );
    }
}

fn rings(mode: Mode, frame: u32) -> Image {
    let settings = RenderSettings::new(96, 54, 4, mode);
    let mut r = Renderer::new(scenes::builtin::rings::scene(), settings).unwrap();
    r.render_frame(frame).unwrap().image
}

#[test]
fn rings_shadermap_frame_12() {
    check(
        "rings_shadermap_f12",
        &rings(Mode::Shadermap, 12),
        Tolerance {
            threshold: 2,
            max_pixels: 10,
        },
    );
}

#[test]
fn rings_direct_frame_12() {
    check(
        "rings_direct_f12",
        &rings(Mode::Direct, 12),
        Tolerance {
            threshold: 2,
            max_pixels: 10,
        },
    );
}
