//! `bowling`: the paper's "Bowling" animation (§4, Fig. 3; DESIGN.md §8) — the camera moves
//! forward down a lane of oak planks while a swirled ball rolls into ten pins and knocks them
//! over. 96 frames at 24 fps, 1280×720. Units are metres, z up, the lane runs along +y.
//!
//! Objects (report groups): `lane` (oakplank, boards along the lane), `side_floor` (neighbouring
//! lanes, the same shader with other colours), `gutters` (brushed steel: a constant grey under RISpec `metal`),
//! `backdrop` (dark plaster behind the pin deck under RISpec `matte`), `ball` (bowling ball: turbulence + colour spline, one channel),
//! `pins` (ten surfaces of revolution: regions + label and scratch textures).
//!
//! Lights: ambient, a distant key, three point lights along the lane and a spotlight over the
//! pin deck (so every RISpec standard light runs when `--shaders sl` swaps in the `.sl` lights).
//!
//! Motion, all scripted with [`Animated::from_fn`]:
//! - ball centre `(x_b, y(t), R)` with `y(t) = y₀ + v·t`; it rolls without slipping, i.e. it
//!   turns about −x by `(y(t) − y₀)/R`, so its reference-pose texture turns with it; past the pin
//!   deck it drops into the pit;
//! - pin k is hit at `t_k` (when the ball, or for back pins the front pins, reach it: the ball's
//!   arrival plus a delay growing with the distance from the ball's path); it then tips about its
//!   base edge away from the ball, by `θ(τ) = ½π·min(1, (τ/0.45)²)`, slides back
//!   `s(τ) = 1.1·(τ' − τ'²/1.6)` with `τ' = min(τ, 0.8)`, spins about z and lifts by its belly radius
//!   as it lies down. Pose: `P ↦ R·(P − c) + c + offset`, c = the base pivot.
//!
//! Shadermap resolutions give level-0 texels at least as fine as the finest 4-spp sample
//! footprint at 1280×720 (vertical fov 40°: 1.0 mrad per pixel, 0.5 mm per sample at 1 m; the
//! nearest visible lane point is 1.6 m away at the end of the move, 0.8 mm per sample across
//! the lane): lane 2048 × 32768 (0.52 mm across × 0.70 mm along, where the footprint is
//! stretched by the grazing view), side floors 4096 × 32768 (0.61 × 0.70 mm), ball 1024 × 512
//! (0.67 mm; nearest 2.9 m, 1.5 mm per sample; periodic in u), pins 512 × 512 (0.74 mm around;
//! nearest 6.6 m; periodic in u), backdrop 4096 × 2048 (1.6 mm; nearest 8.6 m), gutters
//! 256 × 4096 (a constant colour).

use crate::native::{
    BowlingBallDynamic, BowlingBallStatic, BowlingPinStatic, ConstantStatic, GlossyDynamic,
    MarbleStatic, MatteDynamic, MetalDynamic, OakplankStatic, PinTextures, PlasticDynamic,
};
use glam::{Quat, Vec2, Vec3};
use render::animation::Animated;
use render::camera::{Camera, CameraPose};
use render::light::Light;
use render::scene::{Object, Scene, ShaderBinding, ShadermapSettings};
use render::shading::FactoredShader;
use render::surface::revolution::{Profile, ProfileKind, SurfaceOfRevolution};
use render::surface::{BilinearPatch, Sphere, Surface, TessQuality};
use render::transform::Transform;
use shadermap::Wrap;
use sl::stdlib::{AmbientLight, DistantLight, PointLight, SpotLight, StandardLight};
use std::f32::consts::FRAC_PI_2;
use std::sync::Arc;

/// Ball radius (a 8.5 in ball).
pub const BALL_RADIUS: f32 = 0.108;
/// y of the head pin.
pub const HEAD_PIN_Y: f32 = 18.0;
/// Ball speed along the lane (m/s).
const BALL_SPEED: f32 = 7.0;
/// Ball start y.
const BALL_Y0: f32 = 0.5;
/// Ball path x (in the 1–3 pocket).
const BALL_X: f32 = 0.06;
/// Pin spacing (12 in).
const PIN_SPACING: f32 = 0.3048;
/// Pin base radius (its tipping pivot).
const PIN_BASE_R: f32 = 0.026;
/// Pin belly radius (lift once lying).
const PIN_BELLY_R: f32 = 0.0605;

fn map(width: u32, height: u32, wrap_u: Wrap) -> ShadermapSettings {
    ShadermapSettings {
        width,
        height,
        tile_size: 16,
        wrap_u,
        wrap_v: Wrap::Clamp,
    }
}

fn object(
    name: &str,
    group: &str,
    surface: Arc<dyn Surface>,
    world_from_object: Animated<Transform>,
    shader: FactoredShader,
    shader_from_object: Transform,
    shadermap: ShadermapSettings,
) -> Object {
    Object {
        name: name.into(),
        group: group.into(),
        surface,
        tessellation: TessQuality::default(),
        mesh: None,
        world_from_object,
        binding: ShaderBinding::new(shader, shader_from_object, shadermap),
    }
}

/// The pin's profile `(r, z)`: base, belly, neck, head, crown (a 15 in pin).
pub fn pin_profile() -> Profile {
    let points = [
        (0.0, 0.0),
        (0.026, 0.0),
        (0.040, 0.025),
        (0.054, 0.065),
        (0.0605, 0.114),
        (0.056, 0.160),
        (0.041, 0.205),
        (0.0255, 0.245),
        (0.0240, 0.275),
        (0.0290, 0.315),
        (0.0318, 0.345),
        (0.0270, 0.368),
        (0.0150, 0.379),
        (0.0, 0.381),
    ];
    Profile::new(
        points.iter().map(|&(r, z)| Vec2::new(r, z)).collect(),
        ProfileKind::CatmullRom,
    )
    .expect("the pin profile is a valid profile")
}

/// Positions (x, y) of the ten pins, head pin first, row by row.
pub fn pin_positions() -> Vec<Vec2> {
    let row_step = PIN_SPACING * 0.75f32.sqrt();
    (0..4)
        .flat_map(|row| {
            (0..=row).map(move |i| {
                Vec2::new(
                    (i as f32 - 0.5 * row as f32) * PIN_SPACING,
                    HEAD_PIN_Y + row as f32 * row_step,
                )
            })
        })
        .collect()
}

/// Ball centre y at time t.
fn ball_y(t: f32) -> f32 {
    BALL_Y0 + BALL_SPEED * t
}

/// `world_from_object` of the ball at time t: rolling, then dropping into the pit.
fn ball_pose(t: f32) -> Transform {
    let y = ball_y(t);
    let rolled = (y - BALL_Y0) / BALL_RADIUS;
    let drop = (y - (HEAD_PIN_Y + 1.1)).max(0.0) * 0.8;
    Transform::new(
        Quat::from_axis_angle(Vec3::NEG_X, rolled),
        1.0,
        Vec3::new(BALL_X, y, BALL_RADIUS - drop),
    )
}

/// `world_from_object` of a pin standing at `at`, hit at `t_hit`, falling towards `dir`.
fn pin_pose(at: Vec2, t_hit: f32, dir: Vec2, spin: f32, t: f32) -> Transform {
    let tau = t - t_hit;
    if tau <= 0.0 {
        return Transform::from_translation(at.extend(0.0));
    }
    let theta = FRAC_PI_2 * (tau / 0.45).powi(2).min(1.0);
    let ts = tau.min(0.8);
    let slide = 1.1 * (ts - ts * ts / 1.6);
    let d = dir.extend(0.0);
    let axis = Vec3::Z.cross(d).normalize_or_zero();
    let rot = Quat::from_axis_angle(Vec3::Z, spin * ts) * Quat::from_axis_angle(axis, theta);
    let pivot = d * PIN_BASE_R;
    let lift = Vec3::Z * ((PIN_BELLY_R - PIN_BASE_R) * theta.sin());
    let offset = at.extend(0.0) + d * slide + lift;
    Transform::new(rot, 1.0, pivot - rot * pivot + offset)
}

/// The `bowling` scene at 1280×720.
pub fn scene() -> Scene {
    let lane_wood = OakplankStatic {
        plankwidth: 0.106,
        planklength: 2.6,
        groovewidth: 0.0015,
        lightwood: Vec3::new(0.70, 0.48, 0.26),
        darkwood: Vec3::new(0.42, 0.24, 0.10),
        hue_var: 0.012,
        sat_var: 0.15,
        light_var: 0.15,
        ..OakplankStatic::default()
    };
    let side_wood = OakplankStatic {
        lightwood: Vec3::new(0.52, 0.33, 0.16),
        darkwood: Vec3::new(0.28, 0.15, 0.06),
        ..lane_wood
    };
    let varnish = GlossyDynamic {
        ks: 0.9,
        roughness: 0.05,
        ..GlossyDynamic::default()
    };
    let glossy = |st: OakplankStatic| FactoredShader {
        static_phase: Arc::new(st),
        dynamic_phase: Arc::new(varnish),
    };
    // Planks run along shader x: turn the lane's y onto it.
    let along_y = Transform::from_rotation(Quat::from_rotation_z(-FRAC_PI_2));
    let (lane_w, lane_y0, lane_len) = (1.06, -3.0, 23.0);
    let mut objects = vec![object(
        "lane",
        "lane",
        Arc::new(BilinearPatch::parallelogram(
            Vec3::new(-0.5 * lane_w, lane_y0, 0.0),
            Vec3::new(lane_w, 0.0, 0.0),
            Vec3::new(0.0, lane_len, 0.0),
        )),
        Animated::Constant(Transform::IDENTITY),
        glossy(lane_wood),
        along_y,
        map(2048, 32768, Wrap::Clamp),
    )];
    let gutter_shader = FactoredShader {
        static_phase: Arc::new(ConstantStatic {
            color: Vec3::new(0.62, 0.63, 0.65),
        }),
        // Brushed: a broader highlight than the default's.
        dynamic_phase: Arc::new(MetalDynamic {
            ks: 0.9,
            roughness: 0.2,
            ..MetalDynamic::default()
        }),
    };
    let (gutter_w, side_w) = (0.24, 2.5);
    for (side, sign) in [("left", -1.0f32), ("right", 1.0)] {
        let inner = sign * 0.5 * lane_w;
        let outer = sign * (0.5 * lane_w + gutter_w);
        objects.push(object(
            &format!("gutter_{side}"),
            "gutters",
            Arc::new(BilinearPatch::parallelogram(
                Vec3::new(inner.min(outer), lane_y0, -0.06),
                Vec3::new(gutter_w, 0.0, 0.0),
                Vec3::new(0.0, lane_len, 0.0),
            )),
            Animated::Constant(Transform::IDENTITY),
            gutter_shader.clone(),
            Transform::IDENTITY,
            map(256, 4096, Wrap::Clamp),
        ));
        let far = sign * (0.5 * lane_w + gutter_w + side_w);
        objects.push(object(
            &format!("side_floor_{side}"),
            "side_floor",
            Arc::new(BilinearPatch::parallelogram(
                Vec3::new(outer.min(far), lane_y0, 0.0),
                Vec3::new(side_w, 0.0, 0.0),
                Vec3::new(0.0, lane_len, 0.0),
            )),
            Animated::Constant(Transform::IDENTITY),
            glossy(side_wood),
            // Offset so the neighbouring lanes get their own planks.
            Transform::new(
                Quat::from_rotation_z(-FRAC_PI_2),
                1.0,
                Vec3::new(0.0, 7.3, 0.0),
            ),
            map(4096, 32768, Wrap::Clamp),
        ));
    }
    let backdrop_w = 2.0 * (0.5 * lane_w + gutter_w + side_w);
    objects.push(object(
        "backdrop",
        "backdrop",
        Arc::new(BilinearPatch::parallelogram(
            Vec3::new(-0.5 * backdrop_w, lane_y0 + lane_len, 0.0),
            Vec3::new(backdrop_w, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 3.3),
        )),
        Animated::Constant(Transform::IDENTITY),
        FactoredShader {
            static_phase: Arc::new(MarbleStatic {
                knots: vec![
                    Vec3::new(0.10, 0.10, 0.14),
                    Vec3::new(0.10, 0.10, 0.14),
                    Vec3::new(0.14, 0.12, 0.20),
                    Vec3::new(0.20, 0.14, 0.30),
                    Vec3::new(0.12, 0.10, 0.18),
                    Vec3::new(0.12, 0.10, 0.18),
                ],
                ..MarbleStatic::plaster()
            }),
            dynamic_phase: Arc::new(MatteDynamic {
                kd: 0.7,
                ..MatteDynamic::default()
            }),
        },
        Transform::IDENTITY,
        map(4096, 2048, Wrap::Clamp),
    ));
    objects.push(object(
        "ball",
        "ball",
        Arc::new(Sphere::new(BALL_RADIUS)),
        Animated::from_fn(ball_pose),
        FactoredShader {
            static_phase: Arc::new(BowlingBallStatic::default()),
            dynamic_phase: Arc::new(BowlingBallDynamic::default()),
        },
        Transform::IDENTITY,
        map(1024, 512, Wrap::Periodic),
    ));
    let pin_shader = FactoredShader {
        static_phase: Arc::new(BowlingPinStatic::new(Arc::new(
            PinTextures::load_default_or_blank(),
        ))),
        dynamic_phase: Arc::new(PlasticDynamic {
            kd: 0.75,
            ks: 0.6,
            roughness: 0.05,
            ..PlasticDynamic::default()
        }),
    };
    let pin_surface: Arc<dyn Surface> = Arc::new(SurfaceOfRevolution::new(pin_profile()));
    // The ball reaches a pin's row when its front touches the pin's belly.
    let arrival = |y: f32| (y - BALL_RADIUS - PIN_BELLY_R - BALL_Y0) / BALL_SPEED;
    for (k, at) in pin_positions().into_iter().enumerate() {
        let off = at.x - BALL_X;
        let t_hit = arrival(at.y) + 0.12 * (off.abs() - 0.1).max(0.0) / PIN_SPACING;
        let dir = Vec2::new(off * 1.6 + 0.05 * (k as f32 - 4.5), 1.0).normalize();
        let spin = if k % 2 == 0 { 2.5 } else { -3.0 };
        objects.push(object(
            &format!("pin_{}", k + 1),
            "pins",
            pin_surface.clone(),
            Animated::from_fn(move |t| pin_pose(at, t_hit, dir, spin, t)),
            pin_shader.clone(),
            Transform::IDENTITY,
            map(512, 512, Wrap::Periodic),
        ));
    }
    let eye = Animated::from_fn(|t: f32| Vec3::new(0.15, -2.2 + 3.4 * t, 1.25 - 0.15 * t));
    let target = Animated::from_fn(|t: f32| Vec3::new(0.0, HEAD_PIN_Y + 0.4, 0.25 - 0.02 * t));
    let camera = Camera::new(
        CameraPose::LookAt {
            eye,
            target,
            up: Vec3::Z,
        },
        40.0,
        1280,
        720,
    )
    .expect("the bowling camera is valid");
    let mut lights = vec![
        StandardLight::Ambient(AmbientLight {
            intensity: 0.12,
            lightcolor: Vec3::ONE,
        }),
        StandardLight::Distant(DistantLight {
            intensity: 0.35,
            lightcolor: Vec3::new(1.0, 0.95, 0.88),
            from: Vec3::new(1.0, -3.0, 6.0),
            to: Vec3::ZERO,
        }),
    ];
    for y in [2.0, 8.0, 14.0] {
        lights.push(StandardLight::Point(PointLight {
            intensity: 5.0,
            lightcolor: Vec3::new(1.0, 0.96, 0.9),
            from: Vec3::new(0.3, y, 2.6),
        }));
    }
    // The pin deck's spotlight, aimed down at the rack from above the lane.
    lights.push(StandardLight::Spot(SpotLight {
        intensity: 7.0,
        lightcolor: Vec3::new(1.0, 0.97, 0.92),
        from: Vec3::new(0.0, HEAD_PIN_Y - 1.2, 2.6),
        to: Vec3::new(0.0, HEAD_PIN_Y + 0.6, 0.0),
        coneangle: 28f32.to_radians(),
        conedeltaangle: 8f32.to_radians(),
        beamdistribution: 2.0,
    }));
    Scene {
        name: "bowling".into(),
        camera,
        lights: lights.into_iter().map(Light::from).collect(),
        objects,
        frames: 96,
        fps: 24.0,
        background: Vec3::new(0.02, 0.02, 0.03),
        texture_path: vec![crate::texture::texture_dir()],
    }
}
