//! [`SlLight`]: a compiled `light` shader as a scene light, and [`use_sl_lights`], which swaps a
//! scene's native standard lights for the RISpec standard light shaders of the same kind
//! (`ambientlight.sl`, `distantlight.sl`, `pointlight.sl`, `spotlight.sl`).
//!
//! One [`SlLight::samples`] call is one batched-interpreter run over all the points
//! (`sl::interp::light::light_samples`: `Ps` = the points, the sample's `l` = −`L`).
//!
//! Parameters: [`standard_light_shader`] gives a native light's shader name and its fields as
//! parameter values of the same RISpec names (`intensity`, `lightcolor`, `from`, `to`,
//! `coneangle`, `conedeltaangle`, `beamdistribution`), all in world space. So a light shader's
//! "shader" space is world space here: "shader", "world" and "current" are the identity for it,
//! and any other space is a runtime error naming the space.
//!
//! Conventions that differ from the native lights (see the tests in `tests/sl_lights.rs`):
//! `distantlight.sl`'s `solar(to − from, 0)` leaves `l = from − to` unnormalized where the
//! native light normalizes it (every lighting built-in normalizes `L`); `pointlight.sl` and
//! `spotlight.sl` divide by `L·L`, so a point exactly at the light's position gets a non-finite
//! colour where the native lights give none.

use super::program::SlProgram;
use super::{identity_space, ShaderPath, SlError};
use glam::{Mat4, Vec3};
use render::light::{Light, LightShader};
use render::scene::Scene;
use render::shading::ShadingError;
use sl::interp::light::light_samples;
use sl::interp::{HostError, RuntimeError, ShadingHost, Value};
use sl::ir::ShaderKind;
use sl::stdlib::{LightSample, StandardLight};
use sl::CompiledShader;
use std::sync::Arc;

/// A `light` shader with its parameter values.
pub struct SlLight {
    program: SlProgram,
}

impl std::fmt::Debug for SlLight {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SlLight({})", self.program.shader.ir.name)
    }
}

impl SlLight {
    /// Wrap `shader` (a `light` shader) with parameter overrides by name; unknown names and
    /// wrong types are errors now.
    pub fn new(shader: Arc<CompiledShader>, params: &[(&str, Value)]) -> Result<Self, SlError> {
        Ok(SlLight {
            program: SlProgram::new(shader, params, ShaderKind::Light, "light shader")?,
        })
    }

    /// The standard light shader of `light`'s kind from `path`, with `light`'s parameters.
    pub fn standard(light: &StandardLight, path: &ShaderPath) -> Result<Self, SlError> {
        let (name, params) = standard_light_shader(light);
        SlLight::new(path.compile(name)?, &params)
    }

    /// The same light with `fuel` statements per run.
    pub fn with_fuel(mut self, fuel: u64) -> Self {
        self.program.fuel = fuel;
        self
    }

    /// The light's sample at each of `points` (world space), in order.
    pub fn run(&self, points: &[Vec3]) -> Result<Vec<LightSample>, RuntimeError> {
        light_samples(&self.program.interpreter()?, points, &mut LightHost)
    }
}

impl LightShader for SlLight {
    fn name(&self) -> &str {
        &self.program.shader.ir.name
    }

    fn samples(&self, points: &[Vec3]) -> Result<Vec<LightSample>, ShadingError> {
        Ok(self.run(points)?)
    }
}

/// The standard light shader of `light`'s kind and `light`'s fields as its parameter values.
pub fn standard_light_shader(light: &StandardLight) -> (&'static str, Vec<(&'static str, Value)>) {
    let base = |intensity: f32, lightcolor: Vec3| {
        vec![
            ("intensity", Value::Float(intensity)),
            ("lightcolor", Value::Triple(lightcolor)),
        ]
    };
    match light {
        StandardLight::Ambient(l) => ("ambientlight", base(l.intensity, l.lightcolor)),
        StandardLight::Distant(l) => {
            let mut p = base(l.intensity, l.lightcolor);
            p.push(("from", Value::Triple(l.from)));
            p.push(("to", Value::Triple(l.to)));
            ("distantlight", p)
        }
        StandardLight::Point(l) => {
            let mut p = base(l.intensity, l.lightcolor);
            p.push(("from", Value::Triple(l.from)));
            ("pointlight", p)
        }
        StandardLight::Spot(l) => {
            let mut p = base(l.intensity, l.lightcolor);
            p.push(("from", Value::Triple(l.from)));
            p.push(("to", Value::Triple(l.to)));
            p.push(("coneangle", Value::Float(l.coneangle)));
            p.push(("conedeltaangle", Value::Float(l.conedeltaangle)));
            p.push(("beamdistribution", Value::Float(l.beamdistribution)));
            ("spotlight", p)
        }
    }
}

/// Replace every native standard light of `scene` by the standard light shader of its kind with
/// the same parameters (each shader compiled once); returns how many were replaced.
pub fn use_sl_lights(scene: &mut Scene, path: &ShaderPath) -> Result<usize, SlError> {
    let mut compiled: Vec<(&'static str, Arc<CompiledShader>)> = Vec::new();
    let mut replaced = 0;
    for light in &mut scene.lights {
        let Light::Standard(native) = light else {
            continue;
        };
        let (name, params) = standard_light_shader(native);
        let shader = match compiled.iter().find(|(n, _)| *n == name) {
            Some((_, s)) => s.clone(),
            None => {
                let s = path.compile(name)?;
                compiled.push((name, s.clone()));
                s
            }
        };
        *light = Light::Shader(Arc::new(SlLight::new(shader, &params)?));
        replaced += 1;
    }
    Ok(replaced)
}

/// The host of a light shader: no lights, maps or textures; world-space parameters.
struct LightHost;

impl ShadingHost for LightHost {
    fn role(&self) -> &'static str {
        "light shader"
    }

    /// The light's parameters are in world space, so its "shader" space is world space.
    fn space_transform(&mut self, from: &str, to: &str) -> Result<Mat4, HostError> {
        identity_space(shader_is_world(from), shader_is_world(to), "world", "light")
    }
}

/// A light's "shader" space is world space.
fn shader_is_world(space: &str) -> &str {
    if space == "shader" {
        "world"
    } else {
        space
    }
}
