//! `tiles`: glazed square tiles with grout lines, two alternating colours, per-tile variation and
//! mottled glaze — the hallway floor and the teapot's floor (DESIGN.md §8 "Walking").
//!
//! Tiles lie in the shader-space xy plane with side S and grout width g. With
//! `fw = filterwidthp(P)`:
//! - `grout = filteredpulsetrain(g, S, x + g/2, fw) · filteredpulsetrain(g, S, y + g/2, fw)`
//!   (0 in the grout, 1 on a tile; box-filtered);
//! - tile `(i, j) = (⌊x/S⌋, ⌊y/S⌋)` is `tile_a` or `tile_b` by the parity of `i + j`, with a
//!   per-tile lightness factor `1 + variation·(2·cellnoise(i, j) − 1)`; both are faded to their
//!   mean by `fade = 1 − smoothstep(0.2, 0.75, fw/S)` so coarse levels do not alias;
//! - the glaze is mottled by `1 + mottle·fbm(freq·P, freq·fw, octaves, 2, ½)` (frequency-clamped).
//!
//! Channels `Cs.r, Cs.g, Cs.b, spec` with `Cs = mix(groutcolor, tile, grout)` and
//! `spec = glaze·grout` (grout is matte); the dynamic phase is
//! [`GlossyDynamic`](super::GlossyDynamic).

use super::domain::clamp_domain;
use glam::Vec3;
use render::shading::{StaticInputs, StaticPhase};
use shadermap::TexelPrecision;
use sl::interp::Value;
use sl::stdlib::{cellnoise2, fbm, filteredpulsetrain, mix_vec3, smoothstep};

/// The tile static phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TilesStatic {
    /// Tile side S (shader units).
    pub size: f32,
    /// Grout width g.
    pub groutwidth: f32,
    /// Grout colour.
    pub groutcolor: Vec3,
    /// Colour of tiles with even i + j.
    pub tile_a: Vec3,
    /// Colour of tiles with odd i + j.
    pub tile_b: Vec3,
    /// Per-tile relative lightness variation.
    pub variation: f32,
    /// Glaze mottling amplitude.
    pub mottle: f32,
    /// Mottling base frequency.
    pub freq: f32,
    /// Mottling octaves.
    pub octaves: f32,
    /// Specular weight of the glaze.
    pub glaze: f32,
}

impl Default for TilesStatic {
    /// 30 cm cream and terracotta tiles with 6 mm grout (metres).
    fn default() -> Self {
        TilesStatic {
            size: 0.3,
            groutwidth: 0.006,
            groutcolor: Vec3::new(0.25, 0.24, 0.22),
            tile_a: Vec3::new(0.75, 0.70, 0.60),
            tile_b: Vec3::new(0.55, 0.22, 0.12),
            variation: 0.08,
            mottle: 0.15,
            freq: 6.0,
            octaves: 5.0,
            glaze: 0.8,
        }
    }
}

impl StaticPhase for TilesStatic {
    /// Each point shaded from its own inputs alone.
    fn pointwise(&self) -> bool {
        true
    }

    /// Colours and a specular weight in [0, 1]: half keeps them finer than 8-bit output.
    fn texel_precision(&self) -> TexelPrecision {
        TexelPrecision::Half
    }

    fn name(&self) -> &str {
        "tiles_static"
    }

    fn channels(&self) -> &[&'static str] {
        &["Cs.r", "Cs.g", "Cs.b", "spec"]
    }

    #[inline]
    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        let p = clamp_domain(x.p);
        let fw = x.filterwidth_p();
        let (s, g) = (self.size.max(1e-4), self.groutwidth);
        let grout = filteredpulsetrain(g, s, p.x + 0.5 * g, fw)
            * filteredpulsetrain(g, s, p.y + 0.5 * g, fw);
        let (i, j) = ((p.x / s).floor(), (p.y / s).floor());
        let fade = 1.0 - smoothstep(0.2, 0.75, fw / s);
        let odd = (i + j).rem_euclid(2.0);
        let mean = 0.5 * (self.tile_a + self.tile_b);
        let pick = mix_vec3(self.tile_a, self.tile_b, odd);
        let mut tile = mix_vec3(mean, pick, fade);
        tile *= 1.0 + self.variation * (2.0 * cellnoise2(i, j) - 1.0) * fade;
        let m = fbm(p * self.freq, fw * self.freq, self.octaves, 2.0, 0.5);
        tile *= 1.0 + self.mottle * m;
        let cs = mix_vec3(self.groutcolor, tile.max(Vec3::ZERO), grout);
        let spec = self.glaze * grout;
        if let Some(o) = out.get_mut(..4) {
            o.copy_from_slice(&[cs.x, cs.y, cs.z, spec]);
        }
    }

    /// Every field, by its name in `tiles_static.sl` (`crates/sl/shaders/tiles.h`).
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        let f = Value::Float;
        let c = Value::Triple;
        vec![
            ("size", f(self.size)),
            ("groutwidth", f(self.groutwidth)),
            ("groutcolor", c(self.groutcolor)),
            ("tile_a", c(self.tile_a)),
            ("tile_b", c(self.tile_b)),
            ("variation", f(self.variation)),
            ("mottle", f(self.mottle)),
            ("freq", f(self.freq)),
            ("octaves", f(self.octaves)),
            ("glaze", f(self.glaze)),
        ]
    }
}
