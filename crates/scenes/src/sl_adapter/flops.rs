//! Table 2's FLOP column, measured (issue 5): an object's static phase run through its SL twin
//! ([`static_twin`](super::library::static_twin): the phase's entry in `SL_STATIC_TWINS`, compiled from the shader path, with the native
//! phase's instance parameters and the scene's textures) over the 16×16 tile at the middle of
//! level 0 of its shadermap — the finest texels, where frequency clamping admits the most
//! octaves — and the interpreter's count of executed floating-point operations per evaluation
//! ([`sl::interp::RunStats`]).

use super::library::static_twin;
use super::{ShaderPath, SlError};
use render::scene::Object;
use render::shading::StaticPhase;
use std::path::PathBuf;

/// FLOPs per evaluation of `object`'s static phase at level 0 (textures read from
/// `texture_path`, the scene's); `None` when the phase has no SL twin.
pub fn static_phase_flops(
    object: &Object,
    texture_path: &[PathBuf],
    path: &ShaderPath,
) -> Result<Option<f64>, SlError> {
    let Some(sl) = static_twin(&*object.binding.shader.static_phase, texture_path, path)? else {
        return Ok(None);
    };
    let xs = object.level0_tile(16);
    let mut out = vec![0.0f32; xs.len() * sl.channels().len()];
    Ok(Some(sl.run(&xs, &mut out)?.flops_per_evaluation()))
}
