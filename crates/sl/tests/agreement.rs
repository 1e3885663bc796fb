//! The batched interpreter agrees with the scalar reference, lane by lane, on randomly
//! generated shaders with divergent control flow (nested if/else, loops with conditional
//! break/continue, early return from inlined functions, varying array indices, ternaries,
//! illuminance loops) and random inputs; FLOP counts agree too.

use proptest::prelude::*;
use sl::glam::Vec3;
use sl::interp::{BatchInterpreter, ScalarInterpreter};

mod gen;

use gen::{batch, host, same, shader, stmts};

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]
    #[test]
    fn batched_agrees_with_scalar(body in stmts(2, false),
                                  inputs in proptest::collection::vec((0.0f32..1.0, 0.0f32..1.0), 1..9)) {
        let src = shader(body);
        let c = match sl::compile(sl::Input::Source { name: "gen.sl", text: &src }, &[]) {
            Ok(c) => c,
            Err(d) => panic!("generated shader does not compile:\n{src}\n{}", d.render_to_string()),
        };
        let mut b1 = batch(&inputs);
        let mut b2 = b1.clone();
        let mut batched = BatchInterpreter::new(&c, &[]).unwrap();
        batched.fuel = 100_000;
        let mut scalar = ScalarInterpreter::new(&c, &[]).unwrap();
        scalar.fuel = 100_000;
        let s1 = batched.run(&mut b1, &mut host());
        let s2 = scalar.run(&mut b2, &mut host());
        let (s1, s2) = match (s1, s2) {
            (Ok(a), Ok(b)) => (a, b),
            (a, b) => panic!("runs failed: {a:?} / {b:?}\n{src}"),
        };
        for lane in 0..inputs.len() {
            for k in 0..3 {
                prop_assert!(same(b1.ci[lane][k], b2.ci[lane][k]),
                    "lane {} Ci {:?} vs {:?}\n{}", lane, b1.ci[lane], b2.ci[lane], src);
                prop_assert!(same(b1.oi[lane][k], b2.oi[lane][k]), "lane {} Oi\n{}", lane, src);
            }
        }
        prop_assert_eq!(s1.flops, s2.flops, "FLOP counts differ\n{}", src);
    }
}

#[test]
fn divergent_return_and_break_levels() {
    let src = "float f(float x) { if (x > 0.5) return 1; float j; for (j = 0; j < 3; j += 1) { if (x < 0.25) return 2; } return 3; }\n\
               surface d() { float a = f(s); float i, j, n = 0;\n\
               for (i = 0; i < 4; i += 1) { for (j = 0; j < 4; j += 1) { if (j > t * 4) break 2; if (j == 1) continue 2; n += 1; } }\n\
               Ci = color(a, n, i); }";
    let c = sl::compile(
        sl::Input::Source {
            name: "d.sl",
            text: src,
        },
        &[],
    )
    .unwrap_or_else(|d| panic!("{}", d.render_to_string()));
    let inputs: Vec<(f32, f32)> = (0..16)
        .map(|k| (k as f32 / 16.0, (k % 5) as f32 / 5.0))
        .collect();
    let mut b1 = batch(&inputs);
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
    // Hand check of lane 0 (s = 0, t = 0): f returns 2; at i = 0, j = 0 counts once, then
    // j = 1 > 0 breaks both loops with i still 0.
    assert_eq!(b1.ci[0], Vec3::new(2.0, 1.0, 0.0));
    // Lane 15 (s = 15/16 > 0.5): f returns 1.
    assert_eq!(b1.ci[15].x, 1.0);
}
