//! Hostile and careless shaders: every one ends quickly with a clear diagnostic, never a hang,
//! a huge allocation, an include outside the search path, or raw control bytes on a terminal.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use sl::front::preprocess::MemoryLoader;

/// A fresh directory under the system temp dir, named after the test.
fn scratch(test: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sl-hostile-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Compiles `text` as `name` with `include`, returning the rendered result and how long the
/// compilation (and rendering) took.
fn compile_timed(name: &str, text: &str, include: &[PathBuf]) -> (Result<(), String>, Duration) {
    let t = Instant::now();
    let r = sl::compile(sl::Input::Source { name, text }, include)
        .map(|_| ())
        .map_err(|d| d.render_to_string());
    (r, t.elapsed())
}

fn error_of(name: &str, text: &str, include: &[PathBuf]) -> String {
    let (r, took) = compile_timed(name, text, include);
    assert!(took < Duration::from_secs(2), "{name} took {took:?}");
    r.expect_err("must be rejected")
}

fn compiles(name: &str, text: &str, include: &[PathBuf]) {
    if let (Err(e), _) = compile_timed(name, text, include) {
        panic!("{name} does not compile:\n{e}");
    }
}

#[test]
fn exponential_inlining_is_bounded() {
    let mut src = String::from("float f0(float x) { return x; }\n");
    for i in 1..=39 {
        src.push_str(&format!(
            "float f{i}(float x) {{ return f{j}(x) + f{j}(x); }}\n",
            j = i - 1
        ));
    }
    src.push_str("surface s() { Ci = f39(s); }\n");
    let e = error_of("exp.sl", &src, &[]);
    assert!(
        e.contains("inlining") && e.contains("IR expressions"),
        "{e}"
    );
    assert!(e.contains("`f"), "the message names a function: {e}");
}

#[test]
fn include_bomb_is_bounded() {
    let loader = MemoryLoader::default()
        .with(
            "bomb.h",
            "#include \"bomb.h\"\n#include \"bomb.h\"\nfloat x;\n",
        )
        .with("main.sl", "");
    let t = Instant::now();
    let r = sl::compile_with_loader(
        sl::Input::Source {
            name: "main.sl",
            text: "#include \"bomb.h\"\nsurface s() {}\n",
        },
        &[],
        &loader,
    );
    let e = r.unwrap_err().render_to_string();
    assert!(t.elapsed() < Duration::from_secs(1), "{:?}", t.elapsed());
    assert!(e.contains("#include"), "{e}");
    assert!(e.lines().count() < 200, "{e}");
}

#[test]
fn include_guards_and_pragma_once() {
    let loader = MemoryLoader::default()
        .with(
            "guarded.h",
            "#ifndef GUARDED_H\n#define GUARDED_H\nfloat y = 2;\n#endif\n",
        )
        .with("once.h", "#pragma once\nfloat x = 1;\n");
    let src = "surface s() {\n#include \"once.h\"\n#include \"once.h\"\n\
               #include \"guarded.h\"\n#include \"guarded.h\"\nCi = x + y;\n}\n";
    sl::compile_with_loader(
        sl::Input::Source {
            name: "main.sl",
            text: src,
        },
        &[],
        &loader,
    )
    .unwrap();
}

#[test]
fn device_files_and_fifos_are_not_read() {
    let d = scratch("devices");
    let fifo = d.join("fifo.h");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .is_ok_and(|s| s.success());
    let big = d.join("big.h");
    std::fs::write(&big, vec![b' '; 3 << 20]).unwrap();
    let inc = vec![d.clone()];
    let e = error_of("m.sl", "#include \"big.h\"\nsurface s() {}\n", &inc);
    assert!(e.contains("larger than"), "{e}");
    let e = error_of("m.sl", "#include \"/dev/zero\"\nsurface s() {}\n", &inc);
    assert!(e.contains("search path"), "{e}");
    for main in [Path::new("/dev/zero"), Path::new("/dev/urandom"), &big] {
        let t = Instant::now();
        let e = sl::compile(sl::Input::Path(main), &[]).unwrap_err();
        assert!(t.elapsed() < Duration::from_secs(1));
        let e = e.render_to_string();
        assert!(
            e.contains("not a regular file") || e.contains("larger than"),
            "{e}"
        );
    }
    if made {
        let e = error_of("m.sl", "#include \"fifo.h\"\nsurface s() {}\n", &inc);
        assert!(e.contains("not a regular file"), "{e}");
        let e = sl::compile(sl::Input::Path(&fifo), &[]).unwrap_err();
        assert!(e.render_to_string().contains("not a regular file"));
    }
}

#[test]
fn includes_stay_on_the_search_path() {
    let d = scratch("sandbox");
    let shaders = d.join("shaders");
    std::fs::create_dir_all(shaders.join("sub")).unwrap();
    std::fs::write(d.join("secret.h"), "TOP SECRET line\n").unwrap();
    std::fs::write(shaders.join("lib.h"), "float lib() { return 1; }\n").unwrap();
    std::fs::write(shaders.join("sub/inner.h"), "#include \"../lib.h\"\n").unwrap();
    #[cfg(unix)]
    std::os::unix::fs::symlink(d.join("secret.h"), shaders.join("link.h")).unwrap();
    let inc = vec![shaders.clone()];
    let main = shaders.join("main.sl");
    let name = main.display().to_string();
    for bad in [
        "/etc/passwd",
        "/proc/self/environ",
        "../secret.h",
        "sub/../../secret.h",
        "link.h",
    ] {
        if bad == "link.h" && !cfg!(unix) {
            continue;
        }
        let e = error_of(
            &name,
            &format!("#include \"{bad}\"\nsurface s() {{}}\n"),
            &inc,
        );
        assert!(e.contains("search path"), "{bad}: {e}");
        assert!(!e.contains("SECRET") && !e.contains("root:"), "{bad}: {e}");
        let e = error_of(
            &name,
            &format!("#include <{bad}>\nsurface s() {{}}\n"),
            &inc,
        );
        assert!(e.contains("search path"), "{bad}: {e}");
    }
    // `..` that stays inside the search directory is fine.
    compiles(
        &name,
        "#include \"sub/inner.h\"\nsurface s() { Ci = lib(); }\n",
        &inc,
    );
}

#[test]
fn include_read_errors_say_what_is_wrong() {
    let d = scratch("unreadable");
    std::fs::write(
        d.join("latin1.h"),
        b"/* caf\xe9 cr\xe8me */\nfloat one() { return 1; }\n",
    )
    .unwrap();
    std::fs::write(d.join("binary.h"), b"\x7fELF\0\0\0\x01\x02").unwrap();
    std::fs::create_dir_all(d.join("dir.h")).unwrap();
    let inc = vec![d.clone()];
    compiles(
        "m.sl",
        "#include \"latin1.h\"\nsurface s() { Ci = one(); }\n",
        &inc,
    );
    let e = error_of("m.sl", "#include \"binary.h\"\nsurface s() {}\n", &inc);
    assert!(e.contains("not a text file") && !e.contains("ELF"), "{e}");
    let e = error_of("m.sl", "#include \"dir.h\"\nsurface s() {}\n", &inc);
    assert!(e.contains("not a regular file"), "{e}");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let locked = d.join("locked.h");
        std::fs::write(&locked, "float z;\n").unwrap();
        std::fs::set_permissions(&locked, std::fs::Permissions::from_mode(0o000)).unwrap();
        if std::fs::read(&locked).is_err() {
            let e = error_of("m.sl", "#include \"locked.h\"\nsurface s() {}\n", &inc);
            assert!(e.contains("cannot read include file"), "{e}");
        }
    }
}

#[test]
fn diagnostics_are_capped_cut_and_escaped() {
    // 3000 errors on one 130 KB line: lexer errors, then lowering errors.
    let lexer = "x = @;".repeat(3000) + &" ".repeat(115_000);
    let e = error_of("flood.sl", &format!("surface s() {{ {lexer} }}\n"), &[]);
    assert!(
        e.len() < 50_000 && e.contains("more error"),
        "{} bytes",
        e.len()
    );
    let line = "x = y;".repeat(3000) + &" ".repeat(115_000);
    let src = format!("surface s() {{ float x; {line} }}\n");
    let t = Instant::now();
    let e = error_of("flood.sl", &src, &[]);
    assert!(t.elapsed() < Duration::from_secs(1), "{:?}", t.elapsed());
    assert!(e.len() < 50_000, "{} bytes", e.len());
    assert!(e.contains("more error"), "{e}");
    // Terminal control bytes in source lines and messages are escaped.
    let e = error_of(
        "esc.sl",
        "surface s() { float \x1b[2J\x07 = 1; }\n#error \x1b]0;pwned\x07\n",
        &[],
    );
    assert!(!e.contains('\x1b') && !e.contains('\x07'), "{e:?}");
    assert!(e.contains("\\x1b"), "{e}");
}

#[test]
fn small_things_say_what_is_wrong() {
    let e = error_of("a.sl", "surface s() { float a[100000]; }\n", &[]);
    assert!(e.contains("65536"), "{e}");
    let e = error_of(
        "m.sl",
        "surface s(string m = \"m\") { Ci = color shadermap(m, -1); }\n",
        &[],
    );
    assert!(e.contains("non-negative integer"), "{e}");
}
