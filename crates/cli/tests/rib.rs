//! `shadermaps render FILE.rib` end to end: a small animation's files, and bad RIB input —
//! truncated, unbalanced, wrong counts, unknown shaders, huge numbers, 100 MB of garbage,
//! archive recursion and cycles — is one located line on stderr with exit code 2.

use std::path::Path;
use std::process::Output;

mod common;
use common::{scratch_dir as scratch, shadermaps, stderr};

/// Renders `rib` (a file in `dir`) tiny; returns the output.
fn render(dir: &Path, rib: &str) -> Output {
    let out = dir.join("out");
    shadermaps(&[
        "render",
        dir.join(rib).to_str().unwrap(),
        "--size",
        "16x12",
        "--spp",
        "1",
        "--threads",
        "1",
        "--out",
        out.to_str().unwrap(),
    ])
}

const GOOD: &str = r#"Projection "perspective" "fov" [40]
Display "shot.png" "file" "rgb"
FrameBegin 10
  Translate 0 0 4
  WorldBegin
    LightSource "pointlight" 1 "from" [0 0 -3] "intensity" 8
    Surface "plastic"
    Sphere 1 -1 1 360
    Exposure 1 2.2
  WorldEnd
FrameEnd
FrameBegin 11
  Translate 0 0 4
  WorldBegin
    LightSource "pointlight" 1 "from" [0 0 -3] "intensity" 8
    Translate 0.1 0 0
    Surface "plastic"
    Sphere 1 -1 1 360
  WorldEnd
FrameEnd
"#;

#[test]
fn an_animation_renders_frames_named_from_display_and_frame_begin() {
    let dir = scratch("good");
    std::fs::write(dir.join("a.rib"), GOOD).unwrap();
    let o = render(&dir, "a.rib");
    assert!(o.status.success(), "{}", stderr(&o));
    for f in [
        "shot_0010.png",
        "shot_0011.png",
        "stats.json",
        "identity.json",
    ] {
        assert!(dir.join("out").join(f).is_file(), "{f} missing");
    }
    // The unsupported request is a located warning, once.
    let e = stderr(&o);
    assert_eq!(e.matches("Exposure").count(), 1, "{e}");
    assert!(e.contains("a.rib:9:5: warning: Exposure"), "{e}");
    let id: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/identity.json")).unwrap())
            .unwrap();
    assert_eq!(id["identity"]["kept"], 1, "{id}");
    assert_eq!(id["identity"]["created"], 1, "{id}");
    // The left-handed camera renders the sphere lit: not an empty image.
    let png = std::fs::metadata(dir.join("out/shot_0010.png"))
        .unwrap()
        .len();
    assert!(png > 100);
}

/// Writes `text` to `dir/bad.rib`, renders it, and checks the failure is one located line.
fn check_bad(dir: &Path, text: &[u8], at: &str, what: &str) {
    std::fs::write(dir.join("bad.rib"), text).unwrap();
    let o = render(dir, "bad.rib");
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{e}");
    let line = e.lines().last().unwrap_or("");
    assert!(
        line.starts_with("shadermaps: error: ") && line.contains(at) && line.contains(what),
        "expected {at} … {what}, got {e}"
    );
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn bad_rib_is_a_located_error_and_exit_2() {
    let dir = scratch("bad");
    let cut = &GOOD[..GOOD.find("Sphere").unwrap() + 9];
    let cases: &[(&str, &str, &str)] = &[
        (cut, "bad.rib:8:5", "expected 4 numbers"),
        ("WorldBegin\nAttributeBegin\nWorldEnd\n", "bad.rib:2:1", "still open"),
        ("WorldBegin\nTransformEnd\nWorldEnd\n", "bad.rib:2:1", "without its Begin"),
        ("Projection \"perspective\"\nWorldBegin\nSurface \"nosuch\"\nSphere 1 -1 1 360\nWorldEnd\n", "bad.rib:3:1", "nosuch"),
        ("WorldBegin\nPolygon \"P\" [0 0 0 1 0 0]\nWorldEnd\n", "bad.rib:2:1", "3 vertices"),
        ("WorldBegin\nSphere 1 -1 1 1e999\nWorldEnd\n", "bad.rib:2:15", "out of range"),
        ("WorldBegin\nTranslate nan 0 0\nWorldEnd\n", "bad.rib:2:1", "expected 3 numbers"),
        ("WorldBegin\nPolygon \"P\" [0 0 0 1 0 0 0 1 0] \"Cs\" [1 1]\nWorldEnd\n", "bad.rib:2:33", "expected 9"),
    ];
    for (text, at, what) in cases {
        check_bad(&dir, text.as_bytes(), at, what);
    }
}

#[test]
fn garbage_is_refused_early() {
    let dir = scratch("garbage");
    // 100 MB: random bytes stop at the first byte that is no ASCII RIB; 100 MB of words stop
    // at the unknown-request limit — neither is read to the end.
    let mut bytes = Vec::with_capacity(100 << 20);
    let mut x = 0x2545_f491_4f6c_dd1du64;
    while bytes.len() < 100 << 20 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        bytes.extend_from_slice(&x.to_le_bytes());
    }
    std::fs::write(dir.join("bad.rib"), &bytes).unwrap();
    let started = std::time::Instant::now();
    let o = render(&dir, "bad.rib");
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(stderr(&o).contains("bad.rib:1:"), "{}", stderr(&o));
    let words = "Garbage ".repeat((100 << 20) / 8);
    check_bad(&dir, words.as_bytes(), "bad.rib:1:", "not RIB");
    assert!(started.elapsed().as_secs() < 30);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn archive_recursion_and_cycles_are_errors() {
    let dir = scratch("archives");
    std::fs::write(
        dir.join("self.rib"),
        "WorldBegin\nReadArchive \"self.rib\"\nWorldEnd\n",
    )
    .unwrap();
    let o = render(&dir, "self.rib");
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("self.rib:2:13") && stderr(&o).contains("cycle"),
        "{}",
        stderr(&o)
    );
    for k in 0..40 {
        std::fs::write(
            dir.join(format!("d{k}.rib")),
            format!("ReadArchive \"d{}.rib\"\n", k + 1),
        )
        .unwrap();
    }
    let o = render(&dir, "d0.rib");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nests deeper"), "{}", stderr(&o));
}

#[test]
fn a_file_too_big_is_refused_before_reading() {
    let dir = scratch("big");
    let f = std::fs::File::create(dir.join("big.rib")).unwrap();
    // Sparse: no disk is used and nothing is read.
    f.set_len(rib_limit() + 1).unwrap();
    let o = render(&dir, "big.rib");
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("more than"), "{}", stderr(&o));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The reader's file size limit (`rib::MAX_FILE_BYTES`).
fn rib_limit() -> u64 {
    1 << 31
}

#[test]
fn export_writes_a_rib_that_renders() {
    let dir = scratch("export");
    let rib = dir.join("rings.rib");
    let o = shadermaps(&["export", "rings", "--out", rib.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&rib).unwrap();
    assert_eq!(text.matches("FrameBegin").count(), 48);
    let out = dir.join("out");
    let o = shadermaps(&[
        "render",
        rib.to_str().unwrap(),
        "--frames",
        "3..5",
        "--size",
        "16x9",
        "--spp",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("frame_0003.png").is_file() && out.join("frame_0004.png").is_file());
    assert!(!out.join("frame_0005.png").exists());
    let o = shadermaps(&["export", "spinning"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(String::from_utf8_lossy(&o.stdout).contains("\"string patchset\" [\"teapot\"]"));
    let o = shadermaps(&["export", "nosuch"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("unknown scene"), "{}", stderr(&o));
}

#[test]
fn an_exporter_style_rib_renders_and_says_what_it_ignores() {
    let dir = scratch("exporter");
    let rib = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/data/rib/exporter_style.rib"
    );
    let out = dir.join("out");
    let o = shadermaps(&[
        "render",
        rib,
        "--size",
        "32x24",
        "--spp",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.join("exporter_style.0001.png").is_file());
    let e = stderr(&o);
    for ignored in [
        "Option \"statistics\"",
        "PixelFilter",
        "Exposure",
        "Quantize",
        "Hider",
        "Sides",
        "ShadingInterpolation",
        "Attribute \"displacementbound\"",
        "\"N\" on primitives",
        "PixelSamples",
    ] {
        assert_eq!(e.matches(ignored).count(), 1, "{ignored}: {e}");
    }
    assert_eq!(e.lines().count(), 10, "{e}");
    assert!(
        e.lines()
            .all(|l| l.starts_with("shadermaps: ") && l.contains(": warning: ")),
        "{e}"
    );
}

#[test]
fn frames_select_a_world_without_frame_begin_by_its_place_in_the_file() {
    let dir = scratch("noframebegin");
    let text = "Projection \"perspective\" \"fov\" [40]\nTranslate 0 0 4\nWorldBegin\n  Surface \"plastic\"\n  Sphere 1 -1 1 360\nWorldEnd\n";
    std::fs::write(dir.join("single.rib"), text).unwrap();
    let frames = |range: &str| {
        let out = dir.join(format!("out-{range}"));
        let o = shadermaps(&[
            "render",
            dir.join("single.rib").to_str().unwrap(),
            "--frames",
            range,
            "--size",
            "16x12",
            "--spp",
            "1",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        out.join("frame_0000.png").is_file()
    };
    assert!(frames("0..1"), "the file's first world is frame 0");
    assert!(!frames("1..3"));
}
