//! The scene model, evaluated per frame at time t: an animated camera, lights, and objects that
//! bind a surface, a rigid animated transform and a factored shader with its shadermap settings.
//!
//! Objects carry a `group` (e.g. all 32 teapot patches are group "teapot"): each object has its
//! own shadermap (one per patch, as the paper does), and reports add objects up by group
//! (paper Table 1 rows).

use crate::animation::Animated;
use crate::camera::Camera;
use crate::light::Light;
use crate::shading::{FactoredShader, StaticInputs};
use crate::surface::{Surface, TessQuality, TriMesh};
use crate::transform::Transform;
use glam::Vec3;
use shadermap::Wrap;
use std::path::PathBuf;
use std::sync::Arc;

/// How an object's static phase is stored: the shadermap's geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShadermapSettings {
    /// Level-0 width (power of two).
    pub width: u32,
    /// Level-0 height (power of two).
    pub height: u32,
    /// Tile side in texels (8, 16, 32, 64).
    pub tile_size: u32,
    /// Wrap mode along u.
    pub wrap_u: Wrap,
    /// Wrap mode along v.
    pub wrap_v: Wrap,
}

impl Default for ShadermapSettings {
    fn default() -> Self {
        ShadermapSettings {
            width: 4096,
            height: 4096,
            tile_size: 16,
            wrap_u: Wrap::Clamp,
            wrap_v: Wrap::Clamp,
        }
    }
}

impl ShadermapSettings {
    /// Settings whose level-0 texels are about `texel` world units square on `surface`: each
    /// side is a power of two covering the surface's mean extent along its parameter
    /// (`|∂P/∂u|`, `|∂P/∂v|` averaged over a grid) in texels of at most `texel`, with the two
    /// sides' ratio the power of two nearest the surface's own (within √2). Square texels keep
    /// an isotropic screen footprint isotropic in texels, so FELINE spends one probe where a
    /// square map on a long, thin patch would spend up to its budget (DESIGN.md §5).
    pub fn fitted(surface: &dyn Surface, texel: f32, tile_size: u32, wrap: (Wrap, Wrap)) -> Self {
        const GRID: u32 = 16;
        let (mut lu, mut lv) = (0.0f64, 0.0f64);
        for j in 0..GRID {
            for i in 0..GRID {
                let (u, v) = (
                    (i as f32 + 0.5) / GRID as f32,
                    (j as f32 + 0.5) / GRID as f32,
                );
                let sp = surface.eval(u, v);
                lu += f64::from(sp.dpdu.length());
                lv += f64::from(sp.dpdv.length());
            }
        }
        let n = f64::from(GRID * GRID);
        let (lu, lv) = (lu / n / f64::from(texel), lv / n / f64::from(texel));
        let exponent = |x: f64| x.max(1.0).log2().round() as i32;
        let (mut eu, mut ev) = (exponent(lu), exponent(lv));
        // Both sides at least as fine as `texel`, keeping the ratio.
        while f64::from(1u32 << eu.clamp(0, 20)) < lu || f64::from(1u32 << ev.clamp(0, 20)) < lv {
            (eu, ev) = (eu + 1, ev + 1);
        }
        let min = tile_size.max(1).ilog2() as i32;
        let side = |e: i32| 1u32 << e.clamp(min, 20);
        ShadermapSettings {
            width: side(eu),
            height: side(ev),
            tile_size,
            wrap_u: wrap.0,
            wrap_v: wrap.1,
        }
    }
}

/// How an object's static phase reaches its dynamic phase when rendering with shadermaps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Binding {
    /// Through the object's shadermap.
    #[default]
    Shadermap,
    /// The static phase at every sample, as in direct mode (for static phases cheaper than
    /// their reconstruction: constants, the paper's pins).
    Direct,
    /// Decided by the renderer from the measured counts and the static phase's FLOP cost
    /// (see `renderer::binding`).
    Auto,
}

impl Binding {
    /// Lower-case name (`shadermap`, `direct`, `auto`).
    pub fn name(self) -> &'static str {
        match self {
            Binding::Shadermap => "shadermap",
            Binding::Direct => "direct",
            Binding::Auto => "auto",
        }
    }
}

/// A factored shader bound to an object: the phases, where shader space is, and its shadermap.
#[derive(Debug, Clone)]
pub struct ShaderBinding {
    /// Static and dynamic phases (their instance parameters live in them).
    pub shader: FactoredShader,
    /// `shader_from_object`: where the shader's coordinate system sits on the object.
    pub shader_from_object: Transform,
    /// The object's shadermap.
    pub shadermap: ShadermapSettings,
    /// Shadermap, direct, or decided from measurements.
    pub binding: Binding,
    /// The static phase's cost in FLOPs per evaluation (counted by the shading-language
    /// interpreter, or `None` when unknown): what [`Binding::Auto`] weighs against
    /// reconstruction.
    pub static_flops: Option<f64>,
}

impl ShaderBinding {
    /// `shader` on its shadermap, bound [`Binding::Shadermap`], cost unknown.
    pub fn new(
        shader: FactoredShader,
        shader_from_object: Transform,
        shadermap: ShadermapSettings,
    ) -> Self {
        ShaderBinding {
            shader,
            shader_from_object,
            shadermap,
            binding: Binding::Shadermap,
            static_flops: None,
        }
    }
}

/// One object: a surface in its reference pose, how it moves, how it is shaded.
#[derive(Clone)]
pub struct Object {
    /// Unique name (also the shadermap's name).
    pub name: String,
    /// Report group (Table 1 row).
    pub group: String,
    /// The surface, in object space.
    pub surface: Arc<dyn Surface>,
    /// Tessellation quality for rasterization.
    pub tessellation: TessQuality,
    /// A tessellation the scene provides instead (e.g. patches tessellated together so shared
    /// edges are crack-free); `None` tessellates the surface alone at `tessellation`.
    pub mesh: Option<Arc<TriMesh>>,
    /// `world_from_object(t)`.
    pub world_from_object: Animated<Transform>,
    /// Its shader.
    pub binding: ShaderBinding,
}

impl Object {
    /// The static inputs of the `n × n` texels whose first is (`i0`, `j0`) of level `level` of
    /// the object's shadermap, row-major (rows of equal v): one tile as a producer computes it
    /// (the reference-pose surface at each texel centre, in shader space, with the level's
    /// texel spacing), for benchmarks, FLOP counts and tests.
    pub fn tile_inputs(&self, level: u32, (i0, j0): (u32, u32), n: u32) -> Vec<StaticInputs> {
        let m = &self.binding.shadermap;
        let (w, h) = ((m.width >> level).max(1), (m.height >> level).max(1));
        let (du, dv) = (1.0 / w as f32, 1.0 / h as f32);
        (0..n * n)
            .map(|k| {
                let (i, j) = (i0 + k % n, j0 + k / n);
                StaticInputs::on_surface(
                    &*self.surface,
                    &self.binding.shader_from_object,
                    ((i as f32 + 0.5) * du, (j as f32 + 0.5) * dv),
                    (du, dv),
                )
            })
            .collect()
    }

    /// [`tile_inputs`](Self::tile_inputs) of the `n × n` texels at the middle of level 0.
    pub fn level0_tile(&self, n: u32) -> Vec<StaticInputs> {
        let m = &self.binding.shadermap;
        self.tile_inputs(0, (m.width / 2, m.height / 2), n)
    }
}

/// A whole animation.
#[derive(Clone)]
pub struct Scene {
    /// Scene name.
    pub name: String,
    /// The camera (its image size is the default render size).
    pub camera: Camera,
    /// Lights in world space (static): native standard lights or SL light shaders.
    pub lights: Vec<Light>,
    /// The objects.
    pub objects: Vec<Object>,
    /// Frames in the animation.
    pub frames: u32,
    /// Frames per second (time of frame f is f / fps).
    pub fps: f32,
    /// Background colour.
    pub background: Vec3,
    /// Directories SL shaders' `texture()` names resolve in, searched in order (nothing outside
    /// them is read; the content layer (`scenes::sl_adapter::texture`) resolves them).
    pub texture_path: Vec<PathBuf>,
}

impl Scene {
    /// Time of frame `frame`, in seconds.
    pub fn time(&self, frame: u32) -> f32 {
        frame as f32 / self.fps
    }

    /// The report groups, in first-appearance order.
    pub fn groups(&self) -> Vec<String> {
        let mut groups: Vec<String> = Vec::new();
        for o in &self.objects {
            if !groups.contains(&o.group) {
                groups.push(o.group.clone());
            }
        }
        groups
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::BilinearPatch;

    fn fitted(along_u: f32, along_v: f32, texel: f32) -> ShadermapSettings {
        let patch = BilinearPatch::parallelogram(
            Vec3::ZERO,
            Vec3::new(along_u, 0.0, 0.0),
            Vec3::new(0.0, along_v, 0.0),
        );
        ShadermapSettings::fitted(&patch, texel, 16, (Wrap::Clamp, Wrap::Periodic))
    }

    #[test]
    fn fitted_maps_have_square_texels_at_least_as_fine_as_asked() {
        for (lu, lv, texel) in [
            (4.0, 1.0, 1.0 / 256.0),
            (0.15, 2.14, 1e-3),
            (3.0, 3.0, 0.01),
        ] {
            let s = fitted(lu, lv, texel);
            assert!(s.width.is_power_of_two() && s.height.is_power_of_two());
            // At least as fine as `texel` on both sides…
            let (tu, tv) = (lu / s.width as f32, lv / s.height as f32);
            assert!(tu <= texel && tv <= texel, "{s:?}");
            // …square within √2…
            let aspect = (tu / tv).max(tv / tu);
            assert!(
                aspect <= std::f32::consts::SQRT_2 * 1.0001,
                "{s:?}: {aspect}"
            );
            // …and no finer than needed (one step of two on the finer side at most).
            assert!(tu.min(tv) > 0.25 * texel, "{s:?}");
            assert_eq!(
                (s.tile_size, s.wrap_u, s.wrap_v),
                (16, Wrap::Clamp, Wrap::Periodic)
            );
        }
        assert_eq!(
            (
                fitted(4.0, 1.0, 1.0 / 256.0).width,
                fitted(4.0, 1.0, 1.0 / 256.0).height
            ),
            (1024, 256)
        );
        // Tiny surfaces still get one tile.
        let tiny = fitted(1e-6, 1e-6, 1.0);
        assert_eq!((tiny.width, tiny.height), (16, 16));
    }
}
