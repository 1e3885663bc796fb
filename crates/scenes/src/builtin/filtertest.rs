//! The texture-filter torture scene (after OpenImageIO's `testtex`): an effectively infinite
//! checker plane seen at a grazing angle, and a tilted checker plane, both unlit, so the image is
//! nothing but the reconstruction of the static channels. One frame.

use crate::native::{CheckerStatic, ConstantDynamic};
use glam::{Quat, Vec3};
use render::animation::Animated;
use render::camera::Camera;
use render::scene::{Object, Scene, ShaderBinding, ShadermapSettings};
use render::shading::FactoredShader;
use render::surface::{BilinearPatch, TessQuality};
use render::transform::Transform;
use shadermap::Wrap;
use std::sync::Arc;

/// The torture scene at `size × size`; `filtered: false` point-samples the exact checker (the
/// ground truth, rendered direct with many samples).
pub fn scene(size: u32, filtered: bool) -> Scene {
    let checker = |checks: f32| FactoredShader {
        static_phase: Arc::new(CheckerStatic {
            checks_u: checks,
            checks_v: checks,
            a: Vec3::splat(0.05),
            b: Vec3::splat(0.9),
            filtered,
        }),
        dynamic_phase: Arc::new(ConstantDynamic),
    };
    let plane = |name: &str, patch: BilinearPatch, checks: f32, res: u32, pose: Transform| Object {
        name: name.into(),
        group: name.into(),
        surface: Arc::new(patch),
        tessellation: TessQuality {
            max_angle_deg: 7.5,
            min_segments: 64,
            max_segments: 256,
        },
        mesh: None,
        world_from_object: Animated::Constant(pose),
        binding: ShaderBinding::new(
            checker(checks),
            Transform::IDENTITY,
            ShadermapSettings {
                width: res,
                height: res,
                tile_size: 16,
                wrap_u: Wrap::Clamp,
                wrap_v: Wrap::Clamp,
            },
        ),
    };
    // 2000 × 2000 units with one check per unit: 16 texels per check at level 0.
    let ground = plane(
        "ground",
        BilinearPatch::parallelogram(
            Vec3::new(-1000.0, -1000.0, 0.0),
            Vec3::new(2000.0, 0.0, 0.0),
            Vec3::new(0.0, 2000.0, 0.0),
        ),
        2000.0,
        32768,
        Transform::IDENTITY,
    );
    let tilted = plane(
        "tilted",
        BilinearPatch::parallelogram(
            Vec3::new(-1.5, 0.0, -1.5),
            Vec3::new(3.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 3.0),
        ),
        24.0,
        512,
        Transform::new(
            Quat::from_rotation_z(0.9) * Quat::from_rotation_x(-0.5),
            1.0,
            Vec3::new(2.2, 9.0, 2.2),
        ),
    );
    Scene {
        name: "filtertest".into(),
        camera: Camera::look_at(
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(0.0, 10.0, 0.6),
            Vec3::Z,
            60.0,
            size,
            size,
        )
        .expect("the filtertest camera is valid"),
        lights: vec![],
        objects: vec![ground, tilted],
        frames: 1,
        fps: 24.0,
        background: Vec3::new(0.3, 0.45, 0.7),
        texture_path: Vec::new(),
    }
}
