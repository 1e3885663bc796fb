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
use super::{array_element, RunStats, RuntimeError, ShadingBatch, Value, DEFAULT_FUEL};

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

/// Resolves parameter overrides by name, checking types.
pub(crate) fn resolve_overrides(
    shader: &CompiledShader,
    params: &[(&str, Value)],
) -> Result<Vec<Option<Value>>, RuntimeError> {
    let ir = &shader.ir;
    let mut out = vec![None; ir.params.len()];
    for (name, v) in params {
        let idx = ir
            .params
            .iter()
            .position(|p| ir.locals.get(p.local).is_some_and(|l| l.name == *name))
            .ok_or_else(|| RuntimeError::UnknownParameter {
                shader: ir.name.clone(),
                name: (*name).to_owned(),
            })?;
        let ty = ir
            .locals
            .get(ir.params[idx].local)
            .map_or(Ty::Float, |l| l.ty);
        out[idx] = Some(v.convert(ty).ok_or_else(|| RuntimeError::ParameterType {
            shader: ir.name.clone(),
            name: (*name).to_owned(),
            expected: ty.name(),
        })?);
    }
    Ok(out)
}

fn zero_reg(ty: Ty) -> Reg {
    Reg::from_value(&Value::zero(ty))
}

/// FLOPs of a binary operation on one lane.
pub(crate) fn binary_flops(op: BinaryOp, ty: Ty) -> u64 {
    match (op, ty) {
        (BinaryOp::Dot, _) => 5,
        (BinaryOp::Cross, _) => 9,
        (BinaryOp::Mul, Ty::Matrix) => 112,
        (BinaryOp::Div, Ty::Matrix) => 250,
        (_, Ty::Matrix) => 16,
        (_, t) if t.is_triple() => 3,
        _ => 1,
    }
}

/// Cone test of illuminance/illuminate: `dir` within `angle` of `axis`.
pub(crate) fn in_cone(dir: Vec3, axis: Vec3, angle: f32) -> bool {
    let d = dir.normalize_or_zero();
    let a = axis.normalize_or_zero();
    d.dot(a) >= angle.cos() - 1e-6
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

    fn block(&mut self, b: &Block) -> Result<(), RuntimeError> {
        for st in b {
            if self.active == 0 {
                return Ok(());
            }
            self.burn(st.span)?;
            self.stmt(&st.kind, st.span)?;
        }
        Ok(())
    }

    fn store(&mut self, local: Handle<crate::ir::Local>, index: Option<&Reg>, value: &Reg) {
        let uniform = self.shader.ir.locals.get(local).is_some_and(|l| l.uniform);
        let all = self.all_active();
        let Some(slots) = self.vars.get_mut(local.index()) else {
            return;
        };
        let len = slots.len();
        match index {
            None => {
                if let Some(s) = slots.first_mut() {
                    if uniform {
                        *s = value.clone();
                    } else {
                        s.store(value, &self.mask, all);
                    }
                }
            }
            Some(Reg::F(idx)) => {
                // Active lanes are checked; inactive ones read any element.
                let clampi = |x: f32| array_element(x, len).unwrap_or(0);
                match idx {
                    Lanes::U(i) => {
                        let s = &mut slots[clampi(*i)];
                        if uniform {
                            *s = value.clone();
                        } else {
                            s.store(value, &self.mask, all);
                        }
                    }
                    Lanes::V(_) => {
                        for k in 0..len {
                            let sub: Vec<bool> = (0..self.n)
                                .map(|lane| self.mask[lane] && clampi(idx.at(lane)) == k)
                                .collect();
                            if sub.iter().any(|&m| m) {
                                let all = sub.iter().all(|&m| m);
                                slots[k].store(value, &sub, all);
                            }
                        }
                    }
                }
            }
            Some(_) => {}
        }
    }

    /// An error unless the index `idx` into `local` is inside the array on every active lane.
    fn check_index(
        &self,
        local: Handle<crate::ir::Local>,
        idx: &Reg,
        span: Span,
    ) -> Result<(), RuntimeError> {
        let len = self.vars.get(local.index()).map_or(0, Vec::len);
        let Reg::F(idx) = idx else { return Ok(()) };
        let bad = match idx {
            Lanes::U(x) => (self.active > 0 && array_element(*x, len).is_none()).then_some(*x),
            Lanes::V(xs) => xs
                .iter()
                .zip(&self.mask)
                .find(|&(&x, &m)| m && array_element(x, len).is_none())
                .map(|(&x, _)| x),
        };
        match bad {
            None => Ok(()),
            Some(index) => Err(RuntimeError::IndexOutOfRange {
                shader: self.shader.ir.name.clone(),
                location: self.location(span),
                index,
                len,
            }),
        }
    }

    fn stmt(&mut self, s: &Stmt, span: Span) -> Result<(), RuntimeError> {
        match s {
            Stmt::Store {
                local,
                index,
                value,
            } => {
                let v = self.eval(*value)?;
                let i = index.map(|i| self.eval(i)).transpose()?;
                if let Some(i) = &i {
                    self.check_index(*local, i, span)?;
                }
                self.store(*local, i.as_ref(), &v);
            }
            Stmt::Eval(e) => {
                self.eval(*e)?;
            }
            Stmt::CallOut { args, outputs, .. } => {
                // Fresnel is the only built-in with outputs.
                let regs = args
                    .iter()
                    .map(|&a| self.eval(a))
                    .collect::<Result<Vec<_>, _>>()?;
                let mut outs: Vec<Vec<Out>> = vec![Vec::with_capacity(self.n); outputs.len()];
                for lane in 0..self.n {
                    let vals = if self.mask[lane] {
                        let a: Vec<Arg<'_>> = regs.iter().map(|r| r.arg(lane)).collect();
                        eval_fresnel(&a, &mut self.stats.flops)
                    } else {
                        [
                            Out::F(0.0),
                            Out::F(0.0),
                            Out::V(Vec3::ZERO),
                            Out::V(Vec3::ZERO),
                        ]
                    };
                    for (k, o) in outs.iter_mut().enumerate() {
                        o.push(vals[k]);
                    }
                }
                for (k, &dst) in outputs.iter().enumerate() {
                    let reg = match outs[k].first() {
                        Some(Out::V(_)) => Reg::V(Lanes::varying(
                            outs[k]
                                .iter()
                                .map(|o| if let Out::V(v) = o { *v } else { Vec3::ZERO })
                                .collect(),
                        )),
                        _ => Reg::F(Lanes::varying(
                            outs[k]
                                .iter()
                                .map(|o| if let Out::F(f) = o { *f } else { 0.0 })
                                .collect(),
                        )),
                    };
                    self.store(dst, None, &reg);
                }
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } => {
                let c = self.eval(*cond)?;
                let Reg::B(c) = c else { return Ok(()) };
                match c {
                    Lanes::U(true) => self.block(accept)?,
                    Lanes::U(false) => self.block(reject)?,
                    Lanes::V(c) => {
                        let saved = self.mask.clone();
                        for i in 0..self.n {
                            self.mask[i] = saved[i] && c[i];
                        }
                        self.recount();
                        self.block(accept)?;
                        for i in 0..self.n {
                            self.mask[i] = saved[i] && !c[i] && !self.pending(i);
                        }
                        self.recount();
                        self.block(reject)?;
                        self.restore(&saved);
                    }
                }
            }
            Stmt::Loop {
                header,
                cond,
                body,
                step,
            } => {
                let saved = self.mask.clone();
                self.frames.push(Frame {
                    is_loop: true,
                    exit: vec![false; self.n],
                    cont: vec![false; self.n],
                });
                loop {
                    self.burn(span)?;
                    self.restore(&saved);
                    if self.active() == 0 {
                        break;
                    }
                    self.block(header)?;
                    let Reg::B(c) = self.eval(*cond)? else { break };
                    let top = self.frames.len() - 1;
                    for i in 0..self.n {
                        if self.mask[i] && !c.at(i) {
                            self.frames[top].exit[i] = true;
                            self.mask[i] = false;
                        }
                    }
                    self.recount();
                    if self.active() == 0 {
                        break;
                    }
                    self.block(body)?;
                    let top = self.frames.len() - 1;
                    self.frames[top].cont.iter_mut().for_each(|c| *c = false);
                    self.restore(&saved);
                    self.block(step)?;
                }
                self.frames.pop();
                self.restore(&saved);
            }
            Stmt::Break(k) | Stmt::Continue(k) => {
                let is_break = matches!(s, Stmt::Break(_));
                let mut seen = 0;
                let target = self.frames.iter().rposition(|f| {
                    if f.is_loop {
                        seen += 1;
                    }
                    f.is_loop && seen == *k
                });
                if let Some(t) = target {
                    for i in 0..self.n {
                        if self.mask[i] {
                            if is_break {
                                self.frames[t].exit[i] = true;
                            } else {
                                self.frames[t].cont[i] = true;
                            }
                            self.mask[i] = false;
                        }
                    }
                    self.recount();
                }
            }
            Stmt::Scope(b) => {
                let saved = self.mask.clone();
                self.frames.push(Frame {
                    is_loop: false,
                    exit: vec![false; self.n],
                    cont: vec![false; self.n],
                });
                self.block(b)?;
                self.frames.pop();
                self.restore(&saved);
            }
            Stmt::Return => {
                if let Some(t) = self.frames.iter().rposition(|f| !f.is_loop) {
                    for i in 0..self.n {
                        if self.mask[i] {
                            self.frames[t].exit[i] = true;
                            self.mask[i] = false;
                        }
                    }
                    self.recount();
                }
            }
            Stmt::Illuminance {
                category,
                position,
                cone,
                body,
            } => {
                let category = match category {
                    Some(c) => match self.eval(*c)? {
                        Reg::S(s) => Some(s),
                        _ => None,
                    },
                    None => None,
                };
                let pos = self.eval(*position)?;
                let cone = match cone {
                    Some((a, b)) => Some((self.eval(*a)?, self.eval(*b)?)),
                    None => None,
                };
                let mut per_lane: Vec<Vec<LightSample>> = vec![Vec::new(); self.n];
                for (lane, lights) in per_lane.iter_mut().enumerate() {
                    if self.mask[lane] {
                        let p = match pos.arg(lane) {
                            Arg::V(p) => p,
                            _ => Vec3::ZERO,
                        };
                        self.host
                            .light_samples(lane, p, category.as_deref(), lights);
                        lights.retain(|l| !l.ambient);
                    }
                }
                let max = per_lane.iter().map(Vec::len).max().unwrap_or(0);
                let l_local = self.shader.ir.global_local(Global::L);
                let cl_local = self.shader.ir.global_local(Global::Cl);
                let saved = self.mask.clone();
                for k in 0..max {
                    self.burn(span)?;
                    for lane in 0..self.n {
                        let ok = saved[lane]
                            && !self.pending(lane)
                            && per_lane[lane]
                                .get(k)
                                .is_some_and(|s| cone.as_ref().is_none_or_cone(lane, s.l));
                        self.mask[lane] = ok;
                    }
                    self.recount();
                    self.stats.flops += 10 * self.active() as u64;
                    if self.active() == 0 {
                        continue;
                    }
                    let lv = Reg::V(Lanes::varying(
                        (0..self.n)
                            .map(|i| per_lane[i].get(k).map_or(Vec3::ZERO, |s| s.l))
                            .collect(),
                    ));
                    let cv = Reg::V(Lanes::varying(
                        (0..self.n)
                            .map(|i| per_lane[i].get(k).map_or(Vec3::ZERO, |s| s.cl))
                            .collect(),
                    ));
                    if let Some(l) = l_local {
                        self.store(l, None, &lv);
                    }
                    if let Some(c) = cl_local {
                        self.store(c, None, &cv);
                    }
                    self.block(body)?;
                }
                self.restore(&saved);
            }
            Stmt::Illuminate {
                position,
                cone,
                body,
            } => {
                let pos = self.eval(*position)?;
                let cone = match cone {
                    Some((a, b)) => Some((self.eval(*a)?, self.eval(*b)?)),
                    None => None,
                };
                let l_local = self.shader.ir.global_local(Global::L);
                let ps = &self.input.ps;
                let lvec: Vec<Vec3> = (0..self.n)
                    .map(|i| {
                        ps[i]
                            - match pos.arg(i) {
                                Arg::V(v) => v,
                                _ => Vec3::ZERO,
                            }
                    })
                    .collect();
                let saved = self.mask.clone();
                for i in 0..self.n {
                    // `L` of a light shader points from the light to the surface; the cone
                    // (around the emission axis) is tested on that direction.
                    self.mask[i] = saved[i] && cone.as_ref().is_none_or_cone(i, lvec[i]);
                }
                self.recount();
                if let Some(l) = l_local {
                    self.store(l, None, &Reg::V(Lanes::varying(lvec)));
                }
                self.block(body)?;
                self.restore(&saved);
            }
            Stmt::Solar { cone, body } => {
                let axis = match cone {
                    Some((a, _)) => Some(self.eval(*a)?),
                    None => None,
                };
                if let (Some(l), Some(Reg::V(a))) = (self.shader.ir.global_local(Global::L), axis) {
                    self.store(l, None, &Reg::V(a));
                }
                let saved = self.mask.clone();
                self.block(body)?;
                self.restore(&saved);
            }
        }
        Ok(())
    }

    fn eval(&mut self, h: Handle<Expr>) -> Result<Reg, RuntimeError> {
        let ir = &self.shader.ir;
        let Some(e) = ir.exprs.get(h) else {
            return Ok(Reg::F(Lanes::U(0.0)));
        };
        let info = ir.info(h);
        let n = self.n;
        let active = self.active() as u64;
        Ok(match e {
            Expr::Const(c) => match c {
                Const::Float(f) => Reg::F(Lanes::U(*f)),
                Const::Triple(v) => Reg::V(Lanes::U(*v)),
                Const::Matrix(m) => Reg::M(Lanes::U(*m)),
                Const::Str(s) => Reg::S(s.clone()),
                Const::Bool(b) => Reg::B(Lanes::U(*b)),
            },
            Expr::Load(l) => self
                .vars
                .get(l.index())
                .and_then(|v| v.first())
                .cloned()
                .unwrap_or_else(|| zero_reg(info.ty)),
            Expr::LoadIndex(l, i) => {
                let idx = self.eval(*i)?;
                self.check_index(*l, &idx, info.span)?;
                let slots = self.vars.get(l.index()).map_or(&[][..], |v| &v[..]);
                let len = slots.len();
                // Active lanes are checked; inactive ones read any element.
                let clampi = |x: f32| array_element(x, len).unwrap_or(0);
                match idx {
                    Reg::F(Lanes::U(x)) => slots
                        .get(clampi(x))
                        .cloned()
                        .unwrap_or_else(|| zero_reg(info.ty)),
                    Reg::F(idx) => {
                        let pick = |lane: usize| slots.get(clampi(idx.at(lane)));
                        match info.ty {
                            Ty::Float => Reg::F(Lanes::from_iter((0..n).map(|i| match pick(i) {
                                Some(Reg::F(l)) => l.at(i),
                                _ => 0.0,
                            }))),
                            Ty::Matrix => Reg::M(Lanes::from_iter((0..n).map(|i| match pick(i) {
                                Some(Reg::M(l)) => l.at(i),
                                _ => Mat4::ZERO,
                            }))),
                            Ty::String => pick(0).cloned().unwrap_or_else(|| zero_reg(Ty::String)),
                            _ => Reg::V(Lanes::from_iter((0..n).map(|i| match pick(i) {
                                Some(Reg::V(l)) => l.at(i),
                                _ => Vec3::ZERO,
                            }))),
                        }
                    }
                    _ => zero_reg(info.ty),
                }
            }
            Expr::Unary(op, a) => {
                let a = self.eval(*a)?;
                let flops = if info.ty.is_triple() {
                    3
                } else if info.ty == Ty::Matrix {
                    16
                } else {
                    1
                };
                self.stats.flops += flops * active;
                match (op, a) {
                    (UnaryOp::Neg, Reg::F(x)) => Reg::F(x.map(|v| -v)),
                    (UnaryOp::Neg, Reg::V(x)) => Reg::V(x.map(|v| -v)),
                    (UnaryOp::Neg, Reg::M(x)) => Reg::M(x.map(|v| -v)),
                    (UnaryOp::Not, Reg::B(x)) => Reg::B(x.map(|v| !v)),
                    (_, other) => other,
                }
            }
            Expr::Binary(op, a, b) => {
                let operand_ty = ir.info(*a).ty;
                let a = self.eval(*a)?;
                let b = self.eval(*b)?;
                self.stats.flops += binary_flops(*op, operand_ty) * active;
                binary(*op, a, b, n)
            }
            Expr::Select(c, a, b) => {
                let c = self.eval(*c)?;
                let a = self.eval(*a)?;
                let b = self.eval(*b)?;
                let Reg::B(c) = c else { return Ok(a) };
                match (c, a, b) {
                    (Lanes::U(true), a, _) => a,
                    (Lanes::U(false), _, b) => b,
                    (c, Reg::F(x), Reg::F(y)) => Reg::F(Lanes::from_iter((0..n).map(|i| {
                        if c.at(i) {
                            x.at(i)
                        } else {
                            y.at(i)
                        }
                    }))),
                    (c, Reg::V(x), Reg::V(y)) => Reg::V(Lanes::from_iter((0..n).map(|i| {
                        if c.at(i) {
                            x.at(i)
                        } else {
                            y.at(i)
                        }
                    }))),
                    (c, Reg::M(x), Reg::M(y)) => Reg::M(Lanes::from_iter((0..n).map(|i| {
                        if c.at(i) {
                            x.at(i)
                        } else {
                            y.at(i)
                        }
                    }))),
                    (c, Reg::B(x), Reg::B(y)) => Reg::B(Lanes::from_iter((0..n).map(|i| {
                        if c.at(i) {
                            x.at(i)
                        } else {
                            y.at(i)
                        }
                    }))),
                    (_, a, _) => a,
                }
            }
            Expr::Splat(a) => match self.eval(*a)? {
                Reg::F(x) if info.ty == Ty::Matrix => Reg::M(x.map(|f| Mat4::IDENTITY * f)),
                Reg::F(x) => Reg::V(x.map(Vec3::splat)),
                other => other,
            },
            Expr::Retag(a) => self.eval(*a)?,
            Expr::Construct(parts) => {
                let regs = parts
                    .iter()
                    .map(|&p| self.eval(p))
                    .collect::<Result<Vec<_>, _>>()?;
                let uniform = regs.iter().all(Reg::is_uniform);
                let srcs: Vec<Src<'_, f32>> = regs
                    .iter()
                    .map(|r| match r {
                        Reg::F(l) => l.src(),
                        _ => Src::U(0.0),
                    })
                    .collect();
                if let [x, y, z] = srcs[..] {
                    let v = |i: usize| Vec3::new(x.at(i), y.at(i), z.at(i));
                    Reg::V(if uniform {
                        Lanes::U(v(0))
                    } else {
                        (0..n).map(v).collect()
                    })
                } else {
                    let m = |i: usize| {
                        let mut a = [0.0f32; 16];
                        for (k, s) in srcs.iter().take(16).enumerate() {
                            a[k] = s.at(i);
                        }
                        Mat4::from_cols_array(&a)
                    };
                    Reg::M(if uniform {
                        Lanes::U(m(0))
                    } else {
                        (0..n).map(m).collect()
                    })
                }
            }
            Expr::Call(b, args) => {
                let regs = args
                    .iter()
                    .map(|&a| self.eval(a))
                    .collect::<Result<Vec<_>, _>>()?;
                self.call(*b, &regs, info.ty, info.span)?
            }
        })
    }

    fn call(&mut self, b: Builtin, regs: &[Reg], ty: Ty, span: Span) -> Result<Reg, RuntimeError> {
        if b.is_grid_op() {
            return Ok(self.grid_op(b, regs));
        }
        if let Some(r) = self.uniform_space_transform(b, regs, span)? {
            return Ok(r);
        }
        if let Some(r) = self.uniform_color_transform(b, regs, span)? {
            return Ok(r);
        }
        if let Some(k) = kernel(b) {
            let mask = (!self.all_active()).then_some(&self.mask[..]);
            if let Some(r) = run_kernel(k, regs, self.n, mask, &mut self.stats.flops) {
                self.stats.flops += b.flops() * self.active() as u64;
                return Ok(r);
            }
        }
        if b.is_shadermap_store() {
            return self.shadermap_store(regs, span);
        }
        // The result register, `None` for a built-in called for its effect only.
        let out = match ty {
            Ty::Float => Some(Reg::F(Lanes::U(0.0))),
            Ty::Matrix => Some(Reg::M(Lanes::U(Mat4::ZERO))),
            t if t.is_triple() => Some(Reg::V(Lanes::U(Vec3::ZERO))),
            _ => None,
        };
        let n = self.n;
        // A value of uniform arguments is computed once; effects run on every active lane.
        let once = out.is_some() && regs.iter().all(Reg::is_uniform) && !b.is_always_varying();
        let lanes = if once {
            self.mask.iter().position(|&m| m).map_or(0..0, |l| l..l + 1)
        } else {
            0..n
        };
        let active = self.active() as u64;
        let width = if once { 1 } else { n };
        let (mut floats, mut triples, mut mats) = (Vec::new(), Vec::new(), Vec::new());
        match &out {
            Some(Reg::F(_)) => floats.resize(width, 0.0),
            Some(Reg::V(_)) => triples.resize(width, Vec3::ZERO),
            Some(_) => mats.resize(width, Mat4::ZERO),
            None => {}
        }
        let mut args: Vec<Arg<'_>> = Vec::with_capacity(regs.len());
        for lane in lanes {
            if !(once || self.mask[lane]) {
                continue;
            }
            let slot = if once { 0 } else { lane };
            args.clear();
            args.extend(regs.iter().map(|r| r.arg(lane)));
            let mut flops = 0u64;
            let mut ctx = LaneCtx {
                host: &mut *self.host,
                lane,
                p: self.input.p.get(lane).copied().unwrap_or(Vec3::ZERO),
                lights: &mut self.lights,
                flops: &mut flops,
            };
            let r = eval_lane(b, &args, &mut ctx);
            self.stats.flops += if once { flops * active } else { flops };
            match r.map_err(|m| self.host_error(span, m))? {
                Out::F(f) => floats.get_mut(slot).map(|x| *x = f),
                Out::V(v) => triples.get_mut(slot).map(|x| *x = v),
                Out::M(m) => mats.get_mut(slot).map(|x| *x = m),
                Out::Void => None,
            };
        }
        Ok(match out {
            Some(Reg::F(_)) => Reg::F(lanes_of(floats, once)),
            Some(Reg::V(_)) => Reg::V(lanes_of(triples, once)),
            Some(Reg::M(_)) => Reg::M(lanes_of(mats, once)),
            _ => Reg::F(Lanes::U(0.0)),
        })
    }

    /// `shadermap_store(name, channel, value)` on the active lanes, straight to the host.
    fn shadermap_store(&mut self, regs: &[Reg], span: Span) -> Result<Reg, RuntimeError> {
        let [Reg::S(name), Reg::F(channel), value] = regs else {
            return Ok(Reg::F(Lanes::U(0.0)));
        };
        let uniform_channel = match channel {
            Lanes::U(c) => {
                Some(channel_index(*c, "shadermap").map_err(|m| self.host_error(span, m))?)
            }
            Lanes::V(_) => None,
        };
        for lane in 0..self.n {
            if !self.mask[lane] {
                continue;
            }
            let c = match uniform_channel {
                Some(c) => c,
                None => channel_index(channel.at(lane), "shadermap")
                    .map_err(|m| self.host_error(span, m))?,
            };
            let r = match value {
                Reg::V(v) => self
                    .host
                    .shadermap_store(lane, name, c, &v.at(lane).to_array()),
                other => {
                    let x = match other.arg(lane) {
                        Arg::F(x) => x,
                        _ => 0.0,
                    };
                    self.host.shadermap_store(lane, name, c, &[x])
                }
            };
            r.map_err(|e| self.host_error(span, e.0))?;
        }
        Ok(Reg::F(Lanes::U(0.0)))
    }

    /// A host failure at `span`.
    fn host_error(&self, span: Span, message: String) -> RuntimeError {
        RuntimeError::Host {
            shader: self.shader.ir.name.clone(),
            location: self.shader.describe(span),
            message,
        }
    }
}

/// One value (`once`) or one per lane.
fn lanes_of<T: Copy + Default>(v: Vec<T>, once: bool) -> Lanes<T> {
    if once {
        Lanes::U(v.first().copied().unwrap_or_default())
    } else {
        Lanes::varying(v)
    }
}

impl Run<'_, '_> {
    /// `transform("space", x)` / `transform("from", "to", x)` on varying `x`: the matrix is
    /// the same for every lane, so the host is asked once per batch instead of once per lane.
    fn uniform_space_transform(
        &mut self,
        b: Builtin,
        regs: &[Reg],
        span: Span,
    ) -> Result<Option<Reg>, RuntimeError> {
        use crate::ir::builtin::TransformForm;
        let Builtin::Transform(kind, form) = b else {
            return Ok(None);
        };
        let (from, to, x) = match (form, regs) {
            (TransformForm::To, [Reg::S(to), Reg::V(x @ Lanes::V(_))]) => {
                ("current", to.as_str(), x)
            }
            (TransformForm::FromTo, [Reg::S(from), Reg::S(to), Reg::V(x @ Lanes::V(_))]) => {
                (from.as_str(), to.as_str(), x)
            }
            _ => return Ok(None),
        };
        let active = self.active() as u64;
        if active == 0 {
            return Ok(Some(Reg::V(x.clone())));
        }
        let m = self
            .host
            .space_transform(from, to)
            .map_err(|e| RuntimeError::Host {
                shader: self.shader.ir.name.clone(),
                location: self.shader.describe(span),
                message: e.0,
            })?;
        self.stats.flops += b.flops() * active;
        if m == Mat4::IDENTITY {
            // `transform_apply` returns its argument unchanged: share the lanes.
            return Ok(Some(Reg::V(x.clone())));
        }
        let mask = (!self.all_active()).then_some(&self.mask[..]);
        let out = x.map_active(mask, |p| super::builtins::transform_apply(kind, m, p));
        Ok(Some(Reg::V(out)))
    }

    /// `ctransform("to", c)` / `ctransform("from", "to", c)`: the colour spaces are named once
    /// per batch, so they are resolved once instead of once per lane.
    fn uniform_color_transform(
        &mut self,
        b: Builtin,
        regs: &[Reg],
        span: Span,
    ) -> Result<Option<Reg>, RuntimeError> {
        use crate::stdlib::{ctransform, ColorSpace};
        let space = |name: &str| {
            ColorSpace::from_name(name).map_err(|e| self.host_error(span, e.to_string()))
        };
        let (from, to, c) = match (b, regs) {
            (Builtin::CTransformTo, [Reg::S(to), Reg::V(c)]) => (ColorSpace::Rgb, space(to)?, c),
            (Builtin::CTransformFromTo, [Reg::S(from), Reg::S(to), Reg::V(c)]) => {
                (space(from)?, space(to)?, c)
            }
            _ => return Ok(None),
        };
        self.stats.flops += b.flops() * self.active() as u64;
        let mask = (!self.all_active()).then_some(&self.mask[..]);
        Ok(Some(Reg::V(
            c.map_active(mask, |c| ctransform(from, to, c)),
        )))
    }

    /// The lane next to `lane` along `axis` (0 = u, 1 = v): forward, or backward at the edge.
    fn neighbour(&self, lane: usize, axis: usize) -> Option<usize> {
        let (nu, nv) = self.input.grid?;
        let (i, j) = (lane % nu, lane / nu);
        match axis {
            0 if nu >= 2 => Some(if i + 1 < nu { lane + 1 } else { lane - 1 }),
            1 if nv >= 2 => Some(if j + 1 < nv { lane + nu } else { lane - nu }),
            _ => None,
        }
    }

    /// `d x / d(u or v)` on every lane by differencing neighbours.
    fn diff<T>(&self, x: &Lanes<T>, axis: usize) -> Vec<T>
    where
        T: Copy + Default + std::ops::Sub<Output = T> + std::ops::Div<f32, Output = T>,
    {
        (0..self.n)
            .map(|lane| match (x, self.neighbour(lane, axis)) {
                (Lanes::V(_), Some(o)) => {
                    let uv = if axis == 0 {
                        &self.input.u
                    } else {
                        &self.input.v
                    };
                    let dp = uv[o] - uv[lane];
                    if dp != 0.0 {
                        (x.at(o) - x.at(lane)) / dp
                    } else {
                        T::default()
                    }
                }
                _ => T::default(),
            })
            .collect()
    }

    /// Derivative built-ins over the whole batch (see the module doc of [`super`]).
    fn grid_op(&mut self, b: Builtin, regs: &[Reg]) -> Reg {
        use crate::stdlib::{filterstep, filterwidth, filterwidthp};
        self.stats.flops += b.flops() * self.active() as u64;
        let n = self.n;
        let uniform = regs.iter().all(Reg::is_uniform);
        let zf = Lanes::U(0.0f32);
        let zv = Lanes::U(Vec3::ZERO);
        let f = |k: usize| match regs.get(k) {
            Some(Reg::F(l)) => l,
            _ => &zf,
        };
        let v = |k: usize| match regs.get(k) {
            Some(Reg::V(l)) => l,
            _ => &zv,
        };
        let (du, dv) = (&self.input.du, &self.input.dv);
        let width = |dxdu: &[f32], dxdv: &[f32]| -> Vec<f32> {
            (0..n)
                .map(|i| filterwidth(dxdu[i], dxdv[i], du[i], dv[i]))
                .collect()
        };
        let area = |dpdu: &[Vec3], dpdv: &[Vec3]| -> Vec<f32> {
            (0..n)
                .map(|i| (dpdu[i] * du[i]).cross(dpdv[i] * dv[i]).length())
                .collect()
        };
        let out = match b {
            Builtin::DuF => Reg::F(Lanes::varying(self.diff(f(0), 0))),
            Builtin::DvF => Reg::F(Lanes::varying(self.diff(f(0), 1))),
            Builtin::DuV => Reg::V(Lanes::varying(self.diff(v(0), 0))),
            Builtin::DvV => Reg::V(Lanes::varying(self.diff(v(0), 1))),
            Builtin::Deriv => {
                let (nu_, nv_) = (self.diff(f(0), 0), self.diff(f(0), 1));
                let (du_, dv_) = (self.diff(f(1), 0), self.diff(f(1), 1));
                let q = |a: f32, b: f32| if b != 0.0 { a / b } else { 0.0 };
                Reg::F(Lanes::from_iter(
                    (0..n).map(|i| q(nu_[i], du_[i]) + q(nv_[i], dv_[i])),
                ))
            }
            Builtin::DerivV => {
                let (nu_, nv_) = (self.diff(v(0), 0), self.diff(v(0), 1));
                let (du_, dv_) = (self.diff(f(1), 0), self.diff(f(1), 1));
                let q = |a: Vec3, b: f32| if b != 0.0 { a / b } else { Vec3::ZERO };
                Reg::V(Lanes::from_iter(
                    (0..n).map(|i| q(nu_[i], du_[i]) + q(nv_[i], dv_[i])),
                ))
            }
            Builtin::Area => Reg::F(Lanes::varying(area(
                &self.diff(v(0), 0),
                &self.diff(v(0), 1),
            ))),
            Builtin::CalculateNormal => {
                let (a, c) = (self.diff(v(0), 0), self.diff(v(0), 1));
                Reg::V(Lanes::varying((0..n).map(|i| a[i].cross(c[i])).collect()))
            }
            Builtin::FilterWidth => Reg::F(Lanes::varying(width(
                &self.diff(f(0), 0),
                &self.diff(f(0), 1),
            ))),
            Builtin::FilterWidthP => {
                let a = area(&self.diff(v(0), 0), &self.diff(v(0), 1));
                Reg::F(Lanes::varying(a.into_iter().map(filterwidthp).collect()))
            }
            _ => {
                // FilterStepAuto(edge, x).
                let w = width(&self.diff(f(1), 0), &self.diff(f(1), 1));
                let (e, x) = (f(0), f(1));
                Reg::F(Lanes::varying(
                    (0..n).map(|i| filterstep(e.at(i), x.at(i), w[i])).collect(),
                ))
            }
        };
        if uniform {
            // Derivatives of uniform values are zero everywhere: keep the result uniform.
            match out {
                Reg::F(l) => Reg::F(Lanes::U(l.at(0))),
                Reg::V(l) => Reg::V(Lanes::U(l.at(0))),
                other => other,
            }
        } else {
            out
        }
    }
}

trait ConeTest {
    fn is_none_or_cone(&self, lane: usize, dir: Vec3) -> bool;
}

impl ConeTest for Option<&(Reg, Reg)> {
    fn is_none_or_cone(&self, lane: usize, dir: Vec3) -> bool {
        match self {
            None => true,
            Some((axis, angle)) => {
                let a = match axis.arg(lane) {
                    Arg::V(v) => v,
                    _ => Vec3::ZERO,
                };
                let ang = match angle.arg(lane) {
                    Arg::F(f) => f,
                    _ => 0.0,
                };
                in_cone(dir, a, ang)
            }
        }
    }
}

/// Lane-wise binary operation on registers (types verified); arithmetic writes into a
/// temporary operand's lanes in place ([`zip_in_place`]).
pub(crate) fn binary(op: BinaryOp, a: Reg, b: Reg, n: usize) -> Reg {
    use BinaryOp as O;
    match (a, b) {
        (Reg::F(x), Reg::F(y)) if op.is_arithmetic() => Reg::F(match op {
            O::Add => zip_in_place(x, y, n, |a, b| a + b),
            O::Sub => zip_in_place(x, y, n, |a, b| a - b),
            O::Mul => zip_in_place(x, y, n, |a, b| a * b),
            _ => zip_in_place(x, y, n, |a, b| a / b),
        }),
        (Reg::V(x), Reg::V(y)) if op.is_arithmetic() => Reg::V(match op {
            O::Add => zip_in_place(x, y, n, |a, b| a + b),
            O::Sub => zip_in_place(x, y, n, |a, b| a - b),
            O::Mul => zip_in_place(x, y, n, |a, b| a * b),
            _ => zip_in_place(x, y, n, |a, b| a / b),
        }),
        (a, b) => compare_or_combine(op, &a, &b, n),
    }
}

/// The binary operations that do not produce their operands' type in place: comparisons, dot
/// and cross products, matrix and logic operations.
fn compare_or_combine(op: BinaryOp, a: &Reg, b: &Reg, n: usize) -> Reg {
    use BinaryOp as O;
    match (a, b) {
        (Reg::F(x), Reg::F(y)) => match op {
            O::Lt => Reg::B(zip(x, y, n, |a, b| a < b)),
            O::Le => Reg::B(zip(x, y, n, |a, b| a <= b)),
            O::Gt => Reg::B(zip(x, y, n, |a, b| a > b)),
            O::Ge => Reg::B(zip(x, y, n, |a, b| a >= b)),
            O::Eq => Reg::B(zip(x, y, n, |a, b| a == b)),
            O::Ne => Reg::B(zip(x, y, n, |a, b| a != b)),
            _ => Reg::F(x.clone()),
        },
        (Reg::V(x), Reg::V(y)) => match op {
            O::Dot => Reg::F(zip(x, y, n, |a, b| a.dot(b))),
            O::Cross => Reg::V(zip(x, y, n, |a, b| a.cross(b))),
            O::Eq => Reg::B(zip(x, y, n, |a, b| a == b)),
            O::Ne => Reg::B(zip(x, y, n, |a, b| a != b)),
            _ => Reg::V(x.clone()),
        },
        (Reg::M(x), Reg::M(y)) => match op {
            O::Add => Reg::M(zip(x, y, n, |a, b| a + b)),
            O::Sub => Reg::M(zip(x, y, n, |a, b| a - b)),
            O::Mul => Reg::M(zip(x, y, n, |a, b| a * b)),
            O::Div => Reg::M(zip(x, y, n, |a, b| a * b.inverse())),
            O::Eq => Reg::B(zip(x, y, n, |a, b| a == b)),
            O::Ne => Reg::B(zip(x, y, n, |a, b| a != b)),
            _ => Reg::M(x.clone()),
        },
        (Reg::B(x), Reg::B(y)) => match op {
            O::And => Reg::B(zip(x, y, n, |a, b| a && b)),
            O::Or => Reg::B(zip(x, y, n, |a, b| a || b)),
            _ => Reg::B(x.clone()),
        },
        (Reg::S(x), Reg::S(y)) => match op {
            O::Eq => Reg::B(Lanes::U(x == y)),
            O::Ne => Reg::B(Lanes::U(x != y)),
            _ => Reg::S(x.clone()),
        },
        (a, _) => a.clone(),
    }
}
