//! The random program generator shared by the property tests: well-typed shaders with
//! divergent control flow (nested if/else, loops with conditional break/continue, early return
//! from inlined functions, varying array indices, ternaries, illuminance loops), a batch of
//! random inputs and a host with two lights.

use proptest::prelude::*;
use sl::glam::Vec3;
use sl::interp::{ShadingBatch, StandardHost};
use sl::stdlib::{DistantLight, PointLight, StandardLight};

pub fn expr() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        Just("s".to_string()),
        Just("t".to_string()),
        Just("a".to_string()),
        Just("b".to_string()),
        Just("i".to_string()),
        Just("j".to_string()),
        Just("ua".to_string()),
        Just("arr[mod(i, 3)]".to_string()),
        Just("arr[floor(s * 3)]".to_string()),
        (-3i32..4).prop_map(|k| format!("{k}")),
    ];
    leaf.prop_recursive(3, 12, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(x, y)| format!("({x} + {y})")),
            (inner.clone(), inner.clone()).prop_map(|(x, y)| format!("({x} * {y})")),
            (inner.clone(), inner.clone()).prop_map(|(x, y)| format!("({x} - {y})")),
            inner.clone().prop_map(|x| format!("sin({x})")),
            inner.clone().prop_map(|x| format!("noise({x} * 2.5)")),
            inner.clone().prop_map(|x| format!("clampit({x})")),
            (inner.clone(), inner.clone()).prop_map(|(x, y)| format!("mod({x}, 1 + abs({y}))")),
            (inner.clone(), inner.clone(), inner.clone())
                .prop_map(|(c, x, y)| format!("(({c}) > 0.3 ? {x} : {y})")),
            // Built-ins the batched interpreter runs as whole-lane kernels or once per batch.
            (inner.clone(), inner.clone()).prop_map(|(x, y)| {
                format!("fbm(P * ({x}), abs({y}) * 0.1 + 0.001, 3.5, 2, .5)")
            }),
            inner
                .clone()
                .prop_map(|x| format!("smoothstep(-1, 1, {x})")),
            (inner.clone(), inner.clone())
                .prop_map(|(x, y)| format!("length(vector({x}, {y}, s))")),
            inner
                .clone()
                .prop_map(|x| { format!("comp(ctransform(\"hsl\", c1 + color({x}, t, .5)), 1)") }),
            inner
                .clone()
                .prop_map(|x| format!("filteredpulsetrain(.3, 1, {x}, .05)")),
            inner
                .clone()
                .prop_map(|x| format!("xcomp(transform(\"shader\", P * ({x})))")),
        ]
    })
}

pub fn cond() -> impl Strategy<Value = String> {
    (
        expr(),
        expr(),
        prop_oneof![Just("<"), Just(">"), Just("<="), Just("!=")],
    )
        .prop_map(|(x, y, op)| format!("{x} {op} {y}"))
}

pub fn stmts(depth: u32, in_loop: bool) -> BoxedStrategy<String> {
    let simple = prop_oneof![
        expr().prop_map(|e| format!("a = {e};")),
        expr().prop_map(|e| format!("b += {e};")),
        expr().prop_map(|e| format!("arr[mod(i, 3)] = {e};")),
        expr().prop_map(|e| format!("bump2(b, {e});")),
        expr().prop_map(|e| format!("c1 += color noise(P * ({e}));")),
        expr().prop_map(|e| format!("setcomp(c1, 1, {e});")),
        expr().prop_map(|e| format!("c1 = mix(c1, color(a, b, s), clampit({e}));")),
    ]
    .boxed();
    let stmt = if depth == 0 {
        simple
    } else {
        let mut options = vec![
            simple.clone(),
            (cond(), stmts(depth - 1, in_loop), stmts(depth - 1, in_loop))
                .prop_map(|(c, a, b)| format!("if ({c}) {{ {a} }} else {{ {b} }}"))
                .boxed(),
            // Each nesting depth has its own counter, so generated loops always terminate.
            (1u32..5, stmts(depth - 1, true))
                .prop_map(move |(n, body)| {
                    let v = ["k", "j", "i"][depth.min(2) as usize];
                    format!("for ({v} = 0; {v} < {n}; {v} += 1) {{ {body} }}")
                })
                .boxed(),
        ];
        if in_loop {
            options.push(cond().prop_map(|c| format!("if ({c}) break;")).boxed());
            options.push(cond().prop_map(|c| format!("if ({c}) continue;")).boxed());
        }
        proptest::strategy::Union::new(options).boxed()
    };
    proptest::collection::vec(stmt, 1..4)
        .prop_map(|v| v.join("\n"))
        .boxed()
}

pub fn shader(body: String) -> String {
    format!(
        "float clampit(float x) {{\n  if (x > 2) return 2;\n  if (x < -2) return -2;\n  return x;\n}}\n\
         void bump2(output float q; float amt) {{\n  if (amt > 0.5) {{ q += amt; return; }}\n  q -= 1;\n}}\n\
         surface gen(float kk = 0.5) {{\n  float a = 0, b = 1, i = 0, j = 0, k = 0;\n  color c1 = 0;\n  uniform float ua = kk * 2;\n  ua += sin(ua);\n  float arr[3] = {{0, 1, 2}};\n\
         {body}\n  color c = 0;\n  illuminance (P, N, 1.2) {{ if (a > 0) c += Cl * (N . normalize(L)); }}\n\
         Ci = color(a, b, i) + c * k + c1;\n  Oi = arr[1];\n}}\n"
    )
}

pub fn batch(inputs: &[(f32, f32)]) -> ShadingBatch {
    let mut b = ShadingBatch::new(inputs.len());
    for (i, &(s, t)) in inputs.iter().enumerate() {
        b.s[i] = s;
        b.t[i] = t;
        b.p[i] = Vec3::new(s, t, 0.0);
        b.n[i] = Vec3::new(s - 0.5, t - 0.5, 1.0).normalize();
    }
    b
}

pub fn host() -> StandardHost {
    StandardHost::identity_spaces(vec![
        StandardLight::Point(PointLight {
            from: Vec3::new(0.5, 0.5, 2.0),
            ..Default::default()
        }),
        StandardLight::Distant(DistantLight {
            to: Vec3::new(1.0, 0.0, -1.0),
            ..Default::default()
        }),
    ])
}

/// Equal, both NaN, or within 1e-5 relative.
pub fn same(a: f32, b: f32) -> bool {
    a == b || (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-5 * (1.0 + a.abs())
}
