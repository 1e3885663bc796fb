//! Lowering of expressions: literals, names, operators with RSL's implicit conversions,
//! ternaries, assignments (hoisted into statements, the value re-read), casts and typed
//! constructors (`point "shader" (…)`, `color "hsv" (…)`).
//!
//! Invariant: every expression returned is typed per the verifier's rules; `None` means an
//! error was reported.

use crate::ir::{self, Builtin, Expr, Ty};
use crate::source::Span;

use super::{base_ty, Lowerer, H};
use crate::front::ast::{self, BaseType, ExprKind};

/// The first assignment inside an expression, if any.
fn find_assignment(e: &ast::Expr) -> Option<&ast::Expr> {
    match &e.kind {
        ExprKind::Assign(..) => Some(e),
        ExprKind::Number(_) | ExprKind::Str(_) | ExprKind::Ident(_) => None,
        ExprKind::Index(_, i)
        | ExprKind::Channel(_, i)
        | ExprKind::Unary(_, i)
        | ExprKind::Cast(_, _, i) => find_assignment(i),
        ExprKind::Binary(_, a, b) => find_assignment(a).or_else(|| find_assignment(b)),
        ExprKind::Ternary(c, a, b) => find_assignment(c)
            .or_else(|| find_assignment(a))
            .or_else(|| find_assignment(b)),
        ExprKind::Call(_, v) | ExprKind::Tuple(v) | ExprKind::ArrayLit(v) => {
            v.iter().find_map(find_assignment)
        }
    }
}

impl Lowerer<'_> {
    /// Both sides of `?:`, `&&` and `||` are evaluated on every lane (SIMD semantics), so an
    /// assignment in a conditionally evaluated operand would always happen: reject it.
    fn reject_conditional_assignment(&mut self, e: &ast::Expr, op: &str) {
        if let Some(a) = find_assignment(e) {
            self.error_label(
                format!("assignment inside a conditional operand of `{op}`"),
                a.span,
                "use an if statement: both operands are always evaluated",
            );
        }
    }

    // ----- expressions ----------------------------------------------------------------------

    /// Lowers an expression; `hint` is the type the context expects (for tuples and
    /// return-polymorphic calls).
    pub(super) fn expr(&mut self, e: &ast::Expr, hint: Option<Ty>) -> Option<H> {
        let span = e.span;
        match &e.kind {
            ExprKind::Number(n) => Some(self.const_f(*n, span)),
            ExprKind::Str(s) => Some(self.const_s(s, span)),
            ExprKind::Ident(id) => {
                let l = self.resolve(id)?;
                if self.local(l).is_some_and(|x| x.array.is_some()) {
                    self.error(format!("array `{}` used without an index", id.name), span);
                    return None;
                }
                Some(self.load(l, span))
            }
            ExprKind::Index(id, i) => {
                let l = self.resolve(id)?;
                let idx = self
                    .expr(i, Some(Ty::Float))
                    .and_then(|h| self.coerce(h, Ty::Float, i.span));
                let local = self.local(l)?;
                if local.array.is_none() {
                    self.error(format!("`{}` is not an array", id.name), id.span);
                    return None;
                }
                let (ty, u) = (local.ty, local.uniform);
                let idx = idx?;
                let u = u && self.uniform(idx);
                Some(self.push_expr(Expr::LoadIndex(l, idx), ty, u, span))
            }
            ExprKind::Unary(op, a) => {
                let h = self.expr(a, hint)?;
                let t = self.ty(h);
                let u = self.uniform(h);
                match op {
                    ast::UnaryOp::Neg if t == Ty::Float || t.is_triple() || t == Ty::Matrix => {
                        Some(self.push_expr(Expr::Unary(ir::UnaryOp::Neg, h), t, u, span))
                    }
                    ast::UnaryOp::Not => {
                        let b = if t == Ty::Float {
                            self.truth(h, span)
                        } else {
                            h
                        };
                        if self.ty(b) != Ty::Bool {
                            self.error(format!("`!` needs a relation, found {}", t.name()), span);
                            return None;
                        }
                        Some(self.push_expr(Expr::Unary(ir::UnaryOp::Not, b), Ty::Bool, u, span))
                    }
                    ast::UnaryOp::Neg => {
                        self.error(format!("cannot negate a {}", t.name()), span);
                        None
                    }
                }
            }
            ExprKind::Binary(op, a, b) => {
                if matches!(op, ast::BinaryOp::And | ast::BinaryOp::Or) {
                    self.reject_conditional_assignment(b, op.symbol());
                }
                let ha = self.expr(a, hint);
                let hb = self.expr(b, ha.map(|h| self.ty(h)).or(hint));
                self.binary(*op, ha?, hb?, span)
            }
            ExprKind::Ternary(c, a, b) => {
                self.reject_conditional_assignment(a, "?:");
                self.reject_conditional_assignment(b, "?:");
                let c = self.condition(c);
                let ha = self.expr(a, hint);
                let hb = self.expr(b, ha.map(|h| self.ty(h)).or(hint));
                let (c, ha, hb) = (c?, ha?, hb?);
                let (ha, hb, t) = self.unify(ha, hb, span)?;
                let u = self.uniform(c) && self.uniform(ha) && self.uniform(hb);
                Some(self.push_expr(Expr::Select(c, ha, hb), t, u, span))
            }
            ExprKind::Assign(op, target, value) => self.assign(*op, target, value, span),
            ExprKind::Cast(bt, space, inner) => self.cast_expr(*bt, space.as_deref(), inner, span),
            ExprKind::Tuple(elems) => self.tuple(elems, hint, span),
            ExprKind::ArrayLit(_) => {
                self.error("`{…}` is only allowed as an array initialiser", span);
                None
            }
            ExprKind::Channel(..) => {
                self.error(
                    "a channel selection `\"name\"[c]` is only allowed as texture()'s first argument",
                    span,
                );
                None
            }
            ExprKind::Call(name, args) => self.call_expr(name, args, hint, span),
        }
    }

    pub(super) fn tuple(&mut self, elems: &[ast::Expr], hint: Option<Ty>, span: Span) -> Option<H> {
        let mut hs = Vec::new();
        let mut ok = true;
        for e in elems {
            match self
                .expr(e, Some(Ty::Float))
                .and_then(|h| self.coerce(h, Ty::Float, e.span))
            {
                Some(h) => hs.push(h),
                None => ok = false,
            }
        }
        if !ok {
            return None;
        }
        let ty = if elems.len() == 16 {
            Ty::Matrix
        } else {
            hint.filter(|t| t.is_triple()).unwrap_or(Ty::Point)
        };
        if elems.len() == 16 && hint.is_some_and(|t| t != Ty::Matrix) {
            self.error("a 16-element tuple is a matrix", span);
            return None;
        }
        let u = hs.iter().all(|&h| self.uniform(h));
        Some(self.push_expr(Expr::Construct(hs), ty, u, span))
    }

    /// Brings two operands to a common type for arithmetic/selection.
    pub(super) fn unify(&mut self, a: H, b: H, span: Span) -> Option<(H, H, Ty)> {
        let (a, b) = (self.check_value(a)?, self.check_value(b)?);
        let (ta, tb) = (self.ty(a), self.ty(b));
        if ta == tb {
            return Some((a, b, ta));
        }
        if ta == Ty::Float && (tb.is_triple() || tb == Ty::Matrix) {
            let a = self.coerce(a, tb, span)?;
            return Some((a, b, tb));
        }
        if tb == Ty::Float && (ta.is_triple() || ta == Ty::Matrix) {
            let b = self.coerce(b, ta, span)?;
            return Some((a, b, ta));
        }
        if ta.is_pointlike() && tb.is_pointlike() {
            let t = if ta == Ty::Point && tb == Ty::Point {
                Ty::Vector
            } else {
                ta
            };
            let a = self.coerce(a, t, span)?;
            let b = self.coerce(b, t, span)?;
            return Some((a, b, t));
        }
        self.error(
            format!("incompatible operand types {} and {}", ta.name(), tb.name()),
            span,
        );
        None
    }

    pub(super) fn binary(&mut self, op: ast::BinaryOp, a: H, b: H, span: Span) -> Option<H> {
        let (a, b) = (self.check_value(a)?, self.check_value(b)?);
        use ast::BinaryOp as A;
        use ir::BinaryOp as O;
        let (ta, tb) = (self.ty(a), self.ty(b));
        let u = self.uniform(a) && self.uniform(b);
        let bad = |l: &mut Self| {
            l.error_label(
                format!(
                    "operator `{}` cannot be applied to {} and {}",
                    op.symbol(),
                    ta.name(),
                    tb.name()
                ),
                span,
                "in this expression",
            );
            None
        };
        match op {
            A::Add | A::Sub | A::Mul | A::Div => {
                if ta == Ty::String || tb == Ty::String || ta == Ty::Bool || tb == Ty::Bool {
                    return bad(self);
                }
                let (a, b, t) = self.unify(a, b, span)?;
                let t = if t == Ty::Point && ta == Ty::Point && tb == Ty::Point && op == A::Sub {
                    Ty::Vector
                } else {
                    t
                };
                let iop = match op {
                    A::Add => O::Add,
                    A::Sub => O::Sub,
                    A::Mul => O::Mul,
                    _ => O::Div,
                };
                // P − P is a vector: both operands are retagged to the result type.
                let a = self.coerce(a, t, span)?;
                let b = self.coerce(b, t, span)?;
                Some(self.push_expr(Expr::Binary(iop, a, b), t, u, span))
            }
            A::Dot | A::Cross => {
                if !(ta.is_pointlike() && tb.is_pointlike()) {
                    return bad(self);
                }
                let a = self.coerce(a, Ty::Vector, span)?;
                let b = self.coerce(b, Ty::Vector, span)?;
                let (iop, t) = if op == A::Dot {
                    (O::Dot, Ty::Float)
                } else {
                    (O::Cross, Ty::Vector)
                };
                Some(self.push_expr(Expr::Binary(iop, a, b), t, u, span))
            }
            A::Lt | A::Le | A::Gt | A::Ge => {
                if ta != Ty::Float || tb != Ty::Float {
                    return bad(self);
                }
                let iop = match op {
                    A::Lt => O::Lt,
                    A::Le => O::Le,
                    A::Gt => O::Gt,
                    _ => O::Ge,
                };
                Some(self.push_expr(Expr::Binary(iop, a, b), Ty::Bool, u, span))
            }
            A::Eq | A::Ne => {
                if ta == Ty::Bool || tb == Ty::Bool {
                    return bad(self);
                }
                let (a, b) = if ta == Ty::String || tb == Ty::String {
                    if ta != tb {
                        return bad(self);
                    }
                    (a, b)
                } else {
                    let (a, b, _) = self.unify(a, b, span)?;
                    (a, b)
                };
                let iop = if op == A::Eq { O::Eq } else { O::Ne };
                Some(self.push_expr(Expr::Binary(iop, a, b), Ty::Bool, u, span))
            }
            A::And | A::Or => {
                let a = if ta == Ty::Float {
                    self.truth(a, span)
                } else {
                    a
                };
                let b = if tb == Ty::Float {
                    self.truth(b, span)
                } else {
                    b
                };
                if self.ty(a) != Ty::Bool || self.ty(b) != Ty::Bool {
                    return bad(self);
                }
                let iop = if op == A::And { O::And } else { O::Or };
                Some(self.push_expr(Expr::Binary(iop, a, b), Ty::Bool, u, span))
            }
        }
    }

    pub(super) fn assign(
        &mut self,
        op: Option<ast::BinaryOp>,
        target: &ast::Expr,
        value: &ast::Expr,
        span: Span,
    ) -> Option<H> {
        let (id, index) = match &target.kind {
            ExprKind::Ident(id) => (id, None),
            ExprKind::Index(id, i) => (id, Some(i)),
            _ => {
                self.error("left side of assignment must be a variable", target.span);
                return None;
            }
        };
        let l = self.resolve(id);
        let idx = index.and_then(|i| {
            self.expr(i, Some(Ty::Float))
                .and_then(|h| self.coerce(h, Ty::Float, i.span))
        });
        let l = l?;
        let (ty, is_array) = self.local(l).map(|x| (x.ty, x.array.is_some()))?;
        if is_array != index.is_some() {
            self.error(
                if is_array {
                    format!("array `{}` assigned without an index", id.name)
                } else {
                    format!("`{}` is not an array", id.name)
                },
                target.span,
            );
            return None;
        }
        let v = self.expr(value, Some(ty))?;
        if !self.check_writable(l, target.span) {
            return None;
        }
        if index.is_some() && idx.is_none() {
            return None;
        }
        let v = match op {
            None => v,
            Some(op) => {
                let cur = match idx {
                    Some(i) => {
                        // Re-evaluate the index for the read (expressions are trees).
                        let i2 = self
                            .expr(index?, Some(Ty::Float))
                            .and_then(|h| self.coerce(h, Ty::Float, target.span))?;
                        let u = self.local(l).is_some_and(|x| x.uniform) && self.uniform(i);
                        let _ = i;
                        self.push_expr(Expr::LoadIndex(l, i2), ty, u, target.span)
                    }
                    None => self.load(l, target.span),
                };
                self.binary(op, cur, v, span)?
            }
        };
        let v = self.coerce(v, ty, value.span)?;
        self.store(l, idx, v, span);
        Some(match index {
            None => self.load(l, span),
            Some(i) => {
                let i2 = self
                    .expr(i, Some(Ty::Float))
                    .and_then(|h| self.coerce(h, Ty::Float, span))?;
                let u = self.local(l).is_some_and(|x| x.uniform) && self.uniform(i2);
                self.push_expr(Expr::LoadIndex(l, i2), ty, u, span)
            }
        })
    }

    pub(super) fn cast_expr(
        &mut self,
        bt: BaseType,
        space: Option<&str>,
        inner: &ast::Expr,
        span: Span,
    ) -> Option<H> {
        let Some(ty) = base_ty(bt) else {
            self.error("cannot cast to void", span);
            return None;
        };
        let h = self.expr(inner, Some(ty))?;
        let h = self.cast(h, ty, span)?;
        let Some(space) = space else { return Some(h) };
        let s = self.const_s(space, span);
        if ty.is_pointlike() {
            let kind = match ty {
                Ty::Point => ir::builtin::TransformKind::Point,
                Ty::Vector => ir::builtin::TransformKind::Vector,
                _ => ir::builtin::TransformKind::Normal,
            };
            let cur = self.const_s("current", span);
            Some(self.call(
                Builtin::Transform(kind, ir::builtin::TransformForm::FromTo),
                vec![s, cur, h],
                ty,
                span,
            ))
        } else if ty == Ty::Color {
            if crate::stdlib::ColorSpace::from_name(space).is_err() {
                self.error(
                    format!("unknown colour space \"{space}\" (expected rgb, hsv or hsl)"),
                    span,
                );
                return None;
            }
            let rgb = self.const_s("rgb", span);
            Some(self.call(Builtin::CTransformFromTo, vec![s, rgb, h], Ty::Color, span))
        } else if ty == Ty::Matrix {
            Some(self.call(Builtin::MatrixInSpace, vec![s, h], Ty::Matrix, span))
        } else {
            self.error(format!("a space name cannot qualify a {}", ty.name()), span);
            None
        }
    }

    pub(super) fn lower_args(&mut self, args: &[ast::Expr]) -> Option<Vec<H>> {
        let mut out = Vec::new();
        let mut ok = true;
        for a in args {
            match self.expr(a, None) {
                Some(h) => out.push(h),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }
}
