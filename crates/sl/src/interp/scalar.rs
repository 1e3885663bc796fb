//! The scalar reference interpreter: runs one lane at a time with ordinary control flow
//! (no masks, no uniform sharing). It exists only as a test oracle for the batched
//! interpreter: both must produce the same outputs, lane by lane, and the same FLOP count.
//!
//! Invariants: same semantics as [`super::batch`] by construction of the IR, written
//! independently except for the shared per-lane built-ins and the FLOP cost table; never
//! panics on verified IR; fuel counts statements and loop iterations per lane.

use glam::{Mat4, Vec3};

use crate::compile::CompiledShader;
use crate::ir::{BinaryOp, Block, Const, Expr, Global, Handle, LocalOrigin, Stmt, Ty, UnaryOp};
use crate::source::Span;
use crate::stdlib::LightSample;

use super::builtins::{eval_fresnel, eval_lane, Arg, LaneCtx, Out};
use super::host::ShadingHost;
use super::semantics::{binary_flops, in_cone, resolve_overrides};
use super::{array_element, RunStats, RuntimeError, ShadingBatch, Value, DEFAULT_FUEL};

/// Scalar interpreter (test oracle).
pub struct ScalarInterpreter<'s> {
    shader: &'s CompiledShader,
    overrides: Vec<Option<Value>>,
    /// Fuel per lane.
    pub fuel: u64,
}

enum Flow {
    Normal,
    Break(u32),
    Continue(u32),
    Return,
}

struct Lane<'a, 'h> {
    shader: &'a CompiledShader,
    host: &'h mut dyn ShadingHost,
    lane: usize,
    vars: Vec<Vec<Value>>,
    fuel: u64,
    p: Vec3,
    ps: Vec3,
    lights: Vec<LightSample>,
    stats: RunStats,
}

fn arg(v: &Value) -> Arg<'_> {
    match v {
        Value::Float(f) => Arg::F(*f),
        Value::Triple(t) => Arg::V(*t),
        Value::Matrix(m) => Arg::M(*m),
        Value::Str(s) => Arg::S(s),
        Value::Bool(b) => Arg::B(*b),
    }
}

fn triple(v: &Value) -> Vec3 {
    match v {
        Value::Triple(t) => *t,
        _ => Vec3::ZERO,
    }
}

impl<'s> ScalarInterpreter<'s> {
    /// An interpreter for `shader` with parameter overrides by name.
    pub fn new(shader: &'s CompiledShader, params: &[(&str, Value)]) -> Result<Self, RuntimeError> {
        Ok(Self {
            shader,
            overrides: resolve_overrides(shader, params)?,
            fuel: DEFAULT_FUEL,
        })
    }

    /// Runs every lane of `batch` separately, writing outputs back.
    pub fn run(
        &self,
        batch: &mut ShadingBatch,
        host: &mut dyn ShadingHost,
    ) -> Result<RunStats, RuntimeError> {
        batch.check()?;
        let mut total = RunStats::default();
        for lane in 0..batch.len {
            let stats = self.run_lane(batch, lane, host)?;
            total.evaluations += 1;
            total.flops += stats.flops;
            total.statements += stats.statements;
        }
        Ok(total)
    }

    fn run_lane(
        &self,
        batch: &mut ShadingBatch,
        lane: usize,
        host: &mut dyn ShadingHost,
    ) -> Result<RunStats, RuntimeError> {
        let ir = &self.shader.ir;
        let mut l = Lane {
            shader: self.shader,
            host,
            lane,
            vars: Vec::with_capacity(ir.locals.len()),
            fuel: self.fuel,
            p: batch.p[lane],
            ps: batch.ps[lane],
            lights: Vec::new(),
            stats: RunStats::default(),
        };
        for (_, local) in ir.locals.iter() {
            let v = match local.origin {
                LocalOrigin::Global(Global::E) => Value::Triple(batch.e),
                LocalOrigin::Global(Global::Time) => Value::Float(batch.time),
                LocalOrigin::Global(g) => match (batch.triple(g), batch.float(g)) {
                    (Some(v), _) => Value::Triple(v[lane]),
                    (_, Some(f)) => Value::Float(f[lane]),
                    _ => Value::zero(local.ty),
                },
                _ => Value::zero(local.ty),
            };
            l.vars.push(vec![v; local.array.unwrap_or(1) as usize]);
        }
        for (i, p) in ir.params.iter().enumerate() {
            let v = match (&self.overrides[i], p.default) {
                (Some(v), _) => v.clone(),
                (None, Some(d)) => l.eval(d)?,
                (None, None) => continue,
            };
            l.vars[p.local.index()][0] = v;
        }
        l.block(&ir.body)?;
        for (h, local) in ir.locals.iter() {
            if let LocalOrigin::Global(g) = local.origin {
                if matches!(
                    g,
                    Global::Ci
                        | Global::Oi
                        | Global::P
                        | Global::N
                        | Global::Cl
                        | Global::Ol
                        | Global::L
                ) {
                    let v = triple(&l.vars[h.index()][0]);
                    if let Some(dst) = batch.triple_mut(g) {
                        dst[lane] = v;
                    }
                }
            }
        }
        Ok(l.stats)
    }
}

impl Lane<'_, '_> {
    fn burn(&mut self, span: Span) -> Result<(), RuntimeError> {
        self.stats.statements += 1;
        if self.fuel == 0 {
            return Err(RuntimeError::OutOfFuel {
                shader: self.shader.ir.name.clone(),
                location: self.shader.describe(span),
            });
        }
        self.fuel -= 1;
        Ok(())
    }

    fn block(&mut self, b: &Block) -> Result<Flow, RuntimeError> {
        for st in b {
            self.burn(st.span)?;
            match self.stmt(&st.kind, st.span)? {
                Flow::Normal => {}
                other => return Ok(other),
            }
        }
        Ok(Flow::Normal)
    }

    fn index(
        &self,
        local: Handle<crate::ir::Local>,
        i: &Value,
        span: Span,
    ) -> Result<usize, RuntimeError> {
        let len = self.vars.get(local.index()).map_or(1, Vec::len);
        let x = match i {
            Value::Float(f) => *f,
            _ => 0.0,
        };
        array_element(x, len).ok_or_else(|| RuntimeError::IndexOutOfRange {
            shader: self.shader.ir.name.clone(),
            location: self.shader.describe(span),
            index: x,
            len,
        })
    }

    fn set(&mut self, local: Handle<crate::ir::Local>, k: usize, v: Value) {
        if let Some(slot) = self.vars.get_mut(local.index()).and_then(|s| s.get_mut(k)) {
            *slot = v;
        }
    }

    fn stmt(&mut self, s: &Stmt, span: Span) -> Result<Flow, RuntimeError> {
        match s {
            Stmt::Store {
                local,
                index,
                value,
            } => {
                let v = self.eval(*value)?;
                let k = match index {
                    Some(i) => {
                        let iv = self.eval(*i)?;
                        self.index(*local, &iv, span)?
                    }
                    None => 0,
                };
                self.set(*local, k, v);
            }
            Stmt::Eval(e) => {
                self.eval(*e)?;
            }
            Stmt::CallOut { args, outputs, .. } => {
                let vals = args
                    .iter()
                    .map(|&a| self.eval(a))
                    .collect::<Result<Vec<_>, _>>()?;
                let a: Vec<Arg<'_>> = vals.iter().map(arg).collect();
                let outs = eval_fresnel(&a, &mut self.stats.flops);
                for (o, &dst) in outs.iter().zip(outputs) {
                    let v = match o {
                        Out::F(f) => Value::Float(*f),
                        Out::V(v) => Value::Triple(*v),
                        _ => Value::Float(0.0),
                    };
                    self.set(dst, 0, v);
                }
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } => {
                let c = matches!(self.eval(*cond)?, Value::Bool(true));
                return self.block(if c { accept } else { reject });
            }
            Stmt::Loop {
                header,
                cond,
                body,
                step,
            } => loop {
                self.burn(span)?;
                match self.block(header)? {
                    Flow::Normal => {}
                    other => return Ok(other),
                }
                if !matches!(self.eval(*cond)?, Value::Bool(true)) {
                    break;
                }
                match self.block(body)? {
                    Flow::Normal | Flow::Continue(1) => {}
                    Flow::Break(1) => break,
                    Flow::Break(k) => return Ok(Flow::Break(k - 1)),
                    Flow::Continue(k) => return Ok(Flow::Continue(k - 1)),
                    Flow::Return => return Ok(Flow::Return),
                }
                match self.block(step)? {
                    Flow::Normal => {}
                    other => return Ok(other),
                }
            },
            Stmt::Break(k) => return Ok(Flow::Break(*k)),
            Stmt::Continue(k) => return Ok(Flow::Continue(*k)),
            Stmt::Scope(b) => {
                return Ok(match self.block(b)? {
                    Flow::Return | Flow::Normal => Flow::Normal,
                    other => other,
                })
            }
            Stmt::Return => return Ok(Flow::Return),
            Stmt::Illuminance {
                category,
                position,
                cone,
                body,
            } => {
                let category = match category {
                    Some(c) => match self.eval(*c)? {
                        Value::Str(s) => Some(s),
                        _ => None,
                    },
                    None => None,
                };
                let p = triple(&self.eval(*position)?);
                let cone = match cone {
                    Some((a, b)) => Some((triple(&self.eval(*a)?), self.eval(*b)?)),
                    None => None,
                };
                let mut lights = Vec::new();
                self.host
                    .light_samples(self.lane, p, category.as_deref(), &mut lights);
                lights.retain(|l| !l.ambient);
                let l_local = self.shader.ir.global_local(Global::L);
                let cl_local = self.shader.ir.global_local(Global::Cl);
                for s in lights {
                    self.burn(span)?;
                    let inside = match &cone {
                        None => true,
                        Some((axis, Value::Float(angle))) => in_cone(s.l, *axis, *angle),
                        Some(_) => false,
                    };
                    if !inside {
                        continue;
                    }
                    self.stats.flops += 10;
                    if let Some(l) = l_local {
                        self.set(l, 0, Value::Triple(s.l));
                    }
                    if let Some(c) = cl_local {
                        self.set(c, 0, Value::Triple(s.cl));
                    }
                    if let Flow::Return = self.block(body)? {
                        return Ok(Flow::Return);
                    }
                }
            }
            Stmt::Illuminate {
                position,
                cone,
                body,
            } => {
                let pos = triple(&self.eval(*position)?);
                let cone = match cone {
                    Some((a, b)) => Some((triple(&self.eval(*a)?), self.eval(*b)?)),
                    None => None,
                };
                let lvec = self.ps - pos;
                if let Some(l) = self.shader.ir.global_local(Global::L) {
                    self.set(l, 0, Value::Triple(lvec));
                }
                let inside = match &cone {
                    None => true,
                    Some((axis, Value::Float(angle))) => in_cone(lvec, *axis, *angle),
                    Some(_) => false,
                };
                if inside {
                    return self.block(body);
                }
            }
            Stmt::Solar { cone, body } => {
                if let Some((a, _)) = cone {
                    let axis = self.eval(*a)?;
                    if let Some(l) = self.shader.ir.global_local(Global::L) {
                        self.set(l, 0, axis);
                    }
                }
                return self.block(body);
            }
        }
        Ok(Flow::Normal)
    }

    fn eval(&mut self, h: Handle<Expr>) -> Result<Value, RuntimeError> {
        let ir = &self.shader.ir;
        let Some(e) = ir.exprs.get(h) else {
            return Ok(Value::Float(0.0));
        };
        let info = ir.info(h);
        Ok(match e {
            Expr::Const(c) => match c {
                Const::Float(f) => Value::Float(*f),
                Const::Triple(v) => Value::Triple(*v),
                Const::Matrix(m) => Value::Matrix(*m),
                Const::Str(s) => Value::Str(s.clone()),
                Const::Bool(b) => Value::Bool(*b),
            },
            Expr::Load(l) => self.vars[l.index()][0].clone(),
            Expr::LoadIndex(l, i) => {
                let iv = self.eval(*i)?;
                let k = self.index(*l, &iv, info.span)?;
                self.vars[l.index()][k].clone()
            }
            Expr::Unary(op, a) => {
                let a = self.eval(*a)?;
                self.stats.flops += if info.ty.is_triple() {
                    3
                } else if info.ty == Ty::Matrix {
                    16
                } else {
                    1
                };
                match (op, a) {
                    (UnaryOp::Neg, Value::Float(f)) => Value::Float(-f),
                    (UnaryOp::Neg, Value::Triple(v)) => Value::Triple(-v),
                    (UnaryOp::Neg, Value::Matrix(m)) => Value::Matrix(-m),
                    (UnaryOp::Not, Value::Bool(b)) => Value::Bool(!b),
                    (_, other) => other,
                }
            }
            Expr::Binary(op, a, b) => {
                let operand_ty = ir.info(*a).ty;
                let a = self.eval(*a)?;
                let b = self.eval(*b)?;
                self.stats.flops += binary_flops(*op, operand_ty);
                binary_value(*op, &a, &b)
            }
            Expr::Select(c, a, b) => {
                let c = matches!(self.eval(*c)?, Value::Bool(true));
                let a = self.eval(*a)?;
                let b = self.eval(*b)?;
                if c {
                    a
                } else {
                    b
                }
            }
            Expr::Splat(a) => match self.eval(*a)? {
                Value::Float(f) if info.ty == Ty::Matrix => Value::Matrix(Mat4::IDENTITY * f),
                Value::Float(f) => Value::Triple(Vec3::splat(f)),
                other => other,
            },
            Expr::Retag(a) => self.eval(*a)?,
            Expr::Construct(parts) => {
                let mut fs = Vec::with_capacity(parts.len());
                for &p in parts {
                    fs.push(match self.eval(p)? {
                        Value::Float(f) => f,
                        _ => 0.0,
                    });
                }
                if fs.len() == 16 {
                    let mut a = [0.0f32; 16];
                    a.copy_from_slice(&fs);
                    Value::Matrix(Mat4::from_cols_array(&a))
                } else {
                    Value::Triple(Vec3::new(fs[0], fs[1], fs[2]))
                }
            }
            Expr::Call(b, args) => {
                let vals = args
                    .iter()
                    .map(|&a| self.eval(a))
                    .collect::<Result<Vec<_>, _>>()?;
                let a: Vec<Arg<'_>> = vals.iter().map(arg).collect();
                let mut ctx = LaneCtx {
                    host: &mut *self.host,
                    lane: self.lane,
                    p: self.p,
                    lights: &mut self.lights,
                    flops: &mut self.stats.flops,
                };
                match eval_lane(*b, &a, &mut ctx) {
                    Ok(Out::F(f)) => Value::Float(f),
                    Ok(Out::V(v)) => Value::Triple(v),
                    Ok(Out::M(m)) => Value::Matrix(m),
                    Ok(Out::Void) => Value::Float(0.0),
                    Err(message) => {
                        return Err(RuntimeError::Host {
                            shader: ir.name.clone(),
                            location: self.shader.describe(info.span),
                            message,
                        })
                    }
                }
            }
        })
    }
}

fn binary_value(op: BinaryOp, a: &Value, b: &Value) -> Value {
    use BinaryOp as O;
    use Value as V;
    match (a, b) {
        (V::Float(x), V::Float(y)) => {
            let (x, y) = (*x, *y);
            match op {
                O::Add => V::Float(x + y),
                O::Sub => V::Float(x - y),
                O::Mul => V::Float(x * y),
                O::Div => V::Float(x / y),
                O::Lt => V::Bool(x < y),
                O::Le => V::Bool(x <= y),
                O::Gt => V::Bool(x > y),
                O::Ge => V::Bool(x >= y),
                O::Eq => V::Bool(x == y),
                O::Ne => V::Bool(x != y),
                _ => V::Float(x),
            }
        }
        (V::Triple(x), V::Triple(y)) => {
            let (x, y) = (*x, *y);
            match op {
                O::Add => V::Triple(x + y),
                O::Sub => V::Triple(x - y),
                O::Mul => V::Triple(x * y),
                O::Div => V::Triple(x / y),
                O::Dot => V::Float(x.dot(y)),
                O::Cross => V::Triple(x.cross(y)),
                O::Eq => V::Bool(x == y),
                O::Ne => V::Bool(x != y),
                _ => V::Triple(x),
            }
        }
        (V::Matrix(x), V::Matrix(y)) => {
            let (x, y) = (*x, *y);
            match op {
                O::Add => V::Matrix(x + y),
                O::Sub => V::Matrix(x - y),
                O::Mul => V::Matrix(x * y),
                O::Div => V::Matrix(x * y.inverse()),
                O::Eq => V::Bool(x == y),
                O::Ne => V::Bool(x != y),
                _ => V::Matrix(x),
            }
        }
        (V::Bool(x), V::Bool(y)) => match op {
            O::And => V::Bool(*x && *y),
            O::Or => V::Bool(*x || *y),
            _ => V::Bool(*x),
        },
        (V::Str(x), V::Str(y)) => match op {
            O::Eq => V::Bool(x == y),
            O::Ne => V::Bool(x != y),
            _ => V::Str(x.clone()),
        },
        (a, _) => a.clone(),
    }
}
