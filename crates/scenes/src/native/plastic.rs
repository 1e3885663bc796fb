//! RISpec `plastic` as a dynamic phase: the surface colour `Cs` comes from the static channels
//! (three: `Cs.r, Cs.g, Cs.b`); `Ci = Cs·(Ka·ambient() + Kd·diffuse(Nf)) +
//! specularcolor·Ks·specular(Nf, V, roughness)`, opacity 1. Its SL twin is
//! `crates/sl/shaders/plastic_dynamic.sl`, which shares its illumination with the standard
//! `plastic.sl` (`plastic.h`).

use super::highlights;
use glam::Vec3;
use render::shading::{DynamicInputs, DynamicPhase};
use sl::interp::Value;
use sl::stdlib::ambient;

/// `plastic` reading `Cs` from a shadermap.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasticDynamic {
    /// `float Ka = 1`.
    pub ka: f32,
    /// `float Kd = .5`.
    pub kd: f32,
    /// `float Ks = .5`.
    pub ks: f32,
    /// `float roughness = .1`.
    pub roughness: f32,
    /// `color specularcolor = 1`.
    pub specularcolor: Vec3,
}

impl Default for PlasticDynamic {
    fn default() -> Self {
        PlasticDynamic {
            ka: 1.0,
            kd: 0.5,
            ks: 0.5,
            roughness: 0.1,
            specularcolor: Vec3::ONE,
        }
    }
}

impl highlights::Lit for PlasticDynamic {
    fn roughness(&self) -> f32 {
        self.roughness
    }

    #[inline]
    fn lit(&self, x: &DynamicInputs, s: &[f32], diffuse: Vec3, specular: Vec3) -> Vec3 {
        let cs = Vec3::new(s[0], s[1], s[2]);
        cs * (self.ka * ambient(x.lights) + self.kd * diffuse)
            + self.specularcolor * self.ks * specular
    }
}

impl DynamicPhase for PlasticDynamic {
    fn name(&self) -> &str {
        "plastic"
    }

    fn expected_channels(&self) -> Option<&[&'static str]> {
        Some(super::CS)
    }

    highlights::lit_shading!();

    /// `Ka`, `Kd`, `Ks`, `roughness`, `specularcolor` of `plastic_dynamic.sl`.
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("Ka", Value::Float(self.ka)),
            ("Kd", Value::Float(self.kd)),
            ("Ks", Value::Float(self.ks)),
            ("roughness", Value::Float(self.roughness)),
            ("specularcolor", Value::Triple(self.specularcolor)),
        ]
    }
}
