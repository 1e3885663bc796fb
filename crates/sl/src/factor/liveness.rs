//! Live locals and dead-store removal on structured IR: what lets each generated phase keep
//! only the work it needs (the dynamic phase drops the static computation whose results it
//! reads from the shadermap; the static phase drops what no `shadermap_store` uses).
//!
//! Backward liveness: a local is live where a later statement may read it before every path
//! overwrites it. A whole store kills its local only when it runs on every lane that reached
//! the enclosing scope (outside `if`, loops and illuminance, in a scope with no `return`
//! before its end); any other store may leave old values on some lanes. `break`, `continue` and
//! `return` take the live set of their target; loops and illuminance iterate to the fixpoint.
//! [`prune`] removes stores (and `fresnel` calls) whose locals are dead, then compounds left
//! empty. Control statements and `shadermap_store` calls always stay.
//!
//! Invariant: the pruned shader computes the same live-at-end values on every lane.

use crate::ir::{Block, Expr, Handle, Local, Shader, Statement, Stmt};

type Live = Vec<bool>;

/// What survives of one statement, with its child blocks' verdicts.
#[derive(Clone, Debug)]
struct Keep {
    keep: bool,
    blocks: Vec<Vec<Keep>>,
}

impl Keep {
    fn leaf(keep: bool) -> Keep {
        Keep {
            keep,
            blocks: Vec::new(),
        }
    }

    fn of(blocks: Vec<Vec<Keep>>) -> Keep {
        let keep = blocks.iter().flatten().any(|k| k.keep);
        Keep { keep, blocks }
    }
}

fn union(a: &mut Live, b: &Live) {
    for (x, y) in a.iter_mut().zip(b) {
        *x |= *y;
    }
}

/// Whether `b` returns (outside nested scopes, whose returns are their own).
fn has_return(b: &[Statement]) -> bool {
    b.iter().any(|s| match &s.kind {
        Stmt::Return => true,
        Stmt::If { accept, reject, .. } => has_return(accept) || has_return(reject),
        Stmt::Loop {
            header, body, step, ..
        } => has_return(header) || has_return(body) || has_return(step),
        Stmt::Illuminance { body, .. }
        | Stmt::Illuminate { body, .. }
        | Stmt::Solar { body, .. } => has_return(body),
        _ => false,
    })
}

/// A scope whose statements run on every lane that enters it: no `return` but a last one.
fn scope_clean(b: &Block) -> bool {
    match b.split_last() {
        Some((last, rest)) if matches!(last.kind, Stmt::Return) => !has_return(rest),
        _ => !has_return(b),
    }
}

/// Removes dead stores from `shader`; `live_at_end` are read after the body (outputs).
pub fn prune(shader: &mut Shader, live_at_end: &[Handle<Local>]) {
    let mut out = vec![false; shader.locals.len()];
    for l in live_at_end {
        if let Some(f) = out.get_mut(l.index()) {
            *f = true;
        }
    }
    let body = std::mem::take(&mut shader.body);
    let mut w = Walker {
        s: shader,
        loops: Vec::new(),
        exits: vec![out.clone()],
    };
    let (_, keep) = w.block(&body, &out, scope_clean(&body));
    shader.body = apply(body, &keep);
}

fn apply(b: Block, keep: &[Keep]) -> Block {
    b.into_iter()
        .zip(keep)
        .filter(|(_, k)| k.keep)
        .map(|(mut st, k)| {
            let blocks = &k.blocks;
            let sub = |b: &mut Block, i: usize| {
                if let Some(k) = blocks.get(i) {
                    *b = apply(std::mem::take(b), k);
                }
            };
            match &mut st.kind {
                Stmt::If { accept, reject, .. } => {
                    sub(accept, 0);
                    sub(reject, 1);
                }
                Stmt::Loop {
                    header, body, step, ..
                } => {
                    sub(header, 0);
                    sub(body, 1);
                    sub(step, 2);
                }
                Stmt::Scope(b)
                | Stmt::Illuminance { body: b, .. }
                | Stmt::Illuminate { body: b, .. }
                | Stmt::Solar { body: b, .. } => {
                    sub(b, 0);
                }
                _ => {}
            }
            st
        })
        .collect()
}

struct Walker<'a> {
    s: &'a Shader,
    /// Per enclosing loop: live after it (`break`) and at its step (`continue`).
    loops: Vec<(Live, Live)>,
    /// Per enclosing scope: live after it (`return`).
    exits: Vec<Live>,
}

impl Walker<'_> {
    fn uses(&self, h: Handle<Expr>, live: &mut Live) {
        let Some(e) = self.s.exprs.get(h) else {
            return;
        };
        let mut mark = |l: Handle<Local>| {
            if let Some(f) = live.get_mut(l.index()) {
                *f = true;
            }
        };
        match e {
            Expr::Const(_) => {}
            Expr::Load(l) => mark(*l),
            Expr::LoadIndex(l, i) => {
                mark(*l);
                self.uses(*i, live);
            }
            Expr::Unary(_, a) | Expr::Splat(a) | Expr::Retag(a) => self.uses(*a, live),
            Expr::Binary(_, a, b) => {
                self.uses(*a, live);
                self.uses(*b, live);
            }
            Expr::Select(c, a, b) => {
                self.uses(*c, live);
                self.uses(*a, live);
                self.uses(*b, live);
            }
            Expr::Construct(hs) | Expr::Call(_, hs) => {
                for h in hs {
                    self.uses(*h, live);
                }
            }
        }
    }

    fn is_live(live: &Live, l: Handle<Local>) -> bool {
        live.get(l.index()).copied().unwrap_or(true)
    }

    fn kill(live: &mut Live, l: Handle<Local>) {
        if let Some(f) = live.get_mut(l.index()) {
            *f = false;
        }
    }

    fn block(&mut self, b: &Block, out: &Live, uncond: bool) -> (Live, Vec<Keep>) {
        let mut live = out.clone();
        let mut keep = Vec::with_capacity(b.len());
        for st in b.iter().rev() {
            let (l, k) = self.stmt(&st.kind, &live, uncond);
            live = l;
            keep.push(k);
        }
        keep.reverse();
        (live, keep)
    }

    fn stmt(&mut self, kind: &Stmt, out: &Live, uncond: bool) -> (Live, Keep) {
        let mut live = out.clone();
        match kind {
            Stmt::Store {
                local,
                index,
                value,
            } => {
                if !Self::is_live(out, *local) {
                    return (live, Keep::leaf(false));
                }
                if uncond && index.is_none() {
                    Self::kill(&mut live, *local);
                }
                self.uses(*value, &mut live);
                if let Some(i) = index {
                    self.uses(*i, &mut live);
                }
                (live, Keep::leaf(true))
            }
            Stmt::CallOut { args, outputs, .. } => {
                if !outputs.iter().any(|o| Self::is_live(out, *o)) {
                    return (live, Keep::leaf(false));
                }
                if uncond {
                    for o in outputs {
                        Self::kill(&mut live, *o);
                    }
                }
                for a in args {
                    self.uses(*a, &mut live);
                }
                (live, Keep::leaf(true))
            }
            Stmt::Eval(e) => {
                self.uses(*e, &mut live);
                (live, Keep::leaf(true))
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } => {
                let (mut a, ka) = self.block(accept, out, false);
                let (r, kr) = self.block(reject, out, false);
                union(&mut a, &r);
                let keep = Keep::of(vec![ka, kr]);
                if !keep.keep {
                    return (live, keep);
                }
                self.uses(*cond, &mut a);
                (a, keep)
            }
            Stmt::Loop {
                header,
                cond,
                body,
                step,
            } => {
                let mut head = out.clone();
                loop {
                    self.loops.push((out.clone(), Vec::new()));
                    let (step_in, ks) = self.block(step, &head, false);
                    if let Some(top) = self.loops.last_mut() {
                        top.1 = step_in.clone();
                    }
                    let (mut cond_in, kb) = self.block(body, &step_in, false);
                    self.loops.pop();
                    union(&mut cond_in, out);
                    self.uses(*cond, &mut cond_in);
                    let (header_in, kh) = self.block(header, &cond_in, false);
                    let mut next = head.clone();
                    union(&mut next, &header_in);
                    if next == head {
                        let keep = Keep::of(vec![kh, kb, ks]);
                        if !keep.keep {
                            return (live, keep);
                        }
                        return (header_in, keep);
                    }
                    head = next;
                }
            }
            Stmt::Break(n) | Stmt::Continue(n) => {
                let target = (*n as usize)
                    .checked_sub(1)
                    .and_then(|k| self.loops.len().checked_sub(k + 1))
                    .and_then(|i| self.loops.get(i));
                let live = match (target, kind) {
                    (Some((after, _)), Stmt::Break(_)) => after.clone(),
                    (Some((_, step)), _) => step.clone(),
                    // Malformed: keep everything alive.
                    (None, _) => vec![true; out.len()],
                };
                (live, Keep::leaf(true))
            }
            Stmt::Return => {
                let live = self
                    .exits
                    .last()
                    .cloned()
                    .unwrap_or_else(|| vec![true; out.len()]);
                (live, Keep::leaf(true))
            }
            Stmt::Scope(b) => {
                self.exits.push(out.clone());
                let (l, k) = self.block(b, out, uncond && scope_clean(b));
                self.exits.pop();
                let keep = Keep::of(vec![k]);
                if !keep.keep {
                    return (live, keep);
                }
                (l, keep)
            }
            Stmt::Illuminance {
                category,
                position,
                cone,
                body,
            } => {
                let (mut l, keep) = self.repeated(body, out);
                if !keep.keep {
                    return (live, keep);
                }
                for h in category.iter().chain([position]) {
                    self.uses(*h, &mut l);
                }
                if let Some((a, b)) = cone {
                    self.uses(*a, &mut l);
                    self.uses(*b, &mut l);
                }
                (l, keep)
            }
            Stmt::Illuminate {
                position,
                cone,
                body,
            } => {
                let (mut l, keep) = self.repeated(body, out);
                self.uses(*position, &mut l);
                if let Some((a, b)) = cone {
                    self.uses(*a, &mut l);
                    self.uses(*b, &mut l);
                }
                (l, Keep { keep: true, ..keep })
            }
            Stmt::Solar { cone, body } => {
                let (mut l, keep) = self.repeated(body, out);
                if let Some((a, b)) = cone {
                    self.uses(*a, &mut l);
                    self.uses(*b, &mut l);
                }
                (l, Keep { keep: true, ..keep })
            }
        }
    }

    /// A body run zero or more times, to the fixpoint.
    fn repeated(&mut self, body: &Block, out: &Live) -> (Live, Keep) {
        let mut after = out.clone();
        loop {
            let (body_in, k) = self.block(body, &after, false);
            let mut next = after.clone();
            union(&mut next, &body_in);
            if next == after {
                return (after, Keep::of(vec![k]));
            }
            after = next;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::prune;
    use crate::factor::walk::outputs;
    use crate::ir::print::print_shader;

    fn pruned(text: &str) -> String {
        let c = crate::compile(crate::Input::Source { name: "t.sl", text }, &[])
            .unwrap_or_else(|d| panic!("{}", d.render_to_string()));
        let mut s = c.ir;
        let live = outputs(&s);
        prune(&mut s, &live);
        print_shader(&s)
    }

    #[test]
    fn overwritten_stores_go_and_conditional_ones_keep_what_they_may_not_overwrite() {
        let text = pruned(
            "surface f() { float a = sin(s); a = t; float b = cos(s); if (t > .5) b = 1;\n\
             float unused = exp(s); Ci = color(a, b, 0); }",
        );
        assert!(!text.contains("(sin"), "overwritten on every lane:\n{text}");
        assert!(!text.contains("(exp"), "never read:\n{text}");
        assert!(text.contains("(cos"), "read where t <= .5:\n{text}");
    }

    #[test]
    fn loops_and_early_returns_keep_their_live_values() {
        let text = pruned(
            "float g(float x) { float r = sqrt(x); if (x > .5) return r; r = 2; return r; }\n\
             surface f() { float a = 0, i; for (i = 0; i < 3; i += 1) a += log(i + 2);\n\
             Ci = color(a, g(s), 0); }",
        );
        assert!(
            text.contains("(log"),
            "the loop's sum is read after it:\n{text}"
        );
        assert!(
            text.contains("(sqrt"),
            "returned before the overwrite:\n{text}"
        );
    }
}
