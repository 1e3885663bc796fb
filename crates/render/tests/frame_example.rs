//! End-to-end example: tessellate a sphere and the teapot, rasterize a 64×64 frame at 4 spp, and
//! hold the visibility samples to an independent brute-force ray caster (coverage, depth, uv),
//! to finite differences of ray-cast uv (derivatives), and to the surfaces' own `eval` at the
//! rasterized uv (what the shadermap static phase will see).

use glam::{DVec3, Quat, Vec2, Vec3};
use render::raster::{FrameRaster, RasterConfig, RasterObject};
use render::surface::{
    teapot_patches, tessellate_patch_set, Sphere, Surface, TessQuality, TriMesh,
};
use render::{Camera, CameraFrame, Film, PixelFilter, Transform};

struct Scene {
    surfaces: Vec<Box<dyn Surface>>,
    meshes: Vec<TriMesh>,
    poses: Vec<Transform>,
    /// World-space triangles per object, f64.
    world: Vec<Vec<[DVec3; 3]>>,
    bounds: Vec<(DVec3, f64)>,
}

fn scene() -> Scene {
    let mut surfaces: Vec<Box<dyn Surface>> = Vec::new();
    let mut poses = Vec::new();
    let teapot_pose = Transform::new(Quat::from_rotation_z(0.8), 0.6, Vec3::new(-0.4, 0.3, -0.9));
    // Tessellated as a set, so shared patch edges match (no cracks).
    let patches = teapot_patches().unwrap();
    let mut meshes: Vec<TriMesh> = tessellate_patch_set(&patches, TessQuality::default());
    for patch in patches {
        surfaces.push(Box::new(patch));
        poses.push(teapot_pose);
    }
    surfaces.push(Box::new(Sphere::new(0.7)));
    poses.push(Transform::from_translation(Vec3::new(1.6, -0.6, -0.2)));
    meshes.push(surfaces[32].tessellate(TessQuality::default()));
    let mut world = Vec::new();
    let mut bounds = Vec::new();
    for (m, pose) in meshes.iter().zip(&poses) {
        let pts: Vec<DVec3> = m
            .positions
            .iter()
            .map(|&p| pose.transform_point(p).as_dvec3())
            .collect();
        let centre = pts.iter().copied().sum::<DVec3>() / pts.len() as f64;
        let radius = pts
            .iter()
            .map(|p| (*p - centre).length())
            .fold(0.0, f64::max);
        world.push(
            m.triangles
                .iter()
                .map(|t| t.map(|i| pts[i as usize]))
                .collect(),
        );
        bounds.push((centre, radius * 1.001 + 1e-6));
    }
    Scene {
        surfaces,
        meshes,
        poses,
        world,
        bounds,
    }
}

/// Ray parameter and barycentrics of the ray's intersection with the triangle's plane.
fn ray_plane_bary(o: DVec3, d: DVec3, t: &[DVec3; 3]) -> Option<(f64, [f64; 3])> {
    let (e1, e2) = (t[1] - t[0], t[2] - t[0]);
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-18 {
        return None;
    }
    let s = o - t[0];
    let b1 = s.dot(p) / det;
    let q = s.cross(e1);
    let b2 = d.dot(q) / det;
    let dist = e2.dot(q) / det;
    Some((dist, [1.0 - b1 - b2, b1, b2]))
}

/// Brute-force nearest hit: (object, triangle, distance along the unit ray).
fn ray_cast(scene: &Scene, o: DVec3, d: DVec3) -> Option<(usize, usize, f64)> {
    let mut best: Option<(usize, usize, f64)> = None;
    for (obj, tris) in scene.world.iter().enumerate() {
        let (c, r) = scene.bounds[obj];
        let oc = c - o;
        let along = oc.dot(d);
        if oc.length_squared() - along * along > r * r {
            continue;
        }
        for (ti, t) in tris.iter().enumerate() {
            if let Some((dist, b)) = ray_plane_bary(o, d, t) {
                if dist > 0.0
                    && b.iter().all(|&x| x >= 0.0)
                    && best.is_none_or(|(_, _, bd)| dist < bd)
                {
                    best = Some((obj, ti, dist));
                }
            }
        }
    }
    best
}

fn uv_on_triangle(scene: &Scene, cam: &CameraFrame, film: Vec2, obj: usize, tri: usize) -> Vec2 {
    let (o, d) = cam.world_ray(film);
    let (_, b) = ray_plane_bary(o.as_dvec3(), d.as_dvec3(), &scene.world[obj][tri]).unwrap();
    let idx = scene.meshes[obj].triangles[tri];
    let uv = idx.map(|i| scene.meshes[obj].uvs[i as usize].as_dvec2());
    (uv[0] * b[0] + uv[1] * b[1] + uv[2] * b[2]).as_vec2()
}

#[test]
fn sphere_and_teapot_frame_matches_ray_casting() {
    let scene = scene();
    let cam = Camera::look_at(
        Vec3::new(1.0, -7.0, 3.0),
        Vec3::new(0.3, 0.0, 0.0),
        Vec3::Z,
        35.0,
        64,
        64,
    )
    .unwrap()
    .at(0.0)
    .unwrap();
    let objects: Vec<RasterObject> = scene
        .meshes
        .iter()
        .zip(&scene.poses)
        .zip(&scene.surfaces)
        .map(|((mesh, &pose), s)| RasterObject {
            mesh,
            world_from_object: pose,
            sidedness: s.sidedness(),
        })
        .collect();
    let spp = 4;
    let config = RasterConfig {
        spp,
        shading_rate: 1.0,
        seed: 42,
        jitter: true,
        tile_size: 16,
    };
    let frame = FrameRaster::new(&cam, &objects, config).unwrap();
    let tiles = frame.rasterize_all();

    let (mut samples, mut covered, mut object_mismatch, mut triangle_mismatch) = (0, 0, 0, 0);
    let mut sphere_hits = 0;
    let mut first_on_triangle = std::collections::HashMap::new();
    for tile in &tiles {
        for s in &tile.samples {
            samples += 1;
            let (o, d) = cam.world_ray(s.film);
            let reference = ray_cast(&scene, o.as_dvec3(), d.as_dvec3());
            let (hit, (robj, rtri, rdist)) = match (s.hit, reference) {
                (None, None) => continue,
                (Some(h), Some(r)) => (h, r),
                _ => {
                    object_mismatch += 1;
                    continue;
                }
            };
            covered += 1;
            if hit.object as usize != robj {
                object_mismatch += 1;
                continue;
            }
            if hit.triangle as usize != rtri {
                triangle_mismatch += 1;
                continue;
            }
            let obj = robj;
            sphere_hits += usize::from(obj == 32);

            // Depth and position agree with the ray cast.
            let p_ref = o.as_dvec3() + d.as_dvec3() * rdist;
            assert!(
                (hit.p.as_dvec3() - p_ref).length() < 1e-3,
                "P {} vs {p_ref}",
                hit.p
            );
            let depth_ref = -cam.camera_from_world.transform_point(p_ref.as_vec3()).z;
            assert!((hit.depth - depth_ref).abs() < 1e-3 * depth_ref);
            assert!((hit.i - (hit.p - cam.eye())).length() < 1e-5);

            // Exact derivatives agree with central differences of ray-cast uv on this triangle.
            // Tolerance: the uv change over 1/1000 of a pixel (f32 geometry, grazing triangles).
            let uv = uv_on_triangle(&scene, &cam, s.film, obj, rtri);
            // Shading rate 1: the derivatives are per pixel, whatever the spp.
            let per_pixel = hit.duv_dx.length() + hit.duv_dy.length();
            assert!(
                (uv - hit.uv).length() < 1e-3 * per_pixel + 1e-5,
                "uv {uv} vs {} ({per_pixel}/px)",
                hit.uv
            );
            // Taken at the pixel's first sample on the triangle (the pixel's footprint).
            let at = *first_on_triangle
                .entry((s.x, s.y, hit.object, hit.triangle))
                .or_insert(s.film);
            let h = 0.01;
            let f = |dx: Vec2| uv_on_triangle(&scene, &cam, at + dx, obj, rtri);
            let fx = (f(Vec2::X * h) - f(-Vec2::X * h)) / (2.0 * h);
            let fy = (f(Vec2::Y * h) - f(-Vec2::Y * h)) / (2.0 * h);
            let tol = 1e-2 * fx.length().max(fy.length()) + 1e-6;
            assert!(
                (hit.duv_dx - fx).length() < tol,
                "du/dx {} vs {fx}",
                hit.duv_dx
            );
            assert!(
                (hit.duv_dy - fy).length() < tol,
                "du/dy {} vs {fy}",
                hit.duv_dy
            );

            // The surface evaluated at the rasterized uv (reference pose, then posed) is where the
            // sample is, up to tessellation error, with a consistent normal.
            let sp = scene.surfaces[obj].eval(hit.uv.x, hit.uv.y);
            let pose = scene.poses[obj];
            let p_surf = pose.transform_point(sp.p);
            assert!(
                (p_surf - hit.p).length() < 0.03,
                "object {obj}: {p_surf} vs {}",
                hit.p
            );
            let n_surf = pose.transform_normal(sp.n) * if hit.back_facing { -1.0 } else { 1.0 };
            assert!(
                n_surf.dot(hit.n) > 0.98,
                "object {obj}: normal {n_surf} vs {}",
                hit.n
            );
            assert!(
                hit.ng.dot(hit.i) <= 0.0,
                "geometric normal faces away from the eye"
            );
            assert!((hit.n.length() - 1.0).abs() < 1e-4 && (hit.ng.length() - 1.0).abs() < 1e-4);
        }
    }
    eprintln!("samples {samples}, covered {covered}, sphere {sphere_hits}, object mismatches {object_mismatch}, triangle mismatches {triangle_mismatch}");
    assert_eq!(samples, 64 * 64 * 4);
    assert!(
        covered > 3000 && sphere_hits > 300,
        "covered {covered}, sphere {sphere_hits}"
    );
    // Edge-on ties may resolve differently in the two float paths; they must be rare.
    assert!(
        object_mismatch * 1000 <= samples,
        "{object_mismatch} coverage/object mismatches"
    );
    assert!(
        triangle_mismatch * 200 <= covered,
        "{triangle_mismatch} triangle mismatches"
    );

    // Shade normals into a film and resolve: a finite image, background where nothing is hit.
    let background = Vec3::new(0.05, 0.05, 0.1);
    let mut film = Film::new(64, 64, spp, PixelFilter::GAUSSIAN, background).unwrap();
    for tile in &tiles {
        film.add_tile_with(tile, |s| {
            s.hit.map_or(Vec3::ZERO, |h| h.n * 0.5 + Vec3::splat(0.5))
        });
    }
    let img = film.resolve();
    assert!(img.pixels().iter().all(|c| c.is_finite()));
    assert!((img.get(0, 0) - background).length() < 1e-6);
}
