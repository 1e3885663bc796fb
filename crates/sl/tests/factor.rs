//! Automatic factoring (`sl::factor`): the staticness analysis on small shaders; every
//! unfactored shader of `crates/sl/shaders` split automatically needs no more channels than
//! its hand-factored pair, keeps at least the pair's static FLOPs, and equals the unfactored
//! shader when the shadermap is read at the texel it was stored at (the point filter at texel
//! centres); shaders with no or trivially cheap static work are reported so; and the same
//! equality holds for random generated shaders.

use std::path::Path;

use proptest::prelude::*;
use sl::factor::staticness::Class;
use sl::factor::{factor, Factoring, StaticContext, Verdict};
use sl::glam::Mat4;
use sl::glam::Vec3;
use sl::interp::{
    BatchInterpreter, HostError, ShadingBatch, ShadingHost, StandardHost, TextureLookup,
};
use sl::ir::analysis::shadermap_layout;
use sl::ir::Global;
use sl::stdlib::{LightSample, PointLight, StandardLight};

mod gen;

fn shaders_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders")
}

fn compile_file(name: &str) -> sl::CompiledShader {
    let dir = shaders_dir();
    sl::compile(sl::Input::Path(&dir.join(name)), &[dir])
        .unwrap_or_else(|d| panic!("{}", d.render_to_string()))
}

fn compile_text(text: &str) -> sl::CompiledShader {
    sl::compile(sl::Input::Source { name: "t.sl", text }, &[])
        .unwrap_or_else(|d| panic!("{}", d.render_to_string()))
}

/// A standard host whose textures are a smooth function of (s, t) and the channel.
struct TexturedHost(StandardHost);

impl ShadingHost for TexturedHost {
    fn light_samples(&mut self, lane: usize, p: Vec3, c: Option<&str>, out: &mut Vec<LightSample>) {
        self.0.light_samples(lane, p, c, out)
    }
    fn shadermap(
        &mut self,
        lane: usize,
        n: &str,
        ch: u32,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        self.0.shadermap(lane, n, ch, out)
    }
    fn shadermap_store(
        &mut self,
        lane: usize,
        n: &str,
        ch: u32,
        v: &[f32],
    ) -> Result<(), HostError> {
        self.0.shadermap_store(lane, n, ch, v)
    }
    fn texture(
        &mut self,
        _: usize,
        l: &TextureLookup<'_>,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        for (k, o) in out.iter_mut().enumerate() {
            *o = 0.5 + 0.4 * (7.0 * l.st[0] + 3.0 * l.st[1] + k as f32).sin();
        }
        Ok(())
    }
    fn space_transform(&mut self, from: &str, to: &str) -> Result<Mat4, HostError> {
        self.0.space_transform(from, to)
    }
}

fn textured_host() -> TexturedHost {
    TexturedHost(StandardHost::identity_spaces(vec![
        StandardLight::Point(PointLight {
            intensity: 3.0,
            from: Vec3::new(0.4, 1.5, 2.5),
            ..Default::default()
        }),
        StandardLight::Ambient(Default::default()),
    ]))
}

/// A 12×12 grid on a tilted patch (derivatives by grid differencing in both runs).
fn patch() -> ShadingBatch {
    let n = 12;
    let mut b = ShadingBatch::grid(n, n);
    for j in 0..n {
        for i in 0..n {
            let (u, v) = (i as f32 / n as f32, j as f32 / n as f32);
            let k = j * n + i;
            b.p[k] = Vec3::new(1.7 * u - 0.4, 0.9 * v + 0.2, 0.3 * u + 0.15);
            b.n[k] = Vec3::new(-0.3, 0.1 * v, 1.0).normalize();
            b.ng[k] = b.n[k];
            b.i[k] = b.p[k] - Vec3::new(0.2, 0.3, 4.0);
            b.dpdu[k] = Vec3::new(1.7, 0.0, 0.3);
            b.dpdv[k] = Vec3::new(0.0, 0.9, 0.0);
            (b.s[k], b.t[k], b.u[k], b.v[k]) = (u, v, u, v);
            b.du[k] = 1.0 / n as f32;
            b.dv[k] = 1.0 / n as f32;
        }
    }
    b
}

/// The unfactored shader's run and its factoring's, run as the paper's two passes: the static
/// phase stores every lane's channels, the dynamic phase reads each lane's own (a point filter
/// at texel centres).
fn both_runs<H: ShadingHost>(
    original: &sl::CompiledShader,
    f: &Factoring,
    inputs: &ShadingBatch,
    mut host: impl FnMut() -> H,
) -> (ShadingBatch, ShadingBatch) {
    let run = |shader: &sl::CompiledShader, batch: &mut ShadingBatch, h: &mut H| {
        let mut interp = BatchInterpreter::new(shader, &[]).unwrap();
        interp.fuel = 100_000;
        interp.run(batch, h).unwrap();
    };
    let mut direct = inputs.clone();
    run(original, &mut direct, &mut host());
    let mut h = host();
    if let Some(s) = &f.static_phase {
        run(s, &mut inputs.clone(), &mut h);
    }
    let mut shaded = inputs.clone();
    run(&f.dynamic_phase, &mut shaded, &mut h);
    (direct, shaded)
}

/// Largest relative difference in Ci or Oi between the two runs of [`both_runs`].
fn factored_difference<H: ShadingHost>(
    original: &sl::CompiledShader,
    f: &Factoring,
    inputs: &ShadingBatch,
    host: impl FnMut() -> H,
) -> f32 {
    let (direct, shaded) = both_runs(original, f, inputs, host);
    let mut worst = 0.0f32;
    for k in 0..inputs.len {
        for (a, b) in [(direct.ci[k], shaded.ci[k]), (direct.oi[k], shaded.oi[k])] {
            let d = (a - b).abs().max_element() / (1.0 + a.abs().max_element());
            worst = worst.max(if d.is_nan() { f32::INFINITY } else { d });
        }
    }
    worst
}

fn ctx_with(globals: &[Global]) -> StaticContext {
    let mut ctx = StaticContext::default();
    ctx.static_globals.extend_from_slice(globals);
    ctx
}

const DEFAULT_BUDGET: u64 = sl::factor::cut::RECOMPUTE_FLOPS;

/// (unfactored original, hand static phase, current-space globals its hand split takes as
/// static, the cut's recompute budget). The bowling ball's hand split stores the spline index
/// and evaluates the 61-FLOP colour spline per sample; the default budget stores the colour
/// instead (see `the_bowling_ball_stores_its_colour_by_default`), a budget above the spline's
/// cost finds the hand split.
const HAND_SPLITS: &[(&str, &str, &[Global], u64)] = &[
    ("rings", "rings_static", &[], DEFAULT_BUDGET),
    (
        "oakplank",
        "oakplank_static",
        &[Global::DPdu, Global::DPdv],
        DEFAULT_BUDGET,
    ),
    (
        "marble",
        "marble_static",
        &[Global::DPdu, Global::DPdv],
        DEFAULT_BUDGET,
    ),
    (
        "tiles",
        "tiles_static",
        &[Global::DPdu, Global::DPdv],
        DEFAULT_BUDGET,
    ),
    ("bowling_ball", "bowling_ball_static", &[], 64),
    ("bowling_pin", "bowling_pin_static", &[], DEFAULT_BUDGET),
    ("plastic", "constant_static", &[], DEFAULT_BUDGET),
    ("matte", "constant_static", &[], DEFAULT_BUDGET),
    ("metal", "constant_static", &[], DEFAULT_BUDGET),
    (
        "paintedplastic",
        "paintedplastic_static",
        &[],
        DEFAULT_BUDGET,
    ),
];

#[test]
fn automatic_splits_are_no_worse_than_the_hand_splits_and_exact_at_texel_centres() {
    for &(name, hand_static, globals, budget) in HAND_SPLITS {
        let original = compile_file(&format!("{name}.sl"));
        let ctx = StaticContext {
            recompute_flops: budget,
            ..ctx_with(globals)
        };
        let f = factor(&original, &ctx).unwrap();
        let hand = compile_file(&format!("{hand_static}.sl"));
        let hand_floats: usize = shadermap_layout(&hand.ir)
            .unwrap()
            .iter()
            .map(|m| m.floats())
            .sum();
        assert!(
            f.floats() <= hand_floats,
            "{name}: {} floats per texel, the hand split stores {hand_floats}",
            f.floats()
        );
        let hand_flops = sl::factor::report::estimate_flops(&hand.ir);
        assert!(
            f.static_flops >= hand_flops,
            "{name}: static phase {} FLOPs, the hand split's {hand_flops}",
            f.static_flops
        );
        let d = factored_difference(&original, &f, &patch(), textured_host);
        assert!(d <= 1e-5, "{name}: factored differs by {d}");
    }
}

#[test]
fn the_bowling_ball_stores_its_colour_by_default() {
    let original = compile_file("bowling_ball.sl");
    let f = factor(&original, &StaticContext::default()).unwrap();
    let types: Vec<&str> = f.channels.iter().map(|c| c.ty.name()).collect();
    assert_eq!(types, ["color"]);
    assert!(!f.dynamic_phase.ir_text().contains("spline"));
    assert!(factored_difference(&original, &f, &patch(), textured_host) <= 1e-5);
}

#[test]
fn the_paper_rings_split_is_found_automatically() {
    let original = compile_file("rings.sl");
    let f = factor(&original, &StaticContext::default()).unwrap();
    assert_eq!(f.verdict, Verdict::Factored);
    let types: Vec<&str> = f.channels.iter().map(|c| c.ty.name()).collect();
    // Appendix A: dist (float) and Ci (color).
    assert_eq!(types, ["float", "color"]);
    let dynamic = f.dynamic_phase.ir_text();
    assert!(
        !dynamic.contains("transform") && !dynamic.contains("sqrt"),
        "{dynamic}"
    );
    // The interpreter's count: the dynamic phase does less than the unfactored shader.
    let [unfactored, stat, dynamic_flops] = sl::factor::report::measure(&original, &f).unwrap();
    assert!(
        stat > 20.0 && dynamic_flops + stat <= unfactored + 1.0,
        "{unfactored} {stat} {dynamic_flops}"
    );
    let static_text = f.static_phase.as_ref().unwrap().ir_text();
    assert!(!static_text.contains("(diffuse") && !static_text.contains("(specular"));
}

#[test]
fn a_shader_without_static_work_gets_no_shadermap() {
    let original = compile_file("constant.sl");
    let f = factor(&original, &StaticContext::default()).unwrap();
    assert_eq!(f.verdict, Verdict::NoStaticWork);
    assert!(f.static_phase.is_none() && f.channels.is_empty());
    let text = sl::factor::report::report(&original, &f);
    assert!(text.contains("no shadermap"), "{text}");
}

#[test]
fn a_trivially_cheap_static_part_is_not_worth_a_shadermap() {
    let original =
        compile_text("surface f() { Ci = color(du) * diffuse(faceforward(normalize(N), I)); }");
    let f = factor(&original, &StaticContext::default()).unwrap();
    assert_eq!(f.verdict, Verdict::NotWorthIt);
    assert_eq!(f.channels.len(), 1);
    assert!(sl::factor::report::report(&original, &f).contains("not worth a shadermap"));
    // A texture lookup is the host's work, not counted in FLOPs: worth caching.
    let textured = compile_text("surface f() { Ci = color texture(\"w.png\") * diffuse(N); }");
    let f = factor(&textured, &StaticContext::default()).unwrap();
    assert_eq!(f.verdict, Verdict::Factored);
}

fn classes(f: &Factoring) -> Vec<Class> {
    f.staticness.body.iter().map(|n| n.class).collect()
}

#[test]
fn a_value_assigned_under_a_dynamic_condition_is_dynamic() {
    let original = compile_text(
        "surface f() { float x = sin(s * 3); if (N . I > 0) x = t; Ci = x * diffuse(N); }",
    );
    let f = factor(&original, &StaticContext::default()).unwrap();
    assert_eq!(classes(&f), [Class::Static, Class::Dynamic, Class::Dynamic]);
    // sin(s * 3) reaches the join, so it is stored; t is recomputed.
    assert_eq!(f.channels.len(), 1);
    assert!(factored_difference(&original, &f, &patch(), textured_host) <= 1e-6);
}

#[test]
fn loops_are_static_or_dynamic_as_a_whole() {
    let stat = compile_text(
        "surface f() { float a = 0, i; for (i = 0; i < 3; i += 1) a += noise(s * i + t);\n\
         Ci = a * diffuse(N); }",
    );
    let f = factor(&stat, &StaticContext::default()).unwrap();
    assert_eq!(
        f.staticness.body[2].class,
        Class::Static,
        "{:?}",
        classes(&f)
    );
    assert_eq!(f.channels.len(), 1, "only the sum crosses");
    assert!(factored_difference(&stat, &f, &patch(), textured_host) <= 1e-6);

    let dynamic = compile_text(
        "surface f() { float a = 0, i; for (i = 0; i < 3; i += 1) a += noise(s * i) * comp(diffuse(N), 0);\n\
         Ci = a; }",
    );
    let f = factor(&dynamic, &StaticContext::default()).unwrap();
    assert_eq!(f.staticness.body[2].class, Class::Dynamic);
    assert_eq!(f.verdict, Verdict::NoStaticWork);
}

#[test]
fn a_static_branch_with_dynamic_parts_runs_in_both_phases() {
    let original = compile_text(
        "surface f() { if (s > 0.5) Ci = color noise(transform(\"shader\", P) * 4); else Ci = diffuse(N); }",
    );
    let f = factor(&original, &StaticContext::default()).unwrap();
    assert_eq!(classes(&f), [Class::Mixed]);
    assert_eq!(f.verdict, Verdict::Factored);
    assert!(factored_difference(&original, &f, &patch(), textured_host) <= 1e-6);
}

#[test]
fn shader_space_inputs_are_static_and_current_space_ones_dynamic() {
    let original = compile_text(
        "surface f() { Ci = color(noise(transform(\"shader\", P)), noise(P), 0) * diffuse(N); }",
    );
    let f = factor(&original, &StaticContext::default()).unwrap();
    assert_eq!(f.channels.len(), 1);
    let dynamic = f.dynamic_phase.ir_text();
    assert!(!dynamic.contains("transform"), "{dynamic}");
    assert!(dynamic.contains("(noise3 P"), "{dynamic}");
    // Taking current-space P as static moves the second noise too.
    let f2 = factor(&original, &ctx_with(&[Global::P])).unwrap();
    assert!(!f2.dynamic_phase.ir_text().contains("noise"));
}

#[test]
fn textures_are_static_lighting_and_dynamic_parameters_are_not() {
    let src = "surface f(float k = 2; string m = \"w.png\") { Ci = color texture(m) * sin(k * s) + diffuse(N); }";
    let original = compile_text(src);
    let f = factor(&original, &StaticContext::default()).unwrap();
    assert!(!f.dynamic_phase.ir_text().contains("texture"));
    assert!(!f
        .static_phase
        .as_ref()
        .unwrap()
        .ir_text()
        .contains("diffuse"));
    assert!(factored_difference(&original, &f, &patch(), textured_host) <= 1e-6);
    let animated = StaticContext {
        dynamic_params: vec!["k".into()],
        ..Default::default()
    };
    let f = factor(&original, &animated).unwrap();
    let dynamic = f.dynamic_phase.ir_text();
    assert!(
        dynamic.contains("sin") && !dynamic.contains("texture"),
        "{dynamic}"
    );
}

#[test]
fn static_and_dynamic_qualifiers() {
    // A `dynamic` (or `varying dynamic`) parameter animates: what it feeds is dynamic.
    for q in ["dynamic", "varying dynamic", "dynamic varying"] {
        let src = format!("surface f({q} float k = 2) {{ Ci = color(sin(k * s)) * diffuse(N); }}");
        let original = compile_text(&src);
        let f = factor(&original, &StaticContext::default()).unwrap();
        assert_eq!(f.verdict, Verdict::NoStaticWork, "{q}");
    }
    // `static` is the parameters' default.
    let original =
        compile_text("surface f(static float k = 2) { Ci = color(sin(k * s)) * diffuse(N); }");
    let f = factor(&original, &StaticContext::default()).unwrap();
    assert_eq!(f.channels.len(), 1);
    // A `static` variable must be computable by the static phase.
    let original =
        compile_text("surface f() { static float x = sin(s); x += comp(diffuse(N), 0); Ci = x; }");
    let err = factor(&original, &StaticContext::default()).unwrap_err();
    assert!(err.to_string().contains("`x` is declared static"), "{err}");
    let original = compile_text("surface f() { static float x = sin(s); Ci = x * diffuse(N); }");
    assert!(factor(&original, &StaticContext::default()).is_ok());
}

#[test]
fn every_builtin_with_lights_or_shadermaps_is_dynamic_unless_the_lights_are_static() {
    use sl::factor::{builtin_staticness, BuiltinStaticness};
    for sig in sl::ir::builtin::SIGNATURES {
        let b = sig.builtin;
        if b.is_lighting() {
            assert_eq!(
                builtin_staticness(b),
                BuiltinStaticness::Lighting,
                "{}",
                sig.name
            );
        }
        if b.is_shadermap_lookup() || b.is_shadermap_store() {
            assert_eq!(
                builtin_staticness(b),
                BuiltinStaticness::Dynamic,
                "{}",
                sig.name
            );
        }
    }
    assert_eq!(
        builtin_staticness(sl::ir::Builtin::TextureV),
        BuiltinStaticness::Pure
    );
}

#[test]
fn static_lights_move_diffuse_lighting_into_the_static_phase() {
    let original = compile_text(
        "surface f(color base = color(.8, .5, .2)) {\n\
         Ci = base * diffuse(normalize(N)) + specular(normalize(N), -normalize(I), .1); }",
    );
    let moving = factor(&original, &ctx_with(&[Global::P, Global::N])).unwrap();
    assert!(moving.dynamic_phase.ir_text().contains("(diffuse"));
    let fixed = StaticContext {
        static_lights: true,
        ..ctx_with(&[Global::P, Global::N])
    };
    let f = factor(&original, &fixed).unwrap();
    let dynamic = f.dynamic_phase.ir_text();
    // The view-dependent highlight stays dynamic; the diffuse term is stored (and so is the
    // static normalize(N) the highlight reads).
    assert!(
        !dynamic.contains("(diffuse") && dynamic.contains("(specular"),
        "{dynamic}"
    );
    assert_eq!(f.verdict, Verdict::Factored);
    assert!(factored_difference(&original, &f, &patch(), textured_host) <= 1e-6);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn factored_random_shaders_equal_the_unfactored(body in gen::stmts(2, false),
            inputs in proptest::collection::vec((0.0f32..1.0, 0.0f32..1.0), 1..9)) {
        let src = gen::shader(body);
        let original = compile_text(&src);
        let f = factor(&original, &StaticContext::default())
            .unwrap_or_else(|e| panic!("{e}\n{src}"));
        let (direct, shaded) = both_runs(&original, &f, &gen::batch(&inputs), gen::host);
        for k in 0..inputs.len() {
            for c in 0..3 {
                prop_assert!(gen::same(direct.ci[k][c], shaded.ci[k][c])
                        && gen::same(direct.oi[k][c], shaded.oi[k][c]),
                    "lane {} Ci {:?} vs {:?}\n{}\n{}", k, direct.ci[k], shaded.ci[k], src,
                    f.static_phase.as_ref().map(|s| s.ir_text()).unwrap_or_default()
                        + &f.dynamic_phase.ir_text());
            }
        }
    }
}
