//! Automatic factoring: an ordinary `surface` shader split by the compiler into a static phase
//! (a `shadermap_shader`) and a dynamic phase (a `surface` reading a shadermap), with no hand
//! split and a generated channel layout — the paper's future work ("a compiler could perform
//! the factoring", §5; the hand-factored rings of Appendix A is what it automates).
//!
//! Stages, one per file:
//! - [`staticness`]: which values are static in a [`StaticContext`] (forward analysis).
//! - [`cut`]: which static values cross the boundary as channels, which are recomputed.
//! - [`codegen`]: both phases as verified IR (expressions built by `builder`, statements
//!   walked by [`walk`]); [`liveness`]: dead-store removal for both.
//! - [`report`]: the split as text (`shadermaps sl factor`).
//!
//! [`factor`] runs them and says whether a shadermap is worth having ([`Verdict`]): a shader
//! with no static value the dynamic phase reads gets none; one whose static phase costs less
//! than [`WORTH_FLOPS`] per texel and reads no texture (a lookup is the host's filtering work,
//! which the FLOP estimate does not see) is reported as not worth one.
//!
//! # Filtering and the split (paper §3.5)
//! The renderer reconstructs a stored channel with FELINE: a weighted average of texels over
//! the sample's footprint. Averaging is exact only for values the rest of the shader uses
//! linearly; a value used nonlinearly (`specular(…)^roughness`, a colour fed to `pow`, a
//! threshold) is filtered *before* the nonlinear step, which the unfactored shader would have
//! applied per sample — a blur of the input instead of the output, the paper's "linear
//! filtering of nonlinear values". The hand splits accept this (rings stores `dist`, which
//! scales the highlight linearly). The automatic split stores each value at the last static
//! point before the dynamic code reads it, so every nonlinear *static* operation is applied
//! before filtering, per texel, like the hand splits. Conditions are never stored: a boolean
//! filtered between texels means nothing, so a static condition read by the dynamic phase is
//! recomputed there from its stored operands (the filtered operand, then the threshold — the
//! boundary moves a little with the filter, but stays a boundary), and a value assigned in a
//! static branch is stored as the value it selects (texels the branch does not reach hold the
//! value of the other branch, or zero, and neighbouring texels average across the edge). At a
//! texel centre with a point filter every channel is exact: the factored shader then equals the
//! unfactored one (property-tested in `tests/factor.rs`).
//!
//! Decision: raw current-space `P`, `N`, `dPdu`, `dPdv` are dynamic (the dynamic phase runs in
//! world space); their shader-space forms `transform("shader", P)` etc. are the static inputs.
//! [`StaticContext::static_globals`] may add the current-space ones (`--static dPdu`), an
//! assertion that the shader's use of them is the same in shader space (e.g. the length of a
//! cross product under a rotation): the filter widths of `oakplank`, `marble` and `tiles` are
//! written that way, and their hand splits make the same assumption.

mod builder;
pub mod codegen;
pub mod cut;
pub mod liveness;
pub mod report;
pub mod staticness;
pub mod walk;

use std::sync::Arc;

use thiserror::Error;

use crate::diag::Diagnostics;
use crate::ir::{verify, Builtin, Expr, Shader, ShaderKind};
use crate::CompiledShader;

pub use codegen::{BoundaryChannel, Source};
pub use staticness::{builtin_staticness, BuiltinStaticness, StaticContext, Staticness};

/// A static phase estimated below this many FLOPs per texel is not worth a shadermap.
pub const WORTH_FLOPS: u64 = 16;

/// The shadermap name both generated phases use (a phase uses exactly one map).
pub const MAP_NAME: &str = "factored";

/// Whether the split pays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// A static phase worth caching.
    Factored,
    /// The dynamic phase reads no static value: no shadermap.
    NoStaticWork,
    /// A static phase, but cheaper than [`WORTH_FLOPS`] per texel and without texture
    /// lookups: not worth a shadermap.
    NotWorthIt,
}

/// Why a shader cannot be factored.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum FactorError {
    /// Only surface shaders are factored.
    #[error(
        "`{name}` is not a surface shader (it is `{kind}`); only surface shaders are factored"
    )]
    NotSurface {
        /// Shader name.
        name: String,
        /// Its kind's keyword.
        kind: &'static str,
    },
    /// A variable declared `static` is assigned a dynamic value.
    #[error("`{variable}` is declared static but is assigned a dynamic value at {at}")]
    NotStatic {
        /// The variable.
        variable: String,
        /// `file:line:col` of the store.
        at: String,
    },
    /// A generated phase failed verification (a factoring bug, reported, never run).
    #[error(
        "internal error: the generated {phase} phase of `{name}` fails verification: {message}"
    )]
    Verify {
        /// Shader name.
        name: String,
        /// "static" or "dynamic".
        phase: &'static str,
        /// The first violation.
        message: String,
    },
}

/// A factored shader.
#[derive(Clone, Debug)]
pub struct Factoring {
    /// The static phase; `None` when there is no static work.
    pub static_phase: Option<CompiledShader>,
    /// The dynamic phase (the original itself when there is no static work).
    pub dynamic_phase: CompiledShader,
    /// The boundary, by channel index.
    pub channels: Vec<BoundaryChannel>,
    /// Whether a shadermap pays.
    pub verdict: Verdict,
    /// The analysis (for the report).
    pub staticness: Staticness,
    /// Estimated FLOPs per evaluation of the static phase ([`report::estimate_flops`]).
    pub static_flops: u64,
    /// Estimated FLOPs per evaluation of the dynamic phase (as `static_flops`).
    pub dynamic_flops: u64,
}

impl Factoring {
    /// Floats per texel.
    pub fn floats(&self) -> usize {
        self.channels
            .iter()
            .map(|c| if c.ty.is_triple() { 3 } else { 1 })
            .sum()
    }
}

fn checked(
    ir: Shader,
    like: &CompiledShader,
    phase: &'static str,
) -> Result<CompiledShader, FactorError> {
    if let Err(errors) = verify::verify(&ir) {
        return Err(FactorError::Verify {
            name: like.ir.name.clone(),
            phase,
            message: errors
                .first()
                .map(|e| e.message.clone())
                .unwrap_or_default(),
        });
    }
    Ok(CompiledShader {
        ir,
        source_map: like.source_map.clone(),
        warnings: Diagnostics::new(Arc::clone(&like.source_map), Vec::new()),
    })
}

/// Factors `shader` (a surface) in `ctx`.
pub fn factor(shader: &CompiledShader, ctx: &StaticContext) -> Result<Factoring, FactorError> {
    if shader.ir.kind != ShaderKind::Surface {
        return Err(FactorError::NotSurface {
            name: shader.ir.name.clone(),
            kind: shader.ir.kind.keyword(),
        });
    }
    let staticness = staticness::analyse(&shader.ir, ctx);
    if let Some(&(l, span)) = staticness.violations.first() {
        return Err(FactorError::NotStatic {
            variable: shader
                .ir
                .locals
                .get(l)
                .map_or_else(String::new, |l| l.name.clone()),
            at: shader.describe(span),
        });
    }
    let phases = codegen::generate(&shader.ir, &staticness, MAP_NAME, ctx.recompute_flops);
    if phases.channels.is_empty() {
        return Ok(Factoring {
            static_phase: None,
            dynamic_phase: shader.clone(),
            channels: Vec::new(),
            verdict: Verdict::NoStaticWork,
            staticness,
            static_flops: 0,
            dynamic_flops: report::estimate_flops(&shader.ir),
        });
    }
    let static_flops = report::estimate_flops(&phases.static_phase);
    let dynamic_flops = report::estimate_flops(&phases.dynamic_phase);
    let reads_texture = phases
        .static_phase
        .exprs
        .iter()
        .any(|(_, e)| matches!(e, Expr::Call(Builtin::Texture | Builtin::TextureV, _)));
    Ok(Factoring {
        static_phase: Some(checked(phases.static_phase, shader, "static")?),
        dynamic_phase: checked(phases.dynamic_phase, shader, "dynamic")?,
        channels: phases.channels,
        verdict: if static_flops < WORTH_FLOPS && !reads_texture {
            Verdict::NotWorthIt
        } else {
            Verdict::Factored
        },
        staticness,
        static_flops,
        dynamic_flops,
    })
}
