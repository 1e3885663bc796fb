//! Table 2's FLOP column, measured (issue 5): an object's static phase run through its SL twin
//! ([`static_twin`](super::library::static_twin): the phase's entry in `SL_STATIC_TWINS`, compiled from the shader path, with the native
//! phase's instance parameters and the scene's textures) over the 16×16 tile at the middle of
//! level 0 of its shadermap — the finest texels, where frequency clamping admits the most
//! octaves — and the interpreter's count of executed floating-point operations per evaluation
//! ([`sl::interp::RunStats`]), plus the texture filtering the host did for it (its trilinear
//! probes at their FLOP-equivalent cost per channel, as the auto binding weighs them: `texture()` is the host's work, uncounted by the
//! interpreter, and the pin's label and scratches are most of the pin's cost).

use super::library::static_twin;
use super::{ShaderPath, SlError, SlStaticPhase};
use render::scene::{Object, Scene};
use render::shading::StaticPhase;
use std::path::PathBuf;
use std::sync::Arc;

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
    sl_phase_flops(&sl, object).map(Some)
}

/// FLOPs per evaluation of the SL static phase `sl` over `object`'s level-0 middle tile (as
/// [`static_phase_flops`] measures a twin; RIB objects' phases are SL already).
pub fn sl_phase_flops(sl: &SlStaticPhase, object: &Object) -> Result<f64, SlError> {
    let xs = object.level0_tile(16);
    let mut out = vec![0.0f32; xs.len() * sl.channels().len()];
    let run = sl.run(&xs, &mut out)?;
    let filtering = sl.textures().map_or(0.0, |t| t.filtering_flops());
    Ok(run.flops_per_evaluation() + filtering / run.evaluations.max(1) as f64)
}

/// Fill in every object's unknown [`static_flops`](render::scene::ShaderBinding::static_flops)
/// with [`static_phase_flops`] (what the auto binding weighs), counting each distinct static
/// phase once (the 32 teapot patches share one). Count before swapping phases for their SL
/// twins, so native and SL renders decide alike.
pub fn count_static_flops(scene: &mut Scene, path: &ShaderPath) -> Result<(), SlError> {
    let mut counted: Vec<(Arc<dyn StaticPhase>, Option<f64>)> = Vec::new();
    for k in 0..scene.objects.len() {
        let o = &scene.objects[k];
        if o.binding.static_flops.is_some() {
            continue;
        }
        let phase = &o.binding.shader.static_phase;
        let flops = match counted.iter().find(|(p, _)| Arc::ptr_eq(p, phase)) {
            Some(&(_, f)) => f,
            None => {
                let f = static_phase_flops(o, &scene.texture_path, path)?;
                counted.push((phase.clone(), f));
                f
            }
        };
        scene.objects[k].binding.static_flops = flops;
    }
    Ok(())
}
