//! `shadermaps sl check` / `sl ir` end to end (issue 5): the paper's printed rings (`normal NF;`
//! but `Nf` used) is rejected with file:line:column and a caret under `Nf`, exit 2; the factored
//! rings compile (exit 0); the IR is printed; `render --shaders sl` renders; `filtertest
//! --shaders sl` reports what the native shaders do; `sl factor` prints the automatic split
//! (bad `--static`/`--dynamic` names and non-surface shaders: one line, exit 2) and
//! `render --shaders sl-auto` renders.

use std::path::PathBuf;
use std::process::{Command, Output};

mod common;
use common::shadermaps;

fn sl_file(rel: &str) -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../sl")
        .join(rel)
        .to_string_lossy()
        .into_owned()
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

#[test]
fn check_rejects_printed_rings_at_nf_with_line_and_column() {
    let o = shadermaps(&["sl", "check", &sl_file("tests/in/rings_printed.sl")]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("undefined variable `Nf`"), "{err}");
    assert!(err.contains("rings_printed.sl:29:5"), "{err}");
    assert!(err.contains("Nf = faceforward"), "{err}");
    assert!(err.contains("^^"), "{err}");
    assert!(err.contains("1 of 1 shader files have errors"), "{err}");
}

#[test]
fn check_accepts_the_factored_rings_and_reports_every_bad_file() {
    let good = sl_file("shaders/rings_static.sl");
    let o = shadermaps(&["sl", "check", &good, &sl_file("shaders/rings_dynamic.sl")]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(out.contains("rings_static.sl: ok"), "{out}");
    let o = shadermaps(&["sl", "check", &sl_file("tests/in/rings_printed.sl"), &good]);
    let (out, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(out.contains("rings_static.sl: ok"), "{out}");
    let missing = shadermaps(&["sl", "check", "/nonexistent/x.sl"]);
    assert_eq!(missing.status.code(), Some(2));
}

#[test]
fn ir_prints_the_shader() {
    let o = shadermaps(&["sl", "ir", &sl_file("shaders/rings_static.sl")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(out.contains("rings_static"), "{out}");
    let bad = shadermaps(&["sl", "ir", &sl_file("tests/in/rings_printed.sl")]);
    assert_eq!(bad.status.code(), Some(2));
}

#[test]
fn render_with_sl_shaders() {
    let dir = std::env::temp_dir().join(format!("shadermaps-cli-{}-slrender", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let o = shadermaps(&[
        "render",
        "rings",
        "--frames",
        "0",
        "--size",
        "32x18",
        "--spp",
        "1",
        "--shaders",
        "sl",
        "--out",
        d,
    ]);
    let (_, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(dir.join("frame_0000.png").is_file());
    let bad = shadermaps(&[
        "render",
        "rings",
        "--shaders",
        "sl",
        "--shader-path",
        "/nonexistent",
        "--out",
        d,
        "--frames",
        "0",
        "--size",
        "8x8",
        "--spp",
        "1",
    ]);
    let (_, err) = text(&bad);
    assert_eq!(
        bad.status.code(),
        Some(2),
        "a missing --shader-path is an error"
    );
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("--shader-path `/nonexistent`"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn shader_path_directories_come_before_the_standard_shaders() {
    let dir = std::env::temp_dir().join(format!("shadermaps-cli-{}-slpath", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("rings_static.sl"),
        "shadermap_shader rings_static() { Ci = Nf; }",
    )
    .unwrap();
    let d = dir.to_str().unwrap();
    let out = dir.join("out");
    let args = [
        "render",
        "rings",
        "--shaders",
        "sl",
        "--frames",
        "0",
        "--size",
        "8x8",
        "--spp",
        "1",
        "--out",
        out.to_str().unwrap(),
    ];
    let via_flag = Command::new(env!("CARGO_BIN_EXE_shadermaps"))
        .args(args)
        .args(["--shader-path", d])
        .output()
        .unwrap();
    let via_env = Command::new(env!("CARGO_BIN_EXE_shadermaps"))
        .args(args)
        .env("SHADERMAPS_SHADER_PATH", d)
        .output()
        .unwrap();
    for o in [via_flag, via_env] {
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains("rings_static.sl") && err.contains("Nf"),
            "{err}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `shadermaps render rings` (16x9, 1 spp) in `mode` with `source` as the `rings_static.sl`
/// found first on the shader path, and `extra` flags: the exit code and stderr.
fn rings_with_static(tag: &str, source: &str, mode: &str, extra: &[&str]) -> (Option<i32>, String) {
    let dir = std::env::temp_dir().join(format!("shadermaps-cli-{}-{tag}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("rings_static.sl"), source).unwrap();
    let out = dir.join("out");
    let mut args = vec![
        "render",
        "rings",
        "--shaders",
        "sl",
        "--shader-path",
        dir.to_str().unwrap(),
        "--mode",
        mode,
        "--size",
        "16x9",
        "--spp",
        "1",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    let o = shadermaps(&args);
    let _ = std::fs::remove_dir_all(&dir);
    (o.status.code(), text(&o).1)
}

#[test]
fn an_array_index_outside_the_array_fails_the_render_naming_shader_and_line() {
    let source = "shadermap_shader rings_static(string shadermap_name; color lightwood = 0, darkwood = 0;) {\n\
         \x20   float a[2] = {0, 1};\n\
         \x20   float k = u * 8;\n\
         \x20   shadermap_store(shadermap_name, 0, a[k]);\n\
         \x20   shadermap_store(shadermap_name, 1, color(0));\n\
         }\n";
    for mode in ["shadermap", "direct"] {
        let (code, err) = rings_with_static("slindex", source, mode, &["--frames", "0"]);
        assert_eq!(code, Some(2), "{mode}: {err}");
        assert!(
            err.contains("rings_static")
                && err.contains("rings_static.sl:4:")
                && err.contains("array index"),
            "{mode}: {err}"
        );
        assert_eq!(err.trim_end().lines().count(), 1, "{mode}: one line: {err}");
    }
}

#[test]
fn filtertest_through_sl_twins_reports_the_native_numbers() {
    // The SL checker and constant are bit-identical to the native ones, so every PSNR and SSIM
    // printed is the same.
    let run = |shaders: &str| {
        let dir = std::env::temp_dir().join(format!(
            "shadermaps-cli-{}-filtertest-{shaders}",
            std::process::id()
        ));
        let o = shadermaps(&[
            "filtertest",
            "--size",
            "32",
            "--shaders",
            shaders,
            "--out",
            dir.to_str().unwrap(),
        ]);
        let (out, err) = text(&o);
        assert!(o.status.success(), "{err}");
        assert!(!err.contains("no shader with an SL equivalent"), "{err}");
        assert!(dir.join("truth.png").is_file());
        let _ = std::fs::remove_dir_all(&dir);
        out.lines()
            .filter(|l| !l.starts_with("images in"))
            .map(str::to_owned)
            .collect::<Vec<_>>()
    };
    let (native, sl) = (run("native"), run("sl"));
    assert!(
        native.iter().any(|l| l.starts_with("shadermap-feline")),
        "{native:?}"
    );
    assert_eq!(native, sl);
}

#[test]
fn builtins_lists_every_overload_with_its_cost() {
    let o = shadermaps(&["sl", "builtins"]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let fbm = out.lines().find(|l| l.starts_with("fbm(")).unwrap();
    assert!(fbm.contains("per evaluated octave"), "{fbm}");
    assert!(out
        .lines()
        .any(|l| l.starts_with("shadermap_store(string, float, float)")));
    assert!(out.lines().any(|l| l.starts_with("spline(")));
}

#[test]
fn a_runaway_static_phase_fails_a_shadermap_render_soon_with_one_line() {
    // Same layout as the standard `rings_static.sl`, never ends.
    let source = "shadermap_shader rings_static(string shadermap_name;
            color lightwood = 0, darkwood = 0;) {
            float x = 0;
            while (1) { x += 1; }
            shadermap_store(shadermap_name, 0, x);
            shadermap_store(shadermap_name, 1, color(x));
        }";
    let extra = [
        "--binding",
        "shadermap",
        "--frames",
        "0..2",
        "--threads",
        "2",
    ];
    for mode in ["shadermap", "direct"] {
        let start = std::time::Instant::now();
        let (code, err) = rings_with_static("runaway", source, mode, &extra);
        assert_eq!(code, Some(2), "{mode}: {err}");
        assert_eq!(err.lines().count(), 1, "{mode}: {err}");
        assert!(err.contains("out of fuel"), "{mode}: {err}");
        assert!(
            start.elapsed() < std::time::Duration::from_secs(20),
            "{mode}: took {:?}",
            start.elapsed()
        );
    }
}

#[test]
fn factor_prints_the_automatic_split_and_refuses_bad_arguments() {
    let o = shadermaps(&["sl", "factor", &sl_file("shaders/rings.sl")]);
    let (out, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(
        out.contains("rings: factored: 2 channels, 4 floats per texel"),
        "{out}"
    );
    assert!(out.contains("channel 0: float  dist"), "{out}");
    assert!(
        out.contains("static") && out.contains("dist -= floor(dist);"),
        "{out}"
    );
    assert!(
        out.contains("dynamic") && out.contains("Ci *= Kd*diffuse(Nf);"),
        "{out}"
    );
    let o = shadermaps(&["sl", "factor", &sl_file("shaders/constant.sl")]);
    assert!(text(&o).0.contains("no shadermap"));
    for args in [vec!["--static", "Q"], vec!["--dynamic", "nosuchparameter"]] {
        let mut all = vec!["sl", "factor"];
        let file = sl_file("shaders/rings.sl");
        all.push(&file);
        all.extend(args);
        let o = shadermaps(&all);
        let (_, err) = text(&o);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert_eq!(err.lines().count(), 1, "{err}");
    }
    let o = shadermaps(&["sl", "factor", &sl_file("shaders/distantlight.sl")]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("only surface shaders are factored"), "{err}");
}

#[test]
fn render_with_automatically_factored_shaders() {
    let dir = std::env::temp_dir().join(format!("shadermaps-cli-{}-slauto", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let o = shadermaps(&[
        "render",
        "rings",
        "--frames",
        "0",
        "--size",
        "16x9",
        "--spp",
        "1",
        "--shaders",
        "sl-auto",
        "--out",
        d,
    ]);
    let (_, err) = text(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("3 objects factored automatically"), "{err}");
    assert!(dir.join("frame_0000.png").is_file());
    let _ = std::fs::remove_dir_all(&dir);
}
