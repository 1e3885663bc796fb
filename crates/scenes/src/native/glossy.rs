//! `glossy`: RISpec `plastic` whose specular strength is modulated by a static channel — the
//! dynamic phase shared by the varnished-wood (`oakplank`), glazed-tile and polished-marble
//! shaders (paper §3.3: the static phase decides *where* a surface is shiny, the dynamic phase
//! lights it).
//!
//! Static channels (four): `Cs.r, Cs.g, Cs.b, spec`. With `Nf = faceforward(normalize(N), I)` and
//! `V = −normalize(I)`:
//! `Ci = Cs·(Ka·ambient() + Kd·diffuse(Nf)) + spec·Ks·specularcolor·specular(Nf, V, roughness)`.
//! `spec` is a weight in [0, 1] (e.g. 0 in the grooves between planks and in tile grout); it is
//! filtered linearly by the shadermap, which is exact because the expression is linear in it.

use super::highlights;
use glam::Vec3;
use render::shading::{DynamicInputs, DynamicPhase};
use sl::interp::Value;
use sl::stdlib::ambient;

/// Plastic with a per-point specular weight read from the static phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlossyDynamic {
    /// Ambient weight `Ka`.
    pub ka: f32,
    /// Diffuse weight `Kd`.
    pub kd: f32,
    /// Specular weight `Ks` (multiplied by the `spec` channel).
    pub ks: f32,
    /// Specular `roughness`.
    pub roughness: f32,
    /// `specularcolor`.
    pub specularcolor: Vec3,
}

impl Default for GlossyDynamic {
    fn default() -> Self {
        GlossyDynamic {
            ka: 1.0,
            kd: 0.7,
            ks: 0.4,
            roughness: 0.08,
            specularcolor: Vec3::ONE,
        }
    }
}

impl highlights::Lit for GlossyDynamic {
    fn roughness(&self) -> f32 {
        self.roughness
    }

    #[inline]
    fn lit(&self, x: &DynamicInputs, s: &[f32], diffuse: Vec3, specular: Vec3) -> Vec3 {
        let cs = Vec3::new(s[0], s[1], s[2]);
        let spec = s[3];
        cs * (self.ka * ambient(x.lights) + self.kd * diffuse)
            + spec * self.ks * self.specularcolor * specular
    }
}

impl DynamicPhase for GlossyDynamic {
    fn name(&self) -> &str {
        "glossy"
    }

    fn expected_channels(&self) -> Option<&[&'static str]> {
        Some(super::CS_SPEC)
    }

    highlights::lit_shading!();

    /// `Ka`, `Kd`, `Ks`, `roughness`, `specularcolor` of `glossy_dynamic.sl`.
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
