//! `environment()` in SL static phases reads a lat-long map through the texture path (the
//! same search path, pyramid and FELINE filter as `texture()`): a direction to a texel's
//! centre reads that texel, the map is continuous across the seam at s = 0 ≡ 1, and a wider
//! region of directions filters the map more. A file of six square faces side by side is a
//! cube map: a direction reads its major axis' face, where the face's convention puts it.

use glam::Vec3;
use render::image::Image;
use render::image_io::{read_png, write_png};
use render::shading::StaticInputs;
use scenes::sl_adapter::{SlStaticPhase, SlTextures};
use std::f32::consts::{PI, TAU};
use std::path::{Path, PathBuf};
use std::sync::Arc;

const W: u32 = 64;
const H: u32 = 32;

/// A directory with `env.png`, a W×H lat-long map of hashed texel colours, and the map as read
/// back (linear, after 8-bit quantization).
fn env_dir(tag: &str) -> (PathBuf, Image) {
    let dir = std::env::temp_dir().join(format!("sl_env_{}_{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let px = (0..W * H)
        .map(|k| {
            let h = k.wrapping_mul(2_654_435_761);
            Vec3::new(
                (h >> 24) as f32 / 255.0,
                ((h >> 16) & 255) as f32 / 255.0,
                ((h >> 8) & 255) as f32 / 255.0,
            )
        })
        .collect();
    write_png(dir.join("env.png"), &Image::from_pixels(W, H, px).unwrap()).unwrap();
    let back = read_png(dir.join("env.png")).unwrap();
    (dir, back)
}

/// The colour `environment(args)` returns in a one-sample static phase.
fn lookup(dir: &Path, args: &str) -> Vec3 {
    let text = format!(
        "shadermap_shader e(string shadermap_name;) {{
            shadermap_store(shadermap_name, 0, color environment(\"env.png\", {args}));
        }}"
    );
    let c = sl::compile(
        sl::Input::Source {
            name: "e.sl",
            text: &text,
        },
        &[],
    )
    .unwrap_or_else(|d| panic!("{}", d.render_to_string()));
    let phase = SlStaticPhase::new(Arc::new(c), &[])
        .unwrap()
        .with_textures(Arc::new(SlTextures::new(vec![dir.to_path_buf()])));
    let mut out = [0.0; 3];
    phase.run(&[StaticInputs::default()], &mut out).unwrap();
    Vec3::from_array(out)
}

/// The direction of lat-long (s, t): +z up at t = 0, s = 0 along +x, s = ¼ along +y.
fn direction(s: f32, t: f32) -> Vec3 {
    let (phi, theta) = (TAU * s, PI * t);
    Vec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

fn vector(d: Vec3) -> String {
    format!("vector({:e}, {:e}, {:e})", d.x, d.y, d.z)
}

#[test]
fn a_direction_to_a_texel_centre_reads_that_texel() {
    let (dir, map) = env_dir("texels");
    for (i, j) in [(0, 16), (5, 3), (31, 20), (48, 10), (63, 28), (17, 0)] {
        let d = direction((i as f32 + 0.5) / W as f32, (j as f32 + 0.5) / H as f32);
        let got = lookup(&dir, &vector(d * 2.5));
        let want = map.pixels()[(j * W + i) as usize];
        assert!(
            (got - want).abs().max_element() < 1e-3,
            "texel ({i}, {j}): {got} vs {want}"
        );
    }
}

#[test]
fn the_seam_is_continuous() {
    let (dir, map) = env_dir("seam");
    // On the seam (s = 0) the lookup is halfway between the last and the first column; either
    // side of it stays close, where a clamped s would jump from one column to the other.
    let j = 16;
    let t = (j as f32 + 0.5) / H as f32;
    let (first, last) = (
        map.pixels()[(j * W) as usize],
        map.pixels()[(j * W + W - 1) as usize],
    );
    assert!(
        (first - last).abs().max_element() > 0.1,
        "a seam worth testing"
    );
    let on = lookup(&dir, &vector(direction(0.0, t)));
    assert!(
        ((first + last) * 0.5 - on).abs().max_element() < 1e-3,
        "{on} vs {first}, {last}"
    );
    for e in [1e-4, -1e-4] {
        let near = lookup(&dir, &vector(direction(e, t)));
        assert!(
            (near - on).abs().max_element() < 0.02,
            "s = {e}: {near} vs {on}"
        );
    }
}

#[test]
fn a_wider_region_filters_more() {
    let (dir, _) = env_dir("width");
    // Directions round the equator, each read over a square region of directions of half-side
    // `r` radians: the spread of the values shrinks as the region grows.
    let spread = |r: f32| {
        let values: Vec<Vec3> = (0..12)
            .map(|k| {
                let (s, t) = (k as f32 / 12.0 + 0.01, 0.5);
                let (ds, dt) = (r / TAU, r / PI);
                let corners = [(-ds, -dt), (ds, -dt), (-ds, dt), (ds, dt)]
                    .map(|(a, b)| vector(direction(s + a, t + b)))
                    .join(", ");
                lookup(&dir, &corners)
            })
            .collect();
        let mean = values.iter().copied().sum::<Vec3>() / values.len() as f32;
        values
            .iter()
            .map(|v| (*v - mean).length_squared())
            .sum::<f32>()
            / values.len() as f32
    };
    let (narrow, wide) = (spread(0.01), spread(0.6));
    assert!(
        wide < 0.25 * narrow,
        "variance {wide} (wide) vs {narrow} (narrow)"
    );
}

/// A directory with `cube.png`: six 8×8 faces side by side, each texel a hashed colour, and
/// the image as read back.
fn cube_dir(tag: &str) -> (PathBuf, Image) {
    let dir = std::env::temp_dir().join(format!("sl_cube_{}_{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (w, h) = (48, 8);
    let px = (0..w * h)
        .map(|k: u32| {
            let x = k.wrapping_mul(2_246_822_519).rotate_left(13);
            Vec3::new(
                (x >> 24) as f32 / 255.0,
                ((x >> 16) & 255) as f32 / 255.0,
                ((x >> 8) & 255) as f32 / 255.0,
            )
        })
        .collect();
    write_png(dir.join("cube.png"), &Image::from_pixels(w, h, px).unwrap()).unwrap();
    let back = read_png(dir.join("cube.png")).unwrap();
    (dir, back)
}

#[test]
fn a_cube_map_reads_the_face_of_the_major_axis() {
    let (dir, map) = cube_dir("faces");
    let lookup_cube = |d: Vec3| {
        let text = format!(
            "shadermap_shader e(string shadermap_name;) {{
                shadermap_store(shadermap_name, 0, color environment(\"cube.png\", {}));
            }}",
            vector(d)
        );
        let c = sl::compile(
            sl::Input::Source {
                name: "e.sl",
                text: &text,
            },
            &[],
        )
        .unwrap();
        let phase = SlStaticPhase::new(Arc::new(c), &[])
            .unwrap()
            .with_textures(Arc::new(SlTextures::new(vec![dir.clone()])));
        let mut out = [0.0; 3];
        phase.run(&[StaticInputs::default()], &mut out).unwrap();
        Vec3::from_array(out)
    };
    // Texel (i, j) of a face is at (s, t) = ((i + ½)/8, (j + ½)/8); on +x, (s, t) = ((1 − z/x)/2,
    // (1 − y/x)/2), on −z, ((1 − x/|z|)/2, (1 − y/|z|)/2), on +y, ((1 + x/y)/2, (1 + z/y)/2).
    let centre = |k: u32| 2.0 * (k as f32 + 0.5) / 8.0 - 1.0;
    for (face, i, j) in [(0u32, 1u32, 6u32), (5, 4, 2), (2, 7, 0), (0, 3, 3)] {
        let (a, b) = (centre(i), centre(j));
        let d = match face {
            0 => Vec3::new(1.0, -b, -a),
            2 => Vec3::new(a, 1.0, b),
            _ => Vec3::new(-a, -b, -1.0),
        };
        let got = lookup_cube(d * 4.0);
        let want = map.get(face * 8 + i, j);
        assert!(
            (got - want).abs().max_element() < 1e-3,
            "face {face} texel ({i}, {j}): {got} vs {want}"
        );
    }
}

#[test]
fn an_image_that_is_neither_is_read_as_lat_long() {
    // A square map is lat-long (only width = 6 × height is a cube): the +z pole reads its top row.
    let dir = std::env::temp_dir().join(format!("sl_env_{}_square", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let px = (0..16 * 16)
        .map(|k| Vec3::splat(if k < 16 { 0.9 } else { 0.1 }))
        .collect();
    write_png(
        dir.join("env.png"),
        &Image::from_pixels(16, 16, px).unwrap(),
    )
    .unwrap();
    let top = read_png(dir.join("env.png")).unwrap().get(0, 0);
    let got = lookup(&dir, &vector(Vec3::Z));
    assert!((got - top).abs().max_element() < 1e-3, "{got} vs {top}");
}
