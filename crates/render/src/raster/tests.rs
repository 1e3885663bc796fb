//! Rasterizer tests: exact derivatives against independent ray casts, coverage against analytic
//! area, depth order, clipping, facing, and independence from tiling and threads.

use glam::{Quat, Vec2, Vec3};

use super::*;
use crate::camera::{Camera, CameraFrame};
use crate::surface::{BilinearPatch, Sidedness, Sphere, Surface, TessQuality, TriMesh};
use crate::transform::Transform;

fn camera(eye: Vec3, target: Vec3, w: u32, h: u32) -> CameraFrame {
    Camera::look_at(eye, target, Vec3::Z, 50.0, w, h)
        .unwrap()
        .at(0.0)
        .unwrap()
}

fn config(spp: u32, tile_size: u32) -> RasterConfig {
    RasterConfig {
        spp,
        shading_rate: 1.0,
        seed: 11,
        jitter: true,
        tile_size,
    }
}

fn all_samples(frame: &FrameRaster) -> Vec<VisSample> {
    let mut v: Vec<VisSample> = frame
        .rasterize_all()
        .into_iter()
        .flat_map(|t| t.samples)
        .collect();
    v.sort_by_key(|s| (s.y, s.x, s.index));
    v
}

/// uv where the ray through film position `r` meets the plane of a parallelogram patch.
fn plane_uv(cam: &CameraFrame, r: Vec2, origin: Vec3, eu: Vec3, ev: Vec3) -> Vec2 {
    let (o, d) = cam.world_ray(r);
    let (o, d) = (o.as_dvec3(), d.as_dvec3());
    let (origin, eu, ev) = (origin.as_dvec3(), eu.as_dvec3(), ev.as_dvec3());
    let n = eu.cross(ev);
    let t = (origin - o).dot(n) / d.dot(n);
    let p = o + d * t - origin;
    // Solve p = u·eu + v·ev (least squares in 3-D, exact on the plane).
    let (a, b, c) = (eu.dot(eu), eu.dot(ev), ev.dot(ev));
    let (pu, pv) = (p.dot(eu), p.dot(ev));
    let det = a * c - b * b;
    Vec2::new(
        ((pu * c - pv * b) / det) as f32,
        ((pv * a - pu * b) / det) as f32,
    )
}

#[test]
fn tilted_plane_derivatives_match_ray_cast_differences() {
    let cam = camera(Vec3::new(0.3, -3.0, 1.6), Vec3::new(0.0, 0.5, 0.0), 64, 48);
    let (origin, eu, ev) = (
        Vec3::new(-1.5, -1.0, 0.0),
        Vec3::new(3.0, 0.4, 0.0),
        Vec3::new(-0.2, 3.0, 0.3),
    );
    let patch = BilinearPatch::parallelogram(origin, eu, ev);
    let mesh = patch.tessellate(TessQuality::default());
    let objects = [RasterObject {
        mesh: &mesh,
        world_from_object: Transform::IDENTITY,
        sidedness: Sidedness::TwoSided,
    }];
    // The footprint is the shading rate's (√R pixels a side), whatever the spp.
    for (spp, rate) in [(1, 1.0), (4, 1.0), (16, 1.0), (4, 4.0), (16, 0.25)] {
        let config = RasterConfig {
            shading_rate: rate,
            ..config(spp, 16)
        };
        let frame = FrameRaster::new(&cam, &objects, config).unwrap();
        let s = 1.0 / f32::sqrt(rate);
        let samples = all_samples(&frame);
        let mut checked = 0;
        // Derivatives are taken at the pixel's first sample on each triangle.
        let mut first = std::collections::HashMap::new();
        for smp in samples.iter() {
            let Some(hit) = smp.hit else { continue };
            let uv = plane_uv(&cam, smp.film, origin, eu, ev);
            assert!((uv - hit.uv).length() < 2e-5, "uv {uv} vs {}", hit.uv);
            let at = *first
                .entry((smp.x, smp.y, hit.triangle))
                .or_insert(smp.film);
            let h = 0.01;
            let fx = (plane_uv(&cam, at + Vec2::X * h, origin, eu, ev)
                - plane_uv(&cam, at - Vec2::X * h, origin, eu, ev))
                / (2.0 * h);
            let fy = (plane_uv(&cam, at + Vec2::Y * h, origin, eu, ev)
                - plane_uv(&cam, at - Vec2::Y * h, origin, eu, ev))
                / (2.0 * h);
            let tol = 2e-3 * fx.length().max(fy.length()) + 1e-6;
            assert!(
                (hit.duv_dx * s - fx).length() < tol,
                "du/dx {} vs {fx}",
                hit.duv_dx * s
            );
            assert!(
                (hit.duv_dy * s - fy).length() < tol,
                "du/dy {} vs {fy}",
                hit.duv_dy * s
            );
            // dP/dx agrees with the uv derivatives through the plane's parameterization.
            let dp = eu * hit.duv_dx.x + ev * hit.duv_dx.y;
            assert!((dp - hit.dpdx).length() < 1e-3 * dp.length() + 1e-6);
            checked += 1;
        }
        assert!(
            checked > 500 * spp as usize,
            "only {checked} samples covered"
        );
    }
}

#[test]
fn samples_of_a_pixel_on_one_triangle_share_its_footprint() {
    let cam = camera(Vec3::new(0.3, -3.0, 1.6), Vec3::new(0.0, 0.5, 0.0), 32, 24);
    let patch = BilinearPatch::parallelogram(
        Vec3::new(-1.5, -1.0, 0.0),
        Vec3::new(3.0, 0.4, 0.0),
        Vec3::new(-0.2, 3.0, 0.3),
    );
    let mesh = patch.tessellate(TessQuality::default());
    let objects = [RasterObject {
        mesh: &mesh,
        world_from_object: Transform::IDENTITY,
        sidedness: Sidedness::TwoSided,
    }];
    let frame = FrameRaster::new(&cam, &objects, config(16, 8)).unwrap();
    let mut seen = std::collections::HashMap::new();
    let (mut shared, mut distinct_positions) = (0, 0);
    for smp in all_samples(&frame) {
        let Some(hit) = smp.hit else { continue };
        let d = [hit.duv_dx, hit.duv_dy].map(|v| v.to_array().map(f32::to_bits));
        let p = [hit.dpdx, hit.dpdy].map(|v| v.to_array().map(f32::to_bits));
        match seen.entry((smp.x, smp.y, hit.triangle)) {
            std::collections::hash_map::Entry::Occupied(e) => {
                let (d0, p0, uv0): (_, _, Vec2) = *e.get();
                assert_eq!((d0, p0), (d, p), "pixel ({}, {})", smp.x, smp.y);
                distinct_positions += usize::from(uv0 != hit.uv);
                shared += 1;
            }
            std::collections::hash_map::Entry::Vacant(e) => {
                e.insert((d, p, hit.uv));
            }
        }
    }
    // Most samples share a pixel and triangle with an earlier one, at their own position.
    assert!(shared > 2000, "{shared}");
    assert!(
        distinct_positions > shared * 9 / 10,
        "{distinct_positions} of {shared}"
    );
}

#[test]
fn shading_rates_outside_the_range_are_refused() {
    let cam = camera(Vec3::new(0.0, -5.0, 2.0), Vec3::ZERO, 32, 32);
    for rate in [0.0, -1.0, f32::NAN, f32::INFINITY, 1025.0] {
        let config = RasterConfig {
            shading_rate: rate,
            ..config(4, 16)
        };
        assert!(matches!(
            FrameRaster::new(&cam, &[], config),
            Err(RasterError::BadShadingRate(_))
        ));
    }
}

#[test]
fn derivatives_are_not_affine_under_perspective() {
    // Guards against affine (non-perspective-correct) interpolation: along a receding floor,
    // du/dy must change by a large factor between the near and far parts of the image.
    let cam = camera(Vec3::new(0.0, -4.0, 0.5), Vec3::new(0.0, 0.0, 0.3), 32, 32);
    let patch =
        BilinearPatch::parallelogram(Vec3::new(-5.0, -3.0, 0.0), Vec3::X * 10.0, Vec3::Y * 20.0);
    let mesh = patch.tessellate(TessQuality::default());
    let objects = [RasterObject {
        mesh: &mesh,
        world_from_object: Transform::IDENTITY,
        sidedness: Sidedness::TwoSided,
    }];
    let frame = FrameRaster::new(&cam, &objects, config(1, 16)).unwrap();
    let samples = all_samples(&frame);
    let at = |y: u32| {
        samples
            .iter()
            .find(|s| s.x == 16 && s.y == y)
            .and_then(|s| s.hit)
            .unwrap()
    };
    // Rows near the horizon see a longer stretch of floor per pixel.
    let (near, far) = (at(29), at(17));
    assert!(
        far.duv_dy.y.abs() > 4.0 * near.duv_dy.y.abs(),
        "{} vs {}",
        near.duv_dy.y,
        far.duv_dy.y
    );
}

#[test]
fn quad_coverage_matches_projected_area() {
    let cam = camera(Vec3::new(0.5, -4.0, 2.0), Vec3::ZERO, 64, 64);
    let (origin, eu, ev) = (
        Vec3::new(-1.0, -0.8, -0.3),
        Vec3::new(1.9, 0.3, 0.2),
        Vec3::new(0.1, 1.2, 1.1),
    );
    let mesh = BilinearPatch::parallelogram(origin, eu, ev).tessellate(TessQuality::default());
    let objects = [RasterObject {
        mesh: &mesh,
        world_from_object: Transform::IDENTITY,
        sidedness: Sidedness::TwoSided,
    }];
    let corners =
        [origin, origin + eu, origin + eu + ev, origin + ev].map(|p| cam.raster_from_world(p).0);
    let area: f32 = (0..4)
        .map(|k| corners[k].perp_dot(corners[(k + 1) % 4]))
        .sum::<f32>()
        .abs()
        * 0.5;
    for spp in [4, 16, 64] {
        let frame = FrameRaster::new(&cam, &objects, config(spp, 32)).unwrap();
        let covered: usize = frame.rasterize_all().iter().map(|t| t.covered()).sum();
        let measured = covered as f32 / spp as f32;
        assert!(
            (measured - area).abs() < 0.01 * area,
            "spp {spp}: {measured} vs {area}"
        );
    }
}

#[test]
fn closed_sphere_has_no_holes_and_no_back_faces() {
    let cam = camera(Vec3::new(0.0, -5.0, 0.0), Vec3::ZERO, 64, 64);
    let mesh = Sphere::new(1.5).tessellate(TessQuality::default());
    let objects = [RasterObject {
        mesh: &mesh,
        world_from_object: Transform::IDENTITY,
        sidedness: Sidedness::Closed,
    }];
    let frame = FrameRaster::new(&cam, &objects, config(4, 16)).unwrap();
    assert!(frame.stats().culled_back > 0);
    // Silhouette of a sphere centred on the view axis: a circle of radius f·tan(asin(r/d)).
    let radius = cam.focal_px * (1.5f32 / 5.0).asin().tan();
    let centre = Vec2::new(32.0, 32.0);
    for s in all_samples(&frame) {
        let dist = (s.film - centre).length();
        if dist < radius - 1.0 {
            let hit = s.hit.expect("hole inside the silhouette");
            assert!(!hit.back_facing);
            assert!(hit.n.dot(hit.i) < 0.0 && hit.ng.dot(hit.i) < 0.0);
            assert!(hit.depth > 3.4 && hit.depth < 5.0);
        } else if dist > radius + 0.5 {
            assert!(s.hit.is_none());
        }
    }
}

#[test]
fn two_sided_back_faces_are_flipped_towards_the_eye() {
    // Normal of this patch is +z; the camera looks from below.
    let cam = camera(Vec3::new(0.0, -1.0, -3.0), Vec3::ZERO, 32, 32);
    let mesh =
        BilinearPatch::parallelogram(Vec3::new(-1.0, -1.0, 0.0), Vec3::X * 2.0, Vec3::Y * 2.0)
            .tessellate(TessQuality::default());
    let objects = [RasterObject {
        mesh: &mesh,
        world_from_object: Transform::IDENTITY,
        sidedness: Sidedness::TwoSided,
    }];
    let frame = FrameRaster::new(&cam, &objects, config(1, 16)).unwrap();
    let hits: Vec<SurfaceHit> = all_samples(&frame)
        .into_iter()
        .filter_map(|s| s.hit)
        .collect();
    assert!(!hits.is_empty());
    for h in hits {
        assert!(h.back_facing);
        assert!((h.n - Vec3::NEG_Z).length() < 1e-5 && (h.ng - Vec3::NEG_Z).length() < 1e-5);
        assert!(h.n.dot(h.i) < 0.0);
    }
}

#[test]
fn nearer_surface_wins_whatever_the_object_order() {
    let cam = camera(Vec3::new(0.0, -6.0, 0.0), Vec3::ZERO, 48, 48);
    let front =
        BilinearPatch::parallelogram(Vec3::new(-1.0, -1.0, -1.0), Vec3::X * 1.5, Vec3::Z * 2.0)
            .tessellate(TessQuality::default());
    let back =
        BilinearPatch::parallelogram(Vec3::new(-0.5, 1.0, -0.5), Vec3::X * 2.0, Vec3::Z * 1.5)
            .tessellate(TessQuality::default());
    fn obj(m: &TriMesh) -> RasterObject<'_> {
        RasterObject {
            mesh: m,
            world_from_object: Transform::IDENTITY,
            sidedness: Sidedness::TwoSided,
        }
    }
    let a =
        all_samples(&FrameRaster::new(&cam, &[obj(&front), obj(&back)], config(4, 16)).unwrap());
    let b =
        all_samples(&FrameRaster::new(&cam, &[obj(&back), obj(&front)], config(4, 16)).unwrap());
    let (mut front_seen, mut back_seen) = (0, 0);
    for (sa, sb) in a.iter().zip(&b) {
        match (sa.hit, sb.hit) {
            (None, None) => {}
            (Some(ha), Some(hb)) => {
                // Object indices are swapped between the two orders.
                assert_eq!(ha.object, 1 - hb.object);
                assert_eq!(ha.depth, hb.depth);
                if ha.object == 0 {
                    front_seen += 1;
                    assert!(ha.depth < 6.1);
                } else {
                    back_seen += 1;
                    assert!(ha.depth > 6.9);
                }
            }
            _ => panic!("coverage differs between object orders"),
        }
    }
    assert!(front_seen > 100 && back_seen > 100);
    // In the overlap (x in the front quad's range, z in the back's), the front quad wins.
    let overlap = a
        .iter()
        .filter_map(|s| s.hit)
        .filter(|h| h.p.x > -0.4 && h.p.x < 0.4 && h.p.z.abs() < 0.6);
    for h in overlap {
        assert_eq!(h.object, 0);
    }
}

#[test]
fn near_plane_clipping_keeps_the_visible_floor() {
    // Camera 1 unit above a large floor that extends behind it, looking horizontally.
    let cam = Camera::look_at(
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(0.0, 10.0, 1.0),
        Vec3::Z,
        60.0,
        32,
        32,
    )
    .unwrap()
    .with_near(0.1)
    .unwrap()
    .at(0.0)
    .unwrap();
    let (origin, eu, ev) = (
        Vec3::new(-50.0, -50.0, 0.0),
        Vec3::X * 100.0,
        Vec3::Y * 100.0,
    );
    let mesh = BilinearPatch::parallelogram(origin, eu, ev).tessellate(TessQuality::default());
    let objects = [RasterObject {
        mesh: &mesh,
        world_from_object: Transform::IDENTITY,
        sidedness: Sidedness::TwoSided,
    }];
    let frame = FrameRaster::new(&cam, &objects, config(4, 16)).unwrap();
    // The floor's two triangles both cross the near plane; the half with x > y projects
    // entirely to the right of the image (x_r > W/2 + f) and is rejected after clipping.
    assert_eq!(frame.stats().clipped_near, 1, "{:?}", frame.stats());
    assert_eq!(frame.stats().rejected, 1);
    for s in all_samples(&frame) {
        if s.film.y > 17.5 {
            let hit = s.hit.expect("floor below the horizon");
            let uv = plane_uv(&cam, s.film, origin, eu, ev);
            assert!((uv - hit.uv).length() < 1e-4, "{uv} vs {}", hit.uv);
            assert!(hit.depth > 0.1);
        } else if s.film.y < 16.0 {
            assert!(s.hit.is_none());
        }
    }
}

fn teapot_and_sphere() -> (Vec<TriMesh>, Vec<Transform>) {
    let mut meshes = crate::surface::tessellate_patch_set(
        &crate::surface::teapot_patches().unwrap(),
        TessQuality::default(),
    );
    let mut poses = vec![
        Transform::new(Quat::from_rotation_z(0.6), 0.5, Vec3::new(0.0, 0.0, -0.8));
        meshes.len()
    ];
    meshes.push(Sphere::new(0.6).tessellate(TessQuality::default()));
    poses.push(Transform::from_translation(Vec3::new(1.2, 0.5, 0.0)));
    (meshes, poses)
}

#[test]
fn results_do_not_depend_on_threads_tile_order_or_tile_size() {
    let cam = camera(Vec3::new(2.0, -4.0, 2.0), Vec3::ZERO, 64, 64);
    let (meshes, poses) = teapot_and_sphere();
    let objects: Vec<RasterObject> = meshes
        .iter()
        .zip(&poses)
        .map(|(m, &p)| RasterObject {
            mesh: m,
            world_from_object: p,
            sidedness: Sidedness::TwoSided,
        })
        .collect();
    let frame = FrameRaster::new(&cam, &objects, config(4, 16)).unwrap();
    let pool = |n| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
    };
    let one = pool(1).install(|| frame.rasterize_all());
    let two = pool(2).install(|| frame.rasterize_all());
    assert_eq!(one, two);
    // Serial, reverse order, one reused buffer.
    let mut buf = TileSamples::new();
    for tile in (0..frame.tiles().len()).rev() {
        frame.rasterize_tile(tile, &mut buf);
        assert_eq!(buf.samples, one[tile].samples);
    }
    // A different tiling gives the same samples.
    let coarse = FrameRaster::new(&cam, &objects, config(4, 32)).unwrap();
    let mut a = all_samples(&frame);
    let b = all_samples(&coarse);
    assert_eq!(a, b);
    a.retain(|s| s.hit.is_some());
    assert!(a.len() > 1000);
}

/// A frame set up in place, into the buffers of a frame with more objects, runs, tiles and
/// samples, is the frame set up afresh: nothing of the last frame's set-up is left in it, and
/// it can grow again.
#[test]
fn a_frame_set_up_in_place_is_a_fresh_frame() {
    let fine = TessQuality {
        min_segments: 80,
        max_segments: 80,
        ..TessQuality::default()
    };
    let sphere = Sphere::new(1.5).tessellate(fine);
    let patch = BilinearPatch::parallelogram(
        Vec3::new(-2.0, -1.0, -1.6),
        Vec3::new(4.0, 0.0, 0.0),
        Vec3::new(0.0, 4.0, 0.0),
    )
    .tessellate(TessQuality::default());
    let obj = |m| RasterObject {
        mesh: m,
        world_from_object: Transform::IDENTITY,
        sidedness: Sidedness::Closed,
    };
    let big = (
        camera(Vec3::new(0.0, -5.0, 0.5), Vec3::ZERO, 64, 48),
        vec![obj(&sphere), obj(&patch)],
        config(4, 16),
    );
    let small = (
        camera(Vec3::new(1.0, -4.0, 2.0), Vec3::ZERO, 40, 24),
        vec![obj(&patch)],
        config(1, 32),
    );
    let fresh = |(cam, objects, config): &(CameraFrame, Vec<RasterObject>, RasterConfig)| {
        FrameRaster::new(cam, objects, *config).unwrap()
    };
    let mut frame = fresh(&big);
    for next in [&small, &big, &small] {
        frame.set_up(&next.0, &next.1, next.2).unwrap();
        let expect = fresh(next);
        assert_eq!(frame.stats(), expect.stats());
        assert_eq!(frame.tiles(), expect.tiles());
        assert_eq!(all_samples(&frame), all_samples(&expect));
    }
    // A failed set-up leaves an empty frame, which the next set-up fills.
    let bad = RasterConfig { spp: 3, ..big.2 };
    assert!(frame.set_up(&big.0, &big.1, bad).is_err());
    assert!(all_samples(&frame).is_empty());
    frame.set_up(&big.0, &big.1, big.2).unwrap();
    assert_eq!(all_samples(&frame), all_samples(&fresh(&big)));
}

/// Frame setup runs in parallel over runs of an object's triangles: a sphere of many runs, with
/// a second object hidden behind it, has no holes and nothing beyond its silhouette, and sets
/// up the same screen triangles, bins and counts on any number of threads.
#[test]
fn setup_of_a_large_mesh_does_not_depend_on_threads() {
    let cam = camera(Vec3::new(0.0, -5.0, 0.0), Vec3::ZERO, 64, 64);
    let fine = TessQuality {
        min_segments: 80,
        max_segments: 80,
        ..TessQuality::default()
    };
    let sphere = Sphere::new(1.5).tessellate(fine);
    assert!(
        sphere.triangles.len() > 5 * 2048,
        "{}",
        sphere.triangles.len()
    );
    let hidden = Sphere::new(0.3).tessellate(TessQuality::default());
    let objects =
        [(&sphere, Vec3::ZERO), (&hidden, Vec3::new(0.0, 3.0, 0.0))].map(|(m, at)| RasterObject {
            mesh: m,
            world_from_object: Transform::from_translation(at),
            sidedness: Sidedness::Closed,
        });
    let frame_on = |threads| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| FrameRaster::new(&cam, &objects, config(4, 8)).unwrap())
    };
    let one = frame_on(1);
    let stats = *one.stats();
    assert_eq!(
        stats.triangles_in,
        sphere.triangles.len() + hidden.triangles.len()
    );
    assert!(
        stats.culled_back > 0 && stats.screen_triangles > 2048,
        "{stats:?}"
    );
    let samples = all_samples(&one);
    let radius = cam.focal_px * (1.5f32 / 5.0).asin().tan();
    for s in &samples {
        let dist = (s.film - Vec2::new(32.0, 32.0)).length();
        if dist < radius - 1.0 {
            let hit = s.hit.expect("hole inside the silhouette");
            assert_eq!(hit.object, 0);
            assert!(hit.depth > 3.4 && hit.depth < 5.0);
        } else if dist > radius + 0.5 {
            assert!(s.hit.is_none());
        }
    }
    for threads in [2, 3] {
        let many = frame_on(threads);
        assert_eq!(*many.stats(), stats, "{threads} threads");
        assert_eq!(all_samples(&many), samples, "{threads} threads");
    }
}

#[test]
fn invalid_configuration_is_an_error() {
    let cam = camera(Vec3::new(0.0, -4.0, 0.0), Vec3::ZERO, 16, 16);
    assert_eq!(
        FrameRaster::new(&cam, &[], config(3, 16)).unwrap_err(),
        RasterError::BadSpp(3)
    );
    assert_eq!(
        FrameRaster::new(&cam, &[], config(4, 2)).unwrap_err(),
        RasterError::BadTileSize(2)
    );
    let bad = TriMesh {
        positions: vec![Vec3::ZERO],
        normals: vec![Vec3::Z],
        uvs: vec![Vec2::ZERO],
        triangles: vec![[0, 0, 7]],
    };
    let objects = [RasterObject {
        mesh: &bad,
        world_from_object: Transform::IDENTITY,
        sidedness: Sidedness::TwoSided,
    }];
    assert!(matches!(
        FrameRaster::new(&cam, &objects, config(4, 16)),
        Err(RasterError::BadMesh { object: 0, .. })
    ));
    let empty = FrameRaster::new(&cam, &[], config(1, 16)).unwrap();
    let mut buf = TileSamples::new();
    empty.rasterize_tile(999, &mut buf);
    assert!(buf.rect.is_none() && buf.samples.is_empty());
    empty.rasterize_tile(0, &mut buf);
    assert_eq!(buf.samples.len(), 256);
    assert_eq!(buf.covered(), 0);
}

use crate::error::RasterError;
