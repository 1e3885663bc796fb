//! Snapshot tests: every `tests/in/*.sl` and every shipped `shaders/*.sl` is compiled; a
//! shader that compiles is compared with `tests/out/<name>.ir` (the IR printer's text), one
//! that fails with `tests/out/<name>.diag` (the rendered diagnostics); shipped shaders are
//! named `shaders_<name>`. Run with `SL_BLESS=1` to regenerate the expectations; never
//! edit them by hand.

use std::path::{Path, PathBuf};

fn check_snapshot(name: &str, actual: &str) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/out")
        .join(name);
    if std::env::var_os("SL_BLESS").is_some() {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, actual).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&path)
        .unwrap_or_else(|_| panic!("missing snapshot {} (run with SL_BLESS=1)", path.display()));
    assert_eq!(
        expected, actual,
        "snapshot {name} differs (SL_BLESS=1 to update)"
    );
}

fn run_dir(sub: &str, prefix: &str) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join(sub);
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "sl"))
        .collect();
    files.sort();
    assert!(!files.is_empty());
    // Relative include paths (cargo runs tests in the crate root) keep snapshot file names
    // independent of the checkout location.
    let include = vec![Path::new(sub).join("include"), PathBuf::from(sub)];
    for f in files {
        let stem = f.file_stem().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(&f).unwrap();
        let name = format!("{sub}/{stem}.sl");
        // Display names are relative so snapshots do not depend on the checkout path.
        let result = sl::compile(
            sl::Input::Source {
                name: &name,
                text: &text,
            },
            &include,
        );
        match result {
            Ok(c) => check_snapshot(&format!("{prefix}{stem}.ir"), &c.ir_text()),
            Err(d) => check_snapshot(&format!("{prefix}{stem}.diag"), &d.render_to_string()),
        }
    }
}

#[test]
fn test_inputs() {
    run_dir("tests/in", "");
}

#[test]
fn shipped_shaders() {
    run_dir("shaders", "shaders_");
}
