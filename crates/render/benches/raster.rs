//! Criterion benchmarks of the geometric stages, grouped by stage: tessellation, frame setup,
//! tile rasterization and film resolve (teapot on a floor, 320×180, 4 spp).

use criterion::{criterion_main, Criterion};
use glam::Vec3;
use render::raster::{FrameRaster, RasterConfig, RasterObject, TileSamples};
use render::surface::{
    teapot_patches, tessellate_patch_set, BilinearPatch, Sidedness, Surface, TessQuality, TriMesh,
};
use render::{Camera, CameraFrame, Film, PixelFilter, Transform};

fn scene() -> (Vec<TriMesh>, CameraFrame) {
    let mut meshes = tessellate_patch_set(&teapot_patches().unwrap(), TessQuality::default());
    let floor =
        BilinearPatch::parallelogram(Vec3::new(-6.0, -6.0, 0.0), Vec3::X * 12.0, Vec3::Y * 12.0);
    meshes.push(floor.tessellate(TessQuality::default()));
    let cam = Camera::look_at(
        Vec3::new(0.0, -9.0, 4.0),
        Vec3::new(0.0, 0.0, 1.3),
        Vec3::Z,
        30.0,
        320,
        180,
    )
    .unwrap()
    .at(0.0)
    .unwrap();
    (meshes, cam)
}

fn objects(meshes: &[TriMesh]) -> Vec<RasterObject<'_>> {
    meshes
        .iter()
        .map(|mesh| RasterObject {
            mesh,
            world_from_object: Transform::from_axis_angle(Vec3::Z, 0.4),
            sidedness: Sidedness::TwoSided,
        })
        .collect()
}

fn stages(c: &mut Criterion) {
    let patches = teapot_patches().unwrap();
    let (meshes, cam) = scene();
    let objs = objects(&meshes);
    let config = RasterConfig::default();
    let frame = FrameRaster::new(&cam, &objs, config).unwrap();
    let tiles = frame.rasterize_all();

    let mut g = c.benchmark_group("geometry");
    g.sample_size(20);
    g.bench_function("tessellate_teapot", |b| {
        b.iter(|| tessellate_patch_set(&patches, TessQuality::default()))
    });
    g.bench_function("frame_setup", |b| {
        b.iter(|| FrameRaster::new(&cam, &objs, config).unwrap())
    });
    g.bench_function("rasterize_tiles_serial", |b| {
        let mut buf = TileSamples::new();
        b.iter(|| {
            for t in 0..frame.tiles().len() {
                frame.rasterize_tile(t, &mut buf);
            }
        })
    });
    g.bench_function("film_resolve_gaussian", |b| {
        let mut film = Film::new(320, 180, 4, PixelFilter::GAUSSIAN, Vec3::ZERO).unwrap();
        for t in &tiles {
            film.add_tile_with(t, |s| s.hit.map_or(Vec3::ZERO, |h| h.n));
        }
        b.iter(|| film.resolve())
    });
    g.finish();
}

// The macro-generated group function carries no doc comment.
#[allow(missing_docs)]
mod group {
    criterion::criterion_group!(benches, super::stages);
}
use group::benches;
criterion_main!(benches);
