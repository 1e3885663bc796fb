//! Lowering of calls: user functions (checked at first use, inlined at every call with
//! output parameters bound to the caller's variables), built-in overload resolution against
//! [`SIGNATURES`], the static/dynamic phase rules for lighting and shadermaps, and the
//! special forms (`setxcomp`, `setcomp`, `fresnel`, `spline`, implicit `faceforward`
//! arguments; `texture` is lowered in [`texture`](super::texture)).
//!
//! Invariant: a call lowered without error has exactly the built-in's arity with arguments
//! converted to its parameter kinds.

use std::rc::Rc;

use crate::diag::Diagnostic;
use crate::ir::builtin::{ParamKind, RetKind, SIGNATURES};
use crate::ir::{self, Builtin, Expr, Global, Handle, Local, LocalOrigin, Stmt, Ty};
use crate::source::Span;
use crate::stdlib::SplineBasis;

use super::{base_ty, names_of, Frame, Lowerer, H};
use crate::front::ast::{self, BinaryOp, Detail, ExprKind, FunctionDef, ShaderKind};
use crate::front::scope::{global_access, Access};

/// Deepest chain of nested user-function calls inlined (bounds the lowering's recursion).
pub const MAX_INLINE_DEPTH: usize = 64;
/// Most IR expressions a shader may have after inlining (bounds the lowering's time and memory:
/// a function calling the previous one twice, 39 deep, would inline 2³⁹ bodies). The shipped
/// shaders have a few hundred.
pub const MAX_IR_EXPRS: usize = 100_000;

impl Lowerer<'_> {
    // ----- functions ------------------------------------------------------------------------

    /// Type-checks a function body once, with fresh parameters, and discards the IR.
    pub(super) fn check_function(&mut self, f: &Rc<FunctionDef>) {
        let (nl, ne) = (self.locals.len(), self.exprs.len());
        self.scopes.push(true);
        let mut ok = true;
        for p in &f.params {
            let Some(ty) = base_ty(p.ty) else {
                self.error("parameters cannot be void", p.ty_span);
                ok = false;
                continue;
            };
            let uniform = p.detail == Some(Detail::Uniform);
            let l = self.new_local(
                &p.name.name,
                ty,
                p.array,
                uniform,
                LocalOrigin::Var,
                p.name.span,
            );
            self.scopes.bind(&p.name.name, l);
        }
        let ret = base_ty(f.ret);
        let result =
            ret.map(|t| self.new_local("result", t, None, false, LocalOrigin::Temp, f.name.span));
        if ok {
            self.inlining.push(f.name.name.clone());
            self.frames.push(Frame {
                ret,
                result,
                loops: Vec::new(),
                body_depth: 0,
                divergent: false,
            });
            let saved = self.varying_depth;
            let saved_light = self.light_loop;
            self.varying_depth = 0;
            let _ = self.sub_block(|l| {
                for s in &f.body {
                    l.stmt(s);
                }
            });
            self.varying_depth = saved;
            self.light_loop = saved_light;
            self.frames.pop();
            self.inlining.pop();
        }
        self.scopes.pop();
        self.locals.truncate(nl);
        self.exprs.truncate(ne);
        self.info.truncate(ne);
        self.void_results.retain(|h| h.index() < ne);
    }

    /// Inlines a call of a user function.
    /// Inlines a call. A function that can return early under a varying condition while the
    /// call itself is under uniform control flow is inlined again as varying control flow
    /// (like loops with divergent exits), so uniform stores after the return are rejected.
    pub(super) fn call_user(
        &mut self,
        f: &Rc<FunctionDef>,
        args: &[ast::Expr],
        lowered: &[H],
        span: Span,
    ) -> Option<H> {
        let snap = self.snapshot();
        let uniform_context = self.varying_depth == 0;
        let r = self.call_user_once(f, args, lowered, span);
        if uniform_context && self.last_call_divergent {
            self.roll_back(snap);
            self.varying_depth += 1;
            let r = self.call_user_once(f, args, lowered, span);
            self.varying_depth -= 1;
            return r;
        }
        r
    }

    fn call_user_once(
        &mut self,
        f: &Rc<FunctionDef>,
        args: &[ast::Expr],
        lowered: &[H],
        span: Span,
    ) -> Option<H> {
        self.last_call_divergent = false;
        if self.inlining.iter().any(|n| n == &f.name.name) {
            self.error(
                format!(
                    "recursive call of `{}` (RSL functions cannot recurse)",
                    f.name.name
                ),
                span,
            );
            return None;
        }
        if self.exprs.len() > MAX_IR_EXPRS {
            // Reported once, also while inlining quietly: nothing after it can succeed.
            if !self.too_large {
                self.too_large = true;
                self.diags.push(Diagnostic::error_at(
                    format!(
                        "the shader exceeds {MAX_IR_EXPRS} IR expressions after inlining; \
                         this call of `{}` is where it overflows (a function that calls \
                         another several times, nested, multiplies its size)",
                        f.name.name
                    ),
                    self.map,
                    span,
                ));
            }
            return None;
        }
        if self.inlining.len() >= MAX_INLINE_DEPTH {
            self.error(
                format!("calls nested more than {MAX_INLINE_DEPTH} functions deep"),
                span,
            );
            return None;
        }
        // Output arguments are resolved in the caller's scope, before the boundary opens.
        let targets: Vec<Option<Handle<Local>>> = f
            .params
            .iter()
            .zip(args)
            .map(|(p, a)| match (&a.kind, p.output) {
                (ExprKind::Ident(id), true) => self.scopes.lookup(&id.name),
                _ => None,
            })
            .collect();
        self.scopes.push(true);
        for (((p, a), &h), &target) in f.params.iter().zip(args).zip(lowered).zip(&targets) {
            let ty = base_ty(p.ty)?;
            if p.output {
                match target.filter(|&t| {
                    self.local(t)
                        .is_some_and(|x| x.ty == ty && x.array == p.array)
                }) {
                    Some(t) => {
                        self.check_writable(t, a.span);
                        self.bind_param(&p.name.name, t);
                    }
                    None => {
                        self.error(
                            format!(
                                "output parameter `{}` needs a variable of type {}",
                                p.name.name,
                                ty.name()
                            ),
                            a.span,
                        );
                        self.scopes.pop();
                        return None;
                    }
                }
            } else {
                let v = self.coerce(h, ty, a.span)?;
                // A uniform argument gives a uniform parameter only where the call itself is
                // not under varying control flow (the parameter is stored at the call); under
                // a varying condition a `uniform` parameter is varying (`in_varying_call`).
                let uniform = self.varying_depth == 0
                    && (p.detail == Some(Detail::Uniform)
                        || (p.detail.is_none() && self.uniform(v)));
                if uniform && !self.uniform(v) {
                    self.error(
                        format!(
                            "uniform parameter `{}` of `{}` given a varying value",
                            p.name.name, f.name.name
                        ),
                        a.span,
                    );
                }
                let l = self.new_local(
                    &p.name.name,
                    ty,
                    None,
                    uniform,
                    LocalOrigin::Var,
                    p.name.span,
                );
                self.emit(
                    Stmt::Store {
                        local: l,
                        index: None,
                        value: v,
                    },
                    a.span,
                );
                self.bind_param(&p.name.name, l);
            }
        }
        let ret = base_ty(f.ret);
        let result = ret.map(|t| {
            let name = format!("{}_result", f.name.name);
            self.new_local(&name, t, None, false, LocalOrigin::Temp, span)
        });
        self.inlining.push(f.name.name.clone());
        self.frames.push(Frame {
            ret,
            result,
            loops: Vec::new(),
            body_depth: self.varying_depth,
            divergent: false,
        });
        // The first inlining reports errors where they are in the function body; later ones
        // are quiet and report call-site-dependent problems at the call.
        let first = !self.checked.contains(&Rc::as_ptr(f));
        if first {
            self.checked.push(Rc::as_ptr(f));
        }
        let quiet = u32::from(!first);
        self.quiet += quiet;
        let before = self.diags.len();
        let body = self.sub_block(|l| {
            for s in &f.body {
                l.stmt(s);
            }
        });
        self.quiet -= quiet;
        // Errors found inside the body also point at the call that brought them in.
        for i in before..self.diags.len() {
            let d = self.diags[i].clone();
            self.diags[i] =
                d.with_secondary(self.map, span, format!("in this call of `{}`", f.name.name));
        }
        if quiet > 0 && self.quiet == 0 && !self.quiet_errors.is_empty() {
            let (msg, at) = self.quiet_errors.remove(0);
            let more = self.quiet_errors.len();
            self.quiet_errors.clear();
            let mut d = Diagnostic::error_at(
                format!("in this call of `{}`: {msg}", f.name.name),
                self.map,
                span,
            )
            .with_secondary(self.map, at, "inside the function");
            if more > 0 {
                d = d.with_note(format!("{more} more error(s) in this call"));
            }
            self.diags.push(d);
        }
        self.last_call_divergent = self.frames.pop().is_some_and(|fr| fr.divergent);
        self.inlining.pop();
        self.scopes.pop();
        self.emit(Stmt::Scope(body), span);
        match result {
            Some(r) => Some(self.load(r, span)),
            // A void call has no value; a float 0 stands in, marked so that using it as a
            // value is an error.
            None => {
                let h = self.const_f(0.0, span);
                self.void_results.push(h);
                Some(h)
            }
        }
    }

    pub(super) fn call_expr(
        &mut self,
        name: &ast::Ident,
        args: &[ast::Expr],
        hint: Option<Ty>,
        span: Span,
    ) -> Option<H> {
        let n = name.name.as_str();
        // User functions shadow built-ins.
        let user = self.scopes.functions(n);
        if !user.is_empty() {
            let lowered = self.lower_args(args)?;
            let tys: Vec<Ty> = lowered.iter().map(|&h| self.ty(h)).collect();
            let pick = user.iter().find(|f| {
                f.params.len() == args.len()
                    && f.params.iter().zip(&tys).all(|(p, &t)| {
                        base_ty(p.ty).is_some_and(|pt| {
                            pt == t
                                || (t == Ty::Float && (pt.is_triple() || pt == Ty::Matrix))
                                || (pt.is_pointlike() && t.is_pointlike())
                        })
                    })
            });
            let Some(f) = pick.cloned() else {
                self.error_label(
                    format!("no overload of `{n}` takes ({})", names_of(&tys)),
                    span,
                    "in this call",
                );
                return None;
            };
            return self.call_user(&f, args, &lowered, span);
        }
        let unsupported = match n {
            "shadow" => Some("shadermaps renders no shadow maps"),
            "trace" | "transmission" | "gather" | "raylevel" | "isshadowray" | "occlusion"
            | "indirectdiffuse" | "bake3d" | "texture3d" => {
                Some("shadermaps traces no rays and keeps no point clouds")
            }
            "ptlined" | "depth" | "bump" | "textureinfo" | "lightsource" | "attribute"
            | "option" | "incident" | "opposite" | "surface" | "displacement" | "atmosphere" => {
                Some("not implemented")
            }
            _ => None,
        };
        if let Some(why) = unsupported {
            self.error(format!("built-in `{n}` is not supported: {why}"), name.span);
            return None;
        }
        if let (Some(at), "shadermap" | "shadermap_store") = (args.get(1), n) {
            let channel = match &at.kind {
                ExprKind::Number(v) => Some(*v),
                ExprKind::Unary(ast::UnaryOp::Neg, e) => match e.kind {
                    ExprKind::Number(v) => Some(-v),
                    _ => None,
                },
                _ => None,
            };
            if let Some(v) = channel.filter(|v| *v < 0.0 || v.fract() != 0.0) {
                self.error(
                    format!("a shadermap channel is a non-negative integer, not {v}"),
                    at.span,
                );
                return None;
            }
        }
        match n {
            "setxcomp" | "setycomp" | "setzcomp" => return self.setcomp_named(n, args, span),
            "setcomp" => return self.setcomp(args, span),
            "fresnel" => return self.fresnel(args, span),
            "spline" => return self.spline(args, hint, span),
            "texture" => return self.texture(name, args, hint, span),
            "environment" => return self.environment(name, args, hint, span),
            "printf" => {
                // Arguments are still checked; the output is not produced.
                self.lower_args(args)?;
                if self.quiet == 0 {
                    self.diags.push(
                        Diagnostic::error_at(
                            "printf is ignored by this implementation",
                            self.map,
                            span,
                        )
                        .warning(),
                    );
                }
                let h = self.const_f(0.0, span);
                self.void_results.push(h);
                return Some(h);
            }
            _ => {}
        }
        let mut lowered = self.lower_args(args)?;
        if n == "concat" {
            return self.concat(&lowered, span);
        }
        if let (Some(&pattern), "match") = (lowered.first(), n) {
            // A constant pattern is checked now; others when they run.
            if let Some(Expr::Const(ir::Const::Str(p))) = self.exprs.get(pattern) {
                if let Err(e) = regex::Regex::new(p) {
                    let at = self.span_of(pattern);
                    self.error(format!("bad regular expression \"{p}\": {e}"), at);
                    return None;
                }
            }
        }
        // Implicit arguments.
        if n == "random" && lowered.is_empty() {
            // Hashed with the lane's position and parameters and the call site, so each call
            // gives its own value, the same on every run.
            for g in [Global::P, Global::U, Global::V] {
                let l = self.global(g, span)?;
                lowered.push(self.load(l, span));
            }
            self.random_sites += 1;
            lowered.push(self.const_f(self.random_sites as f32, span));
            lowered.push(self.random_draw(span)?);
        }
        if n == "faceforward" && lowered.len() == 2 {
            let ng = if global_access(self.kind, Global::Ng) == Access::None {
                // No geometric normal (static phase): the shading normal stands in.
                self.global(Global::N, span)?
            } else {
                self.global(Global::Ng, span)?
            };
            lowered.push(self.load(ng, span));
        }
        self.builtin_call(name, lowered, hint, span)
    }

    /// The lane's draw number for a `random()` call: a hidden varying counter (zero at the
    /// start of every run, like every local) incremented before each call, so a call site in a
    /// loop gets a new value each iteration. It counts the calls the lane itself executed, so it
    /// depends on the sample's own control flow only, never on batch composition or thread
    /// order.
    fn random_draw(&mut self, span: Span) -> Option<H> {
        let counter = match self.random_counter {
            Some(l) => l,
            None => {
                let l = self.new_local(
                    "random() draws",
                    Ty::Float,
                    None,
                    false,
                    LocalOrigin::Temp,
                    span,
                );
                self.random_counter = Some(l);
                l
            }
        };
        let count = self.load(counter, span);
        let one = self.const_f(1.0, span);
        let next = self.binary(BinaryOp::Add, count, one, span)?;
        self.emit(
            Stmt::Store {
                local: counter,
                index: None,
                value: next,
            },
            span,
        );
        Some(self.load(counter, span))
    }

    /// `concat(s1, s2, …)` of string constants, folded to one constant.
    fn concat(&mut self, lowered: &[H], span: Span) -> Option<H> {
        let mut out = String::new();
        for &h in lowered {
            match self.exprs.get(h) {
                Some(Expr::Const(ir::Const::Str(t))) => out.push_str(t),
                _ => {
                    let at = self.span_of(h);
                    self.error(
                        "`concat` is supported for string constants only (strings are uniform \
                         constants in this implementation)",
                        at,
                    );
                    return None;
                }
            }
        }
        Some(self.const_s(&out, span))
    }

    pub(super) fn builtin_call(
        &mut self,
        name: &ast::Ident,
        args: Vec<H>,
        hint: Option<Ty>,
        span: Span,
    ) -> Option<H> {
        let n = name.name.as_str();
        let tys: Vec<Ty> = args.iter().map(|&h| self.ty(h)).collect();
        let mut best: Option<(u32, &'static ir::builtin::Signature)> = None;
        let mut known = false;
        for sig in SIGNATURES.iter().filter(|s| s.name == n) {
            known = true;
            if sig.params.len() != tys.len() {
                continue;
            }
            let mut score = 0;
            let mut ok = true;
            for (&k, &t) in sig.params.iter().zip(&tys) {
                let s = match (k, t) {
                    (ParamKind::F, Ty::Float)
                    | (ParamKind::S, Ty::String)
                    | (ParamKind::M, Ty::Matrix)
                    | (ParamKind::C, Ty::Color) => 0,
                    (ParamKind::P, t) if t.is_pointlike() => 0,
                    (ParamKind::T, t) if t.is_triple() => 0,
                    (ParamKind::C | ParamKind::P | ParamKind::T | ParamKind::M, Ty::Float) => 2,
                    _ => {
                        ok = false;
                        0
                    }
                };
                score += s;
            }
            if !ok {
                continue;
            }
            match (sig.ret, hint) {
                (RetKind::Triple, Some(h)) if h.is_triple() => {}
                (RetKind::Triple, _) => score += 20,
                (RetKind::F, Some(h))
                    if h.is_triple()
                        && matches!(
                            sig.builtin,
                            Builtin::Noise1
                                | Builtin::Noise3
                                | Builtin::CellNoise3
                                | Builtin::Shadermap
                                | Builtin::Texture
                                | Builtin::Environment
                        ) =>
                {
                    score += 10
                }
                _ => {}
            }
            if best.is_none_or(|(b, _)| score < b) {
                best = Some((score, sig));
            }
        }
        let Some((_, sig)) = best else {
            if known {
                self.error_label(
                    format!("no overload of built-in `{n}` takes ({})", names_of(&tys)),
                    span,
                    "in this call",
                );
            } else {
                self.error_label(
                    format!("undefined function `{n}`"),
                    name.span,
                    "no function or built-in of this name",
                );
            }
            return None;
        };
        let b = sig.builtin;
        if self.kind == ShaderKind::ShadermapShader && (b.is_lighting() || b.is_shadermap_lookup())
        {
            self.error_label(
                format!("`{n}` is not available in a shadermap_shader"),
                name.span,
                "lighting and shadermap lookups belong to the dynamic phase",
            );
            return None;
        }
        if b.is_shadermap_store() && self.kind != ShaderKind::ShadermapShader {
            self.error(
                format!("`{n}` is only allowed in a shadermap_shader"),
                name.span,
            );
            return None;
        }
        if b.is_lighting() && self.kind != ShaderKind::Surface {
            self.error(
                format!("`{n}` is only available in surface shaders"),
                name.span,
            );
            return None;
        }
        // Convert arguments to the parameter kinds.
        let first_triple = tys.iter().copied().find(|t| t.is_triple());
        let mut conv = Vec::with_capacity(args.len());
        for (&k, &h) in sig.params.iter().zip(&args) {
            let t = self.ty(h);
            let target = match k {
                ParamKind::F => Ty::Float,
                ParamKind::S => Ty::String,
                ParamKind::M => Ty::Matrix,
                ParamKind::C => Ty::Color,
                ParamKind::P => {
                    if t.is_pointlike() {
                        t
                    } else {
                        first_triple
                            .filter(|x| x.is_pointlike())
                            .unwrap_or(Ty::Vector)
                    }
                }
                ParamKind::T => {
                    if t.is_triple() {
                        t
                    } else {
                        first_triple.unwrap_or(Ty::Color)
                    }
                }
            };
            conv.push(self.coerce(h, target, self.span_of(h))?);
        }
        let ret = match sig.ret {
            RetKind::F => Ty::Float,
            RetKind::C => Ty::Color,
            RetKind::V => Ty::Vector,
            RetKind::P => Ty::Point,
            RetKind::SameAsTriple => first_triple.unwrap_or(Ty::Vector),
            RetKind::Triple => hint.filter(|h| h.is_triple()).unwrap_or(Ty::Point),
            RetKind::M => Ty::Matrix,
            RetKind::Void => Ty::Float,
        };
        let h = self.call(b, conv, ret, span);
        if sig.ret == RetKind::Void {
            // `shadermap_store` is a statement; its float stand-in must not be used.
            self.void_results.push(h);
        }
        Some(h)
    }

    pub(super) fn target_local(&mut self, e: &ast::Expr, what: &str) -> Option<Handle<Local>> {
        let ExprKind::Ident(id) = &e.kind else {
            self.error(format!("{what} must be a variable"), e.span);
            return None;
        };
        let l = self.resolve(id)?;
        if !self.check_writable(l, e.span) {
            return None;
        }
        Some(l)
    }

    pub(super) fn setcomp_named(&mut self, n: &str, args: &[ast::Expr], span: Span) -> Option<H> {
        if args.len() != 2 {
            self.error(format!("`{n}` takes (variable, float)"), span);
            return None;
        }
        let l = self.target_local(&args[0], "the first argument")?;
        let ty = self.local(l).map(|x| x.ty)?;
        if !ty.is_triple() {
            self.error(
                format!("`{n}` needs a point, vector, normal or colour"),
                args[0].span,
            );
            return None;
        }
        let x = self
            .expr(&args[1], Some(Ty::Float))
            .and_then(|h| self.coerce(h, Ty::Float, args[1].span))?;
        let which = match n {
            "setxcomp" => 0.0,
            "setycomp" => 1.0,
            _ => 2.0,
        };
        let cur = self.load(l, span);
        let i = self.const_f(which, span);
        let v = self.call(Builtin::SetComp, vec![cur, i, x], ty, span);
        self.store(l, None, v, span);
        Some(self.const_f(0.0, span))
    }

    pub(super) fn setcomp(&mut self, args: &[ast::Expr], span: Span) -> Option<H> {
        if args.len() != 3 {
            self.error("`setcomp` takes (variable, index, float)", span);
            return None;
        }
        let l = self.target_local(&args[0], "the first argument")?;
        let ty = self.local(l).map(|x| x.ty)?;
        if !ty.is_triple() {
            self.error("`setcomp` needs a triple variable", args[0].span);
            return None;
        }
        let i = self
            .expr(&args[1], Some(Ty::Float))
            .and_then(|h| self.coerce(h, Ty::Float, args[1].span))?;
        let x = self
            .expr(&args[2], Some(Ty::Float))
            .and_then(|h| self.coerce(h, Ty::Float, args[2].span))?;
        let cur = self.load(l, span);
        let v = self.call(Builtin::SetComp, vec![cur, i, x], ty, span);
        self.store(l, None, v, span);
        Some(self.const_f(0.0, span))
    }

    pub(super) fn fresnel(&mut self, args: &[ast::Expr], span: Span) -> Option<H> {
        if args.len() != 5 && args.len() != 7 {
            self.error("`fresnel` takes (I, N, eta, Kr, Kt [, R, T])", span);
            return None;
        }
        let i = self
            .expr(&args[0], Some(Ty::Vector))
            .and_then(|h| self.coerce(h, Ty::Vector, args[0].span));
        let nn = self
            .expr(&args[1], Some(Ty::Normal))
            .and_then(|h| self.coerce(h, Ty::Vector, args[1].span));
        let eta = self
            .expr(&args[2], Some(Ty::Float))
            .and_then(|h| self.coerce(h, Ty::Float, args[2].span));
        let mut outs = Vec::new();
        for (k, a) in args[3..].iter().enumerate() {
            let l = self.target_local(a, "a fresnel output")?;
            let want_float = k < 2;
            let ty = self.local(l).map(|x| x.ty)?;
            if (want_float && ty != Ty::Float) || (!want_float && !ty.is_pointlike()) {
                self.error(
                    format!(
                        "fresnel output must be a {}",
                        if want_float { "float" } else { "vector" }
                    ),
                    a.span,
                );
                return None;
            }
            if self.local(l).is_some_and(|x| x.uniform) {
                self.error("fresnel outputs are varying", a.span);
                return None;
            }
            outs.push(l);
        }
        let b = if args.len() == 7 {
            Builtin::FresnelRt
        } else {
            Builtin::Fresnel
        };
        self.emit(
            Stmt::CallOut {
                builtin: b,
                args: vec![i?, nn?, eta?],
                outputs: outs,
            },
            span,
        );
        Some(self.const_f(0.0, span))
    }

    pub(super) fn spline(&mut self, args: &[ast::Expr], hint: Option<Ty>, span: Span) -> Option<H> {
        let (basis, rest) = match args.first().map(|a| &a.kind) {
            Some(ExprKind::Str(s)) => match SplineBasis::from_name(s) {
                Ok(b) => (b, &args[1..]),
                Err(e) => {
                    self.error(e.to_string(), args[0].span);
                    return None;
                }
            },
            _ => (SplineBasis::CatmullRom, args),
        };
        if rest.is_empty() {
            self.error("`spline` takes ([basis,] x, k1, k2, k3, k4, …)", span);
            return None;
        }
        let x = self
            .expr(&rest[0], Some(Ty::Float))
            .and_then(|h| self.coerce(h, Ty::Float, rest[0].span));
        // `spline(x, knots)` with an array of knots reads every element.
        let array = match &rest[1..] {
            [ast::Expr {
                kind: ExprKind::Ident(id),
                span: at,
            }] => self
                .scopes
                .lookup(&id.name)
                .and_then(|l| self.local(l).map(|x| (l, x.ty, x.array, x.uniform)))
                .and_then(|(l, ty, len, u)| len.map(|n| (l, ty, n, u, *at))),
            _ => None,
        };
        let (ks, spans): (Option<Vec<H>>, Vec<Span>) = match array {
            Some((l, ty, n, u, at)) => {
                let hs = (0..n)
                    .map(|i| {
                        let idx = self.const_f(i as f32, at);
                        self.push_expr(Expr::LoadIndex(l, idx), ty, u, at)
                    })
                    .collect();
                (Some(hs), vec![at; n as usize])
            }
            None => (
                self.lower_args(&rest[1..]),
                rest[1..].iter().map(|a| a.span).collect(),
            ),
        };
        let knots = spans.len();
        if let Err(e) = basis.spans(knots) {
            self.error(e.to_string(), span);
            return None;
        }
        let (x, ks) = (x?, ks?);
        let triple = ks
            .iter()
            .map(|&h| self.ty(h))
            .find(|t| t.is_triple())
            .or(hint.filter(|h| h.is_triple()));
        let kty = triple.unwrap_or(Ty::Float);
        let mut all = vec![x];
        for (&k, &at) in ks.iter().zip(&spans) {
            all.push(self.coerce(k, kty, at)?);
        }
        let knots = u16::try_from(knots).unwrap_or(u16::MAX);
        Some(self.call(
            Builtin::Spline {
                basis,
                knots,
                triple: triple.is_some(),
            },
            all,
            kty,
            span,
        ))
    }
}
