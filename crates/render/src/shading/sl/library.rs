//! Finding and compiling SL shaders, and putting them in scenes.
//!
//! [`ShaderPath`]: directories searched in order — those in `SHADERMAPS_SHADER_PATH` (or given
//! explicitly, e.g. by `--shader-path`), then the standard shaders of `crates/sl/shaders`,
//! located at build time through `CARGO_MANIFEST_DIR`. Includes resolve on the same path.
//!
//! [`rings_from_sl`] builds the paper's factored rings (`rings_static.sl` + `rings_dynamic.sl`)
//! with default parameters; [`use_sl_shaders`] swaps every native phase of a scene that has an
//! SL twin — static and dynamic phases matched separately by name: the rings, bowling ball and
//! pin phases, the constant-colour static phase (`constant_static.sl`) and the `plastic`
//! dynamic phase (`plastic_dynamic.sl`, the RISpec `plastic` reading Cs from the shadermap) —
//! for the twin with the same parameters (the native
//! phases' [`sl_parameters`](crate::shading::StaticPhase::sl_parameters)), so one scene renders
//! through either implementation. Direct mode runs the same pair at every sample — what direct
//! shading means for a factored shader; that the unfactored `rings.sl` equals the pair is
//! tested in the `sl` crate (`tests/interp.rs`).

use super::{SlDynamicPhase, SlError, SlStaticPhase, SlTextures};
use crate::scene::Scene;
use crate::shading::FactoredShader;
use sl::interp::Value;
use sl::CompiledShader;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Environment variable of extra shader directories (`:`-separated, searched first).
pub const SHADER_PATH_ENV: &str = "SHADERMAPS_SHADER_PATH";

/// The standard shaders, found at build time.
pub const STANDARD_SHADERS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../sl/shaders");

/// Native static phases with an SL twin: (native phase name, SL shader name).
const SL_STATIC_EQUIVALENTS: &[(&str, &str)] = &[
    ("rings_static", "rings_static"),
    ("bowling_ball_static", "bowling_ball_static"),
    ("bowling_pin_static", "bowling_pin_static"),
    ("constant", "constant_static"),
];

/// Native dynamic phases with an SL twin: (native phase name, SL shader name).
const SL_DYNAMIC_EQUIVALENTS: &[(&str, &str)] = &[
    ("rings_dynamic", "rings_dynamic"),
    ("bowling_ball_dynamic", "bowling_ball_dynamic"),
    ("plastic", "plastic_dynamic"),
];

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

/// Replace every native phase that has an SL twin (`SL_STATIC_EQUIVALENTS`,
/// `SL_DYNAMIC_EQUIVALENTS`: static and dynamic phases are matched separately by name) by the
/// twin with the same parameters; SL static phases read textures from the scene's
/// `texture_path` through one shared [`SlTextures`]. Returns how many objects had a phase
/// replaced.
pub fn use_sl_shaders(scene: &mut Scene, path: &ShaderPath) -> Result<usize, SlError> {
    let textures = Arc::new(SlTextures::new(scene.texture_path.clone()));
    let mut compiled: HashMap<&str, Arc<CompiledShader>> = HashMap::new();
    let mut compile = |table: &[(&str, &'static str)], native: &str| {
        let Some(&(_, sl_name)) = table.iter().find(|e| e.0 == native) else {
            return Ok(None);
        };
        if let Some(c) = compiled.get(sl_name) {
            return Ok(Some(c.clone()));
        }
        let c = path.compile(sl_name)?;
        compiled.insert(sl_name, c.clone());
        Ok::<_, SlError>(Some(c))
    };
    let mut replaced = 0;
    for o in &mut scene.objects {
        let shader = &mut o.binding.shader;
        let st = compile(SL_STATIC_EQUIVALENTS, shader.static_phase.name())?;
        let dy = compile(SL_DYNAMIC_EQUIVALENTS, shader.dynamic_phase.name())?;
        if st.is_none() && dy.is_none() {
            continue;
        }
        if let Some(st) = st {
            let params = shader.static_phase.sl_parameters();
            let phase = SlStaticPhase::new(st, &params)?.with_textures(textures.clone());
            shader.static_phase = Arc::new(phase);
        }
        if let Some(dy) = dy {
            let params = shader.dynamic_phase.sl_parameters();
            shader.dynamic_phase = Arc::new(SlDynamicPhase::new(dy, &params)?);
        }
        replaced += 1;
    }
    Ok(replaced)
}
