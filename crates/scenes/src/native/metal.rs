//! RISpec `metal` as a dynamic phase: the surface colour `Cs` comes from the static channels
//! (three: `Cs.r, Cs.g, Cs.b`); with `Nf = faceforward(normalize(N), I)` and `V = −normalize(I)`,
//! `Ci = Cs·(Ka·ambient() + Ks·specular(Nf, V, roughness))` — no diffuse term, and a highlight
//! tinted by the surface — opacity 1. Its SL twin is `crates/sl/shaders/metal_dynamic.sl`, which
//! shares its illumination with the standard `metal.sl` (`metal.h`).

use glam::Vec3;
use render::shading::{DynamicInputs, DynamicPhase};
use sl::interp::Value;
use sl::stdlib::{ambient, faceforward, specular};

/// `metal` reading `Cs` from a shadermap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MetalDynamic {
    /// `float Ka = 1`.
    pub ka: f32,
    /// `float Ks = 1`.
    pub ks: f32,
    /// `float roughness = .1`.
    pub roughness: f32,
}

impl Default for MetalDynamic {
    fn default() -> Self {
        MetalDynamic {
            ka: 1.0,
            ks: 1.0,
            roughness: 0.1,
        }
    }
}

impl DynamicPhase for MetalDynamic {
    fn name(&self) -> &str {
        "metal"
    }

    fn expected_channels(&self) -> Option<&[&'static str]> {
        Some(super::CS)
    }

    #[inline]
    fn shade(&self, x: &DynamicInputs, s: &[f32]) -> Vec3 {
        let cs = Vec3::new(s[0], s[1], s[2]);
        let nf = faceforward(x.n.normalize_or_zero(), x.i, x.ng);
        let v = -x.i.normalize_or_zero();
        cs * (self.ka * ambient(x.lights) + self.ks * specular(x.lights, nf, v, self.roughness))
    }

    /// `Ka`, `Ks`, `roughness` of `metal_dynamic.sl`.
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("Ka", Value::Float(self.ka)),
            ("Ks", Value::Float(self.ks)),
            ("roughness", Value::Float(self.roughness)),
        ]
    }
}
