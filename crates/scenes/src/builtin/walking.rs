//! `walking`: the paper's "Walking" animation (§4; DESIGN.md §8) — a first-person walk down a
//! hallway with procedurally shaded walls, floor and ceiling. 96 frames at 24 fps, 1280×720,
//! metres, z up; the hallway is 2.4 m wide, 2.8 m high and runs from y = −1 to y = 20.
//!
//! Objects (report groups), all bilinear patches:
//! - `floor`: glazed tiles with filtered grout ([`TilesStatic`], 30 cm);
//! - `ceiling`: plaster ([`MarbleStatic::plaster`]) under RISpec `matte` ([`MatteDynamic`]);
//! - `wainscot`: oak panelling, vertical boards, 0–1 m on both walls
//!   ([`OakplankStatic::panelling`]; shader space turns the wall's z onto the planks' x);
//! - `walls`: white marble, 1–2.8 m on both walls and the end wall ([`MarbleStatic`]);
//! - `painting`: a framed landscape (`data/textures/painting.png`, 1 m × 0.5 m, centre at eye
//!   height 1.7 m, y = 7 m) hung 1 cm in front of the left wall, under RISpec `paintedplastic`
//!   factored as [`PaintedStatic`] (the texture lookup) + [`PlasticDynamic`]; (s, t) = (u, v)
//!   runs along +y and down, so the image reads upright from the hallway. The scene's texture
//!   path is the committed texture directory, so SL `texture()` finds the file too.
//!
//! The camera walks at 1.25 m/s from y = 0 with a small head bob and sway:
//! `eye = (0.03·sin(π·f·t), 1.25·t, 1.65 + 0.02·sin(2π·f·t))`, f = 1.8 steps/s. Seven point
//! lights hang along the ceiling.
//!
//! Shadermaps (level 0 finer than the finest 4-spp sample footprint at 1280×720 with the 50°
//! vertical fov: 1.3 mrad per pixel, ≈ 0.78 mm per sample on a wall 1.2 m away or on the ceiling
//! 1.15 m above the eye): floor 4096 × 32768 (0.59 × 0.64 mm), ceiling 32768 × 4096
//! (0.64 × 0.59 mm), wainscot 32768 × 2048 (0.64 × 0.49 mm), upper walls 32768 × 4096
//! (0.64 × 0.44 mm), end wall 4096 × 4096; the painting 1024 × 512 (0.98 mm texels: the
//! nearest view, ≈ 2.3 m away at the end of the walk, has ≈ 1.5 mm samples; the image itself
//! has 2 mm pixels).

use crate::native::{
    GlossyDynamic, MarbleStatic, MatteDynamic, OakplankStatic, PaintedStatic, PlasticDynamic,
    TilesStatic,
};
use crate::texture::texture_dir;
use glam::{Quat, Vec3};
use render::animation::Animated;
use render::camera::{Camera, CameraPose};
use render::light::Light;
use render::scene::{Object, Scene, ShaderBinding, ShadermapSettings};
use render::shading::FactoredShader;
use render::surface::{BilinearPatch, TessQuality};
use render::transform::Transform;
use shadermap::Wrap;
use sl::stdlib::{AmbientLight, PointLight, StandardLight};
use std::f32::consts::{FRAC_PI_2, PI, TAU};
use std::sync::Arc;

/// Half the hallway width.
const HALF_W: f32 = 1.2;
/// Ceiling height.
const HEIGHT: f32 = 2.8;
/// Wainscot height.
const DADO: f32 = 1.0;
/// Hallway start along y.
const Y0: f32 = -1.0;
/// Hallway length along y.
const LEN: f32 = 21.0;
/// Walking speed (m/s).
const SPEED: f32 = 1.25;
/// Step frequency (1/s).
const STEPS: f32 = 1.8;
/// The painting's file in the texture directory.
pub const PAINTING_FILE: &str = "painting.png";
/// The painting's width and height (m).
const CANVAS: (f32, f32) = (1.0, 0.5);
/// The painting's centre: along the hallway (y) and height (z).
const CANVAS_CENTRE: (f32, f32) = (7.0, 1.7);

fn map(width: u32, height: u32) -> ShadermapSettings {
    ShadermapSettings {
        width,
        height,
        tile_size: 16,
        wrap_u: Wrap::Clamp,
        wrap_v: Wrap::Clamp,
    }
}

/// A parallelogram `(origin, edge_u, edge_v)`.
type Quad = (Vec3, Vec3, Vec3);

fn patch(
    name: &str,
    group: &str,
    (origin, edge_u, edge_v): Quad,
    shader: &FactoredShader,
    shader_from_object: Transform,
    shadermap: ShadermapSettings,
) -> Object {
    Object {
        name: name.into(),
        group: group.into(),
        surface: Arc::new(BilinearPatch::parallelogram(origin, edge_u, edge_v)),
        tessellation: TessQuality::default(),
        mesh: None,
        world_from_object: Animated::Constant(Transform::IDENTITY),
        binding: ShaderBinding::new(shader.clone(), shader_from_object, shadermap),
    }
}

/// The camera's eye at time t.
fn eye(t: f32) -> Vec3 {
    Vec3::new(
        0.03 * (PI * STEPS * t).sin(),
        SPEED * t,
        1.65 + 0.02 * (TAU * STEPS * t).sin(),
    )
}

/// The `walking` scene at 1280×720.
pub fn scene() -> Scene {
    let glossy = |static_phase: Arc<dyn render::shading::StaticPhase>, ks: f32| FactoredShader {
        static_phase,
        dynamic_phase: Arc::new(GlossyDynamic {
            ks,
            ..GlossyDynamic::default()
        }),
    };
    let tiles = glossy(Arc::new(TilesStatic::default()), 0.5);
    let plaster = FactoredShader {
        static_phase: Arc::new(MarbleStatic::plaster()),
        dynamic_phase: Arc::new(MatteDynamic {
            kd: 0.7,
            ..MatteDynamic::default()
        }),
    };
    let panelling = glossy(Arc::new(OakplankStatic::panelling()), 0.4);
    let marble = glossy(Arc::new(MarbleStatic::default()), 0.5);
    let (y, w) = (Vec3::new(0.0, LEN, 0.0), Vec3::new(2.0 * HALF_W, 0.0, 0.0));
    let mut objects = vec![
        patch(
            "floor",
            "floor",
            (Vec3::new(-HALF_W, Y0, 0.0), w, y),
            &tiles,
            // Grout lines 15 cm off the walls.
            Transform::from_translation(Vec3::new(0.15, 0.0, 0.0)),
            map(4096, 32768),
        ),
        patch(
            "ceiling",
            "ceiling",
            (Vec3::new(-HALF_W, Y0, HEIGHT), y, w),
            &plaster,
            Transform::IDENTITY,
            map(32768, 4096),
        ),
    ];
    for (side, sign) in [("left", -1.0f32), ("right", 1.0)] {
        let x = sign * HALF_W;
        // Rotate about y so the wall's z runs along the planks' x; then move the wall to z = 0.
        let boards = Transform::new(
            Quat::from_rotation_y(FRAC_PI_2),
            1.0,
            Vec3::new(0.0, 0.0, x),
        );
        objects.push(patch(
            &format!("wainscot_{side}"),
            "wainscot",
            (Vec3::new(x, Y0, 0.0), y, Vec3::new(0.0, 0.0, DADO)),
            &panelling,
            boards,
            map(32768, 2048),
        ));
        objects.push(patch(
            &format!("wall_{side}"),
            "walls",
            (
                Vec3::new(x, Y0, DADO),
                y,
                Vec3::new(0.0, 0.0, HEIGHT - DADO),
            ),
            &marble,
            Transform::from_translation(Vec3::new(0.0, 0.0, 3.0 * sign)),
            map(32768, 4096),
        ));
    }
    objects.push(patch(
        "wall_end",
        "walls",
        (
            Vec3::new(-HALF_W, Y0 + LEN, 0.0),
            w,
            Vec3::new(0.0, 0.0, HEIGHT),
        ),
        &marble,
        Transform::IDENTITY,
        map(4096, 4096),
    ));
    let painted = FactoredShader {
        static_phase: Arc::new(PaintedStatic::load_or_plain(&texture_dir(), PAINTING_FILE)),
        dynamic_phase: Arc::new(PlasticDynamic {
            ks: 0.3,
            ..PlasticDynamic::default()
        }),
    };
    let (cw, ch) = CANVAS;
    let (cy, cz) = CANVAS_CENTRE;
    objects.push(patch(
        "painting",
        "painting",
        // Top-left corner as seen from the hallway; u along +y, v down.
        (
            Vec3::new(-HALF_W + 0.01, cy - 0.5 * cw, cz + 0.5 * ch),
            Vec3::new(0.0, cw, 0.0),
            Vec3::new(0.0, 0.0, -ch),
        ),
        &painted,
        Transform::IDENTITY,
        map(1024, 512),
    ));
    let camera = Camera::new(
        CameraPose::LookAt {
            eye: Animated::from_fn(eye),
            target: Animated::from_fn(|t| eye(t) + Vec3::new(0.1 * (0.5 * t).sin(), 4.0, -0.35)),
            up: Vec3::Z,
        },
        50.0,
        1280,
        720,
    )
    .expect("the walking camera is valid");
    let mut lights = vec![StandardLight::Ambient(AmbientLight {
        intensity: 0.15,
        lightcolor: Vec3::ONE,
    })];
    for k in 0..7 {
        lights.push(StandardLight::Point(PointLight {
            intensity: 2.0,
            lightcolor: Vec3::new(1.0, 0.93, 0.82),
            from: Vec3::new(0.0, 1.0 + 3.0 * k as f32, HEIGHT - 0.5),
        }));
    }
    Scene {
        name: "walking".into(),
        camera,
        lights: lights.into_iter().map(Light::from).collect(),
        objects,
        frames: 96,
        fps: 24.0,
        background: Vec3::new(0.02, 0.02, 0.02),
        texture_path: vec![texture_dir()],
    }
}
