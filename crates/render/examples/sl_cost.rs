//! Cost of a static phase through the SL interpreter against its native twin on one 16×16
//! shadermap tile, single thread, without criterion: run it as is for nanoseconds per
//! evaluation, or under `valgrind --tool=callgrind` for instruction counts that do not depend on
//! machine load. `cargo run --release -p render --example sl_cost [SHADER [ITERATIONS]]`, SHADER
//! one of `rings_static` (the rings floor), `bowling_ball_static` (the ball),
//! `oakplank_static` (the bowling lane); `all` (default) runs each.

use render::scene::Object;
use render::scenes;
use render::shading::sl::{ShaderPath, SlStaticPhase};
use render::shading::{StaticInputs, StaticPhase};
use std::hint::black_box;
use std::time::Instant;

/// (shader, scene, object, level-0 resolution of the object's shadermap).
const CASES: [(&str, &str, &str, (u32, u32)); 3] = [
    ("rings_static", "rings", "floor", (8192, 8192)),
    ("bowling_ball_static", "bowling", "ball", (4096, 2048)),
    ("oakplank_static", "bowling", "lane", (2048, 32768)),
];

/// The static inputs of the 16×16 tile at the middle of level 0 of `object`'s shadermap.
fn tile(object: &Object, (w, h): (u32, u32)) -> Vec<StaticInputs> {
    let t = &object.binding.shader_from_object;
    let (n, w, h) = (16u32, w as f32, h as f32);
    (0..n * n)
        .map(|k| {
            let (i, j) = ((k % n) as f32, (k / n) as f32);
            let (u, v) = ((0.5 * w + i + 0.5) / w, (0.5 * h + j + 0.5) / h);
            let sp = object.surface.eval(u, v);
            StaticInputs {
                u,
                v,
                p: t.transform_point(sp.p),
                n: t.transform_normal(sp.n).normalize_or_zero(),
                dpdu: t.transform_vector(sp.dpdu),
                dpdv: t.transform_vector(sp.dpdv),
                du: 1.0 / w,
                dv: 1.0 / h,
            }
        })
        .collect()
}

fn ns_per_eval(iterations: u32, texels: usize, mut f: impl FnMut()) -> f64 {
    f();
    let t = Instant::now();
    for _ in 0..iterations {
        f();
    }
    t.elapsed().as_nanos() as f64 / (iterations as f64 * texels as f64)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let which = args.next().unwrap_or_else(|| "all".into());
    let iterations: u32 = args.next().map_or(Ok(200), |a| a.parse())?;
    let path = ShaderPath::default();
    for (shader, scene, object, size) in CASES {
        if which != "all" && which != shader {
            continue;
        }
        let scene = (scenes::find(scene).ok_or("unknown scene")?.build)();
        let obj = scene
            .objects
            .iter()
            .find(|o| o.name == object)
            .ok_or("no such object")?;
        let native = &obj.binding.shader.static_phase;
        let sl = SlStaticPhase::new(path.compile(shader)?, &native.sl_parameters())?;
        let xs = tile(obj, size);
        let mut out = vec![0.0f32; xs.len() * native.channels().len()];
        let flops = sl.run(&xs, &mut out)?.flops_per_evaluation();
        let n = ns_per_eval(iterations, xs.len(), || {
            native.eval_batch(black_box(&xs), black_box(&mut out))
        });
        let s = ns_per_eval(iterations, xs.len(), || {
            sl.try_eval_batch(black_box(&xs), black_box(&mut out))
                .expect("runs")
        });
        println!(
            "{shader:<22} native {n:8.1} ns/eval   sl {s:8.1} ns/eval   ratio {:6.2}   {flops:.0} FLOPs/eval",
            s / n
        );
    }
    Ok(())
}
