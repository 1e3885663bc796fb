//! RenderMan shaders written for other renderers (`tests/corpus/`, copied with their licences
//! from public collections; see `tests/corpus/README.md`): every shader compiles except those
//! listed in `tests/corpus/expected_failures.tsv`, each of which uses a feature shadermaps
//! does not support and fails with the diagnostic listed there. The compile rate of the
//! shaders that use only supported features is at least 95%.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus")
}

fn shaders(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            shaders(&p, out);
        } else if p.extension().is_some_and(|x| x == "sl") {
            out.push(p);
        }
    }
}

/// `path → (class, message)` of the expected failures.
fn expected() -> BTreeMap<String, (String, String)> {
    let text = std::fs::read_to_string(corpus().join("expected_failures.tsv")).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            assert_eq!(f.len(), 3, "malformed line: {l}");
            (f[0].to_owned(), (f[1].to_owned(), f[2].to_owned()))
        })
        .collect()
}

#[test]
fn the_corpus_compiles_but_for_unsupported_features() {
    let root = corpus();
    let mut files = Vec::new();
    shaders(&root, &mut files);
    files.sort();
    let expected = expected();
    let include = root.join("aqsis/shaders/include");
    let (mut compiled, mut failed_as_expected, mut wrong) = (0, 0, Vec::new());
    for f in &files {
        let rel = f
            .strip_prefix(&root)
            .unwrap()
            .to_string_lossy()
            .replace('\\', "/");
        let dirs = [f.parent().unwrap().to_path_buf(), include.clone()];
        let result = sl::compile(sl::Input::Path(f), &dirs);
        match (result, expected.get(&rel)) {
            (Ok(_), None) => compiled += 1,
            (Err(d), Some((_, message))) if d.render_to_string().contains(message.as_str()) => {
                failed_as_expected += 1
            }
            (Err(d), Some((class, message))) => wrong.push(format!(
                "{rel} ({class}) should fail with `{message}`:\n{}",
                d.render_to_string()
            )),
            (Ok(_), Some((class, _))) => {
                wrong.push(format!("{rel} compiles: remove it from the list ({class})"))
            }
            (Err(d), None) => wrong.push(format!("{rel}:\n{}", d.render_to_string())),
        }
    }
    for rel in expected.keys() {
        assert!(root.join(rel).is_file(), "listed but missing: {rel}");
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    let supported = files.len() - failed_as_expected;
    let rate = compiled as f64 / supported as f64;
    println!(
        "{} shaders: {compiled} compile ({:.0}%); of the {supported} using only supported \
         features, {:.0}%",
        files.len(),
        100.0 * compiled as f64 / files.len() as f64,
        100.0 * rate
    );
    assert!(files.len() >= 30, "the corpus is {} files", files.len());
    assert!(rate >= 0.95, "{rate}");
}
