//! `texture()` in SL static phases: names resolve only on the scene's texture search path
//! (absolute names, `..` and symbolic links out of a directory are typed errors, as is a
//! missing file), a failing lookup fails the render cleanly with the error's message, channel
//! selection (`"name"[c]`, `stringparam[c]`) picks channels for float and colour lookups, and
//! each (file, wrap modes) is loaded once.

use glam::Vec3;
use render::image::Image;
use render::image_io::{read_png, write_png};
use render::renderer::{Mode, RenderError, RenderSettings, Renderer};
use render::shading::{FactoredShader, StaticInputs};
use scenes::sl_adapter::{
    ShaderPath, SlDynamicPhase, SlStaticPhase, SlTextures, TextureLookupError,
};
use std::path::PathBuf;
use std::sync::Arc;

/// A fresh directory holding `c.png`, a 4×4 texture of one colour, and the colour as read back
/// (linear, after 8-bit sRGB quantization).
fn texture_dir(tag: &str) -> (PathBuf, Vec3) {
    let dir = std::env::temp_dir().join(format!("sl_texture_{}_{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    write_png(
        dir.join("c.png"),
        &Image::filled(4, 4, Vec3::new(0.2, 0.5, 0.8)),
    )
    .unwrap();
    let c = read_png(dir.join("c.png")).unwrap().pixels()[0];
    (dir, c)
}

fn static_phase(body: &str, dirs: Vec<PathBuf>) -> SlStaticPhase {
    let text =
        format!("shadermap_shader t(string shadermap_name; string tex = \"c.png\";) {{ {body} }}");
    let c = sl::compile(
        sl::Input::Source {
            name: "t.sl",
            text: &text,
        },
        &[],
    )
    .unwrap_or_else(|d| panic!("{}", d.render_to_string()));
    SlStaticPhase::new(Arc::new(c), &[])
        .unwrap()
        .with_textures(Arc::new(SlTextures::new(dirs)))
}

/// A 4×4 grid of texel centres over [0, 1]² (a tile of a 4×4 level).
fn grid() -> Vec<StaticInputs> {
    (0..16)
        .map(|k| StaticInputs {
            u: ((k % 4) as f32 + 0.5) / 4.0,
            v: ((k / 4) as f32 + 0.5) / 4.0,
            du: 0.25,
            dv: 0.25,
            ..StaticInputs::default()
        })
        .collect()
}

/// The first texel's colour channel 0 after running `body`.
fn first_texel(body: &str, dirs: Vec<PathBuf>) -> Result<Vec3, String> {
    let phase = static_phase(body, dirs);
    let xs = grid();
    let mut out = vec![0.0; 3 * xs.len()];
    phase.run(&xs, &mut out).map_err(|e| e.to_string())?;
    Ok(Vec3::new(out[0], out[1], out[2]))
}

fn close(a: Vec3, b: Vec3) -> bool {
    (a - b).abs().max_element() < 1e-5
}

#[test]
fn channels_select_float_and_colour_components() {
    let (dir, c) = texture_dir("channels");
    let d = || vec![dir.clone()];
    let store = |e: &str| format!("shadermap_store(shadermap_name, 0, {e});");
    let rgb = first_texel(&store("color texture(\"c.png\", s, t)"), d()).unwrap();
    assert!(close(rgb, c), "{rgb} vs {c}");
    for (k, want) in [c.x, c.y, c.z].into_iter().enumerate() {
        let e = format!("color(float texture(\"c.png\"[{k}], s, t))");
        let got = first_texel(&store(&e), d()).unwrap();
        assert!(
            close(got, Vec3::splat(want)),
            "channel {k}: {got} vs {want}"
        );
        // The same through a string parameter, and with the implicit (s, t).
        let e = format!("color(float texture(tex[{k}]))");
        let got = first_texel(&store(&e), d()).unwrap();
        assert!(close(got, Vec3::splat(want)), "tex[{k}]: {got} vs {want}");
    }
    // A colour from channel 1 on would need a fourth channel.
    let err = first_texel(&store("color texture(\"c.png\"[1], s, t)"), d()).unwrap_err();
    assert!(err.contains("channels 1..4 requested"), "{err}");
}

#[test]
fn names_resolve_only_on_the_search_path() {
    let (dir, _) = texture_dir("path");
    let set = SlTextures::new(vec![dir.join("missing_dir"), dir.clone()]);
    assert_eq!(
        set.resolve("c.png").unwrap(),
        dir.join("c.png").canonicalize().unwrap()
    );
    assert_eq!(
        set.resolve("./c.png").unwrap(),
        dir.join("c.png").canonicalize().unwrap()
    );
    for bad in ["../c.png", "sub/../../c.png", "/etc/passwd", ""] {
        assert!(
            matches!(
                set.resolve(bad),
                Err(TextureLookupError::OutsidePath { .. })
            ),
            "{bad}: {:?}",
            set.resolve(bad)
        );
    }
    // An absolute path to a file that is on the path is refused too.
    let abs = dir.join("c.png").display().to_string();
    assert!(matches!(
        set.resolve(&abs),
        Err(TextureLookupError::OutsidePath { .. })
    ));
    let missing = set.resolve("nope.png").unwrap_err();
    assert!(matches!(missing, TextureLookupError::NotFound { .. }));
    assert!(missing
        .to_string()
        .contains("not found in the texture search path"));
    // A symbolic link out of a search directory does not resolve.
    let (outside, _) = texture_dir("outside");
    let inner = dir.join("inner");
    std::fs::create_dir_all(&inner).unwrap();
    let link = inner.join("link.png");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(outside.join("c.png"), &link).unwrap();
    let set = SlTextures::new(vec![inner]);
    assert!(matches!(
        set.resolve("link.png"),
        Err(TextureLookupError::NotFound { .. })
    ));
    // No search path: nothing resolves.
    assert!(matches!(
        SlTextures::new(Vec::new()).resolve("c.png"),
        Err(TextureLookupError::NotFound { .. })
    ));
}

#[test]
fn a_texture_is_loaded_once_per_wrap_mode() {
    let (dir, c) = texture_dir("once");
    let set = Arc::new(SlTextures::new(vec![dir]));
    let body = "shadermap_store(shadermap_name, 0, color texture(tex, s, t) \
                + color texture(\"c.png\", s, t, \"wrap\", \"periodic\"));";
    let text =
        format!("shadermap_shader t(string shadermap_name; string tex = \"c.png\";) {{ {body} }}");
    let compiled = Arc::new(
        sl::compile(
            sl::Input::Source {
                name: "t.sl",
                text: &text,
            },
            &[],
        )
        .unwrap(),
    );
    let phase = SlStaticPhase::new(compiled, &[])
        .unwrap()
        .with_textures(set.clone());
    let xs = grid();
    let mut out = vec![0.0; 3 * xs.len()];
    for _ in 0..3 {
        phase.run(&xs, &mut out).unwrap();
    }
    assert!(close(Vec3::new(out[0], out[1], out[2]), 2.0 * c));
    assert_eq!(set.loaded(), 2, "one clamped and one periodic map of c.png");
}

/// The rings scene with the floor's static phase replaced by `body` (storing a colour) and
/// `plastic_dynamic.sl` reading it; textures from `dirs`.
fn render_floor(body: &str, dirs: Vec<PathBuf>, mode: Mode) -> Result<(), RenderError> {
    let mut scene = scenes::builtin::rings::scene();
    let plastic = ShaderPath::default().compile("plastic_dynamic").unwrap();
    let floor = scene
        .objects
        .iter_mut()
        .find(|o| o.name == "floor")
        .unwrap();
    floor.binding.shader = FactoredShader {
        static_phase: Arc::new(static_phase(body, dirs)),
        dynamic_phase: Arc::new(SlDynamicPhase::new(plastic, &[]).unwrap()),
    };
    let mut r = Renderer::new(scene, RenderSettings::new(64, 36, 1, mode))?;
    r.render_frame(0).map(|_| ())
}

#[test]
fn texture_errors_fail_the_render_cleanly() {
    let (dir, _) = texture_dir("render");
    let body = |name: &str| {
        format!("shadermap_store(shadermap_name, 0, color texture(\"{name}\", s, t));")
    };
    // The good texture renders in both modes.
    for mode in [Mode::Shadermap, Mode::Direct] {
        render_floor(&body("c.png"), vec![dir.clone()], mode).unwrap();
    }
    for (name, message) in [
        ("missing.png", "not found in the texture search path"),
        ("../c.png", "`..` are not allowed"),
    ] {
        let e = render_floor(&body(name), vec![dir.clone()], Mode::Shadermap).unwrap_err();
        assert!(matches!(e, RenderError::Shadermap(_)), "{e}");
        assert!(e.to_string().contains(message), "{e}");
        let e = render_floor(&body(name), vec![dir.clone()], Mode::Direct).unwrap_err();
        assert!(matches!(e, RenderError::Shading { .. }), "{e}");
        assert!(e.to_string().contains(message), "{e}");
    }
    // A file that is no PNG is a load error naming the file.
    std::fs::write(dir.join("junk.png"), b"not a png").unwrap();
    let e = render_floor(&body("junk.png"), vec![dir.clone()], Mode::Direct).unwrap_err();
    assert!(e.to_string().contains("junk.png"), "{e}");
}
