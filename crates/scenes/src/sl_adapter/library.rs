//! Finding and compiling SL shaders, and putting them in scenes.
//!
//! [`ShaderPath`]: directories searched in order — those in `SHADERMAPS_SHADER_PATH` (or given
//! explicitly, e.g. by `--shader-path`), then the standard shaders of `crates/sl/shaders`,
//! located at build time through `CARGO_MANIFEST_DIR`. Includes resolve on the same path.
//!
//! [`rings_from_sl`] builds the paper's factored rings (`rings_static.sl` + `rings_dynamic.sl`)
//! with default parameters; [`use_sl_shaders`] swaps every native phase of a scene that has an
//! SL twin for that twin with the same parameters (the native phases'
//! [`sl_parameters`](render::shading::StaticPhase::sl_parameters)), so one scene renders through
//! either implementation, and every standard light for the RISpec standard light shader of its
//! kind ([`use_sl_lights`]). Direct mode runs the same pair at every sample — what direct shading
//! means for a factored shader; that the unfactored originals (`rings.sl`, `oakplank.sl`,
//! `marble.sl`, `tiles.sl`, `bowling_ball.sl`, `bowling_pin.sl`) equal their pairs is tested
//! (`crates/sl/tests/interp.rs`, `crates/render/tests/sl_pin.rs`). The `plastic`, `matte`,
//! `metal` and `constant` dynamic phases' twins are the RISpec standard shaders themselves
//! reading Cs from the shadermap (`plastic_dynamic.sl` and `plastic.sl` share `plastic.h`,
//! likewise `matte.h`, `metal.h`, `constant.h`). SL static phases read textures from the scene's `texture_path` through one
//! shared [`SlTextures`].
//!
//! Decision: twins are matched **per phase**, by the native phase's own name, in two tables
//! ([`SL_STATIC_TWINS`], [`SL_DYNAMIC_TWINS`]), not by (static, dynamic) pairs: the animations
//! combine static and dynamic phases freely (one `glossy` dynamic phase lights the wood, the
//! tiles and the marble), so a pair table would need every combination. A phase without a twin
//! stays native, beside an SL partner if it has one: both sides of the boundary speak only
//! channel counts, which the renderer checks when it builds the scene's shadermaps.

use super::{use_sl_lights, SlDynamicPhase, SlError, SlStaticPhase, SlTextures};
use render::scene::Scene;
use render::shading::{FactoredShader, StaticPhase};
use sl::interp::Value;
use sl::CompiledShader;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Environment variable of extra shader directories (`:`-separated, searched first).
pub const SHADER_PATH_ENV: &str = "SHADERMAPS_SHADER_PATH";

/// The standard shaders, found at build time.
pub const STANDARD_SHADERS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../sl/shaders");

/// Native static phase name → the SL `shadermap_shader` (file stem on the path) twin of it.
pub const SL_STATIC_TWINS: &[(&str, &str)] = &[
    ("rings_static", "rings_static"),
    ("bowling_ball_static", "bowling_ball_static"),
    ("oakplank_static", "oakplank_static"),
    ("marble_static", "marble_static"),
    ("tiles_static", "tiles_static"),
    ("bowling_pin_static", "bowling_pin_static"),
    ("constant", "constant_static"),
    ("marble_colour_static", "marble_colour_static"),
    ("checker", "checker_static"),
    ("paintedplastic_static", "paintedplastic_static"),
];

/// Native dynamic phase name → the SL `surface` shader twin of it.
pub const SL_DYNAMIC_TWINS: &[(&str, &str)] = &[
    ("rings_dynamic", "rings_dynamic"),
    ("bowling_ball_dynamic", "bowling_ball_dynamic"),
    ("glossy", "glossy_dynamic"),
    ("plastic", "plastic_dynamic"),
    ("matte", "matte_dynamic"),
    ("metal", "metal_dynamic"),
    ("constant", "constant_dynamic"),
];

/// The SL twin (file stem) of the native phase called `native` in `table` ([`SL_STATIC_TWINS`]
/// or [`SL_DYNAMIC_TWINS`]).
pub fn twin_in(table: &[(&str, &'static str)], native: &str) -> Option<&'static str> {
    table.iter().find(|(n, _)| *n == native).map(|&(_, t)| t)
}

/// The SL twin of the native static phase `native` ([`SL_STATIC_TWINS`]) compiled from `path`
/// with the native's parameters, reading textures from `texture_path`; `None` without a twin.
pub fn static_twin(
    native: &dyn StaticPhase,
    texture_path: &[PathBuf],
    path: &ShaderPath,
) -> Result<Option<SlStaticPhase>, SlError> {
    let Some(twin) = twin_in(SL_STATIC_TWINS, native.name()) else {
        return Ok(None);
    };
    let textures = Arc::new(SlTextures::new(texture_path.to_vec()));
    let phase = SlStaticPhase::new(path.compile(twin)?, &native.sl_parameters())?;
    Ok(Some(phase.with_textures(textures)))
}

/// Directories searched for `NAME.sl`, in order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ShaderPath {
    /// The directories.
    pub dirs: Vec<PathBuf>,
}

impl Default for ShaderPath {
    /// `SHADERMAPS_SHADER_PATH`, then the standard shaders.
    fn default() -> Self {
        let extra = std::env::var_os(SHADER_PATH_ENV)
            .map(|p| std::env::split_paths(&p).collect())
            .unwrap_or_default();
        ShaderPath::with_dirs(extra)
    }
}

impl ShaderPath {
    /// `dirs` (searched first), then the standard shaders.
    pub fn with_dirs(mut dirs: Vec<PathBuf>) -> Self {
        dirs.retain(|d| !d.as_os_str().is_empty());
        dirs.push(PathBuf::from(STANDARD_SHADERS));
        ShaderPath { dirs }
    }

    /// The first `file` (e.g. `rings_static.sl`) on the path.
    pub fn find(&self, file: &str) -> Result<PathBuf, SlError> {
        self.dirs
            .iter()
            .map(|d| d.join(file))
            .find(|p| p.is_file())
            .ok_or_else(|| SlError::NotFound {
                file: file.into(),
                searched: self
                    .dirs
                    .iter()
                    .map(|d| d.display().to_string())
                    .collect::<Vec<_>>()
                    .join(":"),
            })
    }

    /// Compile `NAME.sl` from the path.
    pub fn compile(&self, name: &str) -> Result<Arc<CompiledShader>, SlError> {
        compile_file(&self.find(&format!("{name}.sl"))?, &self.dirs)
    }
}

/// Compile one file, includes resolved in `include_dirs`.
pub fn compile_file(path: &Path, include_dirs: &[PathBuf]) -> Result<Arc<CompiledShader>, SlError> {
    sl::compile(sl::Input::Path(path), include_dirs)
        .map(Arc::new)
        .map_err(|d| SlError::Compile {
            path: path.to_owned(),
            diagnostics: d.render_to_string(),
        })
}

/// An SL factored shader from compiled phases and their parameter overrides.
pub fn sl_factored(
    static_shader: Arc<CompiledShader>,
    static_params: &[(&str, Value)],
    dynamic_shader: Arc<CompiledShader>,
    dynamic_params: &[(&str, Value)],
) -> Result<FactoredShader, SlError> {
    Ok(FactoredShader {
        static_phase: Arc::new(SlStaticPhase::new(static_shader, static_params)?),
        dynamic_phase: Arc::new(SlDynamicPhase::new(dynamic_shader, dynamic_params)?),
    })
}

/// The paper's factored rings in SL (`rings_static.sl` + `rings_dynamic.sl`), default parameters.
pub fn rings_from_sl(path: &ShaderPath) -> Result<FactoredShader, SlError> {
    sl_factored(
        path.compile("rings_static")?,
        &[],
        path.compile("rings_dynamic")?,
        &[],
    )
}

/// Replace every native phase of the scene's objects that has an SL twin ([`SL_STATIC_TWINS`],
/// [`SL_DYNAMIC_TWINS`]) by the twin with the same parameters, each shader compiled once;
/// returns how many phases were replaced. Every standard light becomes the standard light
/// shader of its kind too ([`use_sl_lights`]).
pub fn use_sl_shaders(scene: &mut Scene, path: &ShaderPath) -> Result<usize, SlError> {
    use_sl_lights(scene, path)?;
    let textures = Arc::new(SlTextures::new(scene.texture_path.clone()));
    let mut compiled: HashMap<&'static str, Arc<CompiledShader>> = HashMap::new();
    let mut twin = |table: &[(&str, &'static str)], native: &str| -> Result<_, SlError> {
        let Some(file) = twin_in(table, native) else {
            return Ok(None);
        };
        if let Some(c) = compiled.get(file) {
            return Ok(Some(c.clone()));
        }
        let c = path.compile(file)?;
        compiled.insert(file, c.clone());
        Ok(Some(c))
    };
    let mut replaced = 0;
    for o in &mut scene.objects {
        let shader = &mut o.binding.shader;
        if let Some(c) = twin(SL_STATIC_TWINS, shader.static_phase.name())? {
            let params = shader.static_phase.sl_parameters();
            let phase = SlStaticPhase::new(c, &params)?.with_textures(textures.clone());
            shader.static_phase = Arc::new(phase);
            replaced += 1;
        }
        if let Some(c) = twin(SL_DYNAMIC_TWINS, shader.dynamic_phase.name())? {
            let params = shader.dynamic_phase.sl_parameters();
            shader.dynamic_phase = Arc::new(SlDynamicPhase::new(c, &params)?);
            replaced += 1;
        }
    }
    Ok(replaced)
}
