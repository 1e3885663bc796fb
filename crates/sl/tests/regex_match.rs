//! `match(pattern, subject)` (RSL): 1 where the regular expression matches anywhere in the
//! subject, 0 where not; a malformed constant pattern is a compile error, a malformed pattern
//! from a parameter a runtime error, each naming it.

use sl::interp::{BatchInterpreter, ShadingBatch, StandardHost};

fn run(body: &str) -> Result<f32, String> {
    let text = format!("surface m(string name = \"rusty_metal_03\";) {{ {body} }}");
    let c = sl::compile(
        sl::Input::Source {
            name: "m.sl",
            text: &text,
        },
        &[],
    )
    .map_err(|d| d.render_to_string())?;
    let mut b = ShadingBatch::new(2);
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b, &mut StandardHost::default())
        .map_err(|e| e.to_string())?;
    Ok(b.ci[0].x)
}

#[test]
fn patterns_match_anywhere_in_the_subject() {
    for (pattern, want) in [
        ("metal", 1.0),
        ("^rusty", 1.0),
        ("^metal", 0.0),
        ("_[0-9]+$", 1.0),
        ("wood|metal", 1.0),
        ("wood", 0.0),
        ("", 1.0),
    ] {
        let got = run(&format!("Ci = match(\"{pattern}\", name);")).unwrap();
        assert_eq!(got, want, "match(\"{pattern}\", name)");
    }
    assert_eq!(
        run("if (match(\"a.c\", \"xabcx\")) Ci = 1; else Ci = 0.5;").unwrap(),
        1.0
    );
}

#[test]
fn a_malformed_pattern_is_an_error_naming_it() {
    let e = run("Ci = match(\"(unclosed\", name);").unwrap_err();
    assert!(e.contains("bad regular expression \"(unclosed\""), "{e}");
    // From a parameter, only the run knows it.
    let e = run("Ci = match(name, \"x\");").map(|_| ());
    assert!(e.is_ok(), "a valid pattern from a parameter: {e:?}");
    let e = run("string p = \"[z-a]\"; Ci = match(p, name);").unwrap_err();
    assert!(e.contains("[z-a]"), "{e}");
}
