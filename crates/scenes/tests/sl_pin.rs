//! The bowling pin in SL: `bowling_pin_static.sl` (reading the label and scratch textures through
//! `texture()`) + `plastic_dynamic.sl` against the native `BowlingPinStatic` + `PlasticDynamic`,
//! on shadermap tiles, at scattered direct-mode points, and in renders of the `bowling-approach`
//! scene in both modes; the unfactored `bowling_pin.sl` against the factored pair (bit for bit).
//!
//! Tolerance: the SL pin calls `texture()` with the native footprint (the explicit-axes form,
//! the same chain-rule derivatives in the same f32 operations), and the renderer answers it
//! with the same image pyramid, tile size, wrap modes and FELINE filter as the native pin; the
//! regions and the plastic lighting are the same stdlib functions in the same order. So the
//! pin is bit-identical: measured max channel difference 0 (PSNR ∞) on every tile, at the
//! direct points, and in both renders. The assertions leave room for an interpreter that
//! reassociates f32 arithmetic — 1e-5 on channels, 50 dB PSNR over the image and over the pins'
//! pixels alone.

use glam::Vec3;
use render::renderer::Mode;
use render::scene::Scene;
use render::shading::{DynamicInputs, StaticInputs, StaticPhase};
use render::surface::revolution::SurfaceOfRevolution;
use render::surface::Surface;
use scenes::native::{BowlingPinStatic, PinTextures};
use scenes::sl_adapter::{use_sl_shaders, ShaderPath, SlDynamicPhase, SlStaticPhase, SlTextures};
use sl::interp::{BatchInterpreter, ShadingBatch, StandardHost, Value};
use std::sync::{Arc, OnceLock};

mod common;
mod sl_host;
use common::{assert_agree, render};
use sl_host::{standard_lights, TextureHost};

/// Late frames: the camera is near the pins (before they fall, and as they fall).
const FRAMES: [u32; 2] = [70, 88];

fn sl_scene() -> Scene {
    let mut scene = scenes::builtin::bowling::approach();
    let replaced = use_sl_shaders(&mut scene, &ShaderPath::default()).unwrap();
    assert!(replaced >= 13, "ball, ten pins and two gutters: {replaced}");
    for o in scene.objects.iter().filter(|o| o.group == "pins") {
        let shader = &o.binding.shader;
        assert_eq!(shader.static_phase.name(), "bowling_pin_static");
        assert_eq!(shader.dynamic_phase.name(), "plastic_dynamic");
    }
    // The gutters' constant colour under the standard metal.
    for o in scene.objects.iter().filter(|o| o.group == "gutters") {
        let shader = &o.binding.shader;
        assert_eq!(shader.static_phase.name(), "constant_static");
        assert_eq!(shader.dynamic_phase.name(), "metal_dynamic");
    }
    scene
}

fn native_pin() -> BowlingPinStatic {
    BowlingPinStatic::new(Arc::new(
        PinTextures::load(&scenes::texture::texture_dir()).unwrap(),
    ))
}

fn sl_pin() -> SlStaticPhase {
    let path = ShaderPath::default();
    let textures = Arc::new(SlTextures::new(vec![scenes::texture::texture_dir()]));
    let native = native_pin();
    SlStaticPhase::new(
        path.compile("bowling_pin_static").unwrap(),
        &native.sl_parameters(),
    )
    .unwrap()
    .with_textures(textures)
}

/// The pins' surface (the scene's profile), built once.
fn pin_surface() -> &'static SurfaceOfRevolution {
    static PIN: OnceLock<SurfaceOfRevolution> = OnceLock::new();
    PIN.get_or_init(|| SurfaceOfRevolution::new(scenes::builtin::bowling::pin_profile()))
}

/// The pin's inputs at (u, v) with footprint (du, dv) (shader space = object space for pins).
fn pin_at(u: f32, v: f32, du: f32, dv: f32) -> StaticInputs {
    let sp = pin_surface().eval(u, v);
    StaticInputs {
        u,
        v,
        p: sp.p,
        n: sp.n,
        dpdu: sp.dpdu,
        dpdv: sp.dpdv,
        du,
        dv,
    }
}

/// Tile (tx, ty) of side 16 of the level of `w × h` texels: texel centres, row-major.
fn tile(w: u32, h: u32, tx: u32, ty: u32) -> Vec<StaticInputs> {
    let (du, dv) = (1.0 / w as f32, 1.0 / h as f32);
    (0..256)
        .map(|k| {
            let (i, j) = (tx * 16 + k % 16, ty * 16 + k / 16);
            pin_at((i as f32 + 0.5) * du, (j as f32 + 0.5) * dv, du, dv)
        })
        .collect()
}

/// The 512×512 tile at u ≈ 0.75 (azimuth −π/2, the label's centre) whose centre lies at mid-label
/// height (38% of the pin).
fn label_tile() -> (u32, u32) {
    let ty = (0..32)
        .min_by_key(|&ty| {
            let x = pin_at(0.75, (ty as f32 + 0.5) / 32.0, 0.0, 0.0);
            ((x.p.z / 0.381 - 0.38).abs() * 1e4) as u32
        })
        .unwrap_or(0);
    (24, ty)
}

fn max_abs_diff(a: &[f32], b: &[f32]) -> f32 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f32::max)
}

fn compare(xs: &[StaticInputs], what: &str) -> f32 {
    let (native, sl) = (native_pin(), sl_pin());
    let (mut a, mut b) = (vec![0.0; 3 * xs.len()], vec![0.0; 3 * xs.len()]);
    native.eval_batch(xs, &mut a);
    sl.run(xs, &mut b).unwrap();
    let d = max_abs_diff(&a, &b);
    println!("{what}: max |native − SL| = {d:e}");
    d
}

#[test]
fn sl_pin_static_matches_native_on_tiles() {
    // The whole 32×32 level, and 512×512 tiles on the label, on its left edge and elsewhere.
    let mut worst = compare(
        &(0..4)
            .flat_map(|k| tile(32, 32, k % 2, k / 2))
            .collect::<Vec<_>>(),
        "level 32×32",
    );
    let (lx, ly) = label_tile();
    for (tx, ty) in [(lx, ly), (lx - 3, ly + 1), (lx, 12), (8, 26)] {
        let xs = tile(512, 512, tx, ty);
        worst = worst.max(compare(&xs, &format!("512×512 tile ({tx}, {ty})")));
    }
    assert!(worst < 1e-5, "max diff {worst}");
}

#[test]
fn sl_pin_static_matches_native_at_direct_points() {
    // Scattered samples (no grid), footprints from fine to coarse, as direct mode passes them.
    let xs: Vec<StaticInputs> = (0..400)
        .map(|k| {
            let f = k as f32;
            let (u, v) = ((f * 0.618_034).fract(), (f * 0.754_878).fract());
            let fw = 10f32.powf(-3.5 + 2.5 * (f * 0.569_84).fract());
            pin_at(u, v, fw, 0.7 * fw)
        })
        .collect();
    assert!(compare(&xs, "direct points") < 1e-5);
}

fn check_agreement(mode: Mode) {
    let native = render(scenes::builtin::bowling::approach(), mode, &FRAMES).unwrap();
    let sl = render(sl_scene(), mode, &FRAMES).unwrap();
    let mut no_pins = scenes::builtin::bowling::approach();
    no_pins.objects.retain(|o| o.group != "pins");
    let without = render(no_pins, mode, &FRAMES).unwrap();
    assert_agree(&native, &sl, &without, (&FRAMES, mode), "pins", 20);
}

#[test]
fn sl_pin_matches_native_pin_in_shadermap_mode() {
    check_agreement(Mode::Shadermap);
}

#[test]
fn sl_pin_matches_native_pin_in_direct_mode() {
    check_agreement(Mode::Direct);
}

/// The SL pin on `xs` with parameter overrides.
fn sl_pin_with(xs: &[StaticInputs], params: &[(&str, Value)]) -> Vec<f32> {
    let phase = SlStaticPhase::new(
        ShaderPath::default().compile("bowling_pin_static").unwrap(),
        params,
    )
    .unwrap()
    .with_textures(Arc::new(SlTextures::new(vec![
        scenes::texture::texture_dir(),
    ])));
    let mut out = vec![0.0; 3 * xs.len()];
    phase.run(xs, &mut out).unwrap();
    out
}

#[test]
fn the_label_and_the_scratches_both_show() {
    // On a label tile, removing the label (a label 0.1% of the height, off these texels) or
    // the scratches each changes the colour: both texture reads reach the result.
    let (tx, ty) = label_tile();
    let xs = tile(512, 512, tx, ty);
    let full = sl_pin_with(&xs, &[]);
    let no_label = sl_pin_with(&xs, &[("label_height", Value::Float(1e-3))]);
    let no_scratches = sl_pin_with(&xs, &[("scratch_amount", Value::Float(0.0))]);
    let (dl, ds) = (
        max_abs_diff(&full, &no_label),
        max_abs_diff(&full, &no_scratches),
    );
    println!("label changes the tile by {dl}, scratches by {ds}");
    assert!(dl > 0.05 && ds > 0.01, "label {dl}, scratches {ds}");
}

/// The label tile as an interpreter grid, seen from a camera in front of the pin.
fn label_batch() -> ShadingBatch {
    let (tx, ty) = label_tile();
    let xs = tile(512, 512, tx, ty);
    let mut b = ShadingBatch::new(xs.len());
    for (k, x) in xs.iter().enumerate() {
        (b.p[k], b.n[k], b.ng[k]) = (x.p, x.n, x.n);
        (b.dpdu[k], b.dpdv[k]) = (x.dpdu, x.dpdv);
        (b.u[k], b.v[k], b.s[k], b.t[k]) = (x.u, x.v, x.u, x.v);
        (b.du[k], b.dv[k]) = (x.du, x.dv);
        b.i[k] = x.p - Vec3::new(0.2, -1.5, 0.3);
    }
    b.grid = Some((16, 16));
    b
}

#[test]
fn unfactored_bowling_pin_equals_the_factored_pair() {
    let path = ShaderPath::default();
    let original = path.compile("bowling_pin").unwrap();
    let stat = path.compile("bowling_pin_static").unwrap();
    let dynamic = path.compile("plastic_dynamic").unwrap();
    let textures = SlTextures::new(vec![scenes::texture::texture_dir()]);
    let lights = standard_lights(&scenes::builtin::bowling::approach());
    let mut host = TextureHost {
        inner: StandardHost::identity_spaces(lights),
        textures: textures.reader(),
    };
    let name = [("shadermap_name", Value::Str("pin".into()))];

    let mut direct = label_batch();
    BatchInterpreter::new(&original, &[])
        .unwrap()
        .run(&mut direct, &mut host)
        .unwrap();
    let mut texels = label_batch();
    BatchInterpreter::new(&stat, &name)
        .unwrap()
        .run(&mut texels, &mut host)
        .unwrap();
    let mut shaded = label_batch();
    BatchInterpreter::new(&dynamic, &name)
        .unwrap()
        .run(&mut shaded, &mut host)
        .unwrap();
    // The same functions of bowling_pin.h and plastic.h on the same values: bit for bit.
    assert_eq!(direct.ci, shaded.ci);
    assert!(direct.ci.iter().any(|c| c.max_element() > 0.05), "lit");
    assert_eq!(
        textures.loaded(),
        2,
        "label and scratches, each loaded once"
    );
}

/// FLOPs per evaluation the interpreter counts for the pin's phases (paper Table 2's counted
/// operations): the static phase on the label tile (texture filtering is the host's and counts
/// 0 here, like the paper's texture lookups), `plastic_dynamic` under the scene's lights.
#[test]
fn interpreter_flop_counts_of_the_bowling_pin() {
    let (tx, ty) = label_tile();
    let xs = tile(512, 512, tx, ty);
    let mut out = vec![0.0; 3 * xs.len()];
    let static_flops = sl_pin().run(&xs, &mut out).unwrap().flops_per_evaluation();

    let path = ShaderPath::default();
    let dy = SlDynamicPhase::new(path.compile("plastic_dynamic").unwrap(), &[]).unwrap();
    let scene = scenes::builtin::bowling::approach();
    let p = Vec3::new(0.0, 18.0, 0.15);
    let lights: Vec<_> = standard_lights(&scene)
        .iter()
        .map(|l| l.sample(p))
        .collect();
    let x = DynamicInputs {
        p,
        n: Vec3::new(0.0, -1.0, 0.0),
        ng: Vec3::new(0.0, -1.0, 0.0),
        i: Vec3::new(-0.1, 10.0, -1.0),
        uv: glam::Vec2::new(0.75, 0.4),
        lights: &lights,
        seed: 0,
    };
    let (_, stats) = dy.run(&x, &[0.8, 0.8, 0.8]).unwrap();
    let dynamic_flops = stats.flops_per_evaluation();
    println!(
        "FLOPs per evaluation: bowling_pin_static {static_flops} (label tile), \
         plastic_dynamic {dynamic_flops} ({} lights)",
        lights.len()
    );
    // The interpreter's cost model (`sl::interp`, `Builtin` costs); the static count averages
    // the label branch over the tile. Update these when the cost model changes.
    assert_eq!(static_flops, 214.0);
    assert_eq!(dynamic_flops, 262.0);
}
