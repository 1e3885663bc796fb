//! `bowling` and `bowling-approach`: the paper's "Bowling" animation (§4, Fig. 2–3; DESIGN.md
//! §8) and a stress shot of the same set. 96 frames at 24 fps, 1280×720. Units are metres, z
//! up, the lane runs along +y. One builder ([`build`]) makes both from a [`Shot`].
//!
//! - `bowling` ([`Shot::Strike`], after *Textbook Strike*, the cover of *The RenderMan
//!   Companion*): a low close-up at the pin deck. The camera creeps forward along the lane's
//!   axis, from (−0.05, 16.85, 0.70) to (−0.05, 17.70, 0.58) — 1.15 m to 0.3 m in front of
//!   the head pin — looking down at the rack (target (0.02, 18.4, 0.17 → 0.27), vertical fov
//!   21°, so the floor is seen ≈ 20–35° above its plane); the ball rolls in from under the
//!   camera in slow motion (action × 0.075: 0.53 m/s), reaches the head pin at frame 40 and
//!   drives through the rack into the pit; the pins fall in slow motion too (action × 0.5).
//!   The deck ends at y = 19.05, and the backdrop starts 0.8 m up, so the pit behind the pins
//!   is dark (the background), as on the cover. Composition (320×180, 1 spp, all frames):
//!   shader evaluations pins 61.8%, lane 32.5%, ball 5.7% (paper Table 1: 61 / 29 / 11),
//!   gutters 1.6%, side floors and backdrop 0.0%; mean FELINE probes on the lane A = 2.75
//!   (paper: 2.5).
//! - `bowling-approach` ([`Shot::Approach`]): the camera moves forward down the lane at a
//!   grazing angle while the ball rolls at full speed into ten distant pins (floors seen with
//!   anisotropy 5–9; pins and ball a few thousand samples).
//!
//! Objects (report groups): `lane` (oakplank, boards along the lane), `side_floor` (neighbouring
//! lanes, the same shader with other colours), `gutters` (brushed steel: a constant grey under RISpec `metal`),
//! `backdrop` (dark plaster behind the pin deck under RISpec `matte`), `ball` (bowling ball: turbulence + colour spline, one channel),
//! `pins` (ten surfaces of revolution: regions + label and scratch textures).
//!
//! Lights: ambient, a distant key, three point lights along the lane and a spotlight over the
//! pin deck (so every RISpec standard light runs when `--shaders sl` swaps in the `.sl` lights).
//!
//! Motion, all scripted with [`Animated::from_fn`] on *action time* (scene time × the shot's
//! slow-motion factor, one for the ball and one for a pin once hit; 1 in the approach):
//! - ball centre `(x_b, y(a), R)` with `y(a) = y₀ + v·a`; it rolls without slipping, i.e. it
//!   turns about −x by `(y(a) − y₀)/R`, so its reference-pose texture turns with it; past the pin
//!   deck it drops into the pit;
//! - pin k is hit when the ball, or for back pins the front pins, reach it: the ball's
//!   arrival at its row plus a delay growing with the distance from the ball's path; it then
//!   tips about its base edge away from the ball, by `θ(τ) = ½π·min(1, (τ/0.45)²)`, slides back
//!   `s(τ) = 1.1·(τ' − τ'²/1.6)` with `τ' = min(τ, 0.8)`, spins about z and lifts by its belly radius
//!   as it lies down. Pose: `P ↦ R·(P − c) + c + offset`, c = the base pivot.
//!
//! Shadermap resolutions give level-0 texels at least as fine as the finest 4-spp sample
//! footprint at 1280×720.
//! - Strike (vertical fov 21°: 0.52 mrad per pixel, 0.26 mm per sample at 1 m): the nearest
//!   visible lane point is 1.03 m away at the end of the move, seen 34° above the floor, so
//!   samples are 0.27 mm across × 0.47 mm along the lane: lane 4096 × 65536 (0.26 × 0.34 mm:
//!   texels 1.3× longer along the lane than across, as in the approach, since every view
//!   stretches the footprint along it; A above is in these texels);
//!   side floors 8192 × 65536 (0.31 × 0.34 mm; at most a corner of the frame, ≥ 1.5 m away);
//!   the nearest visible pin and ball points are 0.82 m and 0.83 m away (0.21 mm samples):
//!   pins 2048 × 4096 (0.19 mm around the belly; v is uniform per profile segment, the
//!   longest 4.9 cm long, so ≤ 0.16 mm up the pin; periodic in u), ball 4096 × 2048
//!   (0.17 mm; periodic in u); backdrop 4096 × 2048 and gutters 256 × 4096 (a constant
//!   colour) as in the approach (the backdrop is out of the frame).
//! - Approach (vertical fov 40°: 1.0 mrad per pixel, 0.5 mm per sample at 1 m; the nearest
//!   visible lane point is 1.6 m away at the end of the move, 0.8 mm per sample across the
//!   lane): lane 2048 × 32768 (0.52 mm across × 0.70 mm along, where the footprint is
//!   stretched by the grazing view), side floors 4096 × 32768 (0.61 × 0.70 mm), ball 1024 ×
//!   512 (0.67 mm; nearest 2.9 m, 1.5 mm per sample; periodic in u), pins 512 × 512 (0.74 mm
//!   around; nearest 6.6 m; periodic in u), backdrop 4096 × 2048 (1.6 mm; nearest 8.6 m),
//!   gutters 256 × 4096 (a constant colour).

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
/// The strike shot's slow motion: ball action seconds per scene second (the ball crosses the
/// pin deck at 0.53 m/s).
const STRIKE_SLOW: f32 = 0.075;
/// The strike shot's slow motion for a pin once hit (a pin falls in 0.9 s).
const STRIKE_PIN_SLOW: f32 = 0.5;
/// Frame at which, in the strike shot, the ball reaches the head pin.
const STRIKE_HIT_FRAME: f32 = 40.0;
/// y where the strike shot's pin deck ends and the pit begins, 0.26 m behind the back row (a
/// real deck ends 3 in behind it; the extra room keeps the fallen back pins on the deck).
const STRIKE_DECK_END: f32 = 19.05;
/// y of the wall behind the pit (the backdrop).
const BACK_WALL_Y: f32 = 20.0;
/// Frames of either shot.
const FRAMES: u32 = 96;
/// Frames per second.
const FPS: f32 = 24.0;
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

/// Which shot of the bowling set a scene is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shot {
    /// `bowling`: the close-up at the pin deck after *Textbook Strike*.
    Strike,
    /// `bowling-approach`: the long approach down the lane at a grazing angle.
    Approach,
}

/// The ball's and the pins' timing: `t` is scene time; the motion runs on action time
/// `slow·t`, so the strike shot is the approach's action in slow motion.
#[derive(Clone, Copy, Debug)]
struct Timing {
    /// Ball centre y at action time 0.
    ball_y0: f32,
    /// Ball speed along the lane (m per action second).
    ball_speed: f32,
    /// Action seconds per scene second, for the ball.
    slow: f32,
    /// Action seconds per scene second, for a pin once hit.
    pin_slow: f32,
    /// y past which the ball drops into the pit.
    pit_y: f32,
}

impl Timing {
    /// Ball centre y at action time `a`.
    fn ball_y(&self, a: f32) -> f32 {
        self.ball_y0 + self.ball_speed * a
    }

    /// `world_from_object` of the ball at scene time t: rolling, then dropping into the pit.
    fn ball_pose(&self, t: f32) -> Transform {
        let y = self.ball_y(self.slow * t);
        let rolled = (y - self.ball_y0) / BALL_RADIUS;
        let drop = (y - self.pit_y).max(0.0) * 0.8;
        Transform::new(
            Quat::from_axis_angle(Vec3::NEG_X, rolled),
            1.0,
            Vec3::new(BALL_X, y, BALL_RADIUS - drop),
        )
    }

    /// Scene time at which a pin is hit: the ball's arrival at its row (ball action time
    /// `arrival`) plus the delay (pin action time `delay`) for the front pins to reach it.
    fn hit_time(&self, arrival: f32, delay: f32) -> f32 {
        arrival / self.slow + delay / self.pin_slow
    }

    /// `world_from_object` of a pin hit at scene time `hit`, at scene time t.
    fn pin_pose(&self, at: Vec2, hit: f32, dir: Vec2, spin: f32, t: f32) -> Transform {
        pin_pose(at, hit * self.pin_slow, dir, spin, t * self.pin_slow)
    }

    /// Action time at which the ball's front touches the belly of a pin at row `y`.
    fn arrival(&self, y: f32) -> f32 {
        (y - BALL_RADIUS - PIN_BELLY_R - self.ball_y0) / self.ball_speed
    }
}

/// `world_from_object` of a pin standing at `at`, hit at action time `t_hit`, falling towards
/// `dir`, at action time `a`.
fn pin_pose(at: Vec2, t_hit: f32, dir: Vec2, spin: f32, a: f32) -> Transform {
    let tau = a - t_hit;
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

/// What differs between the shots: the action's timing, where the lane ends, the backdrop's
/// bottom edge, the shadermap resolutions (level 0 as fine as the shot's finest sample
/// footprint; see the file header) and the camera.
struct ShotSetup {
    name: &'static str,
    timing: Timing,
    /// y of the far end of the lane, gutters and side floors.
    lane_end: f32,
    /// z of the backdrop's bottom edge.
    backdrop_z0: f32,
    lane_map: (u32, u32),
    side_map: (u32, u32),
    ball_map: (u32, u32),
    pin_map: (u32, u32),
    eye: Animated<Vec3>,
    target: Animated<Vec3>,
    /// Vertical field of view, degrees.
    fov: f32,
}

impl ShotSetup {
    fn new(shot: Shot) -> ShotSetup {
        match shot {
            Shot::Approach => ShotSetup {
                name: "bowling-approach",
                timing: Timing {
                    ball_y0: BALL_Y0,
                    ball_speed: BALL_SPEED,
                    slow: 1.0,
                    pin_slow: 1.0,
                    pit_y: HEAD_PIN_Y + 1.1,
                },
                lane_end: BACK_WALL_Y,
                backdrop_z0: 0.0,
                lane_map: (2048, 32768),
                side_map: (4096, 32768),
                ball_map: (1024, 512),
                pin_map: (512, 512),
                eye: Animated::from_fn(|t: f32| Vec3::new(0.15, -2.2 + 3.4 * t, 1.25 - 0.15 * t)),
                target: Animated::from_fn(|t: f32| {
                    Vec3::new(0.0, HEAD_PIN_Y + 0.4, 0.25 - 0.02 * t)
                }),
                fov: 40.0,
            },
            Shot::Strike => {
                let hit = STRIKE_HIT_FRAME / FPS;
                let move_t = FRAMES as f32 / FPS;
                ShotSetup {
                    name: "bowling",
                    timing: Timing {
                        ball_y0: HEAD_PIN_Y
                            - BALL_RADIUS
                            - PIN_BELLY_R
                            - BALL_SPEED * STRIKE_SLOW * hit,
                        ball_speed: BALL_SPEED,
                        slow: STRIKE_SLOW,
                        pin_slow: STRIKE_PIN_SLOW,
                        pit_y: STRIKE_DECK_END - 0.1,
                    },
                    lane_end: STRIKE_DECK_END,
                    backdrop_z0: 0.8,
                    lane_map: (4096, 65536),
                    side_map: (8192, 65536),
                    ball_map: (4096, 2048),
                    pin_map: (2048, 4096),
                    eye: Animated::from_fn(move |t: f32| {
                        Vec3::new(-0.05, 16.85, 0.70)
                            .lerp(Vec3::new(-0.05, 17.70, 0.58), t / move_t)
                    }),
                    target: Animated::from_fn(move |t: f32| {
                        Vec3::new(0.02, 18.4, 0.17).lerp(Vec3::new(0.02, 18.4, 0.27), t / move_t)
                    }),
                    fov: 21.0,
                }
            }
        }
    }
}

/// The `bowling` scene at 1280×720: the strike close-up.
pub fn scene() -> Scene {
    build(Shot::Strike)
}

/// The `bowling-approach` scene at 1280×720: down the lane at a grazing angle.
pub fn approach() -> Scene {
    build(Shot::Approach)
}

/// One shot of the bowling set at 1280×720.
pub fn build(shot: Shot) -> Scene {
    let set = ShotSetup::new(shot);
    let timing = set.timing;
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
    let (lane_w, lane_y0) = (1.06, -3.0);
    let lane_len = set.lane_end - lane_y0;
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
        map(set.lane_map.0, set.lane_map.1, Wrap::Clamp),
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
            map(set.side_map.0, set.side_map.1, Wrap::Clamp),
        ));
    }
    let backdrop_z0 = set.backdrop_z0;
    let backdrop_w = 2.0 * (0.5 * lane_w + gutter_w + side_w);
    objects.push(object(
        "backdrop",
        "backdrop",
        Arc::new(BilinearPatch::parallelogram(
            Vec3::new(-0.5 * backdrop_w, BACK_WALL_Y, backdrop_z0),
            Vec3::new(backdrop_w, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 3.3 - backdrop_z0),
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
        Animated::from_fn(move |t| timing.ball_pose(t)),
        FactoredShader {
            static_phase: Arc::new(BowlingBallStatic::default()),
            dynamic_phase: Arc::new(BowlingBallDynamic::default()),
        },
        Transform::IDENTITY,
        map(set.ball_map.0, set.ball_map.1, Wrap::Periodic),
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
    for (k, at) in pin_positions().into_iter().enumerate() {
        let off = at.x - BALL_X;
        let delay = 0.12 * (off.abs() - 0.1).max(0.0) / PIN_SPACING;
        let hit = timing.hit_time(timing.arrival(at.y), delay);
        let dir = Vec2::new(off * 1.6 + 0.05 * (k as f32 - 4.5), 1.0).normalize();
        let spin = if k % 2 == 0 { 2.5 } else { -3.0 };
        objects.push(object(
            &format!("pin_{}", k + 1),
            "pins",
            pin_surface.clone(),
            Animated::from_fn(move |t| timing.pin_pose(at, hit, dir, spin, t)),
            pin_shader.clone(),
            Transform::IDENTITY,
            map(set.pin_map.0, set.pin_map.1, Wrap::Periodic),
        ));
    }
    let (eye, target, fov) = (set.eye, set.target, set.fov);
    let camera = Camera::new(
        CameraPose::LookAt {
            eye,
            target,
            up: Vec3::Z,
        },
        fov,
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
        name: set.name.into(),
        camera,
        lights: lights.into_iter().map(Light::from).collect(),
        objects,
        frames: FRAMES,
        fps: FPS,
        background: Vec3::new(0.02, 0.02, 0.03),
        texture_path: vec![crate::texture::texture_dir()],
    }
}
