//! An SL dynamic phase's `random()` follows the frame: the renderer's frame seed
//! (`DynamicInputs::seed`) changes every value between frames, and the same frame gives the
//! same values again.

use glam::{Vec2, Vec3};
use render::shading::DynamicInputs;
use scenes::sl_adapter::SlDynamicPhase;
use std::sync::Arc;

fn shade(dy: &SlDynamicPhase, seed: u64) -> Vec<Vec3> {
    let xs: Vec<DynamicInputs> = (0..8)
        .map(|k| DynamicInputs {
            p: Vec3::new(k as f32, 0.0, 0.0),
            n: Vec3::Z,
            ng: Vec3::Z,
            i: Vec3::NEG_Z,
            uv: Vec2::new(k as f32 / 8.0, 0.5),
            lights: &[],
            seed,
        })
        .collect();
    let statics = vec![1.0; 3 * xs.len()];
    let mut out = vec![Vec3::ZERO; xs.len()];
    dy.run_batch(&xs, &statics, &mut out).unwrap();
    out
}

#[test]
fn random_varies_with_the_frame_seed_only() {
    let text = "surface grain() { Ci = shadermap(\"m\", 0) * color random(); }";
    let shader = sl::compile(
        sl::Input::Source {
            name: "grain.sl",
            text,
        },
        &[],
    )
    .unwrap();
    let dy = SlDynamicPhase::new(Arc::new(shader), &[]).unwrap();
    let frame3 = shade(&dy, 3);
    assert_eq!(frame3, shade(&dy, 3));
    let frame4 = shade(&dy, 4);
    assert!(
        frame3.iter().zip(&frame4).all(|(a, b)| a != b),
        "{frame3:?} {frame4:?}"
    );
}
