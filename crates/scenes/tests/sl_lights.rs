//! SL light shaders as scene lights (issue 5): the RISpec standard light shaders
//! (`ambientlight.sl`, `distantlight.sl`, `pointlight.sl`, `spotlight.sl`) with a native
//! standard light's parameters give the native light's samples, and a scene lit by them renders
//! as with the native lights in both modes; a failing light shader fails the render with a typed
//! error.
//!
//! Measured (printed): ambient, distant and point samples are bit-identical in colour; the
//! spotlight's colours differ by at most 3e-6 of its peak (up to 1.2e-4 of a point's own colour
//! in the steep smoothstep edge, where `spotlight.sl`'s `L·A/length(L)` and the native
//! `−l·axis/√(l·l)` round differently), asserted ≤ 1e-5 of the peak. Directions agree where
//! lit (≤ 1e-6 after normalizing): `distantlight.sl` leaves `l = from − to` unnormalized where the
//! native light normalizes it (every lighting built-in normalizes `L`), and outside the spot's
//! cone the SL sample's `l` is 0 (the cone masks `L`) with `Cl` 0 in both. Images of the rings
//! scene with a spotlight added differ by at most 5.4e-7 per channel (asserted ≤ 1e-5).

use glam::Vec3;
use render::image::Image;
use render::light::{sample_lights, Light, LightShader};
use render::renderer::{Mode, RenderError, RenderSettings, Renderer};
use render::scene::Scene;
use scenes::sl_adapter::light::standard_light_shader;
use scenes::sl_adapter::{use_sl_lights, ShaderPath, SlError, SlLight};
use sl::stdlib::{AmbientLight, DistantLight, PointLight, SpotLight, StandardLight};
use std::sync::Arc;

/// One light of each kind, none at its defaults.
fn native_lights() -> Vec<StandardLight> {
    vec![
        StandardLight::Ambient(AmbientLight {
            intensity: 0.15,
            lightcolor: Vec3::new(1.0, 0.9, 0.8),
        }),
        StandardLight::Distant(DistantLight {
            intensity: 0.9,
            lightcolor: Vec3::new(1.0, 0.97, 0.9),
            from: Vec3::new(4.0, -3.0, 6.0),
            to: Vec3::new(0.5, 0.0, -1.0),
        }),
        StandardLight::Point(PointLight {
            intensity: 12.0,
            lightcolor: Vec3::new(0.9, 0.95, 1.0),
            from: Vec3::new(-3.0, 3.0, 4.0),
        }),
        StandardLight::Spot(SpotLight {
            intensity: 20.0,
            lightcolor: Vec3::new(1.0, 0.8, 0.6),
            from: Vec3::new(0.0, -1.0, 5.0),
            to: Vec3::new(0.5, 0.5, 0.0),
            coneangle: 0.5,
            conedeltaangle: 0.1,
            beamdistribution: 3.0,
        }),
    ]
}

/// A 24 × 24 grid of points on the floor around the origin, inside and outside the spot's cone.
fn points() -> Vec<Vec3> {
    (0..24 * 24)
        .map(|k| {
            let (i, j) = ((k % 24) as f32, (k / 24) as f32);
            Vec3::new(i * 0.25 - 3.0, j * 0.25 - 3.0, 0.1 * (i - j).sin())
        })
        .collect()
}

#[test]
fn sl_standard_lights_give_the_native_samples() {
    let path = ShaderPath::default();
    let pts = points();
    for native in native_lights() {
        let sl_light = SlLight::standard(&native, &path).unwrap();
        let (name, _) = standard_light_shader(&native);
        assert_eq!(sl_light.name(), name);
        let samples = sl_light.run(&pts).unwrap();
        assert_eq!(samples.len(), pts.len());
        let natives: Vec<_> = pts.iter().map(|p| native.sample(*p)).collect();
        let peak = natives
            .iter()
            .map(|n| n.cl.max_element())
            .fold(0.0, f32::max);
        let (mut dcl, mut rel, mut dir, mut lit) = (0.0f32, 0.0f32, 0.0f32, 0);
        for (n, s) in natives.iter().zip(&samples) {
            assert_eq!(s.ambient, n.ambient, "{name}");
            let d = (s.cl - n.cl).abs().max_element();
            dcl = dcl.max(d);
            if n.cl.max_element() > 0.0 {
                rel = rel.max(d / n.cl.max_element());
                dir = dir.max((s.l.normalize_or_zero() - n.l.normalize_or_zero()).length());
                lit += 1;
            }
        }
        println!(
            "{name}: max |ΔCl| {:e} of the peak Cl (per lit point at most {rel:e} of its Cl), \
             max |Δ normalize(L)| {dir:e} where lit, {lit} of {} points lit",
            dcl / peak,
            pts.len()
        );
        assert!(dcl <= 1e-5 * peak, "{name}: ΔCl {dcl} of peak {peak}");
        assert!(dir <= 1e-6, "{name}: Δ direction {dir}");
        assert!(
            lit > 0 && (name != "spotlight" || lit < pts.len()),
            "{name}: {lit} lit"
        );
    }
}

fn render(scene: Scene, mode: Mode) -> Result<Vec<Image>, RenderError> {
    let mut r = Renderer::new(scene, RenderSettings::new(64, 36, 4, mode))?;
    [0, 1]
        .iter()
        .map(|&f| r.render_frame(f).map(|o| o.image))
        .collect()
}

/// The rings scene with a spotlight added, so every kind of light is in it.
fn rings_with_spot() -> Scene {
    let mut scene = scenes::builtin::rings::scene();
    scene.lights.push(native_lights()[3].into());
    scene
}

fn check_renders(mode: Mode) {
    let native = render(rings_with_spot(), mode).unwrap();
    let mut sl_lit = rings_with_spot();
    let replaced = use_sl_lights(&mut sl_lit, &ShaderPath::default()).unwrap();
    assert_eq!(replaced, 4);
    assert!(sl_lit.lights.iter().all(|l| matches!(l, Light::Shader(_))));
    let sl = render(sl_lit, mode).unwrap();
    for (f, (a, b)) in native.iter().zip(&sl).enumerate() {
        let d = a
            .pixels()
            .iter()
            .zip(b.pixels())
            .map(|(x, y)| (*x - *y).abs().max_element())
            .fold(0.0, f32::max);
        println!(
            "{} frame {f}: SL vs native lights max |Δ| = {d:e}",
            mode.name()
        );
        assert!(d <= 1e-5, "{} frame {f}: max |Δ| = {d}", mode.name());
    }
}

#[test]
fn a_scene_lit_by_sl_lights_matches_native_lights_in_shadermap_mode() {
    check_renders(Mode::Shadermap);
}

#[test]
fn a_scene_lit_by_sl_lights_matches_native_lights_in_direct_mode() {
    check_renders(Mode::Direct);
}

const RUNAWAY: &str = "light runaway(float intensity = 1;) {
    float x = 0;
    while (1) { x += 1; }
    Cl = x;
}";

fn compile(text: &'static str) -> Arc<sl::CompiledShader> {
    let input = sl::Input::Source {
        name: "runaway.sl",
        text,
    };
    Arc::new(sl::compile(input, &[]).unwrap())
}

#[test]
fn a_runaway_light_fails_the_render_with_a_typed_error() {
    let light = SlLight::new(compile(RUNAWAY), &[])
        .unwrap()
        .with_fuel(10_000);
    let mut scene = scenes::builtin::rings::scene();
    scene.lights.push(Light::Shader(Arc::new(light)));
    match render(scene, Mode::Direct) {
        Err(RenderError::Light(e)) => {
            assert_eq!(e.light, "runaway");
            assert!(e.to_string().contains("out of fuel"), "{e}");
        }
        other => panic!("expected a light error, got {:?}", other.map(|_| ())),
    }
    let mut out = Vec::new();
    let lights = [Light::Standard(native_lights()[0])];
    sample_lights(&lights, &points(), &mut out).unwrap();
    assert_eq!(out.len(), points().len());
}

#[test]
fn only_light_shaders_with_known_parameters_are_lights() {
    let path = ShaderPath::default();
    let surface = path.compile("rings_dynamic").unwrap();
    assert!(matches!(
        SlLight::new(surface, &[]),
        Err(SlError::WrongKind { .. })
    ));
    let point = path.compile("pointlight").unwrap();
    let bad = [("falloff", sl::interp::Value::Float(1.0))];
    assert!(matches!(
        SlLight::new(point, &bad),
        Err(SlError::Runtime(_))
    ));
}
