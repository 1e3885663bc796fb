//! Interpreter behaviour on whole shaders: the paper's factored rings (static + dynamic phase
//! through a shadermap) reproduce the unfactored rings exactly at the same points, and so do
//! the animations' unfactored `oakplank`, `marble` and `tiles` against their static phases
//! followed by `glossy_dynamic`; the standard `plastic`, `matte`, `metal` and `constant` equal
//! their dynamic phases reading Cs from a shadermap; runaway
//! loops stop with an error naming shader and line; FLOPs are counted per evaluation.

use std::path::Path;

use sl::glam::Vec3;
use sl::interp::{
    BatchInterpreter, RuntimeError, ScalarInterpreter, ShadingBatch, StandardHost, Value,
};
use sl::stdlib::{PointLight, StandardLight};

fn compile_shader(name: &str) -> sl::CompiledShader {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let p = dir.join(name);
    sl::compile(sl::Input::Path(&p), &[dir]).unwrap_or_else(|d| panic!("{}", d.render_to_string()))
}

fn compile_text(text: &str) -> sl::CompiledShader {
    sl::compile(
        sl::Input::Source {
            name: "test.sl",
            text,
        },
        &[],
    )
    .unwrap_or_else(|d| panic!("{}", d.render_to_string()))
}

fn grid_batch(n: usize) -> ShadingBatch {
    let mut b = ShadingBatch::new(n);
    for i in 0..n {
        let x = i as f32 / n as f32;
        b.p[i] = Vec3::new(3.0 * x - 1.2, 0.7 * x + 0.3, 0.5);
        b.n[i] = Vec3::new(0.1 * x, 0.2, 1.0).normalize();
        b.ng[i] = Vec3::Z;
        b.i[i] = Vec3::new(x - 0.5, 0.1, -1.0);
        b.s[i] = x;
        b.t[i] = 1.0 - x;
        b.u[i] = x;
        b.v[i] = 1.0 - x;
    }
    b
}

fn host() -> StandardHost {
    StandardHost::identity_spaces(vec![
        StandardLight::Point(PointLight {
            intensity: 4.0,
            from: Vec3::new(1.0, 2.0, 3.0),
            ..Default::default()
        }),
        StandardLight::Ambient(Default::default()),
    ])
}

#[test]
fn factored_rings_equal_unfactored_rings() {
    let rings = compile_shader("rings.sl");
    let stat = compile_shader("rings_static.sl");
    let dynamic = compile_shader("rings_dynamic.sl");
    let name = [("shadermap_name", Value::Str("wood".into()))];
    let mut h = host();

    let mut direct = grid_batch(64);
    let stats = BatchInterpreter::new(&rings, &[])
        .unwrap()
        .run(&mut direct, &mut h)
        .unwrap();
    assert!(stats.flops_per_evaluation() > 20.0);

    let mut texels = grid_batch(64);
    BatchInterpreter::new(&stat, &name)
        .unwrap()
        .run(&mut texels, &mut h)
        .unwrap();
    assert_eq!(h.maps.len(), 2, "dist and Ci channels stored");

    let mut shaded = grid_batch(64);
    BatchInterpreter::new(&dynamic, &name)
        .unwrap()
        .run(&mut shaded, &mut h)
        .unwrap();
    for i in 0..64 {
        let d = (direct.ci[i] - shaded.ci[i]).abs().max_element();
        assert!(
            d < 1e-6,
            "lane {i}: {:?} vs {:?}",
            direct.ci[i],
            shaded.ci[i]
        );
    }
    // The wood is not black: lighting reached it.
    assert!(direct.ci.iter().any(|c| c.max_element() > 0.05));
}

/// A 16×16 grid of a 1.6 × 1.6 patch of the z = 0.1 plane (the scale of planks and tiles in
/// metres) with its surface derivatives, so the filter widths are the texel spacing's.
fn plane_batch() -> ShadingBatch {
    let n = 16;
    let mut b = ShadingBatch::new(n * n);
    b.grid = Some((n, n));
    for k in 0..n * n {
        let (u, v) = ((k % n) as f32 / n as f32, (k / n) as f32 / n as f32);
        b.p[k] = Vec3::new(1.6 * u - 0.8, 1.6 * v + 0.3, 0.1);
        b.n[k] = Vec3::Z;
        b.ng[k] = Vec3::Z;
        b.i[k] = Vec3::new(u - 0.5, v - 0.5, -1.0);
        b.dpdu[k] = Vec3::new(1.6, 0.0, 0.0);
        b.dpdv[k] = Vec3::new(0.0, 1.6, 0.0);
        (b.s[k], b.t[k], b.u[k], b.v[k]) = (u, v, u, v);
        (b.du[k], b.dv[k]) = (1.0 / n as f32, 1.0 / n as f32);
    }
    b
}

/// The unfactored `name.sl` equals `name_static.sl` through a shadermap then
/// `glossy_dynamic.sl`, lane by lane, with default parameters.
fn check_unfactored_equals_factored_glossy(name: &str) {
    let whole = compile_shader(&format!("{name}.sl"));
    let stat = compile_shader(&format!("{name}_static.sl"));
    let dynamic = compile_shader("glossy_dynamic.sl");
    let map = [("shadermap_name", Value::Str("m".into()))];
    let mut h = host();
    let mut direct = plane_batch();
    BatchInterpreter::new(&whole, &[])
        .unwrap()
        .run(&mut direct, &mut h)
        .unwrap();
    BatchInterpreter::new(&stat, &map)
        .unwrap()
        .run(&mut plane_batch(), &mut h)
        .unwrap();
    assert_eq!(h.maps.len(), 2, "{name}: Cs and spec stored");
    let mut shaded = plane_batch();
    BatchInterpreter::new(&dynamic, &map)
        .unwrap()
        .run(&mut shaded, &mut h)
        .unwrap();
    let max = direct
        .ci
        .iter()
        .zip(&shaded.ci)
        .map(|(a, b)| (*a - *b).abs().max_element())
        .fold(0.0, f32::max);
    assert!(
        max < 1e-6,
        "{name}: unfactored and factored differ by {max}"
    );
    // A lit pattern, not a constant.
    let lum: Vec<f32> = direct.ci.iter().map(|c| c.x + c.y + c.z).collect();
    let (lo, hi) = lum.iter().fold((f32::INFINITY, 0.0f32), |(lo, hi), &x| {
        (lo.min(x), hi.max(x))
    });
    assert!(lo > 0.01 && hi - lo > 0.01, "{name}: luminance {lo}..{hi}");
}

#[test]
fn unfactored_oakplank_equals_factored_oakplank() {
    check_unfactored_equals_factored_glossy("oakplank");
}

#[test]
fn unfactored_marble_equals_factored_marble() {
    check_unfactored_equals_factored_glossy("marble");
}

#[test]
fn unfactored_tiles_equal_factored_tiles() {
    check_unfactored_equals_factored_glossy("tiles");
}

/// A 16×8 grid on a sphere of radius 0.108 (the bowling ball) with its analytic dPdu, dPdv.
fn ball_batch() -> ShadingBatch {
    let (nu, nv) = (16, 8);
    let mut b = ShadingBatch::new(nu * nv);
    let (du, dv) = (1.0 / 1024.0, 1.0 / 512.0);
    let r = 0.108;
    for k in 0..nu * nv {
        let (u, v) = (0.3 + (k % nu) as f32 * du, 0.45 + (k / nu) as f32 * dv);
        let (phi, theta) = (u * std::f32::consts::TAU, v * std::f32::consts::PI);
        let n = Vec3::new(
            theta.sin() * phi.cos(),
            theta.sin() * phi.sin(),
            theta.cos(),
        );
        b.p[k] = r * n;
        b.n[k] = n;
        b.ng[k] = n;
        b.dpdu[k] = std::f32::consts::TAU * Vec3::new(-b.p[k].y, b.p[k].x, 0.0);
        b.dpdv[k] = std::f32::consts::PI
            * r
            * Vec3::new(
                theta.cos() * phi.cos(),
                theta.cos() * phi.sin(),
                -theta.sin(),
            );
        b.i[k] = b.p[k] - Vec3::new(0.3, -2.0, 0.5);
        (b.u[k], b.v[k], b.s[k], b.t[k]) = (u, v, u, v);
        (b.du[k], b.dv[k]) = (du, dv);
    }
    b.grid = Some((nu, nv));
    b
}

#[test]
fn factored_bowling_ball_equals_unfactored_bowling_ball() {
    let ball = compile_shader("bowling_ball.sl");
    let stat = compile_shader("bowling_ball_static.sl");
    let dynamic = compile_shader("bowling_ball_dynamic.sl");
    let name = [("shadermap_name", Value::Str("ball".into()))];
    let mut h = host();

    let mut direct = ball_batch();
    BatchInterpreter::new(&ball, &[])
        .unwrap()
        .run(&mut direct, &mut h)
        .unwrap();
    let mut texels = ball_batch();
    BatchInterpreter::new(&stat, &name)
        .unwrap()
        .run(&mut texels, &mut h)
        .unwrap();
    let mut shaded = ball_batch();
    BatchInterpreter::new(&dynamic, &name)
        .unwrap()
        .run(&mut shaded, &mut h)
        .unwrap();
    // The same functions of bowling_ball.h on the same values: equal bit for bit.
    assert_eq!(direct.ci, shaded.ci);
    // The ball is lit and not one colour: the index varies over the grid.
    let (lo, hi) = direct.ci.iter().fold((f32::MAX, 0.0f32), |(lo, hi), c| {
        (lo.min(c.max_element()), hi.max(c.max_element()))
    });
    assert!(hi > 0.05 && hi - lo > 0.01, "{lo} … {hi}");
}

/// The standard surface shader `standard` with surface colour Cs and opacity 1 equals its
/// dynamic phase `dynamic` reading the same Cs from a shadermap, bit for bit (both are the
/// shared include's illumination), under `params`; the image is not black.
fn check_dynamic_is_the_standard_with_cs_from_the_shadermap(
    standard: &str,
    dynamic: &str,
    params: &[(&str, Value)],
) {
    let standard = compile_shader(standard);
    let dynamic = compile_shader(dynamic);
    let mut h = host();
    let cs = |i: usize| Vec3::new(0.8, 0.3 + 0.01 * i as f32, 0.1);
    let mut a = grid_batch(32);
    for i in 0..32 {
        a.cs[i] = cs(i);
    }
    BatchInterpreter::new(&standard, params)
        .unwrap()
        .run(&mut a, &mut h)
        .unwrap();
    h.maps.insert(
        ("m".into(), 0),
        (0..32).map(|i| cs(i).to_array().to_vec()).collect(),
    );
    let mut b = grid_batch(32);
    let mut with_map = params.to_vec();
    with_map.push(("shadermap_name", Value::Str("m".into())));
    BatchInterpreter::new(&dynamic, &with_map)
        .unwrap()
        .run(&mut b, &mut h)
        .unwrap();
    assert_eq!(a.ci, b.ci);
    assert!(a.ci.iter().any(|c| c.max_element() > 0.05));
}

#[test]
fn plastic_dynamic_is_the_standard_plastic_with_cs_from_the_shadermap() {
    check_dynamic_is_the_standard_with_cs_from_the_shadermap(
        "plastic.sl",
        "plastic_dynamic.sl",
        &[
            ("Kd", Value::Float(0.75)),
            ("roughness", Value::Float(0.05)),
        ],
    );
}

#[test]
fn matte_dynamic_is_the_standard_matte_with_cs_from_the_shadermap() {
    check_dynamic_is_the_standard_with_cs_from_the_shadermap(
        "matte.sl",
        "matte_dynamic.sl",
        &[("Ka", Value::Float(0.5)), ("Kd", Value::Float(0.7))],
    );
}

#[test]
fn metal_dynamic_is_the_standard_metal_with_cs_from_the_shadermap() {
    check_dynamic_is_the_standard_with_cs_from_the_shadermap(
        "metal.sl",
        "metal_dynamic.sl",
        &[
            ("Ka", Value::Float(0.3)),
            ("Ks", Value::Float(0.9)),
            ("roughness", Value::Float(0.2)),
        ],
    );
}

#[test]
fn constant_dynamic_is_the_standard_constant_with_cs_from_the_shadermap() {
    check_dynamic_is_the_standard_with_cs_from_the_shadermap(
        "constant.sl",
        "constant_dynamic.sl",
        &[],
    );
}

#[test]
fn rings_color_matches_a_hand_computation() {
    let stat = compile_shader("rings_static.sl");
    let mut h = host();
    let mut b = grid_batch(8);
    BatchInterpreter::new(&stat, &[("shadermap_name", Value::Str("m".into()))])
        .unwrap()
        .run(&mut b, &mut h)
        .unwrap();
    let light = Vec3::new(0.69, 0.44, 0.25);
    let dark = Vec3::new(0.35, 0.22, 0.08);
    for i in 0..8 {
        let p = b.p[i];
        let mut dist = (p.x * p.x + p.y * p.y).sqrt();
        dist -= dist.floor();
        let want = light * (1.0 - dist) + dark * dist;
        assert!((b.ci[i] - want).abs().max_element() < 1e-5);
        assert!((h.maps[&("m".to_string(), 0)][i][0] - dist).abs() < 1e-6);
    }
}

#[test]
fn runaway_loop_runs_out_of_fuel_with_location() {
    let c = compile_text(
        "surface spin() {\n  float x = 0;\n  while (x < 1) {\n    x = x * 1;\n  }\n}\n",
    );
    let mut interp = BatchInterpreter::new(&c, &[]).unwrap();
    interp.fuel = 10_000;
    let err = interp
        .run(&mut ShadingBatch::new(4), &mut host())
        .unwrap_err();
    match &err {
        RuntimeError::OutOfFuel { shader, location } => {
            assert_eq!(shader, "spin");
            assert!(location.starts_with("test.sl:"), "{location}");
            let line: u32 = location.split(':').nth(1).unwrap().parse().unwrap();
            assert!((3..=4).contains(&line), "{location}");
        }
        other => panic!("{other:?}"),
    }
    let mut scalar = ScalarInterpreter::new(&c, &[]).unwrap();
    scalar.fuel = 10_000;
    assert!(matches!(
        scalar.run(&mut ShadingBatch::new(1), &mut host()),
        Err(RuntimeError::OutOfFuel { .. })
    ));
}

#[test]
fn array_index_outside_the_array_is_an_error_with_location() {
    let c = compile_text(
        "surface idx() {\n  float a[3] = {1, 2, 3};\n  float k = s * 4;\n  Ci = a[k];\n}\n",
    );
    let mut b = ShadingBatch::new(4);
    b.s = vec![0.1, 0.3, 0.6, 0.9]; // k = 0.4 1.2 2.4 3.6: the last lane reads a[3]
    let err = BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b.clone(), &mut host())
        .unwrap_err();
    match &err {
        RuntimeError::IndexOutOfRange {
            shader,
            location,
            index,
            len,
        } => {
            assert_eq!((shader.as_str(), *len), ("idx", 3));
            assert!((index - 3.6).abs() < 1e-6, "{index}");
            assert!(location.starts_with("test.sl:4:"), "{location}");
        }
        other => panic!("{other:?}"),
    }
    // The scalar oracle fails on the same lane; the in-range lanes alone run.
    let scalar = ScalarInterpreter::new(&c, &[]).unwrap();
    assert!(matches!(
        scalar.run(&mut b.clone(), &mut host()),
        Err(RuntimeError::IndexOutOfRange { len: 3, .. })
    ));
    let mut ok = ShadingBatch::new(3);
    ok.s = b.s[..3].to_vec();
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut ok, &mut host())
        .unwrap();
    assert_eq!(ok.ci[2], Vec3::splat(3.0));
    // Stores are checked too, and a store on an inactive lane is not an error.
    let st = compile_text(
        "surface st() {\n  float a[2] = {0, 0};\n  if (s < 0.5)\n    a[s * 4] = 1;\n  Ci = a[0];\n}\n",
    );
    let mut b = ShadingBatch::new(2);
    b.s = vec![0.2, 0.9]; // the second lane would store a[3.6] but is masked off
    BatchInterpreter::new(&st, &[])
        .unwrap()
        .run(&mut b, &mut host())
        .unwrap();
    b.s = vec![0.2, 0.45]; // a[1.8] = a[1] is fine; 0.45*4 = 1.8
    BatchInterpreter::new(&st, &[])
        .unwrap()
        .run(&mut b, &mut host())
        .unwrap();
    b.s = vec![-0.1, 0.2]; // a[-0.4]: floor is -1
    assert!(matches!(
        BatchInterpreter::new(&st, &[])
            .unwrap()
            .run(&mut b, &mut host()),
        Err(RuntimeError::IndexOutOfRange { len: 2, .. })
    ));
}

#[test]
fn flop_count_grows_with_octaves() {
    let src =
        |oct: u32| format!("surface f() {{ float v = fbm(P * 4, 1e-4, {oct}, 2, 0.5); Ci = v; }}");
    let run = |oct| {
        let c = compile_text(&src(oct));
        BatchInterpreter::new(&c, &[])
            .unwrap()
            .run(&mut grid_batch(4), &mut host())
            .unwrap()
            .flops_per_evaluation()
    };
    let (a, b) = (run(2), run(6));
    assert!(b > a + 3.0 * 50.0, "{a} {b}");
}

#[test]
fn parameter_overrides_are_checked() {
    let c = compile_shader("rings.sl");
    assert!(matches!(
        BatchInterpreter::new(&c, &[("nope", Value::Float(1.0))]),
        Err(RuntimeError::UnknownParameter { .. })
    ));
    assert!(matches!(
        BatchInterpreter::new(&c, &[("Ks", Value::Str("x".into()))]),
        Err(RuntimeError::ParameterType { .. })
    ));
    let mut b = ShadingBatch::new(3);
    b.s.pop();
    assert!(matches!(
        BatchInterpreter::new(&c, &[])
            .unwrap()
            .run(&mut b, &mut host()),
        Err(RuntimeError::BatchShape { .. })
    ));
}

#[test]
fn missing_shadermap_is_a_runtime_error_with_location() {
    let c = compile_shader("rings_dynamic.sl");
    let err = BatchInterpreter::new(&c, &[("shadermap_name", Value::Str("absent".into()))])
        .unwrap()
        .run(&mut grid_batch(2), &mut host())
        .unwrap_err();
    let RuntimeError::Host {
        location, message, ..
    } = err
    else {
        panic!()
    };
    assert!(location.contains("rings_dynamic.sl:"), "{location}");
    assert!(message.contains("absent"));
}

#[test]
fn derivatives_difference_neighbouring_grid_lanes() {
    let c = compile_text(
        "shadermap_shader d() {\n  Ci = color(Du(u * u), Dv(3 * v), filterwidth(u * 4));\n  \
         Oi = color(area(P), Deriv(u * u, u), filterstep(0.5, u));\n}\n",
    );
    let (nu, nv) = (8usize, 4usize);
    let mut b = ShadingBatch::grid(nu, nv);
    for k in 0..b.len {
        b.p[k] = Vec3::new(2.0 * b.u[k], b.v[k], 0.0);
    }
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b, &mut host())
        .unwrap();
    let du = 1.0 / nu as f32;
    for j in 0..nv {
        for i in 0..nu {
            let k = j * nu + i;
            let u = b.u[k];
            // Forward difference of u² is 2u + du; backward in the last column: 2u − du.
            let want = if i + 1 < nu {
                2.0 * u + du
            } else {
                2.0 * u - du
            };
            assert!(
                (b.ci[k].x - want).abs() < 1e-4,
                "Du at ({i},{j}): {} vs {want}",
                b.ci[k].x
            );
            assert!((b.ci[k].y - 3.0).abs() < 1e-4);
            // filterwidth(4u) = |4·du| + 0.
            assert!((b.ci[k].z - 4.0 * du).abs() < 1e-5);
            // P = (2u, v, 0): area = |(2du, 0, 0) × (0, dv, 0)| = 2·du·dv.
            assert!((b.oi[k].x - 2.0 * du * (1.0 / nv as f32)).abs() < 1e-6);
            assert!((b.oi[k].y - want).abs() < 1e-4);
            // The box-filtered step is a ramp of width du around u = 0.5.
            let ramp = ((u + 0.5 * du - 0.5) / du).clamp(0.0, 1.0);
            assert!((b.oi[k].z - ramp).abs() < 1e-5);
        }
    }
    // Without a grid, derivatives are zero and filterwidth is its floor.
    let mut flat = ShadingBatch::new(4);
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut flat, &mut host())
        .unwrap();
    assert!(flat.ci.iter().all(|c| c.x == 0.0 && c.z == 1e-6));
    // The scalar oracle cannot difference lanes and says so.
    let err = ScalarInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut ShadingBatch::grid(2, 2), &mut host());
    assert!(matches!(err, Err(RuntimeError::Host { .. })));
    // A grid that does not match the batch length is rejected.
    let mut bad = ShadingBatch::new(3);
    bad.grid = Some((2, 2));
    assert!(matches!(
        BatchInterpreter::new(&c, &[])
            .unwrap()
            .run(&mut bad, &mut host()),
        Err(RuntimeError::BatchShape { .. })
    ));
}

#[test]
fn displacement_writes_p_and_n_back() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/in");
    let c = sl::compile(sl::Input::Path(&dir.join("displace.sl")), &[]).unwrap();
    let mut b = ShadingBatch::grid(4, 4);
    for k in 0..b.len {
        b.p[k] = Vec3::new(b.u[k], b.v[k], 0.0);
    }
    let before = b.p.clone();
    BatchInterpreter::new(&c, &[("Km", Value::Float(0.5))])
        .unwrap()
        .run(&mut b, &mut host())
        .unwrap();
    for (k, p0) in before.iter().enumerate() {
        // Moved along +z only, by 0.5·noise.
        let d = b.p[k] - *p0;
        assert!(d.x.abs() < 1e-6 && d.y.abs() < 1e-6);
        assert!(d.z > 0.0 && d.z <= 0.5 + 1e-4, "{d:?}");
        // The recomputed normal is the cross product of the grid derivatives of P: it still
        // points mostly along +z.
        assert!(b.n[k].z > 0.0, "{:?}", b.n[k]);
    }
}

#[test]
fn matrix_builtins_follow_rsl_row_vector_order() {
    // A row-major RSL matrix with translation (1, 2, 3) in its last row.
    let c = compile_text(
        "surface m() {\n  matrix T = (1,0,0,0, 0,1,0,0, 0,0,1,0, 1,2,3,1);\n  \
         matrix S = scale(T, point(2, 2, 2));\n  point p = transform(S, point(1, 1, 1));\n  \
         Ci = color(comp(T, 3, 0), comp(T, 3, 2), determinant(S));\n  Oi = color p;\n}\n",
    );
    let mut b = ShadingBatch::new(1);
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b, &mut host())
        .unwrap();
    assert_eq!(b.ci[0], Vec3::new(1.0, 3.0, 8.0));
    // scale(T, s) applies the scale first, then T's translation: (1,1,1)·2 + (1,2,3).
    assert_eq!(b.oi[0], Vec3::new(3.0, 4.0, 5.0));
}

#[test]
fn output_parameters_are_returned_per_lane() {
    let c = compile_text(
        "surface o(output varying float ring = 0; output color base = 0) {\n  \
         ring = s * 2;\n  base = color(1, 0, 0);\n  Ci = base;\n}\n",
    );
    let mut b = grid_batch(3);
    let (_, outs) = BatchInterpreter::new(&c, &[])
        .unwrap()
        .run_with_outputs(&mut b, &mut host())
        .unwrap();
    assert_eq!(outs.len(), 2);
    assert_eq!(outs[0].0, "ring");
    for (i, v) in outs[0].1.iter().enumerate() {
        assert_eq!(*v, Value::Float(b.s[i] * 2.0));
    }
    assert_eq!(outs[1].1[2], Value::Triple(Vec3::X));
}

#[test]
fn spline_over_an_array_of_knots() {
    let c = compile_text(
        "surface sp() {\n  float k[5] = {0, 0, 1, 0, 0};\n  color ck[4] = {0, 0, 1, 1};\n  \
         Ci = color(spline(0.3, k), spline(\"linear\", 0.5, k), 0) + spline(0.5, ck) * 0;\n  \
         Oi = spline(0.5, ck);\n}\n",
    );
    let mut b = ShadingBatch::new(1);
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b, &mut host())
        .unwrap();
    assert!((b.ci[0].x - 0.696).abs() < 1e-5);
    // Linear basis over 5 knots: 2 spans, x = 0.5 is knot 3 (= 1).
    assert!((b.ci[0].y - 1.0).abs() < 1e-6);
    assert!((b.oi[0] - Vec3::splat(0.5)).abs().max_element() < 1e-6);
    let err = sl::compile(
        sl::Input::Source {
            name: "e.sl",
            text: "surface e() { float k[3] = {0, 1, 2}; Ci = spline(0.5, k); }",
        },
        &[],
    )
    .unwrap_err();
    assert!(
        err.render_to_string().contains("at least 4 knots"),
        "{}",
        err.render_to_string()
    );
}

#[test]
fn matrix_space_constructor_uses_the_host_space() {
    let c = compile_text(
        "surface ms() {\n  matrix m = matrix \"shader\" 1;\n  Ci = color transform(m, point(1, 2, 3));\n}\n",
    );
    let mut h = host();
    h.spaces.insert(
        "shader".into(),
        sl::glam::Mat4::from_translation(Vec3::new(10.0, 0.0, 0.0)),
    );
    let mut b = ShadingBatch::new(1);
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b, &mut h)
        .unwrap();
    assert_eq!(b.ci[0], Vec3::new(11.0, 2.0, 3.0));
}

#[test]
fn compiled_shaders_and_interpreters_can_be_shared_across_threads() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<sl::CompiledShader>();
    assert_send_sync::<BatchInterpreter<'static>>();
    assert_send_sync::<sl::Diagnostics>();
}

#[test]
fn static_phase_results_do_not_depend_on_batching() {
    // DESIGN §3: a tile's content is a pure function of shader, parameters and texel; it
    // must not change with how the renderer splits texels into batches.
    let stat = compile_text(
        "shadermap_shader st(string map = \"m\") {\n  float n = fbm(P * 3, du * 3, 6, 2, 0.5);\n  \
         float w = filterwidth(u * 8);\n  if (n > 0) { Ci = color(n, w, 0); } else { Ci = color(0, w, -n); }\n  \
         shadermap_store(map, 0, Ci);\n}\n",
    );
    let interp = BatchInterpreter::new(&stat, &[]).unwrap();
    let whole = {
        let mut b = ShadingBatch::grid(8, 8);
        for k in 0..b.len {
            b.p[k] = Vec3::new(b.u[k], b.v[k], 0.25);
        }
        interp.run(&mut b, &mut host()).unwrap();
        b.ci
    };
    // The same texels as four 8 × 2 row strips.
    for strip in 0..4 {
        let mut b = ShadingBatch::grid(8, 2);
        for k in 0..b.len {
            let row = strip * 2 + k / 8;
            b.v[k] = (row as f32 + 0.5) / 8.0;
            b.dv[k] = 1.0 / 8.0;
            b.p[k] = Vec3::new(b.u[k], b.v[k], 0.25);
        }
        interp.run(&mut b, &mut host()).unwrap();
        for k in 0..b.len {
            assert_eq!(b.ci[k], whole[strip * 16 + k], "strip {strip} lane {k}");
        }
    }
}

/// A host that records the light categories it is asked for and delegates the rest.
struct CategoryHost {
    inner: StandardHost,
    seen: Vec<Option<String>>,
}

impl sl::interp::ShadingHost for CategoryHost {
    fn light_samples(
        &mut self,
        lane: usize,
        p: Vec3,
        category: Option<&str>,
        out: &mut Vec<sl::stdlib::LightSample>,
    ) {
        self.seen.push(category.map(str::to_owned));
        if category != Some("none") {
            self.inner.light_samples(lane, p, category, out);
        }
    }
    fn shadermap(
        &mut self,
        lane: usize,
        name: &str,
        channel: u32,
        out: &mut [f32],
    ) -> Result<(), sl::interp::HostError> {
        self.inner.shadermap(lane, name, channel, out)
    }
    fn shadermap_store(
        &mut self,
        lane: usize,
        name: &str,
        channel: u32,
        values: &[f32],
    ) -> Result<(), sl::interp::HostError> {
        self.inner.shadermap_store(lane, name, channel, values)
    }
    fn texture(
        &mut self,
        lane: usize,
        lookup: &sl::interp::TextureLookup<'_>,
        out: &mut [f32],
    ) -> Result<(), sl::interp::HostError> {
        self.inner.texture(lane, lookup, out)
    }
    fn space_transform(
        &mut self,
        from: &str,
        to: &str,
    ) -> Result<sl::glam::Mat4, sl::interp::HostError> {
        self.inner.space_transform(from, to)
    }
}

#[test]
fn illuminance_passes_its_category_to_the_host() {
    let c = compile_text(
        "surface cat() {\n  color a = 0, b = 0;\n  illuminance (\"key\", P) { a += Cl; }\n  \
         illuminance (\"none\", P) { b += Cl; }\n  Ci = a + diffuse(N) * 0;\n  Oi = b;\n}\n",
    );
    let mut h = CategoryHost {
        inner: host(),
        seen: Vec::new(),
    };
    let mut b = grid_batch(2);
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b, &mut h)
        .unwrap();
    assert!(h.seen.contains(&Some("key".into())));
    assert!(h.seen.contains(&Some("none".into())));
    assert!(h.seen.contains(&None), "diffuse() asks for all lights");
    assert!(b.ci[0].max_element() > 0.0);
    assert_eq!(b.oi[0], Vec3::ZERO);
}

#[test]
fn divergent_exit_makes_a_uniform_loop_varying() {
    // Lanes with s > 0.5 leave the loop early, so `i += 1` afterwards no longer runs on every
    // lane: a uniform `i` would be wrong, so it is lowered as varying with a warning (as aqsl
    // accepts it) and counts per lane.
    let bad = "surface b() {\n  uniform float i;\n  for (i = 0; i < 4; i += 1) {\n    if (s > 0.5) break;\n  }\n  Ci = i;\n}\n";
    let demoted = compile_text(bad);
    let text = demoted.warnings.render_to_string();
    assert!(
        text.contains("uniform variable `i` takes varying values: lowered as varying"),
        "{text}"
    );
    let mut b = grid_batch(8);
    BatchInterpreter::new(&demoted, &[])
        .unwrap()
        .run(&mut b, &mut host())
        .unwrap();
    for k in 0..8 {
        let want = if b.s[k] > 0.5 { 0.0 } else { 4.0 };
        assert_eq!(b.ci[k], Vec3::splat(want), "lane {k}");
    }
    // The same without the divergent break is fine.
    let ok =
        "surface o() {\n  uniform float i;\n  for (i = 0; i < 4; i += 1) {\n    Ci += s;\n  }\n}\n";
    assert!(sl::compile(
        sl::Input::Source {
            name: "o.sl",
            text: ok
        },
        &[]
    )
    .is_ok());
    // With a varying counter both interpreters agree lane by lane.
    let c = compile_text(
        "surface v() {\n  float i, acc = 0;\n  for (i = 0; i < 4; i += 1) {\n    if (s > 0.5) break;\n    acc += 1;\n  }\n  Ci = color(i, acc, 0);\n}\n",
    );
    let mut b1 = grid_batch(8);
    let mut b2 = b1.clone();
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b1, &mut host())
        .unwrap();
    ScalarInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b2, &mut host())
        .unwrap();
    assert_eq!(b1.ci, b2.ci);
    for k in 0..8 {
        let want = if b1.s[k] > 0.5 { 0.0 } else { 4.0 };
        assert_eq!(b1.ci[k], Vec3::new(want, want, 0.0));
    }
}

#[test]
fn divergent_return_makes_an_inlined_body_varying() {
    // A uniform output argument assigned under the callee's divergent return is lowered as
    // varying (with a warning), like the varying version below.
    let bad = "void f(output float q) {\n  if (s > 0.5) return;\n  q = 1;\n}\nsurface t() {\n  uniform float u = 0;\n  f(u);\n  Ci = u;\n}\n";
    let demoted = compile_text(bad);
    let text = demoted.warnings.render_to_string();
    assert!(
        text.contains("uniform variable `u` takes varying values"),
        "{text}"
    );
    let c = compile_text(&bad.replace("uniform float u", "float u"));
    let (mut b1, mut b2) = (grid_batch(8), grid_batch(8));
    BatchInterpreter::new(&demoted, &[])
        .unwrap()
        .run(&mut b1, &mut host())
        .unwrap();
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b2, &mut host())
        .unwrap();
    assert_eq!(b1.ci, b2.ci);
    // A varying output works and agrees with the oracle.
    let c = compile_text(&bad.replace("uniform float u", "float u"));
    let mut b1 = grid_batch(8);
    let mut b2 = b1.clone();
    BatchInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b1, &mut host())
        .unwrap();
    ScalarInterpreter::new(&c, &[])
        .unwrap()
        .run(&mut b2, &mut host())
        .unwrap();
    assert_eq!(b1.ci, b2.ci);
    for k in 0..8 {
        assert_eq!(b1.ci[k].x, if b1.s[k] > 0.5 { 0.0 } else { 1.0 });
    }
}
