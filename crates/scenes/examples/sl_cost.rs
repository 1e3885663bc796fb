//! Cost of a static phase through the SL interpreter against its native twin on the 16×16 tile
//! at the middle of level 0 of the object's shadermap, single thread, without criterion: run it
//! as is for nanoseconds per evaluation, or under `valgrind --tool=callgrind` for instruction
//! counts that do not depend on machine load.
//! `cargo run --release -p render --example sl_cost [SHADER [ITERATIONS]]`, SHADER one of
//! `rings_static` (the rings floor), `bowling_ball_static` (the ball), `oakplank_static` (the
//! bowling lane); `all` (default) runs each.

use render::shading::StaticPhase;
use scenes::sl_adapter::library::static_twin;
use scenes::sl_adapter::{static_phase_flops, ShaderPath};
use std::hint::black_box;
use std::time::Instant;

/// (scene, object) whose static phase is measured.
const CASES: [(&str, &str); 3] = [("rings", "floor"), ("bowling", "ball"), ("bowling", "lane")];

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
    for (scene, object) in CASES {
        let scene = (scenes::find(scene).ok_or("unknown scene")?.build)();
        let obj = scene
            .objects
            .iter()
            .find(|o| o.name == object)
            .ok_or("no such object")?;
        let native = &obj.binding.shader.static_phase;
        let shader = native.name();
        if which != "all" && which != shader {
            continue;
        }
        let sl = static_twin(&**native, &scene.texture_path, &path)?.ok_or("no SL twin")?;
        let flops = static_phase_flops(obj, &scene.texture_path, &path)?.ok_or("no SL twin")?;
        let xs = obj.level0_tile(16);
        let mut out = vec![0.0f32; xs.len() * native.channels().len()];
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
