//! The frame reader on small RIB texts: frames, options, transforms, attributes, archives,
//! located errors and warnings.

use std::path::Path;

use glam::{Mat4, Vec3};
use rib::{Frame, FrameReader, Geometry, RibError, RibReader};

fn frames(text: &str) -> Result<(Vec<Frame>, Vec<String>), RibError> {
    let mut r = FrameReader::new(RibReader::from_text("t.rib", text));
    let mut out = Vec::new();
    while let Some(f) = r.next_frame()? {
        out.push(f);
    }
    let warnings = r.take_warnings().iter().map(|w| w.to_string()).collect();
    Ok((out, warnings))
}

fn error(text: &str) -> String {
    frames(text).expect_err("the text is malformed").to_string()
}

const ANIMATION: &str = r#"
version 3.03
Option "searchpath" "shader" ["shaders:&"]
Format 64 48 1
Display "out.png" "file" "rgb"
FrameBegin 7
  Projection "perspective" "fov" [40]
  Translate 0 0 5
  WorldBegin
    LightSource "distantlight" 1 "intensity" 0.8
    AttributeBegin
      Attribute "identifier" "name" ["ball"]
      Color [1 0 0]
      Surface "oakplank" "float ringscale" [12]
      Translate 1 0 0
      Sphere 1 -1 1 360
    AttributeEnd
    Declare "foo" "uniform float"
    Polygon "P" [0 0 0 1 0 0 1 1 0] "foo" 3
  WorldEnd
FrameEnd
FrameBegin 8
  WorldBegin
  Disk 0 1 360
  WorldEnd
FrameEnd
"#;

#[test]
fn an_animation_reads_frame_by_frame() {
    let (f, warnings) = frames(ANIMATION).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(f.len(), 2);
    assert_eq!((f[0].number, f[1].number), (Some(7), Some(8)));
    assert_eq!(f[0].options.format, (64, 48, 1.0));
    assert_eq!(f[0].options.projection, ("perspective".into(), Some(40.0)));
    // Options in a frame block end with it; those outside last.
    assert_eq!(f[1].options.projection.0, "orthographic");
    assert_eq!(f[1].options.format, (64, 48, 1.0));
    assert_eq!(f[0].options.shader_path, vec![Path::new("shaders")]);
    assert_eq!(
        f[0].camera_from_world,
        Mat4::from_translation(Vec3::new(0.0, 0.0, 5.0))
    );
    let w = &f[0].world;
    assert_eq!(w.lights.len(), 1);
    assert_eq!(w.primitives.len(), 2);
    let ball = &w.primitives[0];
    assert_eq!(ball.attributes.identifier.as_deref(), Some("ball"));
    assert_eq!(ball.attributes.color, [1.0, 0.0, 0.0]);
    let surface = ball.attributes.surface.as_ref().unwrap();
    assert_eq!(surface.name, "oakplank");
    assert_eq!(surface.params.floats("ringscale"), Some(&[12.0][..]));
    assert_eq!(
        ball.world_from_object.transform_point3(Vec3::ZERO),
        Vec3::new(1.0, 0.0, 0.0)
    );
    // The attribute block restored the state: the polygon is at the origin, uncoloured.
    let poly = &w.primitives[1];
    assert_eq!(poly.world_from_object, Mat4::IDENTITY);
    assert_eq!(poly.attributes.color, [1.0; 3]);
    assert_eq!(poly.geometry, Geometry::Polygon { vertices: 3 });
    assert_eq!(poly.params.floats("foo"), Some(&[3.0][..]));
}

#[test]
fn rotate_and_scale_compose_as_rispec_says() {
    // Translate then Rotate: the rotation applies to the object first.
    let (f, _) =
        frames("WorldBegin Translate 1 0 0 Rotate 90 0 0 1 Scale 2 2 2 Sphere 1 -1 1 360 WorldEnd")
            .unwrap();
    let m = f[0].world.primitives[0].world_from_object;
    let p = m.transform_point3(Vec3::new(1.0, 0.0, 0.0));
    assert!((p - Vec3::new(1.0, 2.0, 0.0)).length() < 1e-5, "{p}");
    assert_eq!(f[0].number, None);
}

#[test]
fn unsupported_requests_warn_once_per_name() {
    let (_, w) = frames(
        "Exposure 1 2\nExposure 1 2\nWorldBegin\nSides 2\nAttribute \"displacementbound\" \"sphere\" 1\nWorldEnd",
    )
    .unwrap();
    assert_eq!(w.len(), 3, "{w:?}");
    assert!(w[0].starts_with("t.rib:1:1: warning: Exposure"), "{w:?}");
    assert!(w[1].starts_with("t.rib:4:1: warning: Sides"), "{w:?}");
    assert!(w[2].contains("displacementbound"), "{w:?}");
}

#[test]
fn malformed_requests_are_located_errors() {
    let cases = [
        ("WorldBegin\nSphere 1 -1 1\nWorldEnd", "t.rib:2:1", "expected 4 numbers"),
        ("WorldBegin\nAttributeEnd\nWorldEnd", "t.rib:2:1", "without its Begin"),
        ("WorldBegin\nAttributeBegin\nWorldEnd", "t.rib:2:1", "still open"),
        ("FrameBegin 1\nWorldBegin\nSphere 1 -1 1 360", "t.rib:2:1", "ends inside"),
        ("WorldBegin\nPolygon \"P\" [0 0 0 1 0 0 1 1]\nWorldEnd", "t.rib:2:9", "3 numbers each"),
        (
            "WorldBegin\nPolygon \"P\" [0 0 0 1 0 0 1 1 0] \"Cs\" [1 0 0]\nWorldEnd",
            "t.rib:2:33",
            "expected 9",
        ),
        ("WorldBegin\nSphere 1 -1 1 360 \"Kd\" \"x\"\nWorldEnd", "t.rib:2:24", "declared Float"),
        ("WorldBegin\nSphere 1 -1 1 [360\nWorldEnd", "t.rib:2:15", "never closed"),
        ("Sphere 1 -1 1 360", "t.rib:1:1", "before WorldBegin"),
        ("WorldBegin\nFormat 1 1 1\nWorldEnd", "t.rib:2:1", "option"),
        ("WorldEnd", "t.rib:1:1", "WorldEnd without"),
        ("1 2 3", "t.rib:1:1", "expected a request name"),
        ("WorldBegin Translate 1 nan 3 WorldEnd", "t.rib:1:12", "expected 3 numbers"),
        (
            "WorldBegin\nPointsPolygons [3] [0 1 5] \"P\" [0 0 0 1 0 0 1 1 0]\nWorldEnd",
            "t.rib:2:1",
            "beyond the 3 points",
        ),
        (
            "WorldBegin\nPatchMesh \"bicubic\" 5 \"nonperiodic\" 4 \"nonperiodic\" \"P\" [0 0 0]\nWorldEnd",
            "t.rib:2:1",
            "P",
        ),
    ];
    for (text, at, what) in cases {
        let e = error(text);
        assert!(
            e.starts_with(at) && e.contains(what),
            "{text:?} gave {e:?}, expected {at} … {what}"
        );
    }
}

#[test]
fn reports_show_the_line_with_a_caret() {
    let e = frames("WorldBegin\n  Sphere 1 -1 \"x\"\nWorldEnd").unwrap_err();
    let report = e.report();
    assert!(report.contains("t.rib:2:3"), "{report}");
    assert!(report.contains("Sphere 1 -1 \"x\""), "{report}");
    assert!(report.contains('^'), "{report}");
}

fn write(dir: &Path, name: &str, text: &str) {
    std::fs::write(dir.join(name), text).unwrap();
}

fn read_file(path: &Path) -> Result<Vec<Frame>, RibError> {
    let mut r = FrameReader::new(RibReader::open(path)?);
    let mut out = Vec::new();
    while let Some(f) = r.next_frame()? {
        out.push(f);
    }
    Ok(out)
}

fn temp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("rib-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn archives_are_read_in_place_from_the_search_path() {
    let dir = temp("archive");
    std::fs::create_dir_all(dir.join("lib")).unwrap();
    write(&dir, "lib/ball.rib", "Sphere 1 -1 1 360\n");
    write(
        &dir,
        "main.rib",
        "Option \"searchpath\" \"archive\" [\"lib\"]\nWorldBegin\nReadArchive \"ball.rib\"\nDisk 0 1 360\nWorldEnd\n",
    );
    // The search path is relative to where the renderer runs: run from `dir`.
    let main = dir.join("main.rib");
    let prev = std::env::current_dir().unwrap();
    std::env::set_current_dir(&dir).unwrap();
    let f = read_file(&main);
    std::env::set_current_dir(prev).unwrap();
    let f = f.unwrap();
    assert_eq!(f[0].world.primitives.len(), 2);
    assert!(matches!(
        f[0].world.primitives[0].geometry,
        Geometry::Sphere { .. }
    ));
}

#[test]
fn archive_cycles_and_depth_are_errors() {
    let dir = temp("cycle");
    write(&dir, "a.rib", "ReadArchive \"b.rib\"\n");
    write(&dir, "b.rib", "ReadArchive \"a.rib\"\n");
    let e = read_file(&dir.join("a.rib")).unwrap_err().to_string();
    assert!(e.contains("b.rib:1:13") && e.contains("cycle"), "{e}");
    // A chain of distinct archives deeper than the limit.
    for k in 0..=rib::MAX_ARCHIVE_DEPTH + 1 {
        write(
            &dir,
            &format!("d{k}.rib"),
            &format!("ReadArchive \"d{}.rib\"\n", k + 1),
        );
    }
    let e = read_file(&dir.join("d0.rib")).unwrap_err().to_string();
    assert!(e.contains("nests deeper"), "{e}");
    let e = read_file(&dir.join("missing.rib")).unwrap_err().to_string();
    assert!(e.contains("missing.rib"), "{e}");
    write(&dir, "m.rib", "ReadArchive \"nowhere.rib\"\n");
    let e = read_file(&dir.join("m.rib")).unwrap_err().to_string();
    assert!(e.contains("m.rib:1:13") && e.contains("no archive"), "{e}");
}

#[test]
fn frames_stream_without_reading_ahead() {
    // A file whose second frame is broken still yields its first frame first.
    let mut r = FrameReader::new(RibReader::from_text(
        "t.rib",
        "FrameBegin 1 WorldBegin WorldEnd FrameEnd FrameBegin 2 WorldBegin Sphere WorldEnd FrameEnd",
    ));
    assert_eq!(r.next_frame().unwrap().unwrap().number, Some(1));
    assert!(r.next_frame().is_err());
    assert!(r.next_frame().unwrap().is_none());
}

#[test]
fn garbage_stops_early() {
    let words: String = (0..200).map(|k| format!("Word{k} ")).collect();
    let e = error(&words);
    assert!(e.contains("not RIB"), "{e}");
}

#[test]
fn warnings_and_declarations_are_bounded() {
    let options: String = (0..1000)
        .map(|k| format!("Option \"o{k}\" \"x\" 1\n"))
        .collect();
    let (_, w) = frames(&format!("{options}WorldBegin WorldEnd")).unwrap();
    assert_eq!(w.len(), rib::MAX_WARNINGS + 1);
    assert!(w.last().unwrap().contains("not shown"));
    let declares: String = (0..=rib::MAX_DECLARATIONS)
        .map(|k| format!("Declare \"d{k}\" \"float\"\n"))
        .collect();
    assert!(error(&declares).contains("names declared"));
}

#[test]
fn an_added_display_keeps_the_first_and_names_the_image_when_alone() {
    let text = |displays: &str| {
        format!("{displays}\nFrameBegin 1\nWorldBegin\nSphere 1 -1 1 360\nWorldEnd\nFrameEnd\n")
    };
    let name = |t: &str| {
        let (f, _) = frames(t).unwrap();
        f[0].options.display.clone().map(|(name, _, _)| name)
    };
    let both =
        text("Display \"beauty.tif\" \"file\" \"rgb\"\nDisplay \"+normal.tif\" \"file\" \"N\"");
    assert_eq!(name(&both).as_deref(), Some("beauty.tif"));
    let alone = text("Display \"+detail.tif\" \"file\" \"rgb\"");
    assert_eq!(name(&alone).as_deref(), Some("detail.tif"));
}
