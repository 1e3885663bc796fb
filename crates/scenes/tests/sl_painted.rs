//! The hallway's painting in SL: `paintedplastic_static.sl` (the texture through `texture()`) +
//! `plastic_dynamic.sl` against the native `PaintedStatic` + `PlasticDynamic` in renders of the
//! painting in both modes, and the standard `paintedplastic.sl` against the factored pair on a
//! grid of the painting (bit for bit).
//!
//! Tolerance: the twin calls `texture()` with the native footprint (axes (du, 0), (0, dv)), and
//! the renderer answers it with the same `ImageTexture` kind (pyramid, tile size, clamped edges,
//! FELINE) as the native; the standard shader's derivative-defined region is that footprint
//! exactly on a grid whose (s, t) is (u, v) (Du(s) = 1, Du(t) = 0, …). So all are
//! bit-identical: measured max channel difference 0 (PSNR ∞) in both renders and on the grid.
//! The render assertions leave room for an interpreter that reassociates f32 arithmetic
//! (`common::assert_agree`: 1e-5 on channels, 50 dB PSNR).

use glam::Vec3;
use render::renderer::Mode;
use render::scene::Scene;
use scenes::builtin::walking::{self, PAINTING_FILE};
use scenes::native::PaintedStatic;
use scenes::sl_adapter::{use_sl_shaders, ShaderPath, SlTextures};
use scenes::texture::texture_dir;
use sl::interp::{BatchInterpreter, ShadingBatch, StandardHost, Value};
use std::sync::Arc;

mod common;
mod sl_host;
use common::{assert_agree, render};
use sl_host::{standard_lights, TextureHost};

/// Early (the painting far and oblique) and late (near) in the walk.
const FRAMES: [u32; 2] = [30, 90];

/// The hallway with only its painting (the other objects are other tests' business).
fn painting_only() -> Scene {
    let mut scene = walking::scene();
    scene.objects.retain(|o| o.group == "painting");
    assert_eq!(scene.objects.len(), 1);
    scene
}

fn sl_painting() -> Scene {
    let mut scene = painting_only();
    let replaced = use_sl_shaders(&mut scene, &ShaderPath::default()).unwrap();
    assert_eq!(replaced, 2, "both phases of the painting");
    let shader = &scene.objects[0].binding.shader;
    assert_eq!(shader.static_phase.name(), "paintedplastic_static");
    assert_eq!(shader.dynamic_phase.name(), "plastic_dynamic");
    scene
}

fn check_agreement(mode: Mode) {
    let native = render(painting_only(), mode, &FRAMES).unwrap();
    let sl = render(sl_painting(), mode, &FRAMES).unwrap();
    // The witness: the canvas left white, so the mask is where the texture shows.
    let mut blank = painting_only();
    blank.objects[0].binding.shader.static_phase = Arc::new(PaintedStatic {
        cs: Vec3::ONE,
        texture: None,
    });
    let witness = render(blank, mode, &FRAMES).unwrap();
    assert_agree(&native, &sl, &witness, (&FRAMES, mode), "painting", 4);
}

#[test]
fn sl_painting_matches_native_in_shadermap_mode() {
    check_agreement(Mode::Shadermap);
}

#[test]
fn sl_painting_matches_native_in_direct_mode() {
    check_agreement(Mode::Direct);
}

/// A 16×16 tile of the painting's level 0 at the sun's upper edge, as an interpreter grid
/// with (s, t) = (u, v), surface colour `cs`, seen from the hallway.
fn painting_batch(scene: &Scene, cs: Vec3) -> ShadingBatch {
    let xs = scene.objects[0].tile_inputs(0, (710, 120), 16);
    let eye = Vec3::new(0.0, 4.0, 1.65);
    let mut b = ShadingBatch::new(xs.len());
    for (k, x) in xs.iter().enumerate() {
        (b.p[k], b.n[k], b.ng[k]) = (x.p, x.n, x.n);
        (b.dpdu[k], b.dpdv[k]) = (x.dpdu, x.dpdv);
        (b.u[k], b.v[k], b.s[k], b.t[k]) = (x.u, x.v, x.u, x.v);
        (b.du[k], b.dv[k]) = (x.du, x.dv);
        b.i[k] = x.p - eye;
        b.cs[k] = cs;
    }
    b.grid = Some((16, 16));
    b
}

#[test]
fn standard_paintedplastic_equals_the_factored_pair() {
    let path = ShaderPath::default();
    let scene = painting_only();
    let textures = SlTextures::new(vec![texture_dir()]);
    let mut host = TextureHost {
        inner: StandardHost::identity_spaces(standard_lights(&scene)),
        textures: textures.reader(),
    };
    let cs = Vec3::new(0.9, 0.8, 0.7);
    let plastic = scene.objects[0]
        .binding
        .shader
        .dynamic_phase
        .sl_parameters();
    let texturename = ("texturename", Value::Str(PAINTING_FILE.into()));
    let name = ("shadermap_name", Value::Str("painting".into()));
    let run = |file: &str, params: &[(&str, Value)], host: &mut TextureHost<'_>| {
        let mut b = painting_batch(&scene, cs);
        BatchInterpreter::new(&path.compile(file).unwrap(), params)
            .unwrap()
            .run(&mut b, host)
            .unwrap();
        b.ci
    };
    let mut standard_params = plastic.clone();
    standard_params.push(texturename.clone());
    let direct = run("paintedplastic", &standard_params, &mut host);
    run(
        "paintedplastic_static",
        &[name.clone(), ("basecolor", Value::Triple(cs)), texturename],
        &mut host,
    );
    let mut dynamic_params = plastic;
    dynamic_params.push(name);
    let factored = run("plastic_dynamic", &dynamic_params, &mut host);
    // The same functions of paintedplastic.h and plastic.h on the same values: bit for bit.
    assert_eq!(direct, factored);
    // The texture reaches the colour: the tile spans the sun's edge, so every channel varies.
    for c in 0..3 {
        let (lo, hi) = direct.iter().fold((f32::INFINITY, 0.0f32), |(lo, hi), p| {
            (lo.min(p[c]), hi.max(p[c]))
        });
        assert!(hi - lo > 0.02, "channel {c}: {lo}..{hi}");
    }
    assert_eq!(textures.loaded(), 1, "the painting, loaded once");
}
