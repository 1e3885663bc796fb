//! `texture()`'s forms lower to the host lookup RSL defines: the region from grid derivatives
//! of (s, t), given axes, or a quadrilateral's corners; channel selection; wrap options; and
//! the compile errors of malformed calls.

use sl::glam::{Mat4, Vec3};
use sl::interp::{
    BatchInterpreter, HostError, ShadingBatch, ShadingHost, TextureLookup, TextureWrap,
};
use sl::stdlib::LightSample;

/// One recorded lookup: lane, name, channel, wrap modes, [s, t, ds_u, dt_u, ds_v, dt_v].
type Recorded = (usize, String, u32, [TextureWrap; 2], [f32; 6]);

/// A host that records every texture lookup (owned copies) and answers 0.5.
#[derive(Default)]
struct Recorder {
    lookups: Vec<Recorded>,
}

impl ShadingHost for Recorder {
    fn light_samples(&mut self, _: usize, _: Vec3, _: Option<&str>, _: &mut Vec<LightSample>) {}
    fn shadermap(&mut self, _: usize, _: &str, _: u32, _: &mut [f32]) -> Result<(), HostError> {
        Err(HostError("no maps".into()))
    }
    fn shadermap_store(&mut self, _: usize, _: &str, _: u32, _: &[f32]) -> Result<(), HostError> {
        Ok(())
    }
    fn texture(
        &mut self,
        lane: usize,
        l: &TextureLookup<'_>,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        let r = [
            l.st[0],
            l.st[1],
            l.along_u[0],
            l.along_u[1],
            l.along_v[0],
            l.along_v[1],
        ];
        self.lookups
            .push((lane, l.name.into(), l.channel, l.wrap, r));
        out.fill(0.5);
        Ok(())
    }
    fn space_transform(&mut self, _: &str, _: &str) -> Result<Mat4, HostError> {
        Ok(Mat4::IDENTITY)
    }
}

fn compile(body: &str) -> Result<sl::CompiledShader, String> {
    let text = format!("surface t(string tex = \"p.png\";) {{ {body} }}");
    sl::compile(
        sl::Input::Source {
            name: "t.sl",
            text: &text,
        },
        &[],
    )
    .map_err(|d| d.render_to_string())
}

/// Run `body` on a 4×3 grid with u = i/8, v = j/4 (du = 1/8, dv = 1/4), s = 2u, t = 3v.
fn lookups(body: &str) -> Vec<Recorded> {
    let c = compile(body).unwrap_or_else(|e| panic!("{e}"));
    let (nu, nv) = (4, 3);
    let mut b = ShadingBatch::new(nu * nv);
    for k in 0..nu * nv {
        let (u, v) = ((k % nu) as f32 / 8.0, (k / nu) as f32 / 4.0);
        (b.u[k], b.v[k], b.s[k], b.t[k]) = (u, v, 2.0 * u, 3.0 * v);
        (b.du[k], b.dv[k]) = (0.125, 0.25);
    }
    b.grid = Some((nu, nv));
    let mut host = Recorder::default();
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b, &mut host)
        .unwrap();
    host.lookups
}

fn close(a: [f32; 6], b: [f32; 6]) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-5)
}

#[test]
fn the_region_comes_from_grid_derivatives_of_s_and_t() {
    // ds/du = 2 over du = 1/8, dt/dv = 3 over dv = 1/4; s does not change along v.
    for body in ["Ci = color texture(tex);", "Ci = color texture(tex, s, t);"] {
        let l = lookups(body);
        assert_eq!(l.len(), 12, "{body}");
        for (lane, name, ch, wrap, r) in &l {
            assert_eq!((name.as_str(), *ch), ("p.png", 0));
            assert_eq!(*wrap, [TextureWrap::Clamp; 2]);
            let (u, v) = ((lane % 4) as f32 / 8.0, (lane / 4) as f32 / 4.0);
            let want = [2.0 * u, 3.0 * v, 0.25, 0.0, 0.0, 0.75];
            assert!(close(*r, want), "{body} lane {lane}: {r:?} vs {want:?}");
        }
    }
}

#[test]
fn given_axes_and_quadrilaterals_set_the_region() {
    let l = lookups("Ci = color texture(tex, .5, .25, .1, .02, -.03, .2);");
    assert!(l.iter().all(|x| x.4 == [0.5, 0.25, 0.1, 0.02, -0.03, 0.2]));
    // Corners (s, t), +u, +v, +u+v of the parallelogram with the same axes, centred on (.47, .25).
    let l = lookups("Ci = color texture(tex, .435, .14, .535, .16, .405, .34, .505, .36);");
    assert!(
        close(l[0].4, [0.47, 0.25, 0.1, 0.02, -0.03, 0.2]),
        "{:?}",
        l[0].4
    );
}

#[test]
fn channels_and_wrap_options_reach_the_host() {
    let l = lookups("Ci = float texture(\"q.png\"[2], s, t, \"swrap\", \"periodic\");");
    assert_eq!((l[0].1.as_str(), l[0].2), ("q.png", 2));
    assert_eq!(l[0].3, [TextureWrap::Periodic, TextureWrap::Clamp]);
    let l = lookups("Ci = float texture(tex[1], \"wrap\", \"periodic\", \"blur\", 2);");
    assert_eq!((l[0].1.as_str(), l[0].2), ("p.png", 1));
    assert_eq!(l[0].3, [TextureWrap::Periodic; 2]);
    let c = compile("Ci = float texture(tex, \"blur\", 2);").unwrap();
    assert!(c
        .warnings
        .render_to_string()
        .contains("\"blur\" is ignored"));
}

#[test]
fn malformed_texture_calls_are_compile_errors() {
    for (body, message) in [
        ("Ci = texture(tex, s, t, s);", "0, 2, 6 or 8 coordinates"),
        (
            "Ci = texture(tex, \"wrap\", \"mirror\");",
            "must be \"clamp\" or \"periodic\"",
        ),
        ("Ci = texture(tex, \"wrap\");", "\"name\", value pairs"),
        ("Ci = texture(1, s, t);", "must be a string"),
        (
            "float x = \"a\"[1];",
            "only allowed as texture()'s first argument",
        ),
    ] {
        let e = compile(body).unwrap_err();
        assert!(e.contains(message), "{body}: {e}");
    }
}

#[test]
fn environment_looks_up_the_lat_long_region_of_its_directions() {
    // D = (cos πu, sin πu, 0) (s = 2u): along the equator, the map's s = u/2, t = ½. The grid
    // differences D over du = 1/8, a turn of π/8, whose tangential part sin(π/8) maps to
    // ds = sin(π/8)/2π.
    let body = "vector D = vector(cos(PI * s / 2), sin(PI * s / 2), 0);
                Ci = color environment(\"sky.png\"[1], D);";
    let l = lookups(body);
    assert_eq!(l.len(), 12);
    for (lane, name, ch, wrap, r) in &l {
        assert_eq!((name.as_str(), *ch), ("sky.png", 1));
        assert_eq!(*wrap, [TextureWrap::Periodic, TextureWrap::Clamp]);
        let u = (lane % 4) as f32 / 8.0;
        let ds = (std::f32::consts::PI / 8.0).sin() / std::f32::consts::TAU;
        let want = [u / 2.0, 0.5, ds, 0.0, 0.0, 0.0];
        assert!(close(*r, want), "lane {lane}: {r:?} vs {want:?}");
    }
    // Four directions: the centre is their mean's, the axes the quadrilateral's.
    let l = lookups("Ci = color environment(tex, vector(1, 0, 0), vector(1, 0, 0), vector(1, 0, 0), vector(1, 0, 0));");
    assert!(
        close(l[0].4, [0.0, 0.5, 0.0, 0.0, 0.0, 0.0]),
        "{:?}",
        l[0].4
    );
    for (body, message) in [
        ("Ci = environment(tex, I, I);", "1 or 4 directions"),
        ("Ci = environment(tex);", "1 or 4 directions"),
        ("Ci = environment();", "needs a map name"),
    ] {
        let e = compile(body).unwrap_err();
        assert!(e.contains(message), "{body}: {e}");
    }
}

#[test]
fn width_options_scale_the_region() {
    let axes = |body: &str| lookups(body)[0].4;
    let base = axes("Ci = color texture(tex, .5, .25, .1, .02, -.03, .2);");
    let wide = axes("Ci = color texture(tex, .5, .25, .1, .02, -.03, .2, \"width\", 2);");
    assert!(close(wide, [0.5, 0.25, 0.2, 0.04, -0.06, 0.4]), "{wide:?}");
    let s_only = axes("Ci = color texture(tex, .5, .25, .1, .02, -.03, .2, \"swidth\", 3);");
    assert!(
        close(s_only, [0.5, 0.25, 0.3, 0.02, -0.09, 0.2]),
        "{s_only:?}"
    );
    let t_only = axes("Ci = color texture(tex, .5, .25, .1, .02, -.03, .2, \"twidth\", 0.5);");
    assert!(
        close(t_only, [0.5, 0.25, 0.1, 0.01, -0.03, 0.1]),
        "{t_only:?} vs {base:?}"
    );
    // The grid's derivative region scales too, and the environment's region of directions.
    let d = axes("Ci = color texture(tex, s, t, \"width\", 4);");
    assert!(close(d, [0.0, 0.0, 1.0, 0.0, 0.0, 3.0]), "{d:?}");
    let env = "vector D = vector(cos(PI * s / 2), sin(PI * s / 2), 0);
               Ci = color environment(tex, D, \"width\", 2);";
    let plain = lookups(&env.replace(", \"width\", 2", ""))[0].4;
    let twice = lookups(env)[0].4;
    assert!(
        (twice[2] - 2.0 * plain[2]).abs() < 1e-6 && plain[2] > 0.0,
        "{twice:?} {plain:?}"
    );
    let e = compile("Ci = environment(tex, I, \"swidth\", 2);").unwrap_err();
    assert!(e.contains("takes \"width\""), "{e}");
}
