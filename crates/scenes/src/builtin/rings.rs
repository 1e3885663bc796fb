//! `rings`: the paper's Appendix A shader on three objects — a sphere, a cylinder (a surface of
//! revolution) and a floor plane — with a camera that dollies and pans over 48 frames, lit by an
//! ambient, a distant and a point light.

use crate::native::{RingsDynamic, RingsStatic};
use glam::{Quat, Vec2, Vec3};
use render::animation::Animated;
use render::camera::{Camera, CameraPose};
use render::light::Light;
use render::scene::{Object, Scene, ShaderBinding, ShadermapSettings};
use render::shading::FactoredShader;
use render::surface::revolution::{Profile, ProfileKind, SurfaceOfRevolution};
use render::surface::{BilinearPatch, Sphere, TessQuality};
use render::transform::Transform;
use shadermap::Wrap;
use sl::stdlib::{AmbientLight, DistantLight, PointLight, StandardLight};
use std::sync::Arc;

fn rings_shader(lightwood: Vec3, darkwood: Vec3) -> FactoredShader {
    FactoredShader {
        static_phase: Arc::new(RingsStatic {
            lightwood,
            darkwood,
        }),
        dynamic_phase: Arc::new(RingsDynamic::default()),
    }
}

/// The `rings` scene at 640×360.
pub fn scene() -> Scene {
    let wood = rings_shader(Vec3::new(0.69, 0.44, 0.25), Vec3::new(0.35, 0.22, 0.08));
    let pale = rings_shader(Vec3::new(0.80, 0.62, 0.42), Vec3::new(0.45, 0.30, 0.15));
    let map = |width, height, wrap_u| ShadermapSettings {
        width,
        height,
        tile_size: 16,
        wrap_u,
        wrap_v: Wrap::Clamp,
    };
    let floor = Object {
        name: "floor".into(),
        group: "floor".into(),
        surface: Arc::new(BilinearPatch::parallelogram(
            Vec3::new(-6.0, -6.0, 0.0),
            Vec3::new(12.0, 0.0, 0.0),
            Vec3::new(0.0, 12.0, 0.0),
        )),
        tessellation: TessQuality::default(),
        mesh: None,
        world_from_object: Animated::Constant(Transform::IDENTITY),
        binding: ShaderBinding::new(
            wood.clone(),
            // Rings around a trunk lying along y, 0.35 units apart.
            Transform::new(
                Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
                1.0 / 0.35,
                Vec3::new(0.0, 0.0, 7.0),
            ),
            map(8192, 8192, Wrap::Clamp),
        ),
    };
    let sphere = Object {
        name: "sphere".into(),
        group: "sphere".into(),
        surface: Arc::new(Sphere::new(1.0)),
        tessellation: TessQuality::default(),
        mesh: None,
        world_from_object: Animated::from_fn(|t| {
            Transform::new(
                Quat::from_rotation_z(0.4 * t),
                1.0,
                Vec3::new(-1.3, 0.5, 1.0),
            )
        }),
        binding: ShaderBinding::new(
            pale,
            Transform::new(Quat::from_rotation_y(0.5), 3.0, Vec3::new(0.4, 0.0, 0.0)),
            map(4096, 2048, Wrap::Periodic),
        ),
    };
    let cylinder = Object {
        name: "cylinder".into(),
        group: "cylinder".into(),
        surface: Arc::new(SurfaceOfRevolution::new(
            Profile::new(
                vec![Vec2::new(0.6, 0.0), Vec2::new(0.6, 2.2)],
                ProfileKind::Linear,
            )
            .expect("a two-point profile is valid"),
        )),
        tessellation: TessQuality::default(),
        mesh: None,
        world_from_object: Animated::Constant(Transform::from_translation(Vec3::new(
            1.6, 1.2, 0.0,
        ))),
        binding: ShaderBinding::new(
            wood,
            Transform::new(Quat::from_rotation_x(1.2), 2.5, Vec3::new(0.3, 0.2, 0.0)),
            map(4096, 2048, Wrap::Periodic),
        ),
    };
    let eye = Animated::from_fn(|t: f32| {
        let a = -1.9 + 0.35 * t;
        Vec3::new(7.5 * a.cos(), 7.5 * a.sin(), 3.2 - 0.4 * t)
    });
    let target = Animated::from_fn(|t: f32| Vec3::new(0.2 * t, 0.6, 0.8));
    let camera = Camera::new(
        CameraPose::LookAt {
            eye,
            target,
            up: Vec3::Z,
        },
        40.0,
        640,
        360,
    )
    .expect("the rings camera is valid");
    Scene {
        name: "rings".into(),
        camera,
        lights: vec![
            StandardLight::Ambient(AmbientLight {
                intensity: 0.15,
                lightcolor: Vec3::ONE,
            }),
            StandardLight::Distant(DistantLight {
                intensity: 0.9,
                lightcolor: Vec3::new(1.0, 0.97, 0.9),
                from: Vec3::new(4.0, -3.0, 6.0),
                to: Vec3::ZERO,
            }),
            StandardLight::Point(PointLight {
                intensity: 12.0,
                lightcolor: Vec3::new(0.9, 0.95, 1.0),
                from: Vec3::new(-3.0, 3.0, 4.0),
            }),
        ]
        .into_iter()
        .map(Light::from)
        .collect(),
        objects: vec![floor, sphere, cylinder],
        frames: 48,
        fps: 24.0,
        background: Vec3::new(0.05, 0.06, 0.08),
        texture_path: Vec::new(),
    }
}
