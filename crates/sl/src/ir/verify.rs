//! IR verifier: the contract between the front end and the interpreters.
//!
//! Invariants checked (each failure names the invariant and the source span):
//! 1. **Bounds** — every expression and local handle is inside its arena; `info` has one entry
//!    per expression.
//! 2. **Trees** — every expression is referenced at most once (by a statement, a parameter
//!    default or another expression), and children precede their parent in the arena, so
//!    evaluation order is the arena order and there are no cycles.
//! 3. **Types** — every operation is applied to operand types it is defined for:
//!    `Add/Sub/Mul/Div` on two equal types among float, triples, matrix (result that type);
//!    `Dot` on two point-likes (float), `Cross` on two point-likes (vector); `Lt/Le/Gt/Ge` on
//!    floats, `Eq/Ne` on equal non-bool types, `And/Or/Not` on bools (bool); `Neg` on float,
//!    triple or matrix; `Select` with a bool condition and branches of the result type; `Splat`
//!    from float to triple/matrix; `Retag` between triples; `Construct` of 3 floats to a triple
//!    or 16 to a matrix; `Call` with exactly the built-in's argument count.
//! 4. **Locals** — `Load` reads non-arrays, `LoadIndex` arrays with a float index; stores have
//!    the local's type and an index exactly when the local is an array.
//! 5. **Uniformity** — an expression marked uniform has only uniform operands and is not an
//!    always-varying built-in; uniform locals are stored only uniform values, never under
//!    varying control flow.
//! 6. **Control flow** — `If`/`Loop` conditions are bools; `Break(n)`/`Continue(n)` have at
//!    least `n` enclosing loops inside the innermost scope; `Illuminance` occurs only in surface
//!    shaders, `Illuminate`/`Solar` only in light shaders; `CallOut` stores exactly the
//!    built-in's output count into varying locals.
//! 7. **Parameters** — parameter `i`'s local has origin `Param(i)`; defaults have its type.

use thiserror::Error;

use super::builtin::SIGNATURES;
use super::{BinaryOp, Block, Builtin, Expr, Handle, LocalOrigin, Shader, Stmt, Ty, UnaryOp};
use crate::ir::ShaderKind;
use crate::source::Span;

/// One violated invariant.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("IR invariant violated: {message}")]
pub struct VerifyError {
    /// What is wrong.
    pub message: String,
    /// Where (in the preprocessed text).
    pub span: Span,
}

/// Checks every invariant of the module doc; returns all violations.
pub fn verify(shader: &Shader) -> Result<(), Vec<VerifyError>> {
    let mut v = Verifier {
        s: shader,
        used: vec![false; shader.exprs.len()],
        errors: Vec::new(),
    };
    if shader.info.len() != shader.exprs.len() {
        v.fail(
            "info table length differs from the expression arena",
            Span::default(),
        );
    }
    for (i, p) in shader.params.iter().enumerate() {
        match shader.locals.get(p.local) {
            Some(l) if l.origin == LocalOrigin::Param(i as u32) => {
                if let Some(d) = p.default {
                    v.expr_root(d, l.span);
                    if v.ty(d) != Some(l.ty) {
                        v.fail(
                            format!("default of parameter `{}` has the wrong type", l.name),
                            l.span,
                        );
                    }
                }
            }
            _ => v.fail(
                format!("parameter {i} does not name a Param local"),
                Span::default(),
            ),
        }
    }
    v.block(&shader.body, 0, false);
    if v.errors.is_empty() {
        Ok(())
    } else {
        Err(v.errors)
    }
}

struct Verifier<'a> {
    s: &'a Shader,
    used: Vec<bool>,
    errors: Vec<VerifyError>,
}

/// Number of arguments a built-in takes.
pub fn builtin_arity(b: Builtin) -> Option<usize> {
    match b {
        Builtin::Spline { knots, .. } => Some(usize::from(knots) + 1),
        Builtin::Fresnel | Builtin::FresnelRt => Some(3),
        // Only reached through `matrix "space" (…)` casts, so not in the table.
        Builtin::MatrixInSpace => Some(2),
        _ => SIGNATURES
            .iter()
            .find(|s| s.builtin == b)
            .map(|s| s.params.len()),
    }
}

impl Verifier<'_> {
    fn fail(&mut self, message: impl Into<String>, span: Span) {
        self.errors.push(VerifyError {
            message: message.into(),
            span,
        });
    }

    fn ty(&self, h: Handle<Expr>) -> Option<Ty> {
        self.s.info.get(h.index()).map(|i| i.ty)
    }

    fn uniform(&self, h: Handle<Expr>) -> bool {
        self.s.info.get(h.index()).is_some_and(|i| i.uniform)
    }

    /// Marks a root expression (referenced from a statement) and checks it.
    fn expr_root(&mut self, h: Handle<Expr>, span: Span) {
        self.use_child(h, None, span);
    }

    fn use_child(&mut self, h: Handle<Expr>, parent: Option<Handle<Expr>>, span: Span) {
        let Some(used) = self.used.get_mut(h.index()) else {
            self.fail(format!("expression {h:?} out of bounds"), span);
            return;
        };
        if *used {
            self.fail(
                format!("expression {h:?} used twice (IR must be a tree)"),
                span,
            );
            return;
        }
        *used = true;
        if let Some(p) = parent {
            if h >= p {
                self.fail(
                    format!("expression {h:?} does not precede its parent {p:?}"),
                    span,
                );
                return;
            }
        }
        self.check_expr(h);
    }

    fn check_expr(&mut self, h: Handle<Expr>) {
        let Some(e) = self.s.exprs.get(h) else { return };
        let info = self.s.info(h);
        let span = info.span;
        let children: Vec<Handle<Expr>> = match e {
            Expr::Const(_) | Expr::Load(_) => Vec::new(),
            Expr::LoadIndex(_, i) | Expr::Unary(_, i) | Expr::Splat(i) | Expr::Retag(i) => vec![*i],
            Expr::Binary(_, a, b) => vec![*a, *b],
            Expr::Select(c, a, b) => vec![*c, *a, *b],
            Expr::Construct(v) | Expr::Call(_, v) => v.clone(),
        };
        for &c in &children {
            self.use_child(c, Some(h), span);
        }
        if self
            .errors
            .iter()
            .any(|e| e.message.contains("out of bounds"))
        {
            return;
        }
        let t = info.ty;
        let cty: Vec<Ty> = children.iter().filter_map(|&c| self.ty(c)).collect();
        let ok = match e {
            Expr::Const(c) => {
                matches!(
                    (c, t),
                    (super::Const::Float(_), Ty::Float)
                        | (super::Const::Matrix(_), Ty::Matrix)
                        | (super::Const::Str(_), Ty::String)
                        | (super::Const::Bool(_), Ty::Bool)
                ) || matches!(c, super::Const::Triple(_)) && t.is_triple()
            }
            Expr::Load(l) => match self.s.locals.get(*l) {
                Some(local) => {
                    local.array.is_none() && local.ty == t && (!info.uniform || local.uniform)
                }
                None => {
                    self.fail(format!("local {l:?} out of bounds"), span);
                    return;
                }
            },
            Expr::LoadIndex(l, _) => match self.s.locals.get(*l) {
                Some(local) => {
                    local.array.is_some()
                        && local.ty == t
                        && cty == [Ty::Float]
                        && (!info.uniform || local.uniform)
                }
                None => {
                    self.fail(format!("local {l:?} out of bounds"), span);
                    return;
                }
            },
            Expr::Unary(UnaryOp::Neg, _) => {
                cty == [t] && (t == Ty::Float || t.is_triple() || t == Ty::Matrix)
            }
            Expr::Unary(UnaryOp::Not, _) => cty == [Ty::Bool] && t == Ty::Bool,
            Expr::Binary(op, _, _) => {
                let [a, b] = cty[..] else { return };
                match op {
                    BinaryOp::Add | BinaryOp::Sub | BinaryOp::Mul | BinaryOp::Div => {
                        a == b && a == t && (t == Ty::Float || t.is_triple() || t == Ty::Matrix)
                    }
                    BinaryOp::Dot => a.is_pointlike() && b.is_pointlike() && t == Ty::Float,
                    BinaryOp::Cross => a.is_pointlike() && b.is_pointlike() && t == Ty::Vector,
                    BinaryOp::Lt | BinaryOp::Le | BinaryOp::Gt | BinaryOp::Ge => {
                        a == Ty::Float && b == Ty::Float && t == Ty::Bool
                    }
                    BinaryOp::Eq | BinaryOp::Ne => a == b && a != Ty::Bool && t == Ty::Bool,
                    BinaryOp::And | BinaryOp::Or => a == Ty::Bool && b == Ty::Bool && t == Ty::Bool,
                }
            }
            Expr::Select(..) => cty.len() == 3 && cty[0] == Ty::Bool && cty[1] == t && cty[2] == t,
            Expr::Splat(_) => cty == [Ty::Float] && (t.is_triple() || t == Ty::Matrix),
            Expr::Retag(_) => cty.len() == 1 && cty[0].is_triple() && t.is_triple(),
            Expr::Construct(_) => {
                cty.iter().all(|&c| c == Ty::Float)
                    && ((cty.len() == 3 && t.is_triple()) || (cty.len() == 16 && t == Ty::Matrix))
            }
            Expr::Call(b, _) => {
                if builtin_arity(*b) != Some(cty.len()) {
                    self.fail(format!("call of {b:?} with {} arguments", cty.len()), span);
                }
                if info.uniform && b.is_always_varying() {
                    self.fail(format!("{b:?} is always varying but marked uniform"), span);
                }
                true
            }
        };
        if !ok {
            self.fail(
                format!("ill-typed expression {h:?} ({e:?} : {})", t.name()),
                span,
            );
        }
        if info.uniform && children.iter().any(|&c| !self.uniform(c)) {
            self.fail(
                format!("expression {h:?} marked uniform has a varying operand"),
                span,
            );
        }
    }

    fn cond(&mut self, c: Handle<Expr>, span: Span) {
        self.expr_root(c, span);
        if self.ty(c) != Some(Ty::Bool) {
            self.fail("condition is not a bool", span);
        }
    }

    fn block(&mut self, b: &Block, loops: u32, varying: bool) {
        for st in b {
            let span = st.span;
            match &st.kind {
                Stmt::Store {
                    local,
                    index,
                    value,
                } => {
                    self.expr_root(*value, span);
                    if let Some(i) = index {
                        self.expr_root(*i, span);
                        if self.ty(*i) != Some(Ty::Float) {
                            self.fail("array index is not a float", span);
                        }
                    }
                    match self.s.locals.get(*local) {
                        Some(l) => {
                            if Some(l.ty) != self.ty(*value) {
                                self.fail(
                                    format!("store to `{}` has the wrong type", l.name),
                                    span,
                                );
                            }
                            if l.array.is_some() != index.is_some() {
                                self.fail(format!("store to `{}` has a wrong index", l.name), span);
                            }
                            let idx_varying = index.is_some_and(|i| !self.uniform(i));
                            if l.uniform && (varying || !self.uniform(*value) || idx_varying) {
                                self.fail(
                                    format!("uniform `{}` stored a varying value", l.name),
                                    span,
                                );
                            }
                        }
                        None => self.fail(format!("local {local:?} out of bounds"), span),
                    }
                }
                Stmt::Eval(e) => self.expr_root(*e, span),
                Stmt::CallOut {
                    builtin,
                    args,
                    outputs,
                } => {
                    for &a in args {
                        self.expr_root(a, span);
                    }
                    if builtin_arity(*builtin) != Some(args.len())
                        || outputs.len() != builtin.outputs()
                    {
                        self.fail(
                            format!("{builtin:?} with wrong argument or output count"),
                            span,
                        );
                    }
                    for o in outputs {
                        match self.s.locals.get(*o) {
                            Some(l) if !l.uniform && l.array.is_none() => {}
                            _ => self.fail("CallOut output must be a varying scalar local", span),
                        }
                    }
                }
                Stmt::If {
                    cond,
                    accept,
                    reject,
                } => {
                    self.cond(*cond, span);
                    let v = varying || !self.uniform(*cond);
                    self.block(accept, loops, v);
                    self.block(reject, loops, v);
                }
                Stmt::Loop {
                    header,
                    cond,
                    body,
                    step,
                } => {
                    self.block(header, loops, varying);
                    self.cond(*cond, span);
                    let v = varying || !self.uniform(*cond);
                    self.block(body, loops + 1, v);
                    self.block(step, loops + 1, v);
                }
                Stmt::Break(n) | Stmt::Continue(n) => {
                    if *n == 0 || *n > loops {
                        self.fail(
                            format!("break/continue {n} with {loops} enclosing loops"),
                            span,
                        );
                    }
                }
                Stmt::Scope(b) => self.block(b, 0, varying),
                Stmt::Return => {}
                Stmt::Illuminance {
                    category,
                    position,
                    cone,
                    body,
                } => {
                    if self.s.kind != ShaderKind::Surface {
                        self.fail("illuminance outside a surface shader", span);
                    }
                    if let Some(c) = category {
                        self.expr_root(*c, span);
                    }
                    self.expr_root(*position, span);
                    self.cone(*cone, span);
                    self.block(body, loops, true);
                }
                Stmt::Illuminate {
                    position,
                    cone,
                    body,
                } => {
                    if self.s.kind != ShaderKind::Light {
                        self.fail("illuminate outside a light shader", span);
                    }
                    self.expr_root(*position, span);
                    self.cone(*cone, span);
                    self.block(body, loops, true);
                }
                Stmt::Solar { cone, body } => {
                    if self.s.kind != ShaderKind::Light {
                        self.fail("solar outside a light shader", span);
                    }
                    self.cone(*cone, span);
                    self.block(body, loops, true);
                }
            }
        }
    }

    fn cone(&mut self, cone: Option<(Handle<Expr>, Handle<Expr>)>, span: Span) {
        if let Some((a, b)) = cone {
            self.expr_root(a, span);
            self.expr_root(b, span);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::{Arena, Const, ExprInfo, Local, Statement};

    fn shader() -> Shader {
        Shader {
            kind: ShaderKind::Surface,
            name: "t".into(),
            params: Vec::new(),
            locals: Arena::default(),
            exprs: Arena::default(),
            info: Vec::new(),
            body: Vec::new(),
        }
    }

    fn push(s: &mut Shader, e: Expr, ty: Ty, uniform: bool) -> Handle<Expr> {
        s.info.push(ExprInfo {
            ty,
            uniform,
            span: Span::default(),
        });
        s.exprs.push(e)
    }

    fn local(s: &mut Shader, ty: Ty, uniform: bool) -> Handle<crate::ir::Local> {
        s.locals.push(Local {
            phase: None,
            name: "x".into(),
            ty,
            array: None,
            uniform,
            origin: LocalOrigin::Var,
            span: Span::default(),
        })
    }

    fn stmt(kind: Stmt) -> Statement {
        Statement {
            kind,
            span: Span::default(),
        }
    }

    fn messages(s: &Shader) -> Vec<String> {
        verify(s)
            .err()
            .unwrap_or_default()
            .into_iter()
            .map(|e| e.message)
            .collect()
    }

    #[test]
    fn accepts_well_formed_ir() {
        let mut s = shader();
        let x = local(&mut s, Ty::Float, false);
        let one = push(&mut s, Expr::Const(Const::Float(1.0)), Ty::Float, true);
        let ld = push(&mut s, Expr::Load(x), Ty::Float, false);
        let add = push(
            &mut s,
            Expr::Binary(BinaryOp::Add, one, ld),
            Ty::Float,
            false,
        );
        s.body.push(stmt(Stmt::Store {
            local: x,
            index: None,
            value: add,
        }));
        assert!(verify(&s).is_ok());
    }

    #[test]
    fn rejects_each_broken_invariant() {
        // Shared subexpression (not a tree).
        let mut s = shader();
        let x = local(&mut s, Ty::Float, false);
        let one = push(&mut s, Expr::Const(Const::Float(1.0)), Ty::Float, true);
        let add = push(
            &mut s,
            Expr::Binary(BinaryOp::Add, one, one),
            Ty::Float,
            true,
        );
        s.body.push(stmt(Stmt::Store {
            local: x,
            index: None,
            value: add,
        }));
        assert!(messages(&s).iter().any(|m| m.contains("used twice")));

        // Ill-typed: adding a float to a colour without a splat.
        let mut s = shader();
        let x = local(&mut s, Ty::Color, false);
        let f = push(&mut s, Expr::Const(Const::Float(1.0)), Ty::Float, true);
        let c = push(
            &mut s,
            Expr::Const(Const::Triple(glam::Vec3::ONE)),
            Ty::Color,
            true,
        );
        let add = push(&mut s, Expr::Binary(BinaryOp::Add, f, c), Ty::Color, true);
        s.body.push(stmt(Stmt::Store {
            local: x,
            index: None,
            value: add,
        }));
        assert!(messages(&s).iter().any(|m| m.contains("ill-typed")));

        // Store type mismatch, uniform local fed a varying value, out-of-range handle.
        let mut s = shader();
        let u = local(&mut s, Ty::Float, true);
        let v = local(&mut s, Ty::Float, false);
        let c = push(
            &mut s,
            Expr::Const(Const::Triple(glam::Vec3::ONE)),
            Ty::Color,
            true,
        );
        s.body.push(stmt(Stmt::Store {
            local: v,
            index: None,
            value: c,
        }));
        let ld = push(&mut s, Expr::Load(v), Ty::Float, false);
        s.body.push(stmt(Stmt::Store {
            local: u,
            index: None,
            value: ld,
        }));
        s.body.push(stmt(Stmt::Eval(Handle::from_index(99))));
        let m = messages(&s);
        assert!(m.iter().any(|m| m.contains("wrong type")), "{m:?}");
        assert!(m.iter().any(|m| m.contains("uniform")), "{m:?}");
        assert!(m.iter().any(|m| m.contains("out of bounds")), "{m:?}");

        // Control flow: break outside a loop, non-bool condition, illuminate in a surface.
        let mut s = shader();
        s.body.push(stmt(Stmt::Break(1)));
        let f = push(&mut s, Expr::Const(Const::Float(1.0)), Ty::Float, true);
        s.body.push(stmt(Stmt::If {
            cond: f,
            accept: Vec::new(),
            reject: Vec::new(),
        }));
        let p = push(
            &mut s,
            Expr::Const(Const::Triple(glam::Vec3::ZERO)),
            Ty::Point,
            true,
        );
        s.body.push(stmt(Stmt::Illuminate {
            position: p,
            cone: None,
            body: Vec::new(),
        }));
        let m = messages(&s);
        assert!(m.iter().any(|m| m.contains("break/continue")), "{m:?}");
        assert!(m.iter().any(|m| m.contains("not a bool")), "{m:?}");
        assert!(m.iter().any(|m| m.contains("illuminate outside")), "{m:?}");

        // A child that does not precede its parent, and a wrong built-in arity.
        let mut s = shader();
        let neg = push(
            &mut s,
            Expr::Unary(crate::ir::UnaryOp::Neg, Handle::from_index(1)),
            Ty::Float,
            true,
        );
        let _late = push(&mut s, Expr::Const(Const::Float(2.0)), Ty::Float, true);
        s.body.push(stmt(Stmt::Eval(neg)));
        let a = push(&mut s, Expr::Const(Const::Float(2.0)), Ty::Float, true);
        let call = push(&mut s, Expr::Call(Builtin::Pow, vec![a]), Ty::Float, true);
        s.body.push(stmt(Stmt::Eval(call)));
        let m = messages(&s);
        assert!(m.iter().any(|m| m.contains("does not precede")), "{m:?}");
        assert!(m.iter().any(|m| m.contains("with 1 arguments")), "{m:?}");
    }
}
