//! The shading contract's default batch entry point (`DynamicPhase::try_shade_batch`) equals
//! the per-sample `shade`, bit for bit, on native dynamic phases.

use glam::{Vec2, Vec3};
use render::shading::{DynamicInputs, DynamicPhase};
use scenes::native::{ConstantDynamic, RingsDynamic};
use sl::stdlib::{AmbientLight, LightSample, PointLight, StandardLight};

/// The default batch entry point shades each sample as `shade` does, bit for bit, reading
/// each sample's row of statics.
#[test]
fn the_default_batch_is_the_per_sample_shade() {
    let light = StandardLight::Point(PointLight {
        intensity: 5.0,
        from: Vec3::new(1.0, -1.0, 3.0),
        ..Default::default()
    });
    let ambient = StandardLight::Ambient(AmbientLight::default());
    let points: Vec<Vec3> = (0..9)
        .map(|k| Vec3::new(k as f32 * 0.3, 0.1, 0.0))
        .collect();
    let lights: Vec<[LightSample; 2]> = points
        .iter()
        .map(|&p| [ambient.sample(p), light.sample(p)])
        .collect();
    let xs: Vec<DynamicInputs> = points
        .iter()
        .zip(&lights)
        .map(|(&p, l)| DynamicInputs {
            p,
            n: Vec3::Z,
            ng: Vec3::Z,
            i: p - Vec3::new(0.0, -5.0, 2.0),
            uv: Vec2::new(p.x, 0.5),
            lights: l,
            seed: 0,
        })
        .collect();
    let row = 6;
    let statics: Vec<f32> = (0..xs.len() * row).map(|i| (i % 7) as f32 / 7.0).collect();
    let phases: [&dyn DynamicPhase; 2] = [&RingsDynamic::default(), &ConstantDynamic];
    for phase in phases {
        let mut out = vec![Vec3::NAN; xs.len()];
        phase.try_shade_batch(&xs, &statics, &mut out).unwrap();
        for (k, x) in xs.iter().enumerate() {
            let one = phase.shade(x, &statics[k * row..(k + 1) * row]);
            assert_eq!(
                one.to_array().map(f32::to_bits),
                out[k].to_array().map(f32::to_bits)
            );
        }
    }
}
