//! `oakplank`: a varnished wood plank floor (after the idea of Advanced RenderMan's `oakplank`,
//! written from scratch on our stdlib), factored for shadermaps (paper §3.3–3.4, DESIGN.md §8).
//! With other parameters ([`OakplankStatic::panelling`]) it is the hallway's wall panelling.
//!
//! Planks lie in the shader-space xy plane, their length along x, width along y, the surface
//! normal along z. The static phase, for shader-space P and filter width `fw = filterwidthp(P)`:
//!
//! 1. **Layout.** Column `c = ⌊y/W⌋`; each column is staggered by `L·cellnoise(c)`, so with
//!    `xs = x + L·cellnoise(c)` the plank is `(c, r = ⌊xs/L⌋)` and `(xx, yy)` its local position.
//! 2. **Grooves** (the lines between planks), box-filtered:
//!    `groove = filteredpulsetrain(g, W, y + g/2, fw) · filteredpulsetrain(g, L, xs + g/2, fw)`
//!    (0 in a groove, 1 on wood).
//! 3. **Rings** from the distance to the plank's own trunk axis, a line along x below the
//!    surface at `(y_c, z_c)` from `vcellnoise(c, r)`, tilted by `trunk_tilt` along the plank
//!    (the cathedral arches), wobbling with low-frequency noise (trunk wobble). The position is
//!    domain-warped by a vector fBm of `octaves` octaves: 3 fBm calls.
//!    The radius wobbles with the angle around the axis (angular wobble), `rr = ringfreq·r` is
//!    made uneven by noise along r, and the ring profile is
//!    `ring = ½·(1 − filteredpulsetrain(0.35, 1, rr, wr)) + ½·(½ − ½·cos(2π·rr)·sinc(wr))`
//!    with `wr = ringfreq·fw`; `sinc(w) = sin(πw)/(πw)` (0 once w ≥ 1, the stdlib's `sincbox`) is
//!    the exact box filter of the cosine, so both terms are antialiased.
//! 4. **Grain**: a two-octave fBm stretched along the plank, filtered at its own width.
//! 5. **Colour**: `Ct = mix(lightwood, darkwood, wood)` with
//!    `wood = clamp(0.15 + 0.7·ring + grain_amount·grain, 0, 1)`, then per-plank hue, saturation
//!    and lightness jitter in HSL from `vcellnoise(c, r, 1)`, faded out as `fw` approaches the
//!    plank size (so coarse levels hold the mean, not an aliased plank id), then darkened to the
//!    groove colour by `groove`.
//!
//! Every noise term goes through the stdlib's frequency-clamped `fbm` / `filteredsnoise` with
//! its own width, so each shadermap level (du = 1/W_L) is antialiased for its texel spacing.
//!
//! Cost: `3·octaves + 2 + 3` noise evaluations per point while the clamp admits every octave
//! ([`OakplankStatic::noise_evals`]), so the static phase grows linearly with `octaves`. The clamp
//! stops at the octave whose frequency reaches `0.5/(warp_freq·fw)`: at the bowling lane's
//! level-0 spacing (≈ 0.6 mm) that is ≈ 9 octaves; more would alias, so they cost nothing. A
//! scaling study to 16 octaves therefore needs finer texels (or direct shading up close).
//!
//! **Static/dynamic boundary** (the paper's three variables — grain, shininess, lines between
//! planks — folded into what the dynamic phase needs): channels `Cs.r, Cs.g, Cs.b, spec`, where
//! `Cs` is the wood colour (grain, rings, plank variation and grooves included: the colour
//! mapping is static and non-linear, so it belongs in the static phase) and
//! `spec = mix(shine_light, shine_dark, wood)·groove` (darker wood is shinier, as in the paper's
//! `rings`; grooves are matte). The dynamic phase is [`GlossyDynamic`](super::GlossyDynamic).

use super::domain::clamp_domain;
use glam::Vec3;
use render::shading::{StaticInputs, StaticPhase};
use shadermap::TexelPrecision;
use sl::interp::Value;
use sl::stdlib::{
    cellnoise2, fbm, filteredpulsetrain, filteredsnoise, hsl_to_rgb, mix_vec3, rgb_to_hsl, sincbox,
    smoothstep, vcellnoise3, OctaveSchedule,
};
use std::f32::consts::PI;

/// Fixed offsets that decorrelate the three components of the warp's vector fBm.
const WARP_OFFSETS: [Vec3; 3] = [
    Vec3::new(0.0, 0.0, 0.0),
    Vec3::new(31.416, 17.23, -9.71),
    Vec3::new(-23.1, 41.7, 12.9),
];

/// The oak plank static phase; every field is an instance variable.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OakplankStatic {
    /// Plank width W (shader units).
    pub plankwidth: f32,
    /// Plank length L.
    pub planklength: f32,
    /// Groove width g.
    pub groovewidth: f32,
    /// Colour in the grooves.
    pub groovecolor: Vec3,
    /// Earlywood colour.
    pub lightwood: Vec3,
    /// Latewood colour.
    pub darkwood: Vec3,
    /// Rings per shader unit of radius.
    pub ringfreq: f32,
    /// Mean depth of the trunk axis below the surface.
    pub trunk_depth: f32,
    /// Slope of the trunk axis along the plank (cathedral arches).
    pub trunk_tilt: f32,
    /// Amplitude of the trunk's wander (shader units).
    pub trunk_wobble: f32,
    /// Radius wobble with the angle around the axis (fraction of the radius).
    pub angular_wobble: f32,
    /// Unevenness of the ring spacing (in rings).
    pub ring_unevenness: f32,
    /// Base frequency of the domain warp.
    pub warp_freq: f32,
    /// Amplitude of the domain warp (shader units).
    pub warp_amp: f32,
    /// Grain frequency across the plank.
    pub grain_freq: f32,
    /// How much longer grain features are along the plank than across.
    pub grain_stretch: f32,
    /// Grain contribution to the light/dark mix.
    pub grain_amount: f32,
    /// Per-plank hue jitter (fraction of the hue circle).
    pub hue_var: f32,
    /// Per-plank relative saturation jitter.
    pub sat_var: f32,
    /// Per-plank relative lightness jitter.
    pub light_var: f32,
    /// Specular weight of light wood.
    pub shine_light: f32,
    /// Specular weight of dark wood.
    pub shine_dark: f32,
    /// Octaves of the domain-warp fBm (fractional allowed; frequency-clamped).
    pub octaves: f32,
}

impl Default for OakplankStatic {
    /// A bowling-lane / floor oak: 14 cm × 1.8 m planks (shader units are metres).
    fn default() -> Self {
        OakplankStatic {
            plankwidth: 0.14,
            planklength: 1.8,
            groovewidth: 0.004,
            groovecolor: Vec3::new(0.05, 0.03, 0.015),
            lightwood: Vec3::new(0.62, 0.40, 0.20),
            darkwood: Vec3::new(0.30, 0.16, 0.06),
            ringfreq: 60.0,
            trunk_depth: 0.18,
            trunk_tilt: 0.05,
            trunk_wobble: 0.01,
            angular_wobble: 0.06,
            ring_unevenness: 0.35,
            warp_freq: 3.0,
            warp_amp: 0.012,
            grain_freq: 500.0,
            grain_stretch: 40.0,
            grain_amount: 0.35,
            hue_var: 0.03,
            sat_var: 0.25,
            light_var: 0.25,
            shine_light: 0.4,
            shine_dark: 1.0,
            octaves: 6.0,
        }
    }
}

impl OakplankStatic {
    /// Darker, narrower wall panelling boards (hallway wainscot).
    pub fn panelling() -> Self {
        OakplankStatic {
            plankwidth: 0.11,
            planklength: 1.2,
            groovewidth: 0.003,
            lightwood: Vec3::new(0.45, 0.25, 0.11),
            darkwood: Vec3::new(0.20, 0.09, 0.03),
            ringfreq: 80.0,
            trunk_depth: 0.12,
            hue_var: 0.02,
            sat_var: 0.15,
            light_var: 0.15,
            ..OakplankStatic::default()
        }
    }

    /// This instance with `octaves` warp octaves.
    pub fn with_octaves(self, octaves: f32) -> Self {
        OakplankStatic { octaves, ..self }
    }

    /// Noise evaluations one [`StaticPhase::eval`] at `x` makes (frequency clamping included).
    pub fn noise_evals(&self, x: &StaticInputs) -> u32 {
        let fw = x.filterwidth_p();
        let warp = OctaveSchedule::new(fw * self.warp_freq, self.octaves, 2.0, 0.5).count();
        let grain = OctaveSchedule::new(fw * self.grain_freq, 2.0, 2.0, 0.5).count();
        // Trunk wobble, angular wobble, ring unevenness.
        (3 * warp + grain + 3) as u32
    }
}

impl StaticPhase for OakplankStatic {
    /// Each point shaded from its own inputs alone.
    fn pointwise(&self) -> bool {
        true
    }

    /// Colours and a specular weight in [0, 1]: half keeps them finer than 8-bit output.
    fn texel_precision(&self) -> TexelPrecision {
        TexelPrecision::Half
    }

    fn name(&self) -> &str {
        "oakplank_static"
    }

    fn channels(&self) -> &[&'static str] {
        &["Cs.r", "Cs.g", "Cs.b", "spec"]
    }

    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        let p = clamp_domain(x.p);
        let fw = x.filterwidth_p();
        let (w, l, g) = (
            self.plankwidth.max(1e-4),
            self.planklength.max(1e-4),
            self.groovewidth,
        );

        // 1. Layout: column, staggered row, position in the plank.
        let col = (p.y / w).floor();
        let xs = p.x + l * cellnoise2(col, 0.5);
        let row = (xs / l).floor();
        let (xx, yy) = (xs - row * l, p.y - col * w);

        // 2. Grooves between planks, box-filtered.
        let groove = filteredpulsetrain(g, w, p.y + 0.5 * g, fw)
            * filteredpulsetrain(g, l, xs + 0.5 * g, fw);

        // 3. Rings around this plank's trunk axis.
        let k = vcellnoise3(Vec3::new(col, row, 0.0));
        let q = Vec3::new(xx, yy - 0.5 * w, p.z);
        let seed = k * 97.0;
        let wobble = filteredsnoise(Vec3::new(xx * 1.3, seed.x, seed.y), fw * 1.3);
        let y_c = (k.x - 0.5) * 1.5 * w + self.trunk_wobble * wobble;
        let z_c = -self.trunk_depth * (0.5 + k.y) + self.trunk_tilt * (xx - 0.5 * l);
        let pw = (q + seed) * self.warp_freq;
        let ww = fw * self.warp_freq;
        let warp = Vec3::new(
            fbm(pw + WARP_OFFSETS[0], ww, self.octaves, 2.0, 0.5),
            fbm(pw + WARP_OFFSETS[1], ww, self.octaves, 2.0, 0.5),
            fbm(pw + WARP_OFFSETS[2], ww, self.octaves, 2.0, 0.5),
        );
        let qw = q + self.warp_amp * warp;
        let (dy, dz) = (qw.y - y_c, qw.z - z_c);
        let r = (dy * dy + dz * dz).sqrt().max(1e-6);
        let (ca, sa) = (dy / r, dz / r);
        let angular = filteredsnoise(
            Vec3::new(3.0 * ca, 3.0 * sa, 2.0 * xx + seed.z),
            3.0 * fw / r,
        );
        let r = r * (1.0 + self.angular_wobble * angular);
        let wr = fw * self.ringfreq;
        let rr0 = r * self.ringfreq + 10.0 * k.z;
        let uneven = filteredsnoise(Vec3::new(0.35 * rr0, seed.x, seed.z), 0.35 * wr);
        let rr = rr0 + self.ring_unevenness * uneven;
        let band = 1.0 - filteredpulsetrain(0.35, 1.0, rr, wr);
        let soft = 0.5 - 0.5 * (2.0 * PI * rr).cos() * sincbox(wr);
        let ring = 0.5 * band + 0.5 * soft;

        // 4. Two-octave grain, stretched along the plank.
        let gp = Vec3::new(
            q.x * self.grain_freq / self.grain_stretch.max(1.0),
            q.y * self.grain_freq,
            q.z * self.grain_freq,
        ) + seed;
        let grain = fbm(gp, fw * self.grain_freq, 2.0, 2.0, 0.5);

        // 5. Colour: light/dark mix, per-plank HSL jitter, grooves.
        let wood = (0.15 + 0.7 * ring + self.grain_amount * grain).clamp(0.0, 1.0);
        let ct = mix_vec3(self.lightwood, self.darkwood, wood);
        let jitter = vcellnoise3(Vec3::new(col, row, 1.0)) * 2.0 - Vec3::ONE;
        let fade = 1.0 - smoothstep(0.2, 0.75, fw / w.min(l));
        let mut hsl = rgb_to_hsl(ct);
        hsl.x += 0.5 * self.hue_var * jitter.x * fade;
        hsl.x -= hsl.x.floor();
        hsl.y = (hsl.y * (1.0 + self.sat_var * jitter.y * fade)).clamp(0.0, 1.0);
        hsl.z = (hsl.z * (1.0 + self.light_var * jitter.z * fade)).clamp(0.0, 1.0);
        let ct = mix_vec3(self.groovecolor, hsl_to_rgb(hsl), groove);
        let spec = (self.shine_light + (self.shine_dark - self.shine_light) * wood) * groove;
        if let Some(o) = out.get_mut(..4) {
            o.copy_from_slice(&[ct.x, ct.y, ct.z, spec]);
        }
    }

    /// Every field, by its name in `oakplank_static.sl` (`crates/sl/shaders/oakplank.h`).
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        let f = Value::Float;
        let c = Value::Triple;
        vec![
            ("plankwidth", f(self.plankwidth)),
            ("planklength", f(self.planklength)),
            ("groovewidth", f(self.groovewidth)),
            ("groovecolor", c(self.groovecolor)),
            ("lightwood", c(self.lightwood)),
            ("darkwood", c(self.darkwood)),
            ("ringfreq", f(self.ringfreq)),
            ("trunk_depth", f(self.trunk_depth)),
            ("trunk_tilt", f(self.trunk_tilt)),
            ("trunk_wobble", f(self.trunk_wobble)),
            ("angular_wobble", f(self.angular_wobble)),
            ("ring_unevenness", f(self.ring_unevenness)),
            ("warp_freq", f(self.warp_freq)),
            ("warp_amp", f(self.warp_amp)),
            ("grain_freq", f(self.grain_freq)),
            ("grain_stretch", f(self.grain_stretch)),
            ("grain_amount", f(self.grain_amount)),
            ("hue_var", f(self.hue_var)),
            ("sat_var", f(self.sat_var)),
            ("light_var", f(self.light_var)),
            ("shine_light", f(self.shine_light)),
            ("shine_dark", f(self.shine_dark)),
            ("octaves", f(self.octaves)),
        ]
    }
}
