//! A scene's light: a native RISpec standard light (`sl::stdlib::StandardLight`) or a light
//! shader behind the [`LightShader`] trait (the content layer's SL light shaders), and
//! [`sample_lights`], which samples all of a scene's lights at a batch
//! of surface points into one flat buffer (point-major: the samples of point k are
//! `out[k·n .. (k+1)·n]` for `n` lights, in light order) — what the renderer hands the dynamic
//! phase of a batch.
//!
//! A native light is sampled point by point (its kind's `sample`), except that an ambient or
//! distant light, whose sample is the same at every point, is sampled once per batch; a light
//! shader is called once with all the points (an SL light: one batched-interpreter run, lanes =
//! points).

use crate::error::LightError;
use crate::shading::ShadingError;
use glam::Vec3;
use sl::stdlib::{LightSample, StandardLight};
use std::sync::Arc;

/// A light shader: samples its light at a batch of world-space points at once.
pub trait LightShader: Send + Sync + std::fmt::Debug {
    /// Name for reports and errors (the shader's name).
    fn name(&self) -> &str;

    /// The light's sample at each of `points` (world space), in order.
    fn samples(&self, points: &[Vec3]) -> Result<Vec<LightSample>, ShadingError>;
}

/// One light of a scene, in world space.
#[derive(Debug, Clone)]
pub enum Light {
    /// A native standard light.
    Standard(StandardLight),
    /// A light shader (e.g. a compiled SL `light` shader with its parameter values).
    Shader(Arc<dyn LightShader>),
}

impl From<StandardLight> for Light {
    fn from(l: StandardLight) -> Self {
        Light::Standard(l)
    }
}

impl Light {
    /// Name for reports and errors (`pointlight`, or the SL shader's name).
    pub fn name(&self) -> &str {
        match self {
            Light::Standard(StandardLight::Ambient(_)) => "ambientlight",
            Light::Standard(StandardLight::Distant(_)) => "distantlight",
            Light::Standard(StandardLight::Point(_)) => "pointlight",
            Light::Standard(StandardLight::Spot(_)) => "spotlight",
            Light::Shader(l) => l.name(),
        }
    }
}

/// The samples of every light in `lights` at every point of `points` into `out` (resized to
/// `points.len() · lights.len()`, point-major, lights in order).
pub fn sample_lights(
    lights: &[Light],
    points: &[Vec3],
    out: &mut Vec<LightSample>,
) -> Result<(), LightError> {
    let n = lights.len();
    out.clear();
    out.resize(
        points.len() * n,
        LightSample {
            cl: Vec3::ZERO,
            l: Vec3::ZERO,
            ambient: false,
        },
    );
    for (j, light) in lights.iter().enumerate() {
        let slots = out.iter_mut().skip(j).step_by(n);
        match light {
            Light::Standard(l) => sample_native(l, points, slots),
            Light::Shader(l) => {
                let samples = l.samples(points).map_err(|source| LightError {
                    light: l.name().into(),
                    source,
                })?;
                for (slot, s) in slots.zip(samples) {
                    *slot = s;
                }
            }
        }
    }
    Ok(())
}

/// The samples of native light `light` at `points` into `slots`, in order. The kind is told
/// once, not per point, so that each kind's own `sample` is inlined into its loop. An ambient
/// light has no position and a distant light only a direction: their sample, the same at every
/// point, is taken once.
fn sample_native<'a>(
    light: &StandardLight,
    points: &[Vec3],
    slots: impl Iterator<Item = &'a mut LightSample>,
) {
    fn each<'a>(
        points: &[Vec3],
        slots: impl Iterator<Item = &'a mut LightSample>,
        sample: impl Fn(Vec3) -> LightSample,
    ) {
        for (slot, &p) in slots.zip(points) {
            *slot = sample(p);
        }
    }
    match light {
        StandardLight::Ambient(_) | StandardLight::Distant(_) => {
            if let Some(&p) = points.first() {
                let sample = light.sample(p);
                slots.for_each(|slot| *slot = sample);
            }
        }
        StandardLight::Point(l) => each(points, slots, |p| l.sample(p)),
        StandardLight::Spot(l) => each(points, slots, |p| l.sample(p)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sl::stdlib::{AmbientLight, DistantLight, PointLight, SpotLight};

    #[test]
    fn samples_are_point_major_in_light_order() {
        let lights: Vec<Light> = vec![
            StandardLight::Ambient(AmbientLight::default()).into(),
            StandardLight::Point(PointLight {
                from: Vec3::new(0.0, 0.0, 2.0),
                ..Default::default()
            })
            .into(),
        ];
        let points = [Vec3::ZERO, Vec3::X, Vec3::Y];
        let mut out = Vec::new();
        sample_lights(&lights, &points, &mut out).unwrap();
        assert_eq!(out.len(), 6);
        for (k, p) in points.iter().enumerate() {
            assert!(out[2 * k].ambient);
            assert_eq!(out[2 * k + 1].l, Vec3::new(0.0, 0.0, 2.0) - *p);
        }
        sample_lights(&[], &points, &mut out).unwrap();
        assert!(out.is_empty());
    }

    #[test]
    fn batch_samples_are_each_points_own_sample() {
        let lights = [
            StandardLight::Ambient(AmbientLight::default()),
            StandardLight::Distant(DistantLight {
                from: Vec3::new(1.0, 2.0, 3.0),
                to: Vec3::new(-0.5, 0.25, 0.0),
                ..Default::default()
            }),
            StandardLight::Point(PointLight {
                from: Vec3::new(0.0, 0.0, 2.0),
                ..Default::default()
            }),
            StandardLight::Spot(SpotLight {
                from: Vec3::new(0.0, 3.0, 1.0),
                ..Default::default()
            }),
        ];
        let points: Vec<Vec3> = (0..50)
            .map(|k| Vec3::new((k % 7) as f32 - 3.0, (k / 7) as f32 * 0.3, k as f32 * -0.1))
            .collect();
        let mut out = Vec::new();
        let as_lights: Vec<Light> = lights.iter().map(|&l| l.into()).collect();
        sample_lights(&as_lights, &points, &mut out).unwrap();
        for (k, p) in points.iter().enumerate() {
            for (j, l) in lights.iter().enumerate() {
                let (got, want) = (out[k * lights.len() + j], l.sample(*p));
                let bits = |s: LightSample| [s.cl, s.l].map(|v| v.to_array().map(f32::to_bits));
                assert_eq!(got.ambient, want.ambient);
                assert_eq!(bits(got), bits(want), "point {k}, light {j}");
            }
        }
    }
}
