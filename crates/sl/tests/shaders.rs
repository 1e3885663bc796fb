//! Every shader in `crates/sl/shaders/` compiles, and the paper's printed `rings` is rejected
//! at its use of the undeclared `Nf`.

use std::path::Path;

fn shaders_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders")
}

#[test]
fn all_shipped_shaders_compile() {
    let mut n = 0;
    for e in std::fs::read_dir(shaders_dir()).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|e| e == "sl") {
            n += 1;
            if let Err(d) = sl::compile(sl::Input::Path(&p), &[shaders_dir()]) {
                panic!(
                    "{} does not compile:\n{}",
                    p.display(),
                    d.render_to_string()
                );
            }
        }
    }
    assert!(n >= 3);
}

#[test]
fn printed_rings_is_rejected_at_nf() {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/in/rings_printed.sl");
    let d = sl::compile(sl::Input::Path(&p), &[]).unwrap_err();
    assert!(d.error_count() >= 1);
    let first = &d.list()[0];
    assert!(
        first.message.contains("undefined variable `Nf`"),
        "{}",
        first.message
    );
    let label = &first.labels[0];
    let map = d.source_map();
    let text = &map.file(label.file).unwrap().text;
    assert_eq!(&text[label.range.clone()], "Nf");
    // `Nf = faceforward(...)` is on line 29 of the test input.
    assert_eq!(map.line_col(label.file, label.range.start), (29, 5));
    // Every use of Nf is reported, not just the first.
    assert_eq!(d.error_count(), 3, "{}", d.render_to_string());
}

#[test]
fn printf_and_texture_options_compile_with_warnings() {
    let src = "surface w(string tex = \"wood.tx\") {\n  printf(\"s = %f\\n\", s);\n  \
               Ci = color texture(tex, \"blur\", 0.1) + texture(tex, s, t, \"fill\", 2, \"width\", 2);\n}\n";
    let c = sl::compile(
        sl::Input::Source {
            name: "w.sl",
            text: src,
        },
        &[],
    )
    .unwrap_or_else(|d| panic!("{}", d.render_to_string()));
    let w = c.warnings.render_to_string();
    assert!(w.contains("printf is ignored"), "{w}");
    // printf, "blur" and "fill"; "width" scales the region.
    assert_eq!(c.warnings.list().len(), 3, "{w}");
    assert!(!w.contains("\"width\" is ignored"), "{w}");
    assert!(!c.warnings.has_errors());
    // printf has no value.
    let bad = "surface b() { float x = printf(\"x\"); }";
    assert!(sl::compile(
        sl::Input::Source {
            name: "b.sl",
            text: bad
        },
        &[]
    )
    .is_err());
}

#[test]
fn shadermap_store_has_no_value() {
    let src = "shadermap_shader s() { float x = shadermap_store(\"m\", 0, 1) + 1; }";
    let d = sl::compile(
        sl::Input::Source {
            name: "s.sl",
            text: src,
        },
        &[],
    )
    .unwrap_err();
    assert!(
        d.render_to_string().contains("has no value"),
        "{}",
        d.render_to_string()
    );
}
