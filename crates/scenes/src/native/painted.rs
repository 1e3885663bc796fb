//! `paintedplastic_static`: the view-independent half of RISpec `paintedplastic` — the surface
//! colour `Cs × texture(texturename)` at (s, t) = (u, v), three channels `Cs.r, Cs.g, Cs.b`;
//! the dynamic phase is [`PlasticDynamic`](super::PlasticDynamic), so the pair is the standard
//! shader (the hallway's painting, DESIGN.md §8).
//!
//! The texture is an [`ImageTexture`]: the same pyramid, tile cache and FELINE filter as the
//! pin's textures and SL `texture()`. The footprint of a texel is its (du, dv) box, which
//! (s, t) = (u, v) carries into texture space unchanged: axes (du, 0) and (0, dv) — RSL's
//! derivative-defined region `(Du(s)·du, Du(t)·du), (Dv(s)·dv, Dv(t)·dv)` for these (s, t),
//! and in direct mode (no grid) the renderer's sample footprint. Image rows run top-down, like
//! RSL's t.
//!
//! Without a texture (`texturename = ""` in SL) the colour is `Cs` alone. The SL twin is
//! `crates/sl/shaders/paintedplastic_static.sl`; it and the standard `paintedplastic.sl` share
//! the colour computation (`paintedplastic.h`).

use crate::texture::{ImageTexture, TextureError};
use glam::Vec3;
use render::shading::{StaticInputs, StaticPhase};
use shadermap::TexelPrecision;
use shadermap::{Footprint, Sampler, Wrap};
use sl::interp::Value;
use std::path::Path;
use std::sync::Arc;

/// A texture and the name SL shaders find it by on the scene's texture path.
#[derive(Debug, Clone)]
pub struct NamedTexture {
    /// The file name on the texture path (`texturename` of the SL twin).
    pub name: String,
    /// The loaded texture (RGB, clamped).
    pub texture: Arc<ImageTexture>,
}

impl NamedTexture {
    /// Reads `dir/name` as an RGB texture with clamped edges, the wrap mode of SL `texture()`'s
    /// default.
    pub fn load(dir: &Path, name: &str) -> Result<Self, TextureError> {
        let texture = ImageTexture::load(name, &dir.join(name), 3, (Wrap::Clamp, Wrap::Clamp))?;
        Ok(NamedTexture {
            name: name.into(),
            texture: Arc::new(texture),
        })
    }
}

/// `paintedplastic`'s static phase.
#[derive(Debug, Clone)]
pub struct PaintedStatic {
    /// The surface colour `Cs` the texture multiplies.
    pub cs: Vec3,
    /// The painting; `None`: `Cs` alone.
    pub texture: Option<NamedTexture>,
}

impl PaintedStatic {
    /// A white surface painted with `texture`.
    pub fn new(texture: NamedTexture) -> Self {
        PaintedStatic {
            cs: Vec3::ONE,
            texture: Some(texture),
        }
    }

    /// `dir/name` painted on white, or plain white if the file cannot be read (the SL twin,
    /// given no texture name, then computes the same).
    pub fn load_or_plain(dir: &Path, name: &str) -> Self {
        NamedTexture::load(dir, name).map_or(
            PaintedStatic {
                cs: Vec3::ONE,
                texture: None,
            },
            PaintedStatic::new,
        )
    }

    /// One point, reading the texture through `sampler` (one of its samplers).
    fn eval_with(&self, sampler: Option<&mut Sampler<'_>>, x: &StaticInputs, out: &mut [f32]) {
        let mut ct = self.cs;
        if let (Some(t), Some(sampler)) = (&self.texture, sampler) {
            let fp = Footprint::new(x.u, x.v, x.du, 0.0, 0.0, x.dv);
            let mut texel = [0.0f32; 3];
            t.texture.lookup(sampler, &fp, &mut texel);
            ct *= Vec3::from_array(texel);
        }
        if let Some(o) = out.get_mut(..3) {
            o.copy_from_slice(&ct.to_array());
        }
    }
}

impl StaticPhase for PaintedStatic {
    /// Each point shaded from its own inputs alone.
    fn pointwise(&self) -> bool {
        true
    }

    /// Colours in [0, 1]: half keeps them finer than 8-bit output.
    fn texel_precision(&self) -> TexelPrecision {
        TexelPrecision::Half
    }

    fn name(&self) -> &str {
        "paintedplastic_static"
    }

    fn channels(&self) -> &[&'static str] {
        &["Cs.r", "Cs.g", "Cs.b"]
    }

    /// One point; makes its own sampler (prefer [`StaticPhase::eval_batch`]).
    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        self.eval_batch(std::slice::from_ref(x), out);
    }

    fn eval_batch(&self, xs: &[StaticInputs], out: &mut [f32]) {
        let mut sampler = self.texture.as_ref().map(|t| t.texture.sampler());
        for (x, o) in xs.iter().zip(out.chunks_exact_mut(3)) {
            self.eval_with(sampler.as_mut(), x, o);
        }
    }

    /// `basecolor` (Cs) and `texturename` of `paintedplastic_static.sl`; `""` without a
    /// texture.
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        let name = self.texture.as_ref().map_or("", |t| t.name.as_str());
        vec![
            ("basecolor", Value::Triple(self.cs)),
            ("texturename", Value::Str(name.into())),
        ]
    }
}
