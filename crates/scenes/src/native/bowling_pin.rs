//! `bowling_pin`: a pin shaded by region from its 3-D shader-space position plus two image
//! texture maps, a label and scratches (paper §4 "Bowling", DESIGN.md §8). The static phase's
//! output is the pin's surface colour (three channels `Cs.r, Cs.g, Cs.b`); the dynamic phase is
//! [`PlasticDynamic`](super::PlasticDynamic).
//!
//! With the pin standing on z = 0, height H, `h = P.z/H` and `fh = filterwidthp(P)/H`:
//! - **regions** (all edges box-filtered with `filterstep(edge, h, fh)`): base `h < 0.035`
//!   (grey plastic), body (white), two **neck stripes** `h ∈ [0.575, 0.605] ∪ [0.635, 0.665]`
//!   (red), **crown** `h > 0.88` (ivory);
//! - **label**: on the front (azimuth φ around φ₀ = −π/2, facing −y) with
//!   `s = wrap(φ − φ₀)/(2·φ_w) + ½`, `t = (h − h₀)/h_s`; its box mask is filtered like the regions
//!   and the label colour multiplies the body;
//! - **scratches**: a grey texture tiled 3× around and 2× up (`s' = 3u`, `t' = 2h`, periodic),
//!   darkening the colour by `scratch_amount·value`.
//!
//! Both textures are read with the *same* pyramid, tile cache and FELINE filter as shadermaps
//! (crate [`texture`](crate::texture)). The footprint of a texel is its (du, dv) box carried into
//! texture space by the chain rule (`ds/du = ∇s·∂P/∂u` etc.), so every shadermap level reads the
//! texture at the matching mip level. Each texture is an [`ImageTexture`] (its own tile cache),
//! held in an [`Arc`] owned by the shader (no camera or light reachable); a [`Sampler`] of each
//! is made per [`StaticPhase::eval_batch`] call.
//!
//! The SL twin is `crates/sl/shaders/bowling_pin_static.sl` (its computation in
//! `bowling_pin.h`), reading the same files through `texture()` with this footprint.

use crate::texture::{texture_dir, ImageTexture, TextureError};
use glam::Vec3;
use render::image::Image;
use render::shading::{StaticInputs, StaticPhase};
use shadermap::TexelPrecision;
use shadermap::{Footprint, Sampler, Wrap};
use sl::interp::Value;
use sl::stdlib::{filterstep, mix_vec3};
use std::f32::consts::{FRAC_PI_2, PI, TAU};
use std::path::Path;
use std::sync::Arc;

/// File name of the label texture in the texture directory.
pub const LABEL_FILE: &str = "pin_label.png";
/// File name of the scratches texture in the texture directory.
pub const SCRATCHES_FILE: &str = "pin_scratches.png";

/// The pin's two textures.
#[derive(Debug)]
pub struct PinTextures {
    /// (label, scratches); `None` only if even the blank textures failed to register.
    maps: Option<(ImageTexture, ImageTexture)>,
}

impl PinTextures {
    /// Textures from images: the label (RGB, clamped) and the scratches (grey, periodic).
    pub fn from_images(label: &Image, scratches: &Image) -> Result<Self, TextureError> {
        let label = ImageTexture::new("pin_label", label, 3, (Wrap::Clamp, Wrap::Clamp))?;
        let scratches = ImageTexture::new(
            "pin_scratches",
            scratches,
            1,
            (Wrap::Periodic, Wrap::Periodic),
        )?;
        Ok(PinTextures {
            maps: Some((label, scratches)),
        })
    }

    /// Reads [`LABEL_FILE`] and [`SCRATCHES_FILE`] from `dir` with `image_io::read_png`.
    pub fn load(dir: &Path) -> Result<Self, TextureError> {
        let label = render::image_io::read_png(dir.join(LABEL_FILE))?;
        let scratches = render::image_io::read_png(dir.join(SCRATCHES_FILE))?;
        Self::from_images(&label, &scratches)
    }

    /// A white label and no scratches: the fallback when the files cannot be read.
    pub fn blank() -> Self {
        let white = Image::filled(1, 1, Vec3::ONE);
        let black = Image::filled(1, 1, Vec3::ZERO);
        // 1×1 images and fixed names cannot fail; fall back to no textures at all.
        Self::from_images(&white, &black).unwrap_or(PinTextures { maps: None })
    }

    /// The committed textures, or [`PinTextures::blank`] if they cannot be read.
    pub fn load_default_or_blank() -> Self {
        Self::load(&texture_dir()).unwrap_or_else(|_| Self::blank())
    }

    /// A sampler of each texture (label, scratches), for one batch.
    fn samplers(&self) -> Option<[Sampler<'_>; 2]> {
        self.maps
            .as_ref()
            .map(|(label, scratches)| [label.sampler(), scratches.sampler()])
    }
}

/// The pin's static phase.
#[derive(Debug, Clone)]
pub struct BowlingPinStatic {
    /// The label and scratch textures.
    pub textures: Arc<PinTextures>,
    /// Pin height H (shader units).
    pub height: f32,
    /// Body colour.
    pub body: Vec3,
    /// Crown colour.
    pub crown: Vec3,
    /// Base colour.
    pub base: Vec3,
    /// Neck stripe colour.
    pub stripe: Vec3,
    /// Label half-width in azimuth (radians).
    pub label_half_angle: f32,
    /// Label bottom, as a fraction of the height.
    pub label_bottom: f32,
    /// Label height, as a fraction of the height.
    pub label_height: f32,
    /// How much a full scratch darkens.
    pub scratch_amount: f32,
}

impl BowlingPinStatic {
    /// A standard pin of height 0.381 (metres) with the given textures.
    pub fn new(textures: Arc<PinTextures>) -> Self {
        BowlingPinStatic {
            textures,
            height: 0.381,
            body: Vec3::new(0.85, 0.85, 0.82),
            crown: Vec3::new(0.88, 0.84, 0.72),
            base: Vec3::new(0.45, 0.45, 0.43),
            stripe: Vec3::new(0.70, 0.03, 0.03),
            label_half_angle: 0.55,
            label_bottom: 0.30,
            label_height: 0.16,
            scratch_amount: 0.35,
        }
    }

    /// One point, reading the textures through `samplers` (`self.textures`' samplers).
    fn eval_with(
        &self,
        samplers: Option<&mut [Sampler<'_>; 2]>,
        x: &StaticInputs,
        out: &mut [f32],
    ) {
        let p = x.p;
        let hgt = self.height.max(1e-6);
        let h = p.z / hgt;
        let fh = x.filterwidth_p() / hgt;
        let band = |a: f32, b: f32| filterstep(a, h, fh) - filterstep(b, h, fh);

        // Regions from the height.
        let mut cs = mix_vec3(self.body, self.crown, filterstep(0.88, h, fh));
        let stripes = (band(0.575, 0.605) + band(0.635, 0.665)).clamp(0.0, 1.0);
        cs = mix_vec3(cs, self.stripe, stripes);
        cs = mix_vec3(cs, self.base, 1.0 - filterstep(0.035, h, fh));

        // Label: azimuth and height → (s, t), with the chain-rule footprint.
        let r2 = p.x * p.x + p.y * p.y;
        let grad_phi = if r2 > 1e-12 {
            Vec3::new(-p.y, p.x, 0.0) / r2
        } else {
            Vec3::ZERO
        };
        let mut dphi = p.y.atan2(p.x) + FRAC_PI_2;
        if dphi > PI {
            dphi -= TAU;
        }
        let sw = 2.0 * self.label_half_angle.max(1e-3);
        let th = self.label_height.max(1e-3) * hgt;
        let s = dphi / sw + 0.5;
        let t = (p.z - self.label_bottom * hgt) / th;
        let (ds_du, ds_dv) = (grad_phi.dot(x.dpdu) / sw, grad_phi.dot(x.dpdv) / sw);
        let (dt_du, dt_dv) = (x.dpdu.z / th, x.dpdv.z / th);
        let (fs, ft) = (
            (ds_du * x.du).abs() + (ds_dv * x.dv).abs(),
            (dt_du * x.du).abs() + (dt_dv * x.dv).abs(),
        );
        let inside = |c: f32, w: f32| filterstep(0.0, c, w) * (1.0 - filterstep(1.0, c, w));
        let mask = inside(s, fs) * inside(t, ft);
        let (Some((label_tex, scratch_tex)), Some([label_sampler, scratch_sampler])) =
            (&self.textures.maps, samplers)
        else {
            if let Some(o) = out.get_mut(..3) {
                o.copy_from_slice(&cs.to_array());
            }
            return;
        };
        if mask > 0.0 {
            // Image rows run top-down, so the texture's v is 1 − t.
            let fp = Footprint::new(
                s,
                1.0 - t,
                ds_du * x.du,
                -dt_du * x.du,
                ds_dv * x.dv,
                -dt_dv * x.dv,
            );
            let mut label = [0.0f32; 3];
            label_tex.lookup(label_sampler, &fp, &mut label);
            cs *= mix_vec3(Vec3::ONE, Vec3::from_array(label), mask);
        }

        // Scratches: tiled 3× around, 2× up.
        let fp = Footprint::new(
            3.0 * x.u,
            2.0 * h,
            3.0 * x.du,
            2.0 * x.dpdu.z / hgt * x.du,
            0.0,
            2.0 * x.dpdv.z / hgt * x.dv,
        );
        let mut scratch = [0.0f32; 1];
        scratch_tex.lookup(scratch_sampler, &fp, &mut scratch);
        cs *= 1.0 - self.scratch_amount * scratch[0].clamp(0.0, 1.0);

        if let Some(o) = out.get_mut(..3) {
            o.copy_from_slice(&cs.to_array());
        }
    }
}

impl StaticPhase for BowlingPinStatic {
    /// Each point shaded from its own inputs alone.
    fn pointwise(&self) -> bool {
        true
    }

    /// Colours in [0, 1]: half keeps them finer than 8-bit output.
    fn texel_precision(&self) -> TexelPrecision {
        TexelPrecision::Half
    }

    fn name(&self) -> &str {
        "bowling_pin_static"
    }

    fn channels(&self) -> &[&'static str] {
        &["Cs.r", "Cs.g", "Cs.b"]
    }

    /// One point; makes its own samplers (prefer [`StaticPhase::eval_batch`]).
    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        self.eval_batch(std::slice::from_ref(x), out);
    }

    fn eval_batch(&self, xs: &[StaticInputs], out: &mut [f32]) {
        let mut samplers = self.textures.samplers();
        for (x, o) in xs.iter().zip(out.chunks_exact_mut(3)) {
            self.eval_with(samplers.as_mut(), x, o);
        }
    }

    /// The shape and colour parameters of `bowling_pin_static.sl`; its texture names default
    /// to [`LABEL_FILE`] and [`SCRATCHES_FILE`] on the scene's texture path.
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        vec![
            ("height", Value::Float(self.height)),
            ("body", Value::Triple(self.body)),
            ("crown", Value::Triple(self.crown)),
            ("base", Value::Triple(self.base)),
            ("stripe", Value::Triple(self.stripe)),
            ("label_half_angle", Value::Float(self.label_half_angle)),
            ("label_bottom", Value::Float(self.label_bottom)),
            ("label_height", Value::Float(self.label_height)),
            ("scratch_amount", Value::Float(self.scratch_amount)),
        ]
    }
}
