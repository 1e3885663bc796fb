//! `spinning`: the paper's "Spinning" animation (§4; DESIGN.md §8) — the Utah teapot turning
//! on a tiled floor. 72 frames at 24 fps, 1280×720, teapot units (3.15 high), z up.
//!
//! The teapot is 32 objects, one per bicubic Bézier patch (group `teapot`), each with its own
//! shadermap, as the paper does; all share one static phase, blue-and-white marble
//! ([`MarbleStatic::china`]) on the reference-pose object position, so the solid texture turns
//! with the teapot: `world_from_object(t) = rotate_z(0.7·t)`. The floor (group `floor`) is
//! [`TilesStatic`] with 1-unit tiles.
//!
//! The camera, still, frames the teapot tightly (eye (0, −7.5, 2.8), looking at (0, 0, 1.5),
//! vertical fov 28°): with the far floor edge low in the frame and the background above it, the
//! teapot takes the paper's share of the shader evaluations (Table 1: teapot 68%, floor 32%;
//! measured at 320×180, 1 spp, all 72 frames: teapot 66.9%, floor 33.1%).
//!
//! Shadermaps (level 0 at least as fine as the finest 4-spp sample footprint at 1280×720:
//! 0.35 mrad per sample): 2048 × 2048 per patch (the largest body patch spans ≈ 2.5 units,
//! i.e. 1.2·10⁻³ per texel; the nearest teapot point, the spout or handle turned towards the
//! camera ≈ 4.5 units away, has a 1.6·10⁻³ sample footprint, the body ≥ 5.6 units away
//! 2.0·10⁻³); floor 8192 × 8192 over 16 units (2.0·10⁻³ per texel; the nearest visible floor,
//! 6.9 units away at the bottom of the frame, has a 2.4·10⁻³ sample footprint).

use crate::native::{GlossyDynamic, MarbleStatic, TilesStatic};
use glam::Vec3;
use render::animation::Animated;
use render::camera::{Camera, CameraPose};
use render::light::Light;
use render::scene::{Object, Scene, ShaderBinding, ShadermapSettings};
use render::shading::FactoredShader;
use render::surface::{teapot_patches, tessellate_patch_set, BilinearPatch, TessQuality};
use render::transform::Transform;
use shadermap::Wrap;
use sl::stdlib::{AmbientLight, DistantLight, PointLight, StandardLight};
use std::sync::Arc;

/// Turning speed of the teapot, radians per second.
pub const SPIN_RATE: f32 = 0.7;

fn map(size: u32) -> ShadermapSettings {
    ShadermapSettings {
        width: size,
        height: size,
        tile_size: 16,
        wrap_u: Wrap::Clamp,
        wrap_v: Wrap::Clamp,
    }
}

/// A teapot patch's shadermap: texels about 1.2·10⁻³ units square (the largest body patch's
/// extent over 2048), so that the long, thin rim and handle patches do not read an isotropic
/// footprint as an anisotropic one.
fn teapot_map(patch: &dyn render::surface::Surface) -> ShadermapSettings {
    ShadermapSettings::fitted(patch, 2.5 / 2048.0, 16, (Wrap::Clamp, Wrap::Clamp))
}

/// The `spinning` scene at 1280×720.
pub fn scene() -> Scene {
    let china = FactoredShader {
        static_phase: Arc::new(MarbleStatic::china()),
        dynamic_phase: Arc::new(GlossyDynamic {
            kd: 0.8,
            ks: 0.6,
            roughness: 0.04,
            ..GlossyDynamic::default()
        }),
    };
    // The embedded teapot always parses; an empty list would just render the floor.
    let patches = teapot_patches().unwrap_or_default();
    // Tessellated together so the 32 patches share their edge vertices: no cracks.
    let meshes = tessellate_patch_set(&patches, TessQuality::default());
    let mut objects: Vec<Object> = patches
        .into_iter()
        .zip(meshes)
        .enumerate()
        .map(|(k, (patch, mesh))| Object {
            name: format!("teapot_{k:02}"),
            group: "teapot".into(),
            surface: Arc::new(patch),
            tessellation: TessQuality::default(),
            mesh: Some(Arc::new(mesh)),
            world_from_object: Animated::from_fn(|t| {
                Transform::from_axis_angle(Vec3::Z, SPIN_RATE * t)
            }),
            binding: ShaderBinding::new(china.clone(), Transform::IDENTITY, teapot_map(&patch)),
        })
        .collect();
    objects.push(Object {
        name: "floor".into(),
        group: "floor".into(),
        surface: Arc::new(BilinearPatch::parallelogram(
            Vec3::new(-8.0, -8.0, 0.0),
            Vec3::new(16.0, 0.0, 0.0),
            Vec3::new(0.0, 16.0, 0.0),
        )),
        tessellation: TessQuality::default(),
        mesh: None,
        world_from_object: Animated::Constant(Transform::IDENTITY),
        binding: ShaderBinding::new(
            FactoredShader {
                static_phase: Arc::new(TilesStatic {
                    size: 1.0,
                    groutwidth: 0.03,
                    freq: 2.0,
                    ..TilesStatic::default()
                }),
                dynamic_phase: Arc::new(GlossyDynamic::default()),
            },
            Transform::from_translation(Vec3::new(0.5, 0.5, 0.0)),
            map(8192),
        ),
    });
    let camera = Camera::new(
        CameraPose::LookAt {
            eye: Animated::Constant(Vec3::new(0.0, -7.5, 2.8)),
            target: Animated::Constant(Vec3::new(0.0, 0.0, 1.5)),
            up: Vec3::Z,
        },
        28.0,
        1280,
        720,
    )
    .expect("the spinning camera is valid");
    Scene {
        name: "spinning".into(),
        camera,
        lights: vec![
            StandardLight::Ambient(AmbientLight {
                intensity: 0.12,
                lightcolor: Vec3::ONE,
            }),
            StandardLight::Distant(DistantLight {
                intensity: 0.8,
                lightcolor: Vec3::new(1.0, 0.96, 0.9),
                from: Vec3::new(-4.0, -5.0, 8.0),
                to: Vec3::ZERO,
            }),
            StandardLight::Point(PointLight {
                intensity: 30.0,
                lightcolor: Vec3::new(0.85, 0.9, 1.0),
                from: Vec3::new(5.0, -2.0, 5.0),
            }),
        ]
        .into_iter()
        .map(Light::from)
        .collect(),
        objects,
        frames: 72,
        fps: 24.0,
        background: Vec3::new(0.04, 0.04, 0.05),
        texture_path: Vec::new(),
    }
}
