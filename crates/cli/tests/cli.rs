//! The `shadermaps` binary end to end: a tiny render's files and stats, and every bad input is
//! one line on stderr with exit code 2 (never a panic).

use std::path::Path;
use std::process::Command;

mod common;
use common::{scratch, shadermaps, stderr};

#[test]
fn scenes_lists_rings() {
    let o = shadermaps(&["scenes"]);
    assert!(o.status.success());
    assert!(String::from_utf8_lossy(&o.stdout).starts_with("rings"));
}

#[test]
fn a_tiny_render_writes_frames_ages_and_stats() {
    let dir = scratch("render");
    let d = dir.to_str().unwrap();
    let o = shadermaps(&[
        "render", "rings", "--frames", "3..5", "--size", "48x27", "--spp", "1", "--out", d,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(
        table.contains("Table 1") && table.contains("floor") && table.contains("total"),
        "{table}"
    );
    for f in [
        "frame_0003.png",
        "frame_0004.png",
        "age_0003.png",
        "age_0004.png",
        "stats.json",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("stats.json")).unwrap()).unwrap();
    assert_eq!(stats["frames"], 2);
    assert_eq!(stats["width"], 48);
    assert_eq!(stats["mode"], "shadermap");
    assert_eq!(stats["nonfinite"], serde_json::json!([]), "a clean run");
    assert_eq!(stats["totals"]["dynamic_nonfinite"], 0);
    let objects = stats["objects"].as_array().unwrap();
    assert_eq!(objects.len(), 3);
    for o in objects {
        for key in [
            "name",
            "dynamic_evals",
            "static_evals",
            "ratio",
            "tiles_produced",
            "mean_probes",
        ] {
            assert!(!o[key].is_null(), "{key} missing in {o}");
        }
    }
    let total: u64 = objects
        .iter()
        .map(|o| o["dynamic_evals"].as_u64().unwrap())
        .sum();
    assert_eq!(stats["totals"]["dynamic_evals"].as_u64().unwrap(), total);
    assert!(stats["wall_s"].as_f64().unwrap() > 0.0 && stats["shading_s"].as_f64().unwrap() > 0.0);
    // The rings phase keeps float tiles; `--texel-precision half` stores the same tiles in half
    // the bytes.
    assert_eq!(stats["texel_precision"], "auto");
    assert!(objects.iter().all(|o| o["texel_precision"] == "float"));
    let dir_half = scratch("half");
    let o = shadermaps(&[
        "render",
        "rings",
        "--frames",
        "3..5",
        "--size",
        "48x27",
        "--spp",
        "1",
        "--texel-precision",
        "half",
        "--out",
        dir_half.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let half: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir_half.join("stats.json")).unwrap())
            .unwrap();
    assert_eq!(half["texel_precision"], "half");
    assert!(half["objects"]
        .as_array()
        .unwrap()
        .iter()
        .all(|o| o["texel_precision"] == "half"));
    let peak = |s: &serde_json::Value| s["cache"]["peak_bytes"].as_u64().unwrap();
    assert_eq!(2 * peak(&half), peak(&stats));
    let _ = std::fs::remove_dir_all(dir_half);

    // Direct mode, EXR: no data-age images.
    let dir2 = scratch("direct");
    let d2 = dir2.to_str().unwrap();
    let o = shadermaps(&[
        "render", "rings", "--frames", "0", "--size", "32x18", "--spp", "1", "--mode", "direct",
        "--format", "exr", "--out", d2,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir2.join("frame_0000.exr").is_file());
    assert!(!dir2.join("age_0000.png").exists());
    let _ = std::fs::remove_dir_all(dir);
    let _ = std::fs::remove_dir_all(dir2);
}

fn fails_cleanly(args: &[&str], needle: &str) {
    let o = shadermaps(args);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    let err = stderr(&o);
    assert!(err.contains(needle), "{args:?}: `{err}` lacks `{needle}`");
    assert!(
        !err.contains("panicked") && !err.contains("backtrace"),
        "{err}"
    );
    assert_eq!(err.lines().count(), 1, "{args:?}: not one line: `{err}`");
}

#[test]
fn bad_input_is_one_line_and_exit_code_2() {
    let dir = scratch("errors");
    let d = dir.to_str().unwrap();
    fails_cleanly(&["render", "nosuch", "--out", d], "known scenes: rings");
    fails_cleanly(
        &["render", "rings", "--frames", "5..2", "--out", d],
        "empty",
    );
    fails_cleanly(
        &["render", "rings", "--frames", "0..99", "--out", d],
        "frames 0..48",
    );
    fails_cleanly(&["render", "rings", "--size", "0x20", "--out", d], "--size");
    fails_cleanly(&["render", "rings", "--size", "big", "--out", d], "--size");
    fails_cleanly(&["render", "rings", "--spp", "3", "--out", d], "--spp");
    fails_cleanly(
        &["render", "rings", "--tile-size", "12", "--out", d],
        "--tile-size",
    );
    fails_cleanly(
        &["render", "rings", "--cache-mb=-1", "--out", d],
        "--cache-mb",
    );
    fails_cleanly(
        &["render", "rings", "--cache-mb", "0", "--out", d],
        "--cache-mb",
    );
    fails_cleanly(
        &["render", "rings", "--threads", "0", "--out", d],
        "--threads",
    );
    fails_cleanly(&["render", "rings", "--mode", "fast", "--out", d], "fast");
    fails_cleanly(
        &["render", "rings", "--level-blend", "1.5", "--out", d],
        "--level-blend",
    );
    // An output "directory" that is a file.
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("a-file");
    std::fs::write(&file, b"x").unwrap();
    fails_cleanly(
        &["render", "rings", "--out", file.to_str().unwrap()],
        "output directory",
    );
    fails_cleanly(&["frobnicate"], "frobnicate");
    fails_cleanly(&["render", "rings", "--spp"], "--help");
    fails_cleanly(&["render"], "--help");
    fails_cleanly(&["render", "rings", "--nosuch", "--out", d], "--nosuch");
    // A budget below one tile per worker thread cannot hold the tiles being read.
    fails_cleanly(
        &["render", "rings", "--cache-mb", "1e-30", "--out", d],
        "one tile per thread",
    );
    fails_cleanly(
        &[
            "render",
            "rings",
            "--cache-mb",
            "0.01",
            "--threads",
            "4",
            "--out",
            d,
        ],
        "one tile per thread",
    );
    // A frame too big for memory is refused before anything is allocated.
    fails_cleanly(
        &[
            "render",
            "rings",
            "--size",
            "16384x16384",
            "--spp",
            "64",
            "--out",
            d,
        ],
        "GiB",
    );
    // --shader-path must be a directory, and only with --shaders sl.
    let missing = dir.join("no-such-dir");
    let m = missing.to_str().unwrap();
    let f = file.to_str().unwrap();
    for (args, needle) in [
        (vec!["--shaders", "sl", "--shader-path", m], "No such file"),
        (
            vec!["--shaders", "sl", "--shader-path", f],
            "not a directory",
        ),
        (vec!["--shader-path", d], "--shaders sl"),
    ] {
        let mut all = vec!["render", "rings", "--out", d];
        all.extend(args);
        fails_cleanly(&all, needle);
    }
    assert!(!Path::new(d).join("frame_0000.png").exists());
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn compare_writes_a_report_and_a_summary_with_the_promised_fields() {
    let dir = scratch("compare");
    let d = dir.to_str().unwrap();
    let o = shadermaps(&[
        "compare",
        "rings",
        "--size",
        "32x18",
        "--frames",
        "0..3",
        "--reference-spp",
        "16",
        "--out",
        d,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    for path in [
        "/scene",
        "/frames",
        "/width",
        "/height",
        "/spp",
        "/totals/ratio",
        "/time/direct_s",
        "/time/shadermap_s",
        "/time/warm_s",
        "/time/speedup",
        "/quality/psnr_shadermap_db",
        "/quality/psnr_direct_db",
        "/quality/ssim_shadermap",
        "/quality/flip_shadermap",
    ] {
        assert!(
            !s.pointer(path)
                .unwrap_or(&serde_json::Value::Null)
                .is_null(),
            "{path} missing"
        );
    }
    for obj in s["objects"].as_array().unwrap() {
        for key in ["name", "dynamic_evals", "static_evals", "ratio"] {
            assert!(!obj[key].is_null(), "{key}");
        }
    }
    // Table 2's FLOP column is measured by the SL interpreter: rings_static is 39 FLOPs.
    let rings: Vec<_> = s["costs_ns"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|row| row["static_phase"] == "rings_static")
        .collect();
    assert!(!rings.is_empty());
    for row in rings {
        assert_eq!(row["G_flops"], 39.0, "{row}");
    }
    assert_eq!(s["tile_size_study"].as_array().unwrap().len(), 4);
    // The lookup-rate study: a lookup per pixel is at most one per sample, and
    // at 4 spp fewer; a lookup per sample is one per sample.
    assert_eq!(s["lookup_rate"], "pixel");
    let rates = s["lookup_rate_study"].as_array().unwrap();
    let l = |k: usize| rates[k]["lookups_per_sample"].as_f64().unwrap();
    assert_eq!(
        (&rates[0]["lookup_rate"], &rates[1]["lookup_rate"]),
        (&"pixel".into(), &"sample".into())
    );
    assert!(0.0 < l(0) && l(0) < 1.0 && l(1) == 1.0, "{rates:?}");
    // The texel-precision study: the same frames in exactly half the peak bytes, within
    // half's rounding of the float image.
    let p = s["texel_precision_study"].as_array().unwrap();
    assert_eq!(
        (&p[0]["texel_precision"], &p[1]["texel_precision"]),
        (&"float".into(), &"half".into())
    );
    let peak = |k: usize| p[k]["peak_bytes"].as_u64().unwrap();
    assert_eq!(2 * peak(1), peak(0), "{p:?}");
    let db = |k: usize| p[k]["psnr_db"].as_f64().unwrap();
    assert!((db(0) - db(1)).abs() < 0.05, "{p:?}");
    // Every image the report shows is beside it.
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("Table 1") && html.contains("Table 3") && html.contains("<svg"));
    for src in html.split("src=\"").skip(1) {
        let name = &src[..src.find('"').unwrap()];
        assert!(dir.join(name).is_file(), "{name} missing");
    }
    let _ = std::fs::remove_dir_all(dir);
    fails_cleanly(
        &["compare", "rings", "--size", "32x18", "--full"],
        "exclude",
    );
}

#[test]
fn compare_times_each_mode_as_the_fastest_of_its_repeated_runs() {
    let dir = scratch("compare-repeat");
    let d = dir.to_str().unwrap();
    let o = shadermaps(&[
        "compare",
        "rings",
        "--size",
        "24x16",
        "--frames",
        "0..2",
        "--reference-spp",
        "4",
        "--reference-frames",
        "1",
        "--no-studies",
        "--repeat",
        "3",
        "--out",
        d,
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let t = &s["time"];
    assert_eq!(t["repeat"], 3);
    for (mode, best) in [
        ("direct", "direct_s"),
        ("shadermap", "shadermap_s"),
        ("warm", "warm_s"),
    ] {
        let runs: Vec<f64> = t["runs_s"][mode]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        assert_eq!(runs.len(), 3, "{mode}");
        let fastest = runs.iter().copied().fold(f64::INFINITY, f64::min);
        assert_eq!(t[best].as_f64().unwrap(), fastest, "{mode}: {runs:?}");
    }
    // The ceiling is the speedup of a shadermap mode whose own costs were free: direct time
    // less its static phase, which its threads share.
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    let direct = num(&t["direct_s"]);
    let static_wall = num(&t["direct_breakdown"]["static_s"]) / num(&t["threads"]);
    let ceiling = num(&t["ceiling"]);
    assert!(ceiling > 1.0, "{ceiling}");
    assert!(
        (ceiling * (direct - static_wall) / direct - 1.0).abs() < 1e-9,
        "{t}"
    );
    let share = num(&t["share_of_ceiling"]);
    assert!((share * ceiling - num(&t["speedup"])).abs() < 1e-9, "{t}");
    let _ = std::fs::remove_dir_all(dir);
    fails_cleanly(&["compare", "rings", "--repeat", "0"], "--repeat");
    fails_cleanly(&["compare", "rings", "--repeat", "21"], "--repeat");
}

/// Run `shadermaps ARGS` with its standard output a pipe whose reader has gone, and return the
/// exit status it reported and its standard error.
fn into_closed_pipe(args: &str) -> String {
    let bin = env!("CARGO_BIN_EXE_shadermaps");
    // `true` exits at once; the binary starts writing 0.3 s later, to a pipe without a reader.
    let script = format!("{{ sleep 0.3; '{bin}' {args}; echo \"rc=$?\" >&2; }} | true");
    let o = Command::new("sh").arg("-c").arg(script).output().unwrap();
    stderr(&o)
}

#[test]
fn a_closed_pipe_on_stdout_ends_quietly_with_status_0() {
    assert_eq!(into_closed_pipe("scenes"), "rc=0\n");
    let shader = format!("{}/../sl/shaders/plastic.sl", env!("CARGO_MANIFEST_DIR"));
    assert_eq!(into_closed_pipe(&format!("sl ir '{shader}'")), "rc=0\n");
    assert_eq!(into_closed_pipe("sl builtins"), "rc=0\n");
}

#[test]
fn a_full_stdout_is_one_line_and_exit_code_2() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        return; // no /dev/full on this system
    };
    let o = Command::new(env!("CARGO_BIN_EXE_shadermaps"))
        .arg("scenes")
        .stdout(full)
        .output()
        .unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("standard output"), "{err}");
}

#[test]
fn ctrl_c_keeps_the_frames_done_writes_their_stats_and_exits_130() {
    let dir = scratch("interrupt");
    let d = dir.to_str().unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_shadermaps"))
        .args([
            "render",
            "rings",
            "--size",
            "160x90",
            "--spp",
            "16",
            "--threads",
            "1",
            "--out",
            d,
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let first = dir.join("frame_0000.png");
    let start = std::time::Instant::now();
    while !first.exists() && start.elapsed() < std::time::Duration::from_secs(60) {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let sent = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    let o = child.wait_with_output().unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("interrupted after"), "{err}");
    let stats: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("stats.json")).unwrap()).unwrap();
    let done = stats["frames"].as_u64().unwrap();
    assert!((1..48).contains(&done), "{done} frames");
    for k in 0..48 {
        let frame = dir.join(format!("frame_{k:04}.png"));
        assert_eq!(frame.exists(), k < done, "frame {k} of {done}");
    }
    let temporaries = std::fs::read_dir(&dir)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .file_name()
                .to_string_lossy()
                .contains(".tmp")
        })
        .count();
    assert_eq!(temporaries, 0);
    let _ = std::fs::remove_dir_all(dir);
}
