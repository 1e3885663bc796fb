//! Finding and compiling SL shaders, and putting them in scenes.
//!
//! [`ShaderPath`]: directories searched in order — those in `SHADERMAPS_SHADER_PATH` (or given
//! explicitly, e.g. by `--shader-path`), then the standard shaders of `crates/sl/shaders`,
//! located at build time through `CARGO_MANIFEST_DIR`. Includes resolve on the same path.
//!
//! [`rings_from_sl`] builds the paper's factored rings (`rings_static.sl` + `rings_dynamic.sl`)
//! with default parameters; [`use_sl_shaders`] swaps every object of a scene whose native phases
//! are `rings_static` + `rings_dynamic` or `bowling_ball_static` + `bowling_ball_dynamic` for the
//! SL pair of the same names with the same parameters (the native
//! phases' [`sl_parameters`](crate::shading::StaticPhase::sl_parameters)), so one scene renders
//! through either implementation, and every standard light for the RISpec standard light shader
//! of its kind ([`use_sl_lights`]). Direct mode runs the same pair at every sample — what direct
//! shading means for a factored shader; that the unfactored `rings.sl` equals the pair is
//! tested in the `sl` crate (`tests/interp.rs`).

use super::{use_sl_lights, SlDynamicPhase, SlError, SlStaticPhase};
use crate::scene::Scene;
use crate::shading::FactoredShader;
use sl::interp::Value;
use sl::CompiledShader;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Environment variable of extra shader directories (`:`-separated, searched first).
pub const SHADER_PATH_ENV: &str = "SHADERMAPS_SHADER_PATH";

/// The standard shaders, found at build time.
pub const STANDARD_SHADERS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../sl/shaders");

/// Native (static, dynamic) phase names that have an SL equivalent of the same names.
const SL_EQUIVALENTS: &[(&str, &str)] = &[
    ("rings_static", "rings_dynamic"),
    ("bowling_ball_static", "bowling_ball_dynamic"),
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

/// Replace every object's native shader that has an SL equivalent (`rings_static` +
/// `rings_dynamic`, `bowling_ball_static` + `bowling_ball_dynamic`) by the SL pair with the same parameters; returns how many were replaced.
/// Every standard light becomes the standard light shader of its kind too ([`use_sl_lights`]).
pub fn use_sl_shaders(scene: &mut Scene, path: &ShaderPath) -> Result<usize, SlError> {
    use_sl_lights(scene, path)?;
    let mut compiled: Vec<Option<(Arc<CompiledShader>, Arc<CompiledShader>)>> =
        vec![None; SL_EQUIVALENTS.len()];
    let mut replaced = 0;
    for o in &mut scene.objects {
        let shader = &o.binding.shader;
        let names = (shader.static_phase.name(), shader.dynamic_phase.name());
        let Some(k) = SL_EQUIVALENTS.iter().position(|&e| e == names) else {
            continue;
        };
        let (st, dy) = match &compiled[k] {
            Some(pair) => pair.clone(),
            None => {
                let (s, d) = SL_EQUIVALENTS[k];
                let pair = (path.compile(s)?, path.compile(d)?);
                compiled[k] = Some(pair.clone());
                pair
            }
        };
        let sp = shader.static_phase.sl_parameters();
        let dp = shader.dynamic_phase.sl_parameters();
        o.binding.shader = sl_factored(st, &sp, dy, &dp)?;
        replaced += 1;
    }
    Ok(replaced)
}
