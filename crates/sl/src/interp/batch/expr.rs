//! Expressions: constants, loads, operators, built-in calls (kernels over whole lanes or
//! per-lane evaluation) and `shadermap_store`.

use super::*;

impl Run<'_, '_> {
    pub(super) fn eval(&mut self, h: Handle<Expr>) -> Result<Reg, RuntimeError> {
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

    pub(super) fn call(
        &mut self,
        b: Builtin,
        regs: &[Reg],
        ty: Ty,
        span: Span,
    ) -> Result<Reg, RuntimeError> {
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
    pub(super) fn shadermap_store(
        &mut self,
        regs: &[Reg],
        span: Span,
    ) -> Result<Reg, RuntimeError> {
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
    pub(super) fn host_error(&self, span: Span, message: String) -> RuntimeError {
        RuntimeError::Host {
            shader: self.shader.ir.name.clone(),
            location: self.shader.describe(span),
            message,
        }
    }
}
