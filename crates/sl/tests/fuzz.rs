//! Fuzz-style property tests: the preprocessor, lexer, parser and the whole compiler never
//! panic (or hang) on arbitrary input; they answer with IR or diagnostics, and lowering never
//! produces IR the verifier rejects (no "internal compiler error"). Generated include trees
//! (self-including, mutually including, guarded headers), macros and deep nesting must finish
//! within [`BUDGET`] each with bounded output. A longer campaign:
//! `PROPTEST_CASES=100000 cargo test -p sl --test fuzz --release`.

use std::time::{Duration, Instant};

use proptest::prelude::*;
use sl::front::preprocess::MemoryLoader;

/// Longest one generated compilation may take (debug build, shared CI cores).
const BUDGET: Duration = Duration::from_secs(1);

/// Lines a generated header or shader is built from.
const LINES: &[&str] = &[
    "#include \"a.h\"",
    "#include \"b.h\"",
    "#include <a.h>",
    "#include \"../a.h\"",
    "#include \"/dev/zero\"",
    "#pragma once",
    "#ifndef G\n#define G\n",
    "#endif",
    "#define M(x, y) ((x) + (y) * M(x, y))",
    "#define N M(N, N) N",
    "float f(float x) { return x + f2(x) + f2(x); }",
    "float f2(float x) { return M(x,\n x) + PI; }",
    "surface s() { Ci = f(s) + N; }",
    "surface s() { if (s > .5) { Ci = random(); } }",
    "Ci = M(s,",
    "t);",
    "{ { { ( ( (",
    ") ) ) } } }",
    "\u{1b}[2J\u{7}",
    "/* unterminated",
];

fn compile(text: &str) {
    let r = sl::compile(
        sl::Input::Source {
            name: "fuzz.sl",
            text,
        },
        &[],
    );
    if let Err(d) = r {
        // Rendering must not panic either.
        let text = d.render_to_string();
        assert!(!text.contains("internal compiler error"), "{text}");
    }
}

const SOUP: &[&str] = &[
    "surface",
    "shadermap_shader",
    "light",
    "float",
    "color",
    "point",
    "normal",
    "uniform",
    "varying",
    "output",
    "extern",
    "if",
    "else",
    "for",
    "while",
    "break",
    "continue",
    "return",
    "illuminance",
    "illuminate",
    "solar",
    "(",
    ")",
    "{",
    "}",
    "[",
    "]",
    ";",
    ",",
    "=",
    "+=",
    "*",
    "/",
    "+",
    "-",
    ".",
    "^",
    "?",
    ":",
    "<",
    ">=",
    "==",
    "&&",
    "||",
    "!",
    "P",
    "N",
    "Ci",
    "Cl",
    "L",
    "I",
    "s",
    "x",
    "y",
    "f",
    "1",
    ".5",
    "1e3",
    "\"shader\"",
    "noise",
    "spline",
    "mix",
    "diffuse",
    "shadermap",
    "shadermap_store",
    "transform",
    "#define",
    "#if",
    "#endif",
    "#include",
    "\n",
    " ",
    "/*",
    "*/",
    "//",
];

/// `PROPTEST_CASES` if set (a longer campaign), else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Compiles `main` with headers `a.h` and `b.h` in memory, within [`BUDGET`].
fn compile_tree(main: &str, a: &str, b: &str) {
    let loader = MemoryLoader::default().with("a.h", a).with("b.h", b);
    let t = Instant::now();
    let r = sl::compile_with_loader(
        sl::Input::Source {
            name: "main.sl",
            text: main,
        },
        &[std::path::PathBuf::from(".")],
        &loader,
    );
    if let Err(d) = r {
        let text = d.render_to_string();
        assert!(!text.contains("internal compiler error"), "{text}");
        assert!(text.len() < 1 << 20, "{} bytes of diagnostics", text.len());
        assert!(!text.contains('\u{1b}'), "raw escape in {text:?}");
    }
    assert!(t.elapsed() < BUDGET, "took {:?}", t.elapsed());
}

fn lines() -> impl Strategy<Value = String> {
    proptest::collection::vec(proptest::sample::select(LINES), 0..12).prop_map(|l| l.join("\n"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(200), ..ProptestConfig::default() })]
    #[test]
    fn include_trees_and_macros_end_quickly(main in lines(), a in lines(), b in lines()) {
        compile_tree(&main, &a, &b);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(300), ..ProptestConfig::default() })]
    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        compile(&text);
    }

    #[test]
    fn token_soup_never_panics(words in proptest::collection::vec(proptest::sample::select(SOUP), 0..80)) {
        compile(&words.join(" "));
    }

    #[test]
    fn mutated_shaders_never_panic(cut in 0usize..1200, insert in proptest::sample::select(SOUP)) {
        let base = include_str!("../shaders/rings.sl");
        let at = cut.min(base.len());
        let at = (0..=at).rev().find(|&i| base.is_char_boundary(i)).unwrap_or(0);
        let text = format!("{}{}{}", &base[..at], insert, &base[at..]);
        compile(&text);
    }
}

#[test]
fn deep_and_long_expressions_are_errors_not_crashes() {
    for src in [
        format!("surface s() {{ float x = 1{}; }}", " + 1".repeat(50_000)),
        format!(
            "surface s() {{ float x = {}1{}; }}",
            "(".repeat(50_000),
            ")".repeat(50_000)
        ),
        format!("surface s() {{ {} }}", "{".repeat(50_000)),
        format!(
            "surface s() {{ float x; {}; }}",
            "x = ".repeat(50_000) + "1"
        ),
        format!("surface s() {{ {} }}", "if (1) ".repeat(50_000) + ";"),
    ] {
        let r = sl::compile(
            sl::Input::Source {
                name: "deep.sl",
                text: &src,
            },
            &[],
        );
        let d = r.expect_err("deep input must be rejected");
        assert!(d.render_to_string().contains("nesting too deep"));
    }
}

#[test]
fn deep_call_chains_are_errors_not_crashes() {
    let mut src = String::from("float f0(float x) { return x; }\n");
    for i in 1..2000 {
        src.push_str(&format!(
            "float f{i}(float x) {{ return f{}(x) + 1; }}\n",
            i - 1
        ));
    }
    src.push_str("surface s() { Ci = f1999(s); }\n");
    let d = sl::compile(
        sl::Input::Source {
            name: "calls.sl",
            text: &src,
        },
        &[],
    )
    .unwrap_err();
    assert!(d.render_to_string().contains("functions deep"));
}
