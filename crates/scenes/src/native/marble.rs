//! `marble`: veined stone (or, with soft knots, plaster) from turbulence — a solid texture on
//! shader-space P, for the hallway's walls and ceiling and the spinning teapot (DESIGN.md §8).
//!
//! With `fw = filterwidthp(P)` and `q = freq·P`:
//! `t = turbulence(q, freq·fw, octaves, 2, ½)` (frequency-clamped; `octaves` is the complexity
//! knob), the vein phase `x = vein_dir·q·vein_scale + distortion·t`, and the vein index
//! `index = ½ − ½·cos(2π·x)·sinc(wx)` with `wx = freq·fw·(vein_scale + distortion)` (the box
//! filter of the cosine, the stdlib's `sincbox`); `Cs = spline(index; knots…)` (Catmull-Rom).
//!
//! Channels `Cs.r, Cs.g, Cs.b, spec` with `spec = polish` (uniform); the dynamic phase is
//! [`GlossyDynamic`](super::GlossyDynamic). Without a polish (`polish: None`, the plaster) the
//! phase is `marble_colour_static`, channels `Cs.r, Cs.g, Cs.b` only, for a dynamic phase that
//! reads just a colour ([`MatteDynamic`](super::MatteDynamic)). The colour spline is static here
//! (the whole colour is intrinsic), unlike the bowling ball, which filters its spline index
//! instead.

use super::domain::clamp_domain;
use glam::Vec3;
use render::shading::{StaticInputs, StaticPhase};
use shadermap::TexelPrecision;
use sl::interp::Value;
use sl::stdlib::{sincbox, spline_vec3, turbulence, OctaveSchedule};
use std::f32::consts::TAU;

/// The knot parameters of `marble_static.sl` (SL has no array parameters).
const SL_KNOTS: [&str; 8] = [
    "knot0", "knot1", "knot2", "knot3", "knot4", "knot5", "knot6", "knot7",
];

/// The marble static phase.
#[derive(Debug, Clone, PartialEq)]
pub struct MarbleStatic {
    /// Base frequency (per shader unit).
    pub freq: f32,
    /// Direction the veins run across (unnormalized is fine).
    pub vein_dir: Vec3,
    /// Veins per base period along `vein_dir`.
    pub vein_scale: f32,
    /// How much turbulence bends the veins (in vein periods).
    pub distortion: f32,
    /// Colour knots, index 0 (stone) … 1 (vein); at least 4.
    pub knots: Vec<Vec3>,
    /// Specular weight, stored as channel 3 (`spec`); `None` stores the colour alone.
    pub polish: Option<f32>,
    /// Turbulence octaves (frequency-clamped).
    pub octaves: f32,
}

impl Default for MarbleStatic {
    /// White marble with thin grey-green veins (the vein colours sit at the top of the spline,
    /// where the cosine lingers least, so veins are narrow).
    fn default() -> Self {
        MarbleStatic {
            freq: 0.9,
            vein_dir: Vec3::new(1.0, 0.3, 0.6),
            vein_scale: 0.5,
            distortion: 3.0,
            knots: vec![
                Vec3::new(0.82, 0.81, 0.78),
                Vec3::new(0.82, 0.81, 0.78),
                Vec3::new(0.80, 0.80, 0.77),
                Vec3::new(0.78, 0.78, 0.75),
                Vec3::new(0.74, 0.75, 0.72),
                Vec3::new(0.62, 0.65, 0.62),
                Vec3::new(0.30, 0.34, 0.32),
                Vec3::new(0.30, 0.34, 0.32),
            ],
            polish: Some(0.6),
            octaves: 6.0,
        }
    }
}

impl MarbleStatic {
    /// Warm, low-contrast, matte plaster: no polish, so the colour alone (for `matte`).
    pub fn plaster() -> Self {
        MarbleStatic {
            freq: 3.0,
            vein_scale: 0.3,
            distortion: 1.2,
            knots: vec![
                Vec3::new(0.78, 0.74, 0.66),
                Vec3::new(0.78, 0.74, 0.66),
                Vec3::new(0.74, 0.70, 0.62),
                Vec3::new(0.70, 0.66, 0.58),
                Vec3::new(0.66, 0.62, 0.55),
                Vec3::new(0.66, 0.62, 0.55),
            ],
            polish: None,
            octaves: 5.0,
            ..MarbleStatic::default()
        }
    }

    /// Blue-and-white "china" for the teapot.
    pub fn china() -> Self {
        MarbleStatic {
            freq: 1.5,
            vein_scale: 1.0,
            distortion: 2.0,
            knots: vec![
                Vec3::new(0.85, 0.86, 0.90),
                Vec3::new(0.85, 0.86, 0.90),
                Vec3::new(0.70, 0.75, 0.88),
                Vec3::new(0.25, 0.35, 0.75),
                Vec3::new(0.08, 0.12, 0.45),
                Vec3::new(0.08, 0.12, 0.45),
            ],
            polish: Some(1.0),
            octaves: 6.0,
            ..MarbleStatic::default()
        }
    }

    /// Noise evaluations one [`StaticPhase::eval`] at `x` makes.
    pub fn noise_evals(&self, x: &StaticInputs) -> u32 {
        OctaveSchedule::new(x.filterwidth_p() * self.freq, self.octaves, 2.0, 0.5).count() as u32
    }
}

impl StaticPhase for MarbleStatic {
    /// Each point shaded from its own inputs alone.
    fn pointwise(&self) -> bool {
        true
    }

    /// Colours and a specular weight in [0, 1]: half keeps them finer than 8-bit output.
    fn texel_precision(&self) -> TexelPrecision {
        TexelPrecision::Half
    }

    fn name(&self) -> &str {
        match self.polish {
            Some(_) => "marble_static",
            None => "marble_colour_static",
        }
    }

    fn channels(&self) -> &[&'static str] {
        match self.polish {
            Some(_) => &["Cs.r", "Cs.g", "Cs.b", "spec"],
            None => &["Cs.r", "Cs.g", "Cs.b"],
        }
    }

    #[inline]
    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        let fw = x.filterwidth_p() * self.freq;
        let q = clamp_domain(x.p) * self.freq;
        let t = turbulence(q, fw, self.octaves, 2.0, 0.5);
        let phase =
            self.vein_dir.normalize_or_zero().dot(q) * self.vein_scale + self.distortion * t;
        let wx = fw * (self.vein_scale + self.distortion);
        let index = (0.5 - 0.5 * (TAU * phase).cos() * sincbox(wx)).clamp(0.0, 1.0);
        let cs = spline_vec3(index, &self.knots).unwrap_or(Vec3::splat(0.5));
        if let Some(o) = out.get_mut(..3) {
            o.copy_from_slice(&cs.to_array());
        }
        if let (Some(polish), Some(o)) = (self.polish, out.get_mut(3)) {
            *o = polish;
        }
    }

    /// Every field, by its name in `marble_static.sl` / `marble_colour_static.sl`
    /// (`crates/sl/shaders/marble.h`; `polish` only when there is one): the knots as `knot0`…
    /// with their count `nknots`. The SL shader takes 4 to 8 knots; with any other
    /// count the list also names `knots`, which the SL shader lacks, so swapping it in fails
    /// with an unknown-parameter error rather than rendering other colours.
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        let f = Value::Float;
        let mut params = vec![
            ("freq", f(self.freq)),
            ("vein_dir", Value::Triple(self.vein_dir)),
            ("vein_scale", f(self.vein_scale)),
            ("distortion", f(self.distortion)),
            ("nknots", f(self.knots.len() as f32)),
            ("octaves", f(self.octaves)),
        ];
        params.extend(self.polish.map(|p| ("polish", f(p))));
        params.extend(
            SL_KNOTS
                .iter()
                .zip(&self.knots)
                .map(|(&name, &k)| (name, Value::Triple(k))),
        );
        if !(4..=SL_KNOTS.len()).contains(&self.knots.len()) {
            params.push(("knots", f(self.knots.len() as f32)));
        }
        params
    }
}
