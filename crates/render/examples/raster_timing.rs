//! Times the geometric stages of one frame: the spinning teapot on a floor, 640×360 at 4 spp.
//!
//! `cargo run --release -p render --example raster_timing [-- WIDTH HEIGHT SPP FRAMES OUT.png]`
//! prints milliseconds per frame for tessellation (once), frame setup (transform, clip, project,
//! bin), tile rasterization (serial and rayon-parallel), film sample writes and film resolve; with OUT.png it writes
//! the last frame shaded by its normals.

use std::time::Instant;

use glam::Vec3;
use rayon::prelude::*;
use render::raster::{FrameRaster, RasterConfig, RasterObject, TileSamples};
use render::surface::{
    teapot_patches, tessellate_patch_set, BilinearPatch, Sidedness, Surface, TessQuality, TriMesh,
};
use render::{Camera, Film, PixelFilter, Transform};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: u32| args.get(i).and_then(|s| s.parse().ok()).unwrap_or(default);
    let (width, height, spp, frames) = (arg(0, 640), arg(1, 360), arg(2, 4), arg(3, 20));

    let start = Instant::now();
    let patches = teapot_patches()?;
    let mut meshes: Vec<TriMesh> = tessellate_patch_set(&patches, TessQuality::default());
    let floor =
        BilinearPatch::parallelogram(Vec3::new(-6.0, -6.0, 0.0), Vec3::X * 12.0, Vec3::Y * 12.0);
    meshes.push(floor.tessellate(TessQuality::default()));
    let tess_ms = start.elapsed().as_secs_f64() * 1e3;
    let triangles: usize = meshes.iter().map(|m| m.triangles.len()).sum();

    let camera = Camera::look_at(
        Vec3::new(0.0, -9.0, 4.0),
        Vec3::new(0.0, 0.0, 1.3),
        Vec3::Z,
        30.0,
        width,
        height,
    )?;
    let (mut setup, mut serial, mut parallel, mut add, mut resolve) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut covered = 0;
    let mut film = Film::new(width, height, spp, PixelFilter::GAUSSIAN, Vec3::splat(0.05))?;
    let mut last = None;
    for f in 0..frames {
        let t = f as f32 / 24.0;
        let spin = Transform::from_axis_angle(Vec3::Z, t * 2.0);
        let objects: Vec<RasterObject> = meshes
            .iter()
            .enumerate()
            .map(|(i, mesh)| RasterObject {
                mesh,
                world_from_object: if i < patches.len() {
                    spin
                } else {
                    Transform::IDENTITY
                },
                sidedness: if i < patches.len() {
                    patches[i].sidedness()
                } else {
                    Sidedness::TwoSided
                },
            })
            .collect();
        let config = RasterConfig {
            spp,
            shading_rate: 1.0,
            seed: f as u64,
            jitter: true,
            tile_size: 16,
        };
        let s0 = Instant::now();
        let frame = FrameRaster::new(&camera.at(t)?, &objects, config)?;
        setup += s0.elapsed().as_secs_f64();

        // Serial: rasterize each tile into one reused buffer, then hand it to the film.
        film.clear();
        let mut buf = TileSamples::new();
        for tile in 0..frame.tiles().len() {
            let s1 = Instant::now();
            frame.rasterize_tile(tile, &mut buf);
            let s2 = Instant::now();
            film.add_tile_with(&buf, |s| {
                s.hit.map_or(Vec3::ZERO, |h| h.n * 0.5 + Vec3::splat(0.5))
            });
            serial += (s2 - s1).as_secs_f64();
            add += s2.elapsed().as_secs_f64();
            covered += buf.covered();
        }

        // Parallel: one reused buffer per rayon worker, nothing kept (as a shading loop would).
        let s3 = Instant::now();
        let parallel_covered: usize = (0..frame.tiles().len())
            .into_par_iter()
            .map_init(TileSamples::new, |buf, tile| {
                frame.rasterize_tile(tile, buf);
                buf.covered()
            })
            .sum();
        parallel += s3.elapsed().as_secs_f64();
        std::hint::black_box(parallel_covered);

        let s4 = Instant::now();
        let img = film.resolve();
        resolve += s4.elapsed().as_secs_f64();
        last = Some(img);
    }
    let per = |s: f64| s * 1e3 / f64::from(frames);
    println!(
        "{width}x{height} @ {spp} spp, {triangles} triangles, {} threads, {frames} frames",
        rayon::current_num_threads()
    );
    println!("tessellation (once): {tess_ms:.2} ms");
    println!("frame setup:         {:.2} ms/frame", per(setup));
    println!("rasterize serial:    {:.2} ms/frame", per(serial));
    println!("rasterize parallel:  {:.2} ms/frame", per(parallel));
    println!("film add_tile:       {:.2} ms/frame", per(add));
    println!(
        "film resolve:        {:.2} ms/frame (Gaussian r = 1.5)",
        per(resolve)
    );
    println!(
        "covered samples:     {:.0} per frame",
        covered as f64 / f64::from(frames)
    );
    if let (Some(path), Some(img)) = (args.get(4), last) {
        render::image_io::write_png(path, &img)?;
        println!("wrote {path}");
    }
    Ok(())
}
