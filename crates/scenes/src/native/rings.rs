//! The paper's `rings` shader (Appendix A), factored exactly as printed: the static phase computes
//! `dist` (the fractional distance from the shader-space z axis) and `Ci = mix(lightwood,
//! darkwood, dist)`; the dynamic phase does `Nf = faceforward(normalize(N), I)`,
//! `Ci *= Kd·diffuse(Nf)`, `Ci += dist·specularcolor·Ks·specular(Nf, −normalize(I), roughness)`.
//! Like the paper's listing it does no antialiasing.

use super::highlights;
use glam::Vec3;
use render::shading::{DynamicInputs, DynamicPhase, StaticInputs, StaticPhase};
use sl::interp::Value;
use sl::stdlib::mix_vec3;

/// `rings_static`: channels `dist, Ci.r, Ci.g, Ci.b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingsStatic {
    /// `color lightwood = color (.69, .44, .25)`.
    pub lightwood: Vec3,
    /// `color darkwood = color (.35, .22, .08)`.
    pub darkwood: Vec3,
}

impl Default for RingsStatic {
    fn default() -> Self {
        RingsStatic {
            lightwood: Vec3::new(0.69, 0.44, 0.25),
            darkwood: Vec3::new(0.35, 0.22, 0.08),
        }
    }
}

/// What the rings' static phase stores and its dynamic phase reads: `dist`, then the colour `Ci`.
pub const RINGS_CHANNELS: &[&str] = &["dist", "Ci.r", "Ci.g", "Ci.b"];

impl StaticPhase for RingsStatic {
    /// Each point shaded from its own inputs alone.
    fn pointwise(&self) -> bool {
        true
    }

    fn name(&self) -> &str {
        "rings_static"
    }

    fn channels(&self) -> &[&'static str] {
        RINGS_CHANNELS
    }

    #[inline]
    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        let pp = x.p;
        let mut dist = (pp.x * pp.x + pp.y * pp.y).sqrt();
        dist -= dist.floor();
        let ci = mix_vec3(self.lightwood, self.darkwood, dist);
        out[..4].copy_from_slice(&[dist, ci.x, ci.y, ci.z]);
    }

    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("lightwood", Value::Triple(self.lightwood)),
            ("darkwood", Value::Triple(self.darkwood)),
        ]
    }
}

/// `rings_dynamic`: reads `dist, Ci` and lights them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RingsDynamic {
    /// `float Ks = .6`.
    pub ks: f32,
    /// `float Kd = .6`.
    pub kd: f32,
    /// `float roughness = .1`.
    pub roughness: f32,
    /// `color specularcolor = 1`.
    pub specularcolor: Vec3,
}

impl Default for RingsDynamic {
    fn default() -> Self {
        RingsDynamic {
            ks: 0.6,
            kd: 0.6,
            roughness: 0.1,
            specularcolor: Vec3::ONE,
        }
    }
}

impl highlights::Lit for RingsDynamic {
    fn roughness(&self) -> f32 {
        self.roughness
    }

    #[inline]
    fn lit(&self, _: &DynamicInputs, s: &[f32], diffuse: Vec3, specular: Vec3) -> Vec3 {
        let dist = s[0];
        let ci = Vec3::new(s[1], s[2], s[3]);
        ci * self.kd * diffuse + dist * self.specularcolor * self.ks * specular
    }
}

impl DynamicPhase for RingsDynamic {
    fn name(&self) -> &str {
        "rings_dynamic"
    }

    fn expected_channels(&self) -> Option<&[&'static str]> {
        Some(RINGS_CHANNELS)
    }

    highlights::lit_shading!();

    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("Ks", Value::Float(self.ks)),
            ("Kd", Value::Float(self.kd)),
            ("roughness", Value::Float(self.roughness)),
            ("specularcolor", Value::Triple(self.specularcolor)),
        ]
    }
}
