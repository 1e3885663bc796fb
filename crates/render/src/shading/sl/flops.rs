//! Table 2's FLOP column, measured (issue 5): an object's static phase run through its SL twin
//! (the `.sl` file of the same name on the shader path, with the native phase's instance
//! parameters) over the 16×16 tile at the middle of level 0 of its shadermap — the finest
//! texels, where frequency clamping admits the most octaves — and the interpreter's count of
//! executed floating-point operations per evaluation ([`sl::interp::RunStats`]).

use super::{ShaderPath, SlError, SlStaticPhase};
use crate::scene::Object;
use crate::shading::StaticPhase;

/// FLOPs per evaluation of `object`'s static phase at level 0; `None` when the phase has no SL
/// twin on `path`.
pub fn static_phase_flops(object: &Object, path: &ShaderPath) -> Result<Option<f64>, SlError> {
    let phase = &object.binding.shader.static_phase;
    if path.find(&format!("{}.sl", phase.name())).is_err() {
        return Ok(None);
    }
    let sl = SlStaticPhase::new(path.compile(phase.name())?, &phase.sl_parameters())?;
    let xs = object.level0_tile(16);
    let mut out = vec![0.0f32; xs.len() * sl.channels().len()];
    Ok(Some(sl.run(&xs, &mut out)?.flops_per_evaluation()))
}
