//! RIB animations through the renderer: the identity rule keeps a shadermap across a rigid move
//! (no tile is produced again) and makes a new one when a static input changes.

use render::renderer::{Mode, RenderSettings};
use scenes::rib::RibAnimation;

/// Three frames: the ball and the camera move together by one unit (the view is unchanged),
/// then the ball's colour — a static input of `plastic` (`constant_static`'s colour) — changes.
const RIB: &str = r#"
Format 32 24 1
Projection "perspective" "fov" [40]
FrameBegin 1
  Scale 1 1 -1
  Translate 0 0 -4
  WorldBegin
    LightSource "distantlight" 1 "from" [0 0 0] "to" [0 0 -1]
    AttributeBegin
      Attribute "identifier" "name" ["ball"]
      Attribute "shadermap" "resolution" [64 64]
      Color [0.8 0.3 0.2]
      Surface "plastic" "Kd" 0.7
      Sphere 1 -1 1 360
    AttributeEnd
  WorldEnd
FrameEnd
FrameBegin 2
  Scale 1 1 -1
  Translate -1 0 -4
  WorldBegin
    LightSource "distantlight" 1 "from" [0 0 0] "to" [0 0 -1]
    AttributeBegin
      Attribute "identifier" "name" ["ball"]
      Attribute "shadermap" "resolution" [64 64]
      Translate 1 0 0
      Color [0.8 0.3 0.2]
      Surface "plastic" "Kd" 0.7
      Sphere 1 -1 1 360
    AttributeEnd
  WorldEnd
FrameEnd
FrameBegin 3
  Scale 1 1 -1
  Translate -1 0 -4
  WorldBegin
    LightSource "distantlight" 1 "from" [0 0 0] "to" [0 0 -1]
    AttributeBegin
      Attribute "identifier" "name" ["ball"]
      Attribute "shadermap" "resolution" [64 64]
      Translate 1 0 0
      Color [0.2 0.3 0.8]
      Surface "plastic" "Kd" 0.7
      Sphere 1 -1 1 360
    AttributeEnd
  WorldEnd
FrameEnd
"#;

fn tiles(r: &render::renderer::Renderer) -> Vec<u64> {
    r.report()
        .objects
        .iter()
        .map(|o| o.tally.counts.tiles_produced)
        .collect()
}

#[test]
fn a_rigid_move_keeps_the_shadermap_and_a_changed_colour_makes_a_new_one() {
    let mut anim = RibAnimation::from_text("identity.rib", RIB, Vec::new());
    let settings = RenderSettings::new(0, 0, 1, Mode::Shadermap);
    let (mut r, info) = anim.start(settings).unwrap().unwrap();
    assert_eq!(info.number, Some(1));
    assert!(!info.mirrored, "Scale 1 1 -1 makes the camera right-handed");
    assert_eq!((r.settings().width, r.settings().height), (32, 24));
    let first = r.render_frame(0).unwrap();
    let after_first = tiles(&r);
    assert_eq!(after_first.len(), 1);
    assert!(after_first[0] > 0);

    let info = anim.advance(&mut r).unwrap().unwrap();
    assert_eq!(info.number, Some(2));
    let second = r.render_frame(1).unwrap();
    assert_eq!(tiles(&r), after_first, "a rigid move produced tiles again");
    assert_eq!(anim.stats().kept, 1);
    // The same view of the same object (the jitter differs by frame, so compare means).
    let mean = |i: &render::image::Image| {
        i.pixels().iter().map(|p| p.x + p.y + p.z).sum::<f32>() / i.pixels().len() as f32
    };
    assert!((mean(&first.image) - mean(&second.image)).abs() < 0.02);

    anim.advance(&mut r).unwrap().unwrap();
    let third = r.render_frame(2).unwrap();
    // Only the new, blue ball is drawn: the old red one is hidden.
    let sum = third
        .image
        .pixels()
        .iter()
        .fold(glam::Vec3::ZERO, |a, p| a + *p);
    assert!(sum.z > 2.0 * sum.x, "{sum}");
    let after_third = tiles(&r);
    assert_eq!(
        after_third.len(),
        2,
        "a new object (and shadermap) for the new colour"
    );
    assert_eq!(
        after_third[0], after_first[0],
        "the old shadermap is not read again"
    );
    assert!(after_third[1] > 0);
    let stats = anim.stats();
    assert_eq!(
        (stats.frames, stats.created, stats.kept, stats.replaced),
        (3, 2, 1, 1)
    );
    assert!(anim.advance(&mut r).unwrap().is_none());
}

#[test]
fn unknown_shaders_and_parameters_are_located_errors() {
    let p = "Projection \"perspective\"\n";
    let cases = [
        (
            "WorldBegin\nSurface \"nosuch\"\nSphere 1 -1 1 360\nWorldEnd",
            "3:1",
            "not found",
        ),
        (
            "WorldBegin\nSurface \"plastic\" \"Kz\" 1\nSphere 1 -1 1 360\nWorldEnd",
            "3:19",
            "neither",
        ),
        (
            "WorldBegin\nSurface \"plastic\" \"Kd\" \"x\"\nSphere 1 -1 1 360\nWorldEnd",
            "3:24",
            "declared",
        ),
        ("WorldBegin\nSphere 0 -1 1 360\nWorldEnd", "3:1", "radius"),
        (
            "WorldBegin\nScale 1 2 1\nSphere 1 -1 1 360\nWorldEnd",
            "4:1",
            "non-uniform",
        ),
    ];
    for (text, at, what) in cases {
        let text = format!("{p}{text}");
        let mut anim = RibAnimation::from_text("bad.rib", &text, Vec::new());
        let e = match anim.start(RenderSettings::new(8, 8, 1, Mode::Shadermap)) {
            Ok(_) => panic!("{text:?} rendered"),
            Err(e) => e.to_string(),
        };
        let at = format!("bad.rib:{at}:");
        assert!(
            e.starts_with(&at) && e.contains(what),
            "{text:?} gave {e:?}, expected {at} … {what}"
        );
    }
    let mut anim = RibAnimation::from_text(
        "bad.rib",
        "Projection \"orthographic\"\nWorldBegin\nWorldEnd",
        Vec::new(),
    );
    let e = anim
        .start(RenderSettings::new(8, 8, 1, Mode::Shadermap))
        .err()
        .unwrap()
        .to_string();
    assert!(
        e.starts_with("bad.rib:2:1:") && e.contains("perspective"),
        "{e}"
    );
}

#[test]
fn a_thousand_frame_animation_streams_with_one_object() {
    // The ball rolls along x for 1000 frames: one object and one shadermap the whole way, the
    // reader holding one frame at a time.
    let mut text = String::from("Format 8 6 1\nProjection \"perspective\" \"fov\" [40]\n");
    for f in 0..1000 {
        let x = f as f32 * 0.001;
        text.push_str(&format!(
            "FrameBegin {f}\n Scale 1 1 -1\n Translate 0 0 -5\n WorldBegin\n  AttributeBegin\n   \
             Translate {x} 0 0\n   Attribute \"shadermap\" \"resolution\" [32 32]\n   \
             Surface \"constant\"\n   Sphere 1 -1 1 360\n  AttributeEnd\n WorldEnd\nFrameEnd\n"
        ));
    }
    let mut anim = RibAnimation::from_text("long.rib", &text, Vec::new());
    let (mut r, mut info) = anim
        .start(RenderSettings::new(0, 0, 1, Mode::Shadermap))
        .unwrap()
        .unwrap();
    loop {
        let n = info.number.unwrap();
        if n % 250 == 0 {
            r.render_frame(n as u32).unwrap();
        }
        match anim.advance(&mut r).unwrap() {
            Some(i) => info = i,
            None => break,
        }
    }
    assert_eq!(r.scene().objects.len(), 1);
    let s = anim.stats();
    assert_eq!((s.frames, s.created, s.kept, s.replaced), (1000, 1, 999, 0));
}

#[test]
fn every_geometry_request_renders_in_both_modes() {
    let text = r#"Format 24 18 1
Projection "perspective" "fov" [60]
Scale 1 1 -1
Translate 0 0 -8
WorldBegin
LightSource "distantlight" 1 "from" [0 0 0] "to" [0 0 -1]
Surface "plastic"
Attribute "shadermap" "resolution" [64 64]
TransformBegin Translate -3 2 0 Sphere 1 -0.5 0.8 270 TransformEnd
TransformBegin Translate -1 2 0 Cylinder 0.5 -0.5 0.5 300 TransformEnd
TransformBegin Translate 1 2 0 Cone 1 0.6 360 TransformEnd
TransformBegin Translate 3 2 0 Disk 0 0.7 360 TransformEnd
TransformBegin Translate -3 0 0 Torus 0.6 0.2 0 360 360 TransformEnd
TransformBegin Translate -1 0 0 Hyperboloid 0.5 0 -0.5 0.2 0.4 0.5 360 TransformEnd
TransformBegin Translate 1 0 0 Paraboloid 0.6 0 1 360 TransformEnd
TransformBegin Translate 3 0 0 Patch "bilinear" "P" [0 0 0 1 0 0 0 1 0 1 1 0.3] TransformEnd
TransformBegin Translate -3 -2 0
  Basis "catmull-rom" 1 "b-spline" 1
  PatchMesh "bicubic" 5 "nonperiodic" 4 "periodic" "P" [
    0 0 0  0.5 0 0.2  1 0 0  1.5 0 0.2  2 0 0
    0 0.5 0.1  0.5 0.5 0.3  1 0.5 0.1  1.5 0.5 0.3  2 0.5 0.1
    0 1 0  0.5 1 0.2  1 1 0  1.5 1 0.2  2 1 0
    0 1.5 0.1  0.5 1.5 0.3  1 1.5 0.1  1.5 1.5 0.3  2 1.5 0.1]
TransformEnd
TransformBegin Translate 0 -2 0 Polygon "P" [0 0 0 1 0 0 1 1 0 0.5 0.4 0 0 1 0] TransformEnd
TransformBegin Translate 1.5 -2 0
  PointsGeneralPolygons [2] [4 3] [0 1 2 3 4 5 6]
    "P" [0 0 0 1 0 0 1 1 0 0 1 0 0.2 0.2 0 0.5 0.2 0 0.2 0.5 0]
TransformEnd
TransformBegin Translate 3 -2 0 Scale 1 0.5 1
  PointsPolygons [3 3] [0 1 2 0 2 3] "P" [0 0 0 1 0 0 1 1 0 0 1 0]
TransformEnd
WorldEnd
"#;
    for mode in [Mode::Shadermap, Mode::Direct] {
        let mut anim = RibAnimation::from_text("all.rib", text, Vec::new());
        let (mut r, _) = anim
            .start(RenderSettings::new(0, 0, 1, mode))
            .unwrap()
            .unwrap();
        assert_eq!(r.scene().objects.len(), 12);
        let out = r.render_frame(0).unwrap();
        assert!(out.image.pixels().iter().all(|p| p.is_finite()));
        // Holes are filled, with a warning; the non-uniform Scale is baked into the points.
        let w = anim.take_warnings();
        assert!(w.iter().any(|w| w.message.contains("holes")), "{w:?}");
    }
}
