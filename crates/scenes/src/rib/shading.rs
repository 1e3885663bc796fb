//! Shaders and lights by name, as RIB names them.
//!
//! A surface is a factored pair of SL shaders from the shader search path (the RIB's
//! `Option "searchpath" "shader"`, relative to the RIB file, then `--shader-path`, then
//! `SHADERMAPS_SHADER_PATH` and the standard shaders):
//! 1. our extension `Attribute "shadermap" "string static" ["S"] "string dynamic" ["D"]` names
//!    the pair (one of them may be left to the `Surface` name);
//! 2. the RISpec standard surfaces `plastic`, `matte`, `metal`, `constant` are
//!    `constant_static` (Cs from `Color`) with `NAME_dynamic`, and `paintedplastic` is
//!    `paintedplastic_static` with `plastic_dynamic`;
//! 3. otherwise `NAME_static.sl` with `NAME_dynamic.sl` when both are on the path;
//! 4. otherwise the unfactored surface `NAME.sl`, split by the compiler (`sl::factor`, the
//!    default static context: shader-space P, N, dPdu, dPdv, s, t, u, v and the parameters
//!    static), its phases named `NAME_auto_static` / `NAME_auto_dynamic`.
//!
//! A surface with no static work (it reads only dynamic inputs) and no pair is an error naming
//! the request. The `Surface` request's parameters go to whichever phase
//! declares a parameter of that name (an unknown one is an error); `Color` fills a phase's
//! `constantcolor` or `Cs` when the request does not set it. The shadermap attribute also
//! takes `"resolution" [w h]` (powers of two), `"tilesize" n` and `"binding"
//! "shadermap|direct|auto"`.
//!
//! Lights: `ambientlight`, `distantlight`, `pointlight` and `spotlight` are the standard
//! lights with RISpec's defaults, `from`/`to` taken from the light's space to the world; any
//! other name is that SL light shader from the path.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use glam::{Mat4, Vec3};
use render::light::Light;
use render::scene::{Binding, ShadermapSettings};
use render::shading::FactoredShader;
use rib::{Attributes, LightItem, ParamList, ShaderCall, Values};
use sl::interp::Value;
use sl::ir::Ty;
use sl::stdlib::{AmbientLight, DistantLight, PointLight, SpotLight, StandardLight};
use sl::CompiledShader;

use crate::error::{RibSceneError, SlError};
use crate::sl_adapter::{
    factor_surface, AutoSplit, ShaderPath, SlDynamicPhase, SlLight, SlStaticPhase, SlTextures,
};
use sl::factor::StaticContext;

/// The RISpec standard surfaces as (static, dynamic) pairs.
const STANDARD_SURFACES: &[(&str, &str, &str)] = &[
    ("plastic", "constant_static", "plastic_dynamic"),
    ("matte", "constant_static", "matte_dynamic"),
    ("metal", "constant_static", "metal_dynamic"),
    ("constant", "constant_static", "constant_dynamic"),
    ("paintedplastic", "paintedplastic_static", "plastic_dynamic"),
];

/// The shader used where no `Surface` is given (RISpec's `defaultsurface` is a headlight
/// shader; `matte` is the nearest standard one).
pub const DEFAULT_SURFACE: &str = "matte";

/// An object's shader, ready to bind, and what identifies its static inputs.
pub struct Shading {
    /// The phases.
    pub shader: FactoredShader,
    /// The static phase (also in `shader`), for counting its FLOPs.
    pub static_phase: Arc<SlStaticPhase>,
    /// The shadermap's settings (wrap modes are the geometry's to set).
    pub shadermap: ShadermapSettings,
    /// Its binding.
    pub binding: Binding,
    /// The static and dynamic shader names and parameter values, as text (identity).
    pub key: String,
}

/// Compiles shaders by name, each file once per run.
pub struct ShaderLibrary {
    extra: Vec<PathBuf>,
    compiled: HashMap<PathBuf, Arc<CompiledShader>>,
    factored: HashMap<PathBuf, Option<AutoSplit>>,
    textures: HashMap<Vec<PathBuf>, Arc<SlTextures>>,
}

impl ShaderLibrary {
    /// A library searching `extra` (`--shader-path`) after the RIB's own search path.
    pub fn new(extra: Vec<PathBuf>) -> Self {
        ShaderLibrary {
            extra,
            compiled: HashMap::new(),
            factored: HashMap::new(),
            textures: HashMap::new(),
        }
    }

    /// The search path of a frame: its `searchpath` (relative to `base`), then ours.
    fn path(&self, rib_dirs: &[PathBuf], base: &Path) -> ShaderPath {
        let mut dirs: Vec<PathBuf> = rib_dirs.iter().map(|d| base.join(d)).collect();
        dirs.extend(self.extra.iter().cloned());
        let mut path = ShaderPath::default();
        path.dirs.splice(0..0, dirs);
        path
    }

    fn compile(&mut self, path: &ShaderPath, name: &str) -> Result<Arc<CompiledShader>, SlError> {
        let file = path.find(&format!("{name}.sl"))?;
        if let Some(c) = self.compiled.get(&file) {
            return Ok(c.clone());
        }
        let c = crate::sl_adapter::library::compile_file(&file, &path.dirs)?;
        self.compiled.insert(file, c.clone());
        Ok(c)
    }

    /// The unfactored surface `name` split by the compiler (`sl::factor`, default static
    /// context), each once per run; `None` when it has no static work.
    fn factored(&mut self, path: &ShaderPath, name: &str) -> Result<Option<AutoSplit>, SlError> {
        let file = path.find(&format!("{name}.sl"))?;
        if let Some(split) = self.factored.get(&file) {
            return Ok(split.clone());
        }
        let shader = self.compile(path, name)?;
        let split = factor_surface(&shader, &StaticContext::default())?;
        self.factored.insert(file, split.clone());
        Ok(split)
    }

    /// The textures of a frame's texture search path (shared by its static phases).
    fn textures(&mut self, dirs: Vec<PathBuf>) -> Arc<SlTextures> {
        self.textures
            .entry(dirs.clone())
            .or_insert_with(|| Arc::new(SlTextures::new(dirs)))
            .clone()
    }

    /// The shader of a primitive with `attributes`, in a frame whose shader and texture
    /// search paths are `shader_dirs`, `texture_dirs` (relative to `base`).
    pub fn shading(
        &mut self,
        attributes: &Attributes,
        shader_dirs: &[PathBuf],
        texture_dirs: &[PathBuf],
        base: &Path,
        at: &rib::Location,
    ) -> Result<Shading, RibSceneError> {
        let default_call;
        let call = match &attributes.surface {
            Some(c) => c,
            None => {
                default_call = ShaderCall {
                    name: DEFAULT_SURFACE.into(),
                    params: ParamList::default(),
                    at: at.clone(),
                };
                &default_call
            }
        };
        let sm = &attributes.shadermap;
        let (mut st, mut dy) = match (sm.string("static"), sm.string("dynamic")) {
            (Some(s), Some(d)) => (s.to_string(), d.to_string()),
            (Some(s), None) => (s.to_string(), call.name.clone()),
            (None, Some(d)) => (call.name.clone(), d.to_string()),
            (None, None) => match STANDARD_SURFACES.iter().find(|(n, _, _)| *n == call.name) {
                Some((_, s, d)) => (s.to_string(), d.to_string()),
                None => (
                    format!("{}_static", call.name),
                    format!("{}_dynamic", call.name),
                ),
            },
        };
        let path = self.path(shader_dirs, base);
        let shader_err = |source: SlError| RibSceneError::Shader {
            at: call.at.clone(),
            source,
        };
        let (static_shader, dynamic_shader) = match (
            self.compile(&path, &st),
            self.compile(&path, &dy),
        ) {
            (Ok(s), Ok(d)) => (s, d),
            (Err(SlError::NotFound { .. }), _) | (_, Err(SlError::NotFound { .. }))
                if sm.string("static").is_none()
                    && sm.string("dynamic").is_none()
                    && !STANDARD_SURFACES.iter().any(|(n, _, _)| *n == call.name) =>
            {
                let split = self.factored(&path, &call.name).map_err(shader_err)?.ok_or_else(|| {
                    RibSceneError::at(
                        &call.at,
                        format!(
                            "surface \"{}\" has no static work for a shadermap (it reads only dynamic inputs) \
                             and no factored pair ({st}.sl and {dy}.sl)",
                            call.name
                        ),
                    )
                })?;
                st = split.static_phase.ir.name.clone();
                dy = split.dynamic_phase.ir.name.clone();
                (split.static_phase, split.dynamic_phase)
            }
            (Err(e), _) | (_, Err(e)) => return Err(shader_err(e)),
        };
        let color = Vec3::from(attributes.color);
        let sp = phase_params(&static_shader, &call.params, color);
        let dp = phase_params(&dynamic_shader, &call.params, color);
        let (sp, dp) = (
            sp.map_err(|m| RibSceneError::at(&call.at, m))?,
            dp.map_err(|m| RibSceneError::at(&call.at, m))?,
        );
        for p in &call.params.0 {
            if !sp.iter().chain(&dp).any(|(n, _)| n == &p.name) {
                return Err(RibSceneError::at(
                    &p.at,
                    format!("\"{}\" is a parameter of neither {st} nor {dy}", p.name),
                ));
            }
        }
        let textures = self.textures(texture_dirs.iter().map(|d| base.join(d)).collect());
        let sp_ref = as_refs(&sp);
        let dp_ref = as_refs(&dp);
        let static_phase = Arc::new(
            SlStaticPhase::new(static_shader, &sp_ref)
                .map_err(shader_err)?
                .with_textures(textures),
        );
        let dynamic_phase = SlDynamicPhase::new(dynamic_shader, &dp_ref).map_err(shader_err)?;
        let (shadermap, binding) =
            shadermap_settings(sm).map_err(|m| RibSceneError::at(&call.at, m))?;
        let key = format!("{st}{sp:?}|{dy}{dp:?}|{shadermap:?}|{binding:?}");
        Ok(Shading {
            shader: FactoredShader {
                static_phase: static_phase.clone(),
                dynamic_phase: Arc::new(dynamic_phase),
            },
            static_phase,
            shadermap,
            binding,
            key,
        })
    }

    /// The lights of a world.
    pub fn lights(
        &mut self,
        lights: &[LightItem],
        shader_dirs: &[PathBuf],
        base: &Path,
    ) -> Result<Vec<Light>, RibSceneError> {
        let mut out = Vec::with_capacity(lights.len());
        for l in lights {
            let p = &l.shader.params;
            let m = l.world_from_light;
            let float =
                |name: &str, d: f32| p.floats(name).and_then(|v| v.first().copied()).unwrap_or(d);
            let triple = |name: &str, d: Vec3| {
                p.floats(name)
                    .filter(|v| v.len() == 3)
                    .map_or(d, |v| Vec3::new(v[0], v[1], v[2]))
            };
            let point = |name: &str, d: Vec3| m.transform_point3(triple(name, d));
            let (intensity, lightcolor) =
                (float("intensity", 1.0), triple("lightcolor", Vec3::ONE));
            let standard = match l.shader.name.as_str() {
                "ambientlight" => Some(StandardLight::Ambient(AmbientLight {
                    intensity,
                    lightcolor,
                })),
                "distantlight" => Some(StandardLight::Distant(DistantLight {
                    intensity,
                    lightcolor,
                    from: point("from", Vec3::ZERO),
                    to: point("to", Vec3::Z),
                })),
                "pointlight" => Some(StandardLight::Point(PointLight {
                    intensity,
                    lightcolor,
                    from: point("from", Vec3::ZERO),
                })),
                "spotlight" => Some(StandardLight::Spot(SpotLight {
                    intensity,
                    lightcolor,
                    from: point("from", Vec3::ZERO),
                    to: point("to", Vec3::Z),
                    coneangle: float("coneangle", 30f32.to_radians()),
                    conedeltaangle: float("conedeltaangle", 5f32.to_radians()),
                    beamdistribution: float("beamdistribution", 2.0),
                })),
                _ => None,
            };
            if let Some(s) = standard {
                for q in &p.0 {
                    if !matches!(
                        q.name.as_str(),
                        "intensity"
                            | "lightcolor"
                            | "from"
                            | "to"
                            | "coneangle"
                            | "conedeltaangle"
                            | "beamdistribution"
                    ) {
                        return Err(RibSceneError::at(
                            &q.at,
                            format!("\"{}\" is not a parameter of {}", q.name, l.shader.name),
                        ));
                    }
                }
                out.push(Light::Standard(s));
                continue;
            }
            let path = self.path(shader_dirs, base);
            let shader_err = |source: SlError| RibSceneError::Shader {
                at: l.shader.at.clone(),
                source,
            };
            let shader = self.compile(&path, &l.shader.name).map_err(shader_err)?;
            let params = phase_params(&shader, p, Vec3::ONE)
                .map_err(|m| RibSceneError::at(&l.shader.at, m))?;
            let refs: Vec<(&str, Value)> = params
                .iter()
                .map(|(n, v)| (n.as_str(), v.clone()))
                .collect();
            out.push(Light::Shader(Arc::new(
                SlLight::new(shader, &refs).map_err(shader_err)?,
            )));
        }
        Ok(out)
    }
}

/// The values of `params` that `shader` declares, typed as it declares them; `color` for its
/// `constantcolor` or `Cs` when `params` does not set them.
fn phase_params(
    shader: &CompiledShader,
    params: &ParamList,
    color: Vec3,
) -> Result<Vec<(String, Value)>, String> {
    let mut out = Vec::new();
    for p in &shader.ir.params {
        let Some(local) = shader.ir.locals.get(p.local) else {
            continue;
        };
        if p.output || local.array.is_some() {
            continue;
        }
        let name = &local.name;
        let Some(given) = params.get(name) else {
            if matches!(name.as_str(), "constantcolor" | "Cs") && local.ty == Ty::Color {
                out.push((name.clone(), Value::Triple(color)));
            }
            continue;
        };
        let bad = |what: &str| {
            format!(
                "parameter \"{name}\" of {} is {what}, given {} values",
                shader.ir.name,
                given.values.len()
            )
        };
        let value = match (&given.values, local.ty) {
            (Values::Floats(v), Ty::Float) if v.len() == 1 => Value::Float(v[0]),
            (Values::Floats(v), Ty::Color | Ty::Point | Ty::Vector | Ty::Normal)
                if v.len() == 3 =>
            {
                Value::Triple(Vec3::new(v[0], v[1], v[2]))
            }
            (Values::Floats(v), Ty::Matrix) if v.len() == 16 => {
                Value::Matrix(Mat4::from_cols_slice(v))
            }
            (Values::Strings(v), Ty::String) if v.len() == 1 => Value::Str(v[0].clone()),
            (_, Ty::Float) => return Err(bad("a float")),
            (_, Ty::String) => return Err(bad("a string")),
            (_, Ty::Matrix) => return Err(bad("a matrix")),
            _ => return Err(bad("a triple")),
        };
        out.push((name.clone(), value));
    }
    Ok(out)
}

/// Parameter values as the SL adapter takes them.
fn as_refs(params: &[(String, Value)]) -> Vec<(&str, Value)> {
    params
        .iter()
        .map(|(n, v)| (n.as_str(), v.clone()))
        .collect()
}

/// The shadermap attribute's resolution, tile size and binding.
fn shadermap_settings(sm: &ParamList) -> Result<(ShadermapSettings, Binding), String> {
    let mut s = ShadermapSettings::default();
    if let Some(r) = sm.floats("resolution") {
        let side = |x: f32| {
            (x >= 1.0
                && x <= (1u32 << 20) as f32
                && x.fract() == 0.0
                && (x as u32).is_power_of_two())
            .then_some(x as u32)
        };
        match r {
            [w, h] => match (side(*w), side(*h)) {
                (Some(w), Some(h)) => (s.width, s.height) = (w, h),
                _ => {
                    return Err(format!(
                        "shadermap resolution {w}×{h}: sides must be powers of two up to 2^20"
                    ))
                }
            },
            _ => return Err("shadermap resolution takes two numbers".into()),
        }
    }
    if let Some(t) = sm.floats("tilesize") {
        match t {
            [t] if [8.0, 16.0, 32.0, 64.0].contains(t) => s.tile_size = *t as u32,
            _ => return Err("shadermap tilesize must be 8, 16, 32 or 64".into()),
        }
    }
    let binding = match sm.string("binding") {
        None | Some("shadermap") => Binding::Shadermap,
        Some("direct") => Binding::Direct,
        Some("auto") => Binding::Auto,
        Some(other) => {
            return Err(format!(
                "shadermap binding {other:?}: shadermap, direct or auto"
            ))
        }
    };
    Ok((s, binding))
}
