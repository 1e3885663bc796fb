//! RISpec `matte` as a dynamic phase: the surface colour `Cs` comes from the static channels
//! (three: `Cs.r, Cs.g, Cs.b`); `Ci = Cs·(Ka·ambient() + Kd·diffuse(Nf))`, opacity 1. Its SL twin
//! is `crates/sl/shaders/matte_dynamic.sl`, which shares its illumination with the standard
//! `matte.sl` (`matte.h`).

use glam::Vec3;
use render::shading::{DynamicInputs, DynamicPhase};
use sl::interp::Value;
use sl::stdlib::{ambient, diffuse, faceforward};

/// `matte` reading `Cs` from a shadermap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatteDynamic {
    /// `float Ka = 1`.
    pub ka: f32,
    /// `float Kd = 1`.
    pub kd: f32,
}

impl Default for MatteDynamic {
    fn default() -> Self {
        MatteDynamic { ka: 1.0, kd: 1.0 }
    }
}

impl DynamicPhase for MatteDynamic {
    fn name(&self) -> &str {
        "matte"
    }

    fn expected_channels(&self) -> Option<&[&'static str]> {
        Some(super::CS)
    }

    #[inline]
    fn shade(&self, x: &DynamicInputs, s: &[f32]) -> Vec3 {
        let cs = Vec3::new(s[0], s[1], s[2]);
        let nf = faceforward(x.n.normalize_or_zero(), x.i, x.ng);
        cs * (self.ka * ambient(x.lights) + self.kd * diffuse(x.lights, nf))
    }

    /// `Ka`, `Kd` of `matte_dynamic.sl`.
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        vec![("Ka", Value::Float(self.ka)), ("Kd", Value::Float(self.kd))]
    }
}
