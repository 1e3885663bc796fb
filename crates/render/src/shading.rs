//! Factored shaders: a static phase and a dynamic phase joined by a channel layout (paper §3.3–3.4,
//! DESIGN.md §3).
//!
//! The **static phase** ([`StaticPhase`]) computes the intrinsic appearance from [`StaticInputs`]
//! alone: (u, v), the surface in its reference pose in shader space (P, N, dPdu, dPdv) and the
//! spacing du, dv it must band-limit itself to. In shadermap mode the spacing is the texel size of
//! the level being produced; in direct mode it is the sample's screen footprint in (u, v).
//! The **dynamic phase** ([`DynamicPhase`]) finishes the shading from [`DynamicInputs`] — the
//! visible point in world space, the view vector and the light samples — and the static channels.
//!
//! Architecture invariant: [`StaticInputs`] holds no camera, light, time or screen-space quantity,
//! and a [`StaticPhase`] is handed nothing else, so the static phase cannot depend on them: the
//! type system enforces what the paper's factoring assumes.

use crate::surface::Surface;
use crate::transform::Transform;
use glam::{Vec2, Vec3};
use shadermap::TexelPrecision;
use sl::interp::Value;
use sl::stdlib::LightSample;

/// Most static channels a shader may pass to its dynamic phase.
pub const MAX_STATIC_CHANNELS: usize = 16;

/// A shader's failure at run time (e.g. an SL shader that ran out of fuel), boxed so native and
/// interpreted shaders share one error path; the renderer turns it into a typed render error.
pub type ShadingError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// Everything a static phase may read, for one point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StaticInputs {
    /// Surface parameter u in [0, 1].
    pub u: f32,
    /// Surface parameter v in [0, 1].
    pub v: f32,
    /// Position in shader space, reference pose.
    pub p: Vec3,
    /// Unit surface normal in shader space.
    pub n: Vec3,
    /// ∂P/∂u in shader space.
    pub dpdu: Vec3,
    /// ∂P/∂v in shader space.
    pub dpdv: Vec3,
    /// Spacing in u to band-limit to (texel spacing, or the sample footprint).
    pub du: f32,
    /// Spacing in v to band-limit to.
    pub dv: f32,
}

impl StaticInputs {
    /// The inputs at (u, v) of `surface` in its reference pose, in shader space, band-limited to
    /// the spacing (du, dv). Both render modes use it: shadermap mode at texel centres with the
    /// texel spacing, direct mode at the sample's (u, v) with its footprint, so both shade the
    /// exact same surface (the tessellation only decides visibility).
    pub fn on_surface(
        surface: &dyn Surface,
        shader_from_object: &Transform,
        (u, v): (f32, f32),
        (du, dv): (f32, f32),
    ) -> StaticInputs {
        let sp = surface.eval(u, v);
        let t = shader_from_object;
        StaticInputs {
            u,
            v,
            p: t.transform_point(sp.p),
            n: t.transform_normal(sp.n).normalize_or_zero(),
            dpdu: t.transform_vector(sp.dpdu),
            dpdv: t.transform_vector(sp.dpdv),
            du,
            dv,
        }
    }

    /// RSL `filterwidthp(P)`: `sqrt(area(P))` with `area = |dPdu·du × dPdv·dv|`, at least 1e-6.
    #[inline]
    pub fn filterwidth_p(&self) -> f32 {
        ((self.dpdu * self.du).cross(self.dpdv * self.dv))
            .length()
            .sqrt()
            .max(1e-6)
    }
}

/// The part of a shader that depends only on static appearance parameters.
pub trait StaticPhase: Send + Sync {
    /// Shader name, for reports.
    fn name(&self) -> &str;

    /// Names of the channels it writes, in order.
    fn channels(&self) -> &[&'static str];

    /// Evaluate one point into `out` (`channels().len()` values).
    fn eval(&self, x: &StaticInputs, out: &mut [f32]);

    /// Evaluate a batch (one shadermap tile, or the samples of a screen tile) into `out`
    /// (point-major, channels interleaved).
    fn eval_batch(&self, xs: &[StaticInputs], out: &mut [f32]) {
        let c = self.channels().len();
        for (x, o) in xs.iter().zip(out.chunks_exact_mut(c)) {
            self.eval(x, o);
        }
    }

    /// Whether a batch's channels at each point depend on that point's inputs alone, as the
    /// default [`eval_batch`](Self::eval_batch) makes them: a shadermap tile may then copy the
    /// texels it shares with resident neighbours instead of producing them again
    /// ([`shadermap::Producer::pointwise`]). `false` unless a phase says so; a phase that
    /// differences neighbouring points of a batch (the shading language's `Du`, `area`) must
    /// not.
    fn pointwise(&self) -> bool {
        false
    }

    /// How a shadermap of this phase stores its channels: `Float` unless a phase says its
    /// channels suit IEEE half (finite, well inside ±65504, needing no more than 11
    /// significant bits: colours, weights, indices in [0, 1]; half the memory and the bytes a
    /// lookup reads). A phase whose channels hold positions or large values must not.
    fn texel_precision(&self) -> TexelPrecision {
        TexelPrecision::Float
    }

    /// [`eval_batch`](Self::eval_batch) for shaders that can fail at run time (interpreted
    /// ones); the renderer calls this. Native shaders cannot fail and keep the default.
    fn try_eval_batch(&self, xs: &[StaticInputs], out: &mut [f32]) -> Result<(), ShadingError> {
        self.eval_batch(xs, out);
        Ok(())
    }

    /// Instance parameters as shading-language values (`lightwood`, …), so an SL shader of the
    /// same name can stand in for this one with the same look; empty when unknown.
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        Vec::new()
    }
}

/// Everything a dynamic phase may read, for one visible sample (world space).
#[derive(Debug, Clone, Copy)]
pub struct DynamicInputs<'a> {
    /// Surface position P.
    pub p: Vec3,
    /// Unit shading normal N (facing the viewer on two-sided back faces).
    pub n: Vec3,
    /// Unit geometric normal Ng.
    pub ng: Vec3,
    /// Incident vector I = P − E.
    pub i: Vec3,
    /// (u, v) of the sample.
    pub uv: Vec2,
    /// The lights' samples at P.
    pub lights: &'a [LightSample],
    /// The frame's seed (the raster's [`RasterConfig::seed`](crate::raster::RasterConfig),
    /// the frame number): what a dynamic phase's `random()` varies with between frames, so
    /// noise changes from frame to frame while every frame stays reproducible.
    pub seed: u64,
}

/// The part of a shader that depends on lighting and view: it completes the shading.
pub trait DynamicPhase: Send + Sync {
    /// Shader name, for reports.
    fn name(&self) -> &str;

    /// How many static channels it reads: by default as many as
    /// [`expected_channels`](Self::expected_channels) names.
    fn static_channels(&self) -> usize {
        self.expected_channels().map_or(0, <[_]>::len)
    }

    /// The names of the static floats it reads, in order, named as static phases name what
    /// they write ([`StaticPhase::channels`]: `Cs.r`, `Cs.g`, `Cs.b`, `spec`), so the renderer
    /// checks each channel's width and position ([`channel_groups`]) when it is built; `None`
    /// (the default) when unknown, and only the count is checked.
    fn expected_channels(&self) -> Option<&[&'static str]> {
        None
    }

    /// The colour `Ci` at one sample, given the static phase's channels there.
    fn shade(&self, x: &DynamicInputs, statics: &[f32]) -> Vec3;

    /// [`shade`](Self::shade) for shaders that can fail at run time (interpreted ones); the
    /// renderer calls this. Native shaders cannot fail and keep the default.
    fn try_shade(&self, x: &DynamicInputs, statics: &[f32]) -> Result<Vec3, ShadingError> {
        Ok(self.shade(x, statics))
    }

    /// The colours `Ci` of a batch of samples into `out` (one per sample), the renderer's entry
    /// point: it passes the consecutive samples of one object in a screen tile. `statics` holds
    /// one row of static channels per sample, all rows of one length
    /// (`statics.len() / xs.len()`, at least [`static_channels`](Self::static_channels)).
    /// The default shades sample after sample with [`try_shade`](Self::try_shade), which native
    /// shaders keep; interpreted ones run the batch at once.
    fn try_shade_batch(
        &self,
        xs: &[DynamicInputs],
        statics: &[f32],
        out: &mut [Vec3],
    ) -> Result<(), ShadingError> {
        let row = statics.len().checked_div(xs.len()).unwrap_or(0);
        for (k, (x, o)) in xs.iter().zip(out).enumerate() {
            *o = self.try_shade(x, &statics[k * row..(k + 1) * row])?;
        }
        Ok(())
    }

    /// Instance parameters as shading-language values (see [`StaticPhase::sl_parameters`]).
    fn sl_parameters(&self) -> Vec<(&'static str, Value)> {
        Vec::new()
    }
}

/// How many of the rows of `width` floats in `values` hold a non-finite value (a shader's
/// results with a division by zero or `sqrt(-1)`): counted once per batch, after the shader.
pub fn nonfinite_rows(values: &[f32], width: usize) -> u64 {
    values
        .chunks_exact(width.max(1))
        .filter(|row| row.iter().any(|v| !v.is_finite()))
        .count() as u64
}

/// A layout's channels from its float names: `(channel name, width in floats)`, consecutive
/// names `X.c` sharing their `X` forming one channel (`Cs.r, Cs.g, Cs.b, spec` → `Cs` of 3,
/// `spec` of 1).
pub fn channel_groups<'a>(names: &[&'a str]) -> Vec<(&'a str, usize)> {
    let mut groups: Vec<(&str, usize)> = Vec::new();
    for name in names {
        match (name.split_once('.'), groups.last_mut()) {
            (Some((base, _)), Some((last, width))) if *last == base && *width > 0 => *width += 1,
            (Some((base, _)), _) => groups.push((base, 1)),
            (None, _) => groups.push((name, 0)),
        }
    }
    // A name without a component is one float (0 marked it as not extensible).
    groups.iter_mut().for_each(|(_, w)| *w = (*w).max(1));
    groups
}

/// The first channel at which a written and a read layout differ in width:
/// `(channel index, written as, read as)`, each described as `` `name` (n floats) ``.
pub fn first_layout_difference(written: &[&str], read: &[&str]) -> Option<(usize, String, String)> {
    let (w, r) = (channel_groups(written), channel_groups(read));
    let describe = |g: Option<&(&str, usize)>| match g {
        Some((name, 1)) => format!("`{name}` (1 float)"),
        Some((name, n)) => format!("`{name}` ({n} floats)"),
        None => "nothing".to_owned(),
    };
    (0..w.len().max(r.len()))
        .find(|&k| w.get(k).map(|g| g.1) != r.get(k).map(|g| g.1))
        .map(|k| (k, describe(w.get(k)), describe(r.get(k))))
}

/// A factored shader: static and dynamic phases, with matching channel layouts.
#[derive(Clone)]
pub struct FactoredShader {
    /// The static phase (a `shadermap_shader`).
    pub static_phase: std::sync::Arc<dyn StaticPhase>,
    /// The dynamic phase (a surface shader reading the shadermap).
    pub dynamic_phase: std::sync::Arc<dyn DynamicPhase>,
}

impl std::fmt::Debug for FactoredShader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "FactoredShader({} → {})",
            self.static_phase.name(),
            self.dynamic_phase.name()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channels_group_by_name_and_layouts_differ_by_width_and_position() {
        assert_eq!(
            channel_groups(&["Cs.r", "Cs.g", "Cs.b", "spec"]),
            [("Cs", 3), ("spec", 1)]
        );
        assert_eq!(
            channel_groups(&["dist", "c1.0", "c1.1", "c1.2", "a", "b"]),
            [("dist", 1), ("c1", 3), ("a", 1), ("b", 1)]
        );
        let rings = ["dist", "Ci.r", "Ci.g", "Ci.b"];
        assert_eq!(
            first_layout_difference(&rings, &["c0", "c1.0", "c1.1", "c1.2"]),
            None
        );
        assert_eq!(
            first_layout_difference(&rings, &["Cs.r", "Cs.g", "Cs.b", "spec"]),
            Some((0, "`dist` (1 float)".into(), "`Cs` (3 floats)".into()))
        );
    }
}
