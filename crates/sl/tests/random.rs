//! `random()`: a new value per call site, per loop iteration, per sample and per host seed,
//! and for each sample the same value whatever batch it is shaded in (the stream is the
//! sample's own: its P, u, v and how many `random()` calls it executed).

use glam::{Mat4, Vec3};
use sl::interp::{BatchInterpreter, HostError, ShadingBatch, ShadingHost, StandardHost};

fn compile(text: &str) -> sl::CompiledShader {
    sl::compile(sl::Input::Source { name: "r.sl", text }, &[]).unwrap()
}

/// A host whose only service is a given `random()` seed.
struct Seeded(u32);

impl ShadingHost for Seeded {
    fn random_seed(&self) -> u32 {
        self.0
    }
    fn space_transform(&mut self, _: &str, _: &str) -> Result<Mat4, HostError> {
        Ok(Mat4::IDENTITY)
    }
}

/// `Ci` of lanes at P = (x, 0, 0) for each x of `xs`, in one batch.
fn shade(shader: &sl::CompiledShader, xs: &[f32], host: &mut dyn ShadingHost) -> Vec<Vec3> {
    let interp = BatchInterpreter::new(shader, &[]).unwrap();
    let mut batch = ShadingBatch::new(xs.len());
    for (p, &x) in batch.p.iter_mut().zip(xs) {
        p.x = x;
    }
    interp.run(&mut batch, host).unwrap();
    batch.ci.clone()
}

#[test]
fn each_iteration_and_call_site_draws_anew() {
    let s = compile(
        "surface s() {
            float first = -1, second = -1, i;
            for (i = 0; i < 2; i += 1) {
                float r = random();
                if (i == 0) first = r; else second = r;
            }
            Ci = color(first, second, random());
        }",
    );
    let xs: Vec<f32> = (0..8).map(|k| k as f32).collect();
    let ci = shade(&s, &xs, &mut StandardHost::default());
    for c in &ci {
        assert!(c.x != c.y && c.y != c.z && c.x != c.z, "{c:?}");
        assert!(c.to_array().iter().all(|v| (0.0..1.0).contains(v)), "{c:?}");
    }
    assert!(
        ci.windows(2).all(|w| w[0] != w[1]),
        "samples share values: {ci:?}"
    );
}

#[test]
fn a_sample_draws_the_same_in_any_batch() {
    // Lanes draw a varying number of values before the last call: a count kept per batch or in
    // evaluation order would give a lane another value in another batch.
    let s = compile(
        "surface s() {
            float i;
            for (i = 0; i < xcomp(P); i += 1) { float skip = random(); }
            if (xcomp(P) > 2) { float more = random(); }
            Ci = random();
        }",
    );
    let xs = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
    let together = shade(&s, &xs, &mut StandardHost::default());
    for (k, &x) in xs.iter().enumerate() {
        let alone = shade(&s, &[x], &mut StandardHost::default());
        assert_eq!(alone[0], together[k], "lane {k}");
    }
    let reversed: Vec<f32> = xs.iter().rev().copied().collect();
    let back = shade(&s, &reversed, &mut StandardHost::default());
    assert!(back.iter().rev().eq(together.iter()));
}

#[test]
fn the_host_seed_changes_every_value() {
    let s = compile("surface s() { Ci = color random(); }");
    let xs = [0.0, 1.0, 2.0, 3.0];
    let a = shade(&s, &xs, &mut Seeded(1));
    assert_eq!(a, shade(&s, &xs, &mut Seeded(1)));
    let b = shade(&s, &xs, &mut Seeded(2));
    assert!(a.iter().zip(&b).all(|(x, y)| x != y), "{a:?} {b:?}");
}
