//! The batched interpreter: runs a shader over a [`ShadingBatch`] of lanes at once.
//!
//! Values are [`Reg`]s: uniform ones are stored and computed once, varying ones per lane
//! (structure of arrays). Divergent control flow runs under a *mask* of active lanes: `if`
//! runs each side with the lanes that take it, loops iterate while any lane is active, and
//! `break`/`continue`/`return` park lanes in the frame they target until it completes (the
//! usual SIMD mask-stack scheme). Lanes outside the mask are never written and never call the
//! host.
//!
//! Invariants: verified IR never panics; every statement and loop iteration costs one unit of
//! fuel, and running out is [`RuntimeError::OutOfFuel`] at that statement's source line; FLOPs
//! are counted per active lane (uniform work is counted as if done per lane, so the count is a
//! property of the shader, equal to the scalar interpreter's).

// Lane loops index several parallel per-lane arrays (mask, frames, values) at once.
#![allow(clippy::needless_range_loop)]

use glam::{Mat4, Vec3};

use crate::compile::CompiledShader;
use crate::ir::{
    BinaryOp, Block, Builtin, Const, Expr, Global, Handle, LocalOrigin, Stmt, Ty, UnaryOp,
};
use crate::source::Span;
use crate::stdlib::LightSample;

use super::builtins::{channel_index, eval_fresnel, eval_lane, kernel, Arg, LaneCtx, Out};
use super::host::ShadingHost;
use super::lanes::{run_kernel, zip, zip_in_place, Lanes, Reg, Src};
use super::semantics::{binary_flops, in_cone, resolve_overrides};
use super::{array_element, RunStats, RuntimeError, ShadingBatch, Value, DEFAULT_FUEL};

mod binary;
mod expr;
mod grid;
mod stmt;
mod transforms;

use binary::binary;
use transforms::lanes_of;

/// A shader's `output` parameters after a run: name and one value per lane.
pub type OutputParams = Vec<(String, Vec<Value>)>;

/// Batched SoA interpreter for one compiled shader and one set of parameter values.
pub struct BatchInterpreter<'s> {
    shader: &'s CompiledShader,
    overrides: Vec<Option<Value>>,
    /// Fuel per run.
    pub fuel: u64,
}

struct Frame {
    is_loop: bool,
    exit: Vec<bool>,
    cont: Vec<bool>,
}

struct Run<'a, 'h> {
    shader: &'a CompiledShader,
    /// The batch's inputs (read only while the shader runs; outputs are written back after).
    input: &'a ShadingBatch,
    host: &'h mut dyn ShadingHost,
    n: usize,
    vars: Vec<Vec<Reg>>,
    mask: Vec<bool>,
    /// Lanes set in `mask` (kept current by [`Run::recount`] after every change of `mask`).
    active: usize,
    frames: Vec<Frame>,
    fuel: u64,
    lights: Vec<LightSample>,
    stats: RunStats,
}

fn zero_reg(ty: Ty) -> Reg {
    Reg::from_value(&Value::zero(ty))
}

impl<'s> BatchInterpreter<'s> {
    /// An interpreter for `shader` with parameter overrides by name (others use defaults).
    pub fn new(shader: &'s CompiledShader, params: &[(&str, Value)]) -> Result<Self, RuntimeError> {
        Ok(Self {
            shader,
            overrides: resolve_overrides(shader, params)?,
            fuel: DEFAULT_FUEL,
        })
    }

    /// The shader it runs.
    pub fn shader(&self) -> &'s CompiledShader {
        self.shader
    }

    /// Runs the shader over every lane of `batch`, writing its outputs back into `batch`.
    pub fn run(
        &self,
        batch: &mut ShadingBatch,
        host: &mut dyn ShadingHost,
    ) -> Result<RunStats, RuntimeError> {
        self.execute(batch, host, None)
    }

    /// Like [`run`](Self::run), and also returns the shader's `output` parameters: for each,
    /// its name and one value per lane (for AOVs and tests).
    pub fn run_with_outputs(
        &self,
        batch: &mut ShadingBatch,
        host: &mut dyn ShadingHost,
    ) -> Result<(RunStats, OutputParams), RuntimeError> {
        let mut outputs = Vec::new();
        let stats = self.execute(batch, host, Some(&mut outputs))?;
        Ok((stats, outputs))
    }

    fn execute(
        &self,
        batch: &mut ShadingBatch,
        host: &mut dyn ShadingHost,
        outputs: Option<&mut OutputParams>,
    ) -> Result<RunStats, RuntimeError> {
        batch.check()?;
        let ir = &self.shader.ir;
        let n = batch.len;
        let mut run = Run {
            shader: self.shader,
            input: batch,
            host,
            n,
            vars: Vec::with_capacity(ir.locals.len()),
            mask: vec![true; n],
            active: n,
            frames: Vec::new(),
            fuel: self.fuel,
            lights: Vec::new(),
            stats: RunStats {
                evaluations: n as u64,
                ..RunStats::default()
            },
        };
        for (_, l) in ir.locals.iter() {
            let init = match l.origin {
                LocalOrigin::Global(Global::E) => Reg::V(Lanes::U(batch.e)),
                LocalOrigin::Global(Global::Time) => Reg::F(Lanes::U(batch.time)),
                LocalOrigin::Global(g) => match (batch.triple(g), batch.float(g)) {
                    (Some(v), _) => Reg::V(v.iter().copied().collect()),
                    (_, Some(f)) => Reg::F(f.iter().copied().collect()),
                    _ => zero_reg(l.ty),
                },
                _ => zero_reg(l.ty),
            };
            run.vars.push(vec![init; l.array.unwrap_or(1) as usize]);
        }
        if n == 0 {
            if let Some(out) = outputs {
                out.extend(
                    ir.params.iter().filter(|p| p.output).filter_map(|p| {
                        ir.locals.get(p.local).map(|l| (l.name.clone(), Vec::new()))
                    }),
                );
            }
            return Ok(run.stats);
        }
        for (i, p) in ir.params.iter().enumerate() {
            let reg = match (&self.overrides[i], p.default) {
                (Some(v), _) => Reg::from_value(v),
                (None, Some(d)) => run.eval(d)?,
                (None, None) => continue,
            };
            if let Some(slot) = run
                .vars
                .get_mut(p.local.index())
                .and_then(|v| v.first_mut())
            {
                *slot = reg;
            }
        }
        run.frames.push(Frame {
            is_loop: false,
            exit: vec![false; n],
            cont: vec![false; n],
        });
        run.block(&ir.body)?;
        let (vars, stats) = (run.vars, run.stats);
        // Write back the outputs.
        for (h, l) in ir.locals.iter() {
            let LocalOrigin::Global(g) = l.origin else {
                continue;
            };
            if !matches!(
                g,
                Global::Ci
                    | Global::Oi
                    | Global::P
                    | Global::N
                    | Global::Cl
                    | Global::Ol
                    | Global::L
            ) {
                continue;
            }
            if let (Some(Reg::V(v)), Some(dst)) = (vars[h.index()].first(), batch.triple_mut(g)) {
                for (i, d) in dst.iter_mut().enumerate() {
                    *d = v.at(i);
                }
            }
        }
        if let Some(out) = outputs {
            for p in ir.params.iter().filter(|p| p.output) {
                let (Some(l), Some(reg)) = (
                    ir.locals.get(p.local),
                    vars.get(p.local.index()).and_then(|v| v.first()),
                ) else {
                    continue;
                };
                out.push((l.name.clone(), (0..n).map(|i| reg.value(i)).collect()));
            }
        }
        Ok(stats)
    }
}

impl Run<'_, '_> {
    fn location(&self, span: Span) -> String {
        self.shader.describe(span)
    }

    fn active(&self) -> usize {
        self.active
    }

    /// Every lane is active.
    fn all_active(&self) -> bool {
        self.active == self.n
    }

    /// Recounts the active lanes after `mask` changed.
    fn recount(&mut self) {
        self.active = self.mask.iter().filter(|&&m| m).count();
    }

    fn pending(&self, lane: usize) -> bool {
        self.frames.iter().any(|f| f.exit[lane] || f.cont[lane])
    }

    /// `mask = saved & !pending`.
    fn restore(&mut self, saved: &[bool]) {
        for i in 0..self.n {
            self.mask[i] = saved[i] && !self.pending(i);
        }
        self.recount();
    }

    fn burn(&mut self, span: Span) -> Result<(), RuntimeError> {
        self.stats.statements += 1;
        if self.fuel == 0 {
            return Err(RuntimeError::OutOfFuel {
                shader: self.shader.ir.name.clone(),
                location: self.location(span),
            });
        }
        self.fuel -= 1;
        Ok(())
    }
}
