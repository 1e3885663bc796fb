//! Shaders written for other RenderMan renderers: every `tests/rsl/*.sl` (small shaders in the
//! style of public RSL collections, using PI, Latin-1 comments, multi-line macro calls,
//! `Deriv` of triples, `rotate` of points, `concat`, `random`, surfaces writing P and N,
//! uniform library parameters under varying conditions, `L` set outside `illuminate`, include
//! guards and `#pragma once`) compiles; the features shadermaps lacks are precise errors.

use std::path::{Path, PathBuf};

use sl::interp::{BatchInterpreter, ShadingBatch, StandardHost};

fn dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/rsl")
}

#[test]
fn corpus_compiles() {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "sl"))
        .collect();
    files.sort();
    assert!(files.len() >= 12, "{files:?}");
    for f in files {
        if let Err(d) = sl::compile(sl::Input::Path(&f), &[dir()]) {
            panic!("{} does not compile:\n{d}", f.display());
        }
    }
}

#[test]
fn random_is_reproducible_and_varies() {
    let shader = sl::compile(sl::Input::Path(&dir().join("random_speckle.sl")), &[]).unwrap();
    let run = || {
        let interp = BatchInterpreter::new(&shader, &[]).unwrap();
        let mut batch = ShadingBatch::new(16);
        for (k, p) in batch.p.iter_mut().enumerate() {
            p.x = k as f32;
        }
        interp
            .run(&mut batch, &mut StandardHost::default())
            .unwrap();
        batch.ci.clone()
    };
    let a = run();
    assert_eq!(a, run());
    assert!(a.iter().any(|c| *c != a[0]), "{a:?}");
    assert_ne!(
        sl::stdlib::hash_unit(&[1, 2], 0),
        sl::stdlib::hash_unit(&[1, 2], 1)
    );
}

#[test]
fn unsupported_features_are_named() {
    for (src, expect) in [
        ("imager i() { }", "imager shaders are not supported"),
        ("volume v() { }", "volume shaders are not supported"),
        (
            "surface s() { Ci = shadow(\"m\", P); }",
            "`shadow` is not supported: shadermaps renders no shadow maps",
        ),
        (
            "surface s(string n = \"a\") { string m = concat(n, \"b\"); }",
            "string constants only",
        ),
    ] {
        let e = sl::compile(
            sl::Input::Source {
                name: "u.sl",
                text: src,
            },
            &[],
        )
        .unwrap_err()
        .render_to_string();
        assert!(e.contains(expect), "{src}: {e}");
    }
}
