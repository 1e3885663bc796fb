//! Statements under the lane mask: blocks, stores (masked, copy on write), array bounds,
//! `if`/loops/`break`/`continue`/`return`, `illuminance` and `illuminate` (with their cone test).

use super::*;

impl Run<'_, '_> {
    pub(super) fn block(&mut self, b: &Block) -> Result<(), RuntimeError> {
        for st in b {
            if self.active == 0 {
                return Ok(());
            }
            self.burn(st.span)?;
            self.stmt(&st.kind, st.span)?;
        }
        Ok(())
    }

    pub(super) fn store(
        &mut self,
        local: Handle<crate::ir::Local>,
        index: Option<&Reg>,
        value: &Reg,
    ) {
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
    pub(super) fn check_index(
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

    pub(super) fn stmt(&mut self, s: &Stmt, span: Span) -> Result<(), RuntimeError> {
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
}

pub(super) trait ConeTest {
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
