//! `--shaders sl-auto`: every object whose native (static, dynamic) pair has an unfactored SL
//! original is shaded by that original, factored automatically by `sl::factor` — the
//! compiler's split instead of the hand-written twins.
//!
//! [`SL_AUTO_ORIGINALS`] maps the native pair to the original and the context its split
//! needs: the three filter widths written on current-space `dPdu`, `dPdv` take them as static
//! (their hand splits assume the same: shader space up to a rotation), and the bowling ball's
//! cut may recompute its colour spline (61 FLOPs) per sample, as its hand split does — the
//! default budget would store the colour instead, which filters differently (paper §3.5).
//! Both phases take the native phases' parameters that the original declares.
//!
//! A pair with no original, or whose original has no static work for the shadermap (the
//! RISpec `plastic`, `matte`, `metal` read the `Cs` attribute, which is not a static input),
//! keeps the hand-factored SL twins of [`use_sl_shaders`]. So does the painting
//! (`paintedplastic_static` + `plastic`): the standard `paintedplastic.sl` colours the texture
//! with the `Cs` and `Os` attributes and reads it over the (s, t) grid's footprint, while the
//! scenes' painting takes its colour from a parameter and the texel's (u, v) footprint —
//! the same shader only on the test grid of `crates/scenes/tests/sl_painted.rs`, not in a
//! scene, where the renderer passes no `Cs`. Generated phases are named
//! `NAME_auto_static` / `NAME_auto_dynamic`, so the twin tables never match them.

use super::library::use_sl_shaders;
use super::{ShaderPath, SlDynamicPhase, SlError, SlStaticPhase, SlTextures};
use render::scene::Scene;
use sl::factor::{factor, StaticContext};
use sl::interp::Value;
use sl::ir::Global;
use sl::CompiledShader;
use std::collections::HashMap;
use std::sync::Arc;

/// One native pair's unfactored original and the context of its split.
#[derive(Debug, Clone, Copy)]
pub struct AutoOriginal {
    /// Native static phase name.
    pub native_static: &'static str,
    /// Native dynamic phase name.
    pub native_dynamic: &'static str,
    /// The unfactored surface shader (file stem on the shader path).
    pub original: &'static str,
    /// Current-space globals taken as static.
    pub static_globals: &'static [Global],
    /// The cut's recompute budget (FLOPs per value).
    pub recompute_flops: u64,
}

const FILTER_WIDTH: &[Global] = &[Global::DPdu, Global::DPdv];
const BUDGET: u64 = sl::factor::cut::RECOMPUTE_FLOPS;

const fn original(
    native_static: &'static str,
    native_dynamic: &'static str,
    original: &'static str,
    static_globals: &'static [Global],
    recompute_flops: u64,
) -> AutoOriginal {
    AutoOriginal {
        native_static,
        native_dynamic,
        original,
        static_globals,
        recompute_flops,
    }
}

/// Native (static, dynamic) pair → its unfactored SL original.
pub const SL_AUTO_ORIGINALS: &[AutoOriginal] = &[
    original("rings_static", "rings_dynamic", "rings", &[], BUDGET),
    original(
        "oakplank_static",
        "glossy",
        "oakplank",
        FILTER_WIDTH,
        BUDGET,
    ),
    original("marble_static", "glossy", "marble", FILTER_WIDTH, BUDGET),
    original("tiles_static", "glossy", "tiles", FILTER_WIDTH, BUDGET),
    original(
        "bowling_ball_static",
        "bowling_ball_dynamic",
        "bowling_ball",
        &[],
        64,
    ),
    original("bowling_pin_static", "plastic", "bowling_pin", &[], BUDGET),
    original("constant", "plastic", "plastic", &[], BUDGET),
    original("constant", "matte", "matte", &[], BUDGET),
    original("constant", "metal", "metal", &[], BUDGET),
];

/// What [`use_auto_factored_shaders`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct AutoFactored {
    /// Objects shaded by an automatically factored original.
    pub factored: usize,
    /// Phases swapped for hand-factored SL twins instead.
    pub twins: usize,
}

/// The generated phases of an unfactored surface, compiled once.
#[derive(Debug, Clone)]
pub struct AutoSplit {
    /// The generated `shadermap_shader` (`NAME_auto_static`).
    pub static_phase: Arc<CompiledShader>,
    /// The generated `surface` reading it (`NAME_auto_dynamic`).
    pub dynamic_phase: Arc<CompiledShader>,
}

fn split(path: &ShaderPath, o: &AutoOriginal) -> Result<Option<AutoSplit>, SlError> {
    let shader = path.compile(o.original)?;
    let mut ctx = StaticContext {
        recompute_flops: o.recompute_flops,
        ..StaticContext::default()
    };
    ctx.static_globals.extend_from_slice(o.static_globals);
    factor_surface(&shader, &ctx)
}

/// The unfactored surface `shader` split by the compiler in `ctx`: its generated
/// `shadermap_shader` and `surface` phases, named `NAME_auto_static` / `NAME_auto_dynamic`, or
/// `None` when it has no static work for a shadermap.
pub fn factor_surface(
    shader: &CompiledShader,
    ctx: &StaticContext,
) -> Result<Option<AutoSplit>, SlError> {
    let f = factor(shader, ctx)?;
    let Some(mut static_phase) = f.static_phase else {
        return Ok(None);
    };
    let mut dynamic_phase = f.dynamic_phase;
    static_phase.ir.name = format!("{}_auto_static", shader.ir.name);
    dynamic_phase.ir.name = format!("{}_auto_dynamic", shader.ir.name);
    Ok(Some(AutoSplit {
        static_phase: Arc::new(static_phase),
        dynamic_phase: Arc::new(dynamic_phase),
    }))
}

/// The parameters `shader` declares among `given` (first of each name).
fn declared(
    shader: &CompiledShader,
    given: &[(&'static str, Value)],
) -> Vec<(&'static str, Value)> {
    let mut out: Vec<(&'static str, Value)> = Vec::new();
    for (name, v) in given {
        if shader.ir.param(name).is_some() && !out.iter().any(|(n, _)| n == name) {
            out.push((name, v.clone()));
        }
    }
    out
}

/// Shade every object whose native pair is in [`SL_AUTO_ORIGINALS`] (and whose original has
/// static work) with its automatically factored original; every other phase with an SL twin
/// gets the twin ([`use_sl_shaders`], lights included).
pub fn use_auto_factored_shaders(
    scene: &mut Scene,
    path: &ShaderPath,
) -> Result<AutoFactored, SlError> {
    let textures = Arc::new(SlTextures::new(scene.texture_path.clone()));
    let mut splits: HashMap<&'static str, Option<AutoSplit>> = HashMap::new();
    let mut factored = 0;
    for o in &mut scene.objects {
        let shader = &mut o.binding.shader;
        let (s, d) = (shader.static_phase.name(), shader.dynamic_phase.name());
        let Some(entry) = SL_AUTO_ORIGINALS
            .iter()
            .find(|a| a.native_static == s && a.native_dynamic == d)
        else {
            continue;
        };
        if !splits.contains_key(entry.original) {
            splits.insert(entry.original, split(path, entry)?);
        }
        let Some(Some(sp)) = splits.get(entry.original) else {
            continue;
        };
        let mut params = shader.static_phase.sl_parameters();
        params.extend(shader.dynamic_phase.sl_parameters());
        let st = SlStaticPhase::new(
            sp.static_phase.clone(),
            &declared(&sp.static_phase, &params),
        )?
        .with_textures(textures.clone());
        let dy = SlDynamicPhase::new(
            sp.dynamic_phase.clone(),
            &declared(&sp.dynamic_phase, &params),
        )?;
        shader.static_phase = Arc::new(st);
        shader.dynamic_phase = Arc::new(dy);
        factored += 1;
    }
    let twins = use_sl_shaders(scene, path)?;
    Ok(AutoFactored { factored, twins })
}
