//! An unfactored surface named by a RIB file, with no factored pair on the shader path, is
//! split by the compiler (`sl::factor`) and renders as its hand-factored pair does.

use render::image::Image;
use render::renderer::{Mode, RenderSettings};
use scenes::rib::RibAnimation;

/// A bowling pin (a sphere standing in for its body) shaded by `surface` lines.
fn rib(surface: &str) -> String {
    let textures = concat!(env!("CARGO_MANIFEST_DIR"), "/data/textures");
    format!(
        r#"
Option "searchpath" "texture" ["{textures}"]
Format 32 24 1
Projection "perspective" "fov" [30]
FrameBegin 1
  Scale 1 1 -1
  Translate 0 -0.19 -1.2
  WorldBegin
    LightSource "distantlight" 1 "from" [0 0 0] "to" [0.3 -0.2 -1]
    LightSource "ambientlight" 2 "intensity" 0.1
    AttributeBegin
      Attribute "shadermap" "resolution" [128 128]
      {surface}
      Translate 0 0.19 0
      Sphere 0.2 -0.2 0.2 360
    AttributeEnd
  WorldEnd
FrameEnd
"#
    )
}

fn render(text: &str, mode: Mode) -> (Image, String) {
    let mut anim = RibAnimation::from_text("pin.rib", text, Vec::new());
    let (mut r, _) = anim
        .start(RenderSettings::new(0, 0, 1, mode))
        .unwrap()
        .unwrap();
    let image = r.render_frame(1).unwrap().image;
    let name = r.report().objects[0].static_phase.clone();
    (image, name)
}

#[test]
fn an_unfactored_surface_is_factored_automatically_and_matches_its_hand_pair() {
    let hand = rib(
        r#"Attribute "shadermap" "string static" ["bowling_pin_static"] "string dynamic" ["plastic_dynamic"]
      Surface "bowling_pin""#,
    );
    let auto = rib(r#"Surface "bowling_pin""#);
    for mode in [Mode::Shadermap, Mode::Direct] {
        let (a, a_name) = render(&auto, mode);
        let (h, h_name) = render(&hand, mode);
        assert_eq!(a_name, "bowling_pin_auto_static");
        assert_eq!(h_name, "bowling_pin_static");
        let diff = a
            .pixels()
            .iter()
            .zip(h.pixels())
            .map(|(p, q)| (*p - *q).abs().max_element())
            .fold(0.0f32, f32::max);
        let lit = a.pixels().iter().filter(|p| p.max_element() > 0.05).count();
        assert!(lit > 50, "{mode:?}: the pin covers {lit} pixels");
        assert!(
            diff < 1e-5,
            "{mode:?}: automatic and hand splits differ by {diff}"
        );
    }
}

#[test]
fn a_surface_with_no_static_work_and_no_pair_is_a_located_error() {
    let dir = std::env::temp_dir().join(format!("rib-auto-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("headlight.sl"),
        "surface headlight() { Ci = Cs * abs(normalize(N) . normalize(I)); }\n",
    )
    .unwrap();
    let text = "Projection \"perspective\"\nWorldBegin\nSurface \"headlight\"\nSphere 1 -1 1 360\nWorldEnd";
    let mut anim = RibAnimation::from_text("bad.rib", text, vec![dir.clone()]);
    let e = match anim.start(RenderSettings::new(8, 8, 1, Mode::Shadermap)) {
        Ok(_) => panic!("a shader with no static work rendered"),
        Err(e) => e.to_string(),
    };
    std::fs::remove_dir_all(&dir).ok();
    assert!(
        e.starts_with("bad.rib:3:1:") && e.contains("no static work"),
        "{e}"
    );
}
