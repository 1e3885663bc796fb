//! A test static phase with three colour channels: a checkerboard in (u, v) box-filtered over
//! the band-limiting width (exact for a rectangular box: the checker is the exclusive or
//! `a + b − 2ab` of two square waves, and the box filter of a separable product is the product
//! of the filtered factors). Its SL twin is `checker_static.sl` (`crates/sl/shaders`).

use glam::Vec3;
use render::shading::{StaticInputs, StaticPhase};
use shadermap::TexelPrecision;
use sl::interp::Value;
use sl::stdlib::{filteredpulsetrain, mix_vec3};

/// A band-limited checkerboard of `checks_u × checks_v` squares over [0, 1]².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckerStatic {
    /// Squares across u.
    pub checks_u: f32,
    /// Squares across v.
    pub checks_v: f32,
    /// Colour of the (0, 0) square.
    pub a: Vec3,
    /// The other colour.
    pub b: Vec3,
    /// Box-filter over (du, dv); `false` point-samples the exact pattern (for ground truth).
    pub filtered: bool,
}

impl CheckerStatic {
    /// The unfiltered checker value at (u, v): 0 on `a` squares, 1 on `b` squares.
    pub fn exact(&self, u: f32, v: f32) -> f32 {
        let i = (u * self.checks_u).floor() as i64 + (v * self.checks_v).floor() as i64;
        (i & 1) as f32
    }
}

impl StaticPhase for CheckerStatic {
    /// Each point shaded from its own inputs alone.
    fn pointwise(&self) -> bool {
        true
    }

    /// Colours in [0, 1]: half keeps them finer than 8-bit output.
    fn texel_precision(&self) -> TexelPrecision {
        TexelPrecision::Half
    }

    fn name(&self) -> &str {
        "checker"
    }

    fn channels(&self) -> &[&'static str] {
        &["Cs.r", "Cs.g", "Cs.b"]
    }

    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        let t = if self.filtered {
            // Square waves with period two squares: 0 on even squares, 1 on odd ones.
            let wave = |t: f32, dt: f32| filteredpulsetrain(1.0, 2.0, t, dt);
            let a = wave(x.u * self.checks_u, x.du * self.checks_u);
            let b = wave(x.v * self.checks_v, x.dv * self.checks_v);
            a + b - 2.0 * a * b
        } else {
            self.exact(x.u, x.v)
        };
        out[..3].copy_from_slice(&mix_vec3(self.a, self.b, t).to_array());
    }

    /// Every field, by its name in `checker_static.sl` (`filtered` as 1 or 0).
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("checks_u", Value::Float(self.checks_u)),
            ("checks_v", Value::Float(self.checks_v)),
            ("a", Value::Triple(self.a)),
            ("b", Value::Triple(self.b)),
            ("filtered", Value::Float(f32::from(u8::from(self.filtered)))),
        ]
    }
}
