//! The round trip: a built-in scene written as RIB (`rib::export`) and read back renders the
//! same images bit for bit as the scene itself through the SL twins it names, in both modes
//! (tiny sizes, a few frames) — and so as the native scene wherever the twins equal the
//! natives (every scene but rings, whose twin differs from the native rings).

use render::image::Image;
use render::renderer::{Mode, RenderSettings, Renderer};
use scenes::rib::export::export_rib;
use scenes::rib::RibAnimation;
use scenes::sl_adapter::{use_sl_shaders, ShaderPath};
use shadermap::TexelPrecision;

/// The built-in scene through the SL twins of its phases (what the exported RIB names) and
/// its native standard lights (what the RIB's `LightSource`s read back as).
fn builtin(name: &str, s: &RenderSettings, frames: &[u32]) -> Vec<Image> {
    let mut scene = (scenes::find(name).unwrap().build)();
    let lights = scene.lights.clone();
    use_sl_shaders(&mut scene, &ShaderPath::default()).unwrap();
    scene.lights = lights;
    let mut r = Renderer::new(scene, *s).unwrap();
    frames
        .iter()
        .map(|&f| r.render_frame(f).unwrap().image)
        .collect()
}

fn through_rib(name: &str, s: &RenderSettings, frames: &[u32]) -> Vec<Image> {
    let scene = (scenes::find(name).unwrap().build)();
    let mut text = Vec::new();
    export_rib(&scene, &mut text).unwrap();
    let text = String::from_utf8(text).unwrap();
    let mut anim = RibAnimation::from_text(&format!("{name}.rib"), &text, Vec::new());
    let (mut r, mut info) = anim.start(*s).unwrap().unwrap();
    let mut out = Vec::new();
    loop {
        let n = info.number.unwrap() as u32;
        assert!(!info.mirrored);
        if frames.contains(&n) {
            out.push(r.render_frame(n).unwrap().image);
        }
        if n >= *frames.iter().max().unwrap() {
            break;
        }
        info = anim.advance(&mut r).unwrap().unwrap();
    }
    let stats = anim.stats();
    assert_eq!(stats.replaced, 0, "{stats:?}");
    out
}

#[test]
fn rings_round_trips_bit_for_bit_in_both_modes() {
    for mode in [Mode::Shadermap, Mode::Direct] {
        let s = RenderSettings::new(32, 18, 1, mode);
        let frames = [0, 5];
        let a = builtin("rings", &s, &frames);
        let b = through_rib("rings", &s, &frames);
        for (k, (x, y)) in a.iter().zip(&b).enumerate() {
            let differ = x
                .pixels()
                .iter()
                .zip(y.pixels())
                .filter(|(p, q)| p != q)
                .count();
            assert_eq!(
                differ, 0,
                "{mode:?} frame {}: {differ} pixels differ",
                frames[k]
            );
        }
    }
}

#[test]
fn every_exportable_builtin_round_trips_in_both_modes() {
    for (name, frame) in [
        ("bowling", 60),
        ("bowling-approach", 10),
        ("walking", 30),
        ("spinning", 12),
    ] {
        for mode in [Mode::Shadermap, Mode::Direct] {
            let s = RenderSettings::new(24, 14, 1, mode);
            let a = builtin(name, &s, &[frame]);
            let b = through_rib(name, &s, &[frame]);
            let differ = a[0]
                .pixels()
                .iter()
                .zip(b[0].pixels())
                .filter(|(p, q)| p != q)
                .count();
            assert_eq!(differ, 0, "{name} {mode:?}: {differ} pixels differ");
        }
    }
}

#[test]
fn the_exported_animation_reuses_its_shadermaps_as_the_builtin_does() {
    // The paper's kind of shot (the camera moves over procedurally shaded objects): the RIB's
    // counts — static and dynamic evaluations, tiles, lookups — are the built-in scene's,
    // so its reuse ratios are too.
    let s = RenderSettings::new(32, 18, 1, Mode::Shadermap);
    let frames: Vec<u32> = (0..6).collect();
    let mut scene = (scenes::find("rings").unwrap().build)();
    let lights = scene.lights.clone();
    use_sl_shaders(&mut scene, &ShaderPath::default()).unwrap();
    scene.lights = lights;
    let mut a = Renderer::new(scene.clone(), s).unwrap();
    for &f in &frames {
        a.render_frame(f).unwrap();
    }
    let mut text = Vec::new();
    export_rib(&scene, &mut text).unwrap();
    let mut anim =
        RibAnimation::from_text("rings.rib", std::str::from_utf8(&text).unwrap(), Vec::new());
    let (mut b, mut info) = anim.start(s).unwrap().unwrap();
    let mut first_tiles = 0;
    loop {
        b.render_frame(info.number.unwrap() as u32).unwrap();
        if info.number == Some(0) {
            first_tiles = b.report().total().counts.tiles_produced;
        }
        if info.number == Some(5) {
            break;
        }
        info = anim.advance(&mut b).unwrap().unwrap();
    }
    let counts =
        |r: &Renderer| -> Vec<_> { r.report().objects.iter().map(|o| o.tally.counts).collect() };
    assert_eq!(counts(&a), counts(&b));
    let total = b.report().total();
    // The shadermaps were reused: the five later frames together produced fewer tiles than
    // the first frame did.
    let later = total.counts.tiles_produced - first_tiles;
    assert!(
        later < first_tiles,
        "{later} tiles after a first frame of {first_tiles}"
    );
    assert_eq!(anim.stats().kept, 3 * 5);
}

#[test]
fn what_rib_cannot_say_is_refused() {
    // A scene-provided mesh that is no patch set.
    let mut scene = (scenes::find("rings").unwrap().build)();
    let floor = &mut scene.objects[0];
    floor.mesh = Some(std::sync::Arc::new(
        floor
            .surface
            .tessellate(render::surface::TessQuality::default()),
    ));
    let e = export_rib(&scene, &mut Vec::new()).unwrap_err().to_string();
    assert!(e.contains("floor") && e.contains("tessellation"), "{e}");
}

#[test]
fn the_paper_scenes_round_trip_bit_for_bit_against_their_native_shaders() {
    // Their SL twins equal the native phases bit for bit (tests/sl_scenes.rs measures it for
    // bowling, spinning and walking), so the RIB equals the native built-in scene itself.
    for (name, frame) in [
        ("bowling", 70),
        ("bowling-approach", 20),
        ("spinning", 30),
        ("walking", 50),
    ] {
        for mode in [Mode::Shadermap, Mode::Direct] {
            // Both in float: the native phases store their colours as halves by default, their
            // SL twins in float (an SL phase does not say what its channels hold).
            let s = RenderSettings {
                texel_precision: Some(TexelPrecision::Float),
                ..RenderSettings::new(24, 14, 1, mode)
            };
            let scene = (scenes::find(name).unwrap().build)();
            let native = Renderer::new(scene, s)
                .unwrap()
                .render_frame(frame)
                .unwrap()
                .image;
            let rib = through_rib(name, &s, &[frame]);
            let differ = native
                .pixels()
                .iter()
                .zip(rib[0].pixels())
                .filter(|(p, q)| p != q)
                .count();
            assert_eq!(
                differ, 0,
                "{name} {mode:?}: {differ} pixels differ from the native scene"
            );
        }
    }
}
