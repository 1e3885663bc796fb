//! Lowering with semantic checks: AST to verified-shape IR, reporting every error found.
//!
//! One pass resolves names, types every expression, applies RSL's implicit conversions
//! (float → triple/matrix, point-like ↔ point-like), resolves built-in overloads, inlines user
//! functions, and enforces the rules of each shader type:
//! - undefined names, type errors, wrong argument counts, assignments to read-only globals;
//! - uniform variables never receive varying values, nor any value under varying control flow;
//! - a `shadermap_shader` (the static phase) sees only the static globals
//!   ([`scope::STATIC_GLOBALS`](super::scope::STATIC_GLOBALS)); lighting, `illuminance`, `I`,
//!   `E`, `L`, `Cl`, `time` and `shadermap()` lookups are compile errors there;
//!   `shadermap_store` is only allowed there;
//! - `illuminance` only in surface shaders, `illuminate`/`solar` only in light shaders.
//!
//! Errors poison the expression (`None`) so one mistake does not cascade into many.
//! Nested functions are checked where they are defined; top-level functions (libraries) at
//! their first call, so an unused library function that reads `I` does not break a static
//! shader. Later inlinings are quiet and report call-site-dependent problems at the call. Invariant: when no error was reported, the produced IR passes
//! [`crate::ir::verify::verify`].

use std::rc::Rc;

use crate::diag::Diagnostic;
use crate::ir::builtin::{ParamKind, RetKind, SIGNATURES};
use crate::ir::{
    self, Arena, Block, Builtin, Const, Expr, ExprInfo, Global, Handle, Local, LocalOrigin, Param,
    Statement, Stmt, Ty,
};
use crate::source::{SourceMap, Span};
use crate::stdlib::SplineBasis;

use super::ast::{self, BaseType, Detail, ExprKind, FunctionDef, ShaderDef, ShaderKind, StmtKind};
use super::scope::{global_access, Access, Scopes, STATIC_GLOBALS};

type H = Handle<Expr>;

/// Lowers one shader (with the file's top-level functions) to IR.
pub fn lower_shader(
    shader: &ShaderDef,
    functions: &[Rc<FunctionDef>],
    map: &SourceMap,
    diags: &mut Vec<Diagnostic>,
) -> Option<ir::Shader> {
    let mut l = Lowerer {
        map,
        diags: Vec::new(),
        quiet: 0,
        kind: shader.kind,
        locals: Arena::default(),
        exprs: Arena::default(),
        info: Vec::new(),
        scopes: Scopes::default(),
        out: vec![Vec::new()],
        varying_depth: 0,
        light_loop: 0,
        frames: vec![Frame {
            ret: None,
            result: None,
            loops: 0,
        }],
        inlining: Vec::new(),
        quiet_errors: Vec::new(),
        void_results: Vec::new(),
        checked: Vec::new(),
    };
    if matches!(shader.kind, ShaderKind::Volume | ShaderKind::Imager) {
        l.error(
            format!("{} shaders are not supported", shader.kind.keyword()),
            shader.name.span,
        );
    }
    l.scopes.push(false);
    for f in functions {
        l.scopes.bind_function(f.clone());
    }
    // Top-level functions (often from `#include`d libraries) are checked where they are first
    // called, not where defined: a library function that reads `I` must not break a static
    // shader that never calls it.
    let params = l.params(&shader.params);
    if shader.kind == ShaderKind::Light {
        // A light's outputs exist even when its source never names them (`solar` sets `L`
        // implicitly), so the interpreters always have somewhere to put them.
        for g in [Global::L, Global::Cl, Global::Ol] {
            l.new_local(
                g.name(),
                g.ty(),
                None,
                false,
                LocalOrigin::Global(g),
                Span::default(),
            );
        }
    }
    l.scopes.push(false);
    for s in &shader.body {
        l.stmt(s);
    }
    l.scopes.pop();
    l.scopes.pop();
    let body = l.out.pop().unwrap_or_default();
    let failed = l
        .diags
        .iter()
        .any(|d| d.severity == crate::diag::Severity::Error);
    diags.append(&mut l.diags);
    if failed {
        return None;
    }
    Some(ir::Shader {
        kind: shader.kind,
        name: shader.name.name.clone(),
        params,
        locals: l.locals,
        exprs: l.exprs,
        info: l.info,
        body,
    })
}

/// Per inlined function: result slot and loop nesting (for break/continue checks).
struct Frame {
    ret: Option<Ty>,
    result: Option<Handle<Local>>,
    loops: u32,
}

struct Lowerer<'a> {
    map: &'a SourceMap,
    diags: Vec<Diagnostic>,
    /// > 0 while re-lowering an already checked function body: no diagnostics.
    quiet: u32,
    kind: ShaderKind,
    locals: Arena<Local>,
    exprs: Arena<Expr>,
    info: Vec<ExprInfo>,
    scopes: Scopes,
    /// Blocks being built, innermost last.
    out: Vec<Block>,
    /// > 0 inside control flow that depends on varying values.
    varying_depth: u32,
    /// > 0 inside illuminance / illuminate / solar.
    light_loop: u32,
    frames: Vec<Frame>,
    /// Names of functions being inlined (recursion check).
    inlining: Vec<String>,
    /// Errors found while inlining quietly; they depend on the call site (e.g. a uniform
    /// variable assigned under the caller's varying condition) and are reported there.
    quiet_errors: Vec<(String, Span)>,
    /// Stand-ins for the results of void function calls.
    void_results: Vec<H>,
    /// Functions whose body has been checked with diagnostics on.
    checked: Vec<*const FunctionDef>,
}

fn base_ty(t: BaseType) -> Option<Ty> {
    Some(match t {
        BaseType::Float => Ty::Float,
        BaseType::Color => Ty::Color,
        BaseType::Point => Ty::Point,
        BaseType::Vector => Ty::Vector,
        BaseType::Normal => Ty::Normal,
        BaseType::Matrix => Ty::Matrix,
        BaseType::String => Ty::String,
        BaseType::Void => return None,
    })
}

fn names_of(ts: &[Ty]) -> String {
    ts.iter().map(|t| t.name()).collect::<Vec<_>>().join(", ")
}

impl Lowerer<'_> {
    // ----- infrastructure -------------------------------------------------------------------

    fn error(&mut self, msg: impl Into<String>, span: Span) {
        if self.quiet == 0 {
            self.diags.push(Diagnostic::error_at(msg, self.map, span));
        } else {
            self.quiet_errors.push((msg.into(), span));
        }
    }

    fn error_label(&mut self, msg: impl Into<String>, span: Span, label: impl Into<String>) {
        if self.quiet == 0 {
            self.diags
                .push(Diagnostic::error_at(msg, self.map, span).with_label_message(label));
        } else {
            self.quiet_errors.push((msg.into(), span));
        }
    }

    fn emit(&mut self, kind: Stmt, span: Span) {
        if let Some(b) = self.out.last_mut() {
            b.push(Statement { kind, span });
        }
    }

    fn sub_block(&mut self, f: impl FnOnce(&mut Self)) -> Block {
        self.out.push(Vec::new());
        f(self);
        self.out.pop().unwrap_or_default()
    }

    fn push_expr(&mut self, e: Expr, ty: Ty, uniform: bool, span: Span) -> H {
        self.info.push(ExprInfo { ty, uniform, span });
        self.exprs.push(e)
    }

    fn ty(&self, h: H) -> Ty {
        self.info.get(h.index()).map_or(Ty::Float, |i| i.ty)
    }

    fn uniform(&self, h: H) -> bool {
        self.info.get(h.index()).is_some_and(|i| i.uniform)
    }

    fn span_of(&self, h: H) -> Span {
        self.info
            .get(h.index())
            .map_or_else(Span::default, |i| i.span)
    }

    fn local(&self, l: Handle<Local>) -> Option<&Local> {
        self.locals.get(l)
    }

    fn new_local(
        &mut self,
        name: &str,
        ty: Ty,
        array: Option<u32>,
        uniform: bool,
        origin: LocalOrigin,
        span: Span,
    ) -> Handle<Local> {
        self.locals.push(Local {
            name: name.to_owned(),
            ty,
            array,
            uniform,
            origin,
            span,
        })
    }

    fn const_f(&mut self, v: f32, span: Span) -> H {
        self.push_expr(Expr::Const(Const::Float(v)), Ty::Float, true, span)
    }

    fn const_s(&mut self, s: &str, span: Span) -> H {
        self.push_expr(
            Expr::Const(Const::Str(s.to_owned())),
            Ty::String,
            true,
            span,
        )
    }

    fn load(&mut self, l: Handle<Local>, span: Span) -> H {
        let (ty, uniform) = self
            .local(l)
            .map_or((Ty::Float, true), |x| (x.ty, x.uniform));
        self.push_expr(Expr::Load(l), ty, uniform, span)
    }

    fn call(&mut self, b: Builtin, args: Vec<H>, ty: Ty, span: Span) -> H {
        let uniform = !b.is_always_varying() && args.iter().all(|&a| self.uniform(a));
        self.push_expr(Expr::Call(b, args), ty, uniform, span)
    }

    // ----- conversions ----------------------------------------------------------------------

    /// Reports the use of a void call's result as a value.
    fn check_value(&mut self, h: H) -> Option<H> {
        if self.void_results.contains(&h) {
            let span = self.span_of(h);
            self.error_label("a void function has no value", span, "used as a value here");
            return None;
        }
        Some(h)
    }

    /// Implicit conversion (assignment, arguments).
    fn coerce(&mut self, h: H, to: Ty, span: Span) -> Option<H> {
        let h = self.check_value(h)?;
        let from = self.ty(h);
        let u = self.uniform(h);
        if from == to {
            return Some(h);
        }
        if from == Ty::Float && (to.is_triple() || to == Ty::Matrix) {
            return Some(self.push_expr(Expr::Splat(h), to, u, span));
        }
        if from.is_pointlike() && to.is_pointlike() {
            return Some(self.push_expr(Expr::Retag(h), to, u, span));
        }
        if from == Ty::Float && to == Ty::Bool {
            return Some(self.truth(h, span));
        }
        self.error_label(
            format!(
                "type mismatch: expected {}, found {}",
                to.name(),
                from.name()
            ),
            span,
            format!("this is a {}", from.name()),
        );
        None
    }

    /// Explicit conversion (type casts): also between any two triple types.
    fn cast(&mut self, h: H, to: Ty, span: Span) -> Option<H> {
        let from = self.ty(h);
        if from.is_triple() && to.is_triple() && from != to {
            let u = self.uniform(h);
            return Some(self.push_expr(Expr::Retag(h), to, u, span));
        }
        self.coerce(h, to, span)
    }

    fn truth(&mut self, h: H, span: Span) -> H {
        let zero = self.const_f(0.0, span);
        let u = self.uniform(h);
        self.push_expr(Expr::Binary(ir::BinaryOp::Ne, h, zero), Ty::Bool, u, span)
    }

    fn condition(&mut self, e: &ast::Expr) -> Option<H> {
        let h = self.expr(e, None)?;
        let h = self.check_value(h)?;
        match self.ty(h) {
            Ty::Bool => Some(h),
            Ty::Float => Some(self.truth(h, e.span)),
            t => {
                self.error(
                    format!(
                        "condition must be a relation or a float, found {}",
                        t.name()
                    ),
                    e.span,
                );
                None
            }
        }
    }

    // ----- declarations ---------------------------------------------------------------------

    fn params(&mut self, decls: &[ast::VarDecl]) -> Vec<Param> {
        let mut params = Vec::new();
        for (i, d) in decls.iter().enumerate() {
            let Some(ty) = base_ty(d.ty) else {
                self.error("parameters cannot be void", d.ty_span);
                continue;
            };
            if d.array.is_some() {
                self.error("array parameters are not supported yet", d.name.span);
                continue;
            }
            if self.scopes.declared_here(&d.name.name) {
                self.error(
                    format!("parameter `{}` declared twice", d.name.name),
                    d.name.span,
                );
                continue;
            }
            let uniform = d.detail != Some(Detail::Varying);
            let local = self.new_local(
                &d.name.name,
                ty,
                None,
                uniform,
                LocalOrigin::Param(u32::try_from(i).unwrap_or(u32::MAX)),
                d.name.span,
            );
            let default = d.init.as_ref().and_then(|init| {
                let mut h = None;
                let block = self.sub_block(|l| {
                    h = l.expr(init, Some(ty)).and_then(|h| l.coerce(h, ty, init.span));
                });
                if !block.is_empty() {
                    self.error(
                        "a parameter default must be an expression without assignments or function calls",
                        init.span,
                    );
                    return None;
                }
                if let Some(x) = h {
                    if uniform && !self.uniform(x) {
                        self.error("uniform parameter with a varying default", init.span);
                    }
                }
                h
            });
            self.scopes.bind(&d.name.name, local);
            params.push(Param {
                local,
                default,
                output: d.output,
            });
        }
        params
    }

    fn declare(&mut self, d: &ast::VarDecl) {
        let Some(ty) = base_ty(d.ty) else {
            self.error("variables cannot be void", d.ty_span);
            return;
        };
        if d.is_extern {
            match self.scopes.lookup_extern(&d.name.name) {
                Some(l) => {
                    if self.local(l).map(|x| x.ty) != Some(ty) {
                        self.error(
                            format!("extern `{}` has a different type outside", d.name.name),
                            d.name.span,
                        );
                    }
                    self.scopes.bind(&d.name.name, l);
                }
                None => {
                    if Global::from_name(&d.name.name).is_none() {
                        self.error_label(
                            format!("extern variable `{}` is not defined outside", d.name.name),
                            d.name.span,
                            "no enclosing variable of this name",
                        );
                    }
                }
            }
            return;
        }
        if self.scopes.declared_here(&d.name.name) {
            self.error(
                format!("`{}` is already declared in this scope", d.name.name),
                d.name.span,
            );
            return;
        }
        let uniform = d.detail == Some(Detail::Uniform);
        if ty == Ty::String && d.detail == Some(Detail::Varying) {
            self.error("strings are always uniform", d.ty_span);
        }
        let uniform = uniform || ty == Ty::String;
        let local = self.new_local(
            &d.name.name,
            ty,
            d.array,
            uniform,
            LocalOrigin::Var,
            d.name.span,
        );
        if let Some(init) = &d.init {
            self.init_local(local, ty, d.array, init);
        }
        self.scopes.bind(&d.name.name, local);
    }

    fn init_local(&mut self, local: Handle<Local>, ty: Ty, array: Option<u32>, init: &ast::Expr) {
        match (&init.kind, array) {
            (ExprKind::ArrayLit(elems), Some(n)) => {
                if elems.len() != n as usize {
                    self.error(
                        format!("array of {n} initialised with {} values", elems.len()),
                        init.span,
                    );
                    return;
                }
                for (i, e) in elems.iter().enumerate() {
                    if let Some(v) = self
                        .expr(e, Some(ty))
                        .and_then(|v| self.coerce(v, ty, e.span))
                    {
                        let idx = self.const_f(i as f32, e.span);
                        self.store(local, Some(idx), v, e.span);
                    }
                }
            }
            (ExprKind::ArrayLit(_), None) => self.error("`{…}` initialises arrays only", init.span),
            (_, Some(_)) => self.error("an array is initialised with `{…}`", init.span),
            (_, None) => {
                if let Some(v) = self
                    .expr(init, Some(ty))
                    .and_then(|v| self.coerce(v, ty, init.span))
                {
                    self.store(local, None, v, init.span);
                }
            }
        }
    }

    /// Emits a store, checking uniformity.
    fn store(&mut self, local: Handle<Local>, index: Option<H>, value: H, span: Span) {
        let Some(l) = self.local(local) else { return };
        if l.uniform {
            let name = l.name.clone();
            let index_varying = index.is_some_and(|i| !self.uniform(i));
            if !self.uniform(value) || index_varying {
                self.error_label(
                    format!("varying value assigned to uniform variable `{name}`"),
                    span,
                    "this value is varying",
                );
                return;
            }
            if self.varying_depth > 0 {
                self.error(
                    format!("uniform variable `{name}` assigned under a varying condition"),
                    span,
                );
                return;
            }
        }
        self.emit(
            Stmt::Store {
                local,
                index,
                value,
            },
            span,
        );
    }

    // ----- functions ------------------------------------------------------------------------

    /// Type-checks a function body once, with fresh parameters, and discards the IR.
    fn check_function(&mut self, f: &Rc<FunctionDef>) {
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
                loops: 0,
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
    fn call_user(
        &mut self,
        f: &Rc<FunctionDef>,
        args: &[ast::Expr],
        lowered: &[H],
        span: Span,
    ) -> Option<H> {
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
                // not under varying control flow (the parameter is stored at the call).
                let uniform = self.varying_depth == 0
                    && (p.detail == Some(Detail::Uniform)
                        || (p.detail.is_none() && self.uniform(v)));
                if p.detail == Some(Detail::Uniform) && !uniform {
                    self.error(
                        format!(
                            "uniform parameter `{}` of `{}` called under a varying condition",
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
            loops: 0,
        });
        // The first inlining reports errors where they are in the function body; later ones
        // are quiet and report call-site-dependent problems at the call.
        let first = !self.checked.contains(&Rc::as_ptr(f));
        self.checked.push(Rc::as_ptr(f));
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
        self.frames.pop();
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

    fn bind_param(&mut self, name: &str, l: Handle<Local>) {
        self.scopes.bind(name, l);
    }

    fn check_writable(&mut self, l: Handle<Local>, span: Span) -> bool {
        let Some(local) = self.local(l) else {
            return false;
        };
        if let LocalOrigin::Global(g) = local.origin {
            if global_access(self.kind, g) != Access::ReadWrite {
                self.error_label(
                    format!(
                        "`{}` is read-only in a {} shader",
                        g.name(),
                        self.kind.keyword()
                    ),
                    span,
                    "cannot assign here",
                );
                return false;
            }
        }
        true
    }

    // ----- names ----------------------------------------------------------------------------

    fn resolve(&mut self, id: &ast::Ident) -> Option<Handle<Local>> {
        if let Some(l) = self.scopes.lookup(&id.name) {
            return Some(l);
        }
        if let Some(g) = Global::from_name(&id.name) {
            return self.global(g, id.span);
        }
        self.error_label(
            format!("undefined variable `{}`", id.name),
            id.span,
            "not declared in this scope",
        );
        None
    }

    fn global(&mut self, g: Global, span: Span) -> Option<Handle<Local>> {
        match global_access(self.kind, g) {
            Access::None => {
                if self.kind == ShaderKind::ShadermapShader {
                    self.error_label(
                        format!("`{}` is not available in a shadermap_shader", g.name()),
                        span,
                        "the static phase cannot depend on this",
                    );
                    if let Some(d) = self.diags.last_mut() {
                        if self.quiet == 0 {
                            *d = d.clone().with_note(format!(
                                "the static phase sees only {STATIC_GLOBALS}; move this to the dynamic phase"
                            ));
                        }
                    }
                } else {
                    self.error(
                        format!(
                            "`{}` is not available in a {} shader",
                            g.name(),
                            self.kind.keyword()
                        ),
                        span,
                    );
                }
                return None;
            }
            Access::InLightLoop if self.light_loop == 0 => {
                let lp = if self.kind == ShaderKind::Light {
                    "an illuminate or solar statement"
                } else {
                    "an illuminance loop"
                };
                self.error(format!("`{}` is only defined inside {lp}", g.name()), span);
                return None;
            }
            _ => {}
        }
        if let Some((h, _)) = self
            .locals
            .iter()
            .find(|(_, l)| l.origin == LocalOrigin::Global(g))
        {
            return Some(h);
        }
        Some(self.new_local(
            g.name(),
            g.ty(),
            None,
            g.is_uniform(),
            LocalOrigin::Global(g),
            Span::default(),
        ))
    }

    // ----- statements -----------------------------------------------------------------------

    fn frame(&mut self) -> &mut Frame {
        let n = self.frames.len() - 1;
        &mut self.frames[n]
    }

    fn stmt(&mut self, s: &ast::Stmt) {
        match &s.kind {
            StmtKind::Decl(ds) => {
                for d in ds {
                    self.declare(d);
                }
            }
            StmtKind::Expr(e) => {
                if let Some(h) = self.expr(e, None) {
                    if matches!(self.exprs.get(h), Some(Expr::Call(b, _)) if b.is_shadermap_store())
                    {
                        self.emit(Stmt::Eval(h), s.span);
                    }
                }
            }
            StmtKind::Return(e) => {
                let (ret, result) = {
                    let f = self.frame();
                    (f.ret, f.result)
                };
                match (e, ret, result) {
                    (Some(e), Some(t), Some(r)) => {
                        if let Some(v) = self
                            .expr(e, Some(t))
                            .and_then(|v| self.coerce(v, t, e.span))
                        {
                            self.emit(
                                Stmt::Store {
                                    local: r,
                                    index: None,
                                    value: v,
                                },
                                s.span,
                            );
                        }
                    }
                    (Some(e), _, _) => {
                        self.error("this function or shader returns no value", e.span)
                    }
                    (None, Some(_), _) => self.error("missing return value", s.span),
                    (None, None, _) => {}
                }
                self.emit(Stmt::Return, s.span);
            }
            StmtKind::Break(n) | StmtKind::Continue(n) => {
                let loops = self.frame().loops;
                if *n == 0 || *n > loops {
                    self.error(
                        format!(
                            "`{}` outside of {} enclosing loop(s)",
                            if matches!(s.kind, StmtKind::Break(_)) {
                                "break"
                            } else {
                                "continue"
                            },
                            n
                        ),
                        s.span,
                    );
                    return;
                }
                let k = if matches!(s.kind, StmtKind::Break(_)) {
                    Stmt::Break(*n)
                } else {
                    Stmt::Continue(*n)
                };
                self.emit(k, s.span);
            }
            StmtKind::If(c, a, b) => {
                let Some(cond) = self.condition(c) else {
                    // Still check the branches.
                    self.branch(a);
                    if let Some(b) = b {
                        self.branch(b);
                    }
                    return;
                };
                let varying = !self.uniform(cond);
                self.varying_depth += u32::from(varying);
                let accept = self.sub_block(|l| l.branch(a));
                let reject = self.sub_block(|l| {
                    if let Some(b) = b {
                        l.branch(b);
                    }
                });
                self.varying_depth -= u32::from(varying);
                self.emit(
                    Stmt::If {
                        cond,
                        accept,
                        reject,
                    },
                    s.span,
                );
            }
            StmtKind::While(c, body) => self.lower_loop(None, Some(c), None, body, s.span),
            StmtKind::For(init, c, step, body) => {
                self.lower_loop(init.as_ref(), c.as_ref(), step.as_ref(), body, s.span)
            }
            StmtKind::Illuminance {
                category,
                position,
                cone,
                body,
            } => {
                if self.kind != ShaderKind::Surface {
                    let msg = if self.kind == ShaderKind::ShadermapShader {
                        "illuminance is not available in a shadermap_shader: lighting belongs to the dynamic phase".to_string()
                    } else {
                        format!(
                            "illuminance is only allowed in surface shaders, not in a {} shader",
                            self.kind.keyword()
                        )
                    };
                    self.error(msg, s.span);
                    return;
                }
                let category = category.as_ref().and_then(|c| {
                    let h = self.expr(c, None)?;
                    self.coerce(h, Ty::String, c.span)
                });
                let position = self
                    .expr(position, Some(Ty::Point))
                    .and_then(|h| self.coerce(h, Ty::Point, s.span));
                let cone = self.cone(cone.as_ref());
                self.varying_depth += 1;
                self.light_loop += 1;
                let body = self.sub_block(|l| l.branch(body));
                self.light_loop -= 1;
                self.varying_depth -= 1;
                if let (Some(position), Some(cone)) = (position, cone) {
                    self.emit(
                        Stmt::Illuminance {
                            category,
                            position,
                            cone,
                            body,
                        },
                        s.span,
                    );
                }
            }
            StmtKind::Illuminate {
                position,
                cone,
                body,
            } => {
                if self.kind != ShaderKind::Light {
                    self.error("illuminate is only allowed in light shaders", s.span);
                    return;
                }
                let position = self
                    .expr(position, Some(Ty::Point))
                    .and_then(|h| self.coerce(h, Ty::Point, s.span));
                let cone = self.cone(cone.as_ref());
                self.varying_depth += 1;
                self.light_loop += 1;
                let body = self.sub_block(|l| l.branch(body));
                self.light_loop -= 1;
                self.varying_depth -= 1;
                if let (Some(position), Some(cone)) = (position, cone) {
                    self.emit(
                        Stmt::Illuminate {
                            position,
                            cone,
                            body,
                        },
                        s.span,
                    );
                }
            }
            StmtKind::Solar { cone, body } => {
                if self.kind != ShaderKind::Light {
                    self.error("solar is only allowed in light shaders", s.span);
                    return;
                }
                let cone = self.cone(cone.as_ref());
                self.varying_depth += 1;
                self.light_loop += 1;
                let body = self.sub_block(|l| l.branch(body));
                self.light_loop -= 1;
                self.varying_depth -= 1;
                if let Some(cone) = cone {
                    self.emit(Stmt::Solar { cone, body }, s.span);
                }
            }
            StmtKind::Block(stmts) => {
                self.scopes.push(false);
                for s in stmts {
                    self.stmt(s);
                }
                self.scopes.pop();
            }
            StmtKind::Function(f) => {
                let f = Rc::new((**f).clone());
                self.scopes.bind_function(f.clone());
                self.check_function(&f);
                self.checked.push(Rc::as_ptr(&f));
            }
            StmtKind::Empty => {}
        }
    }

    /// A branch or loop body: its own scope.
    fn branch(&mut self, s: &ast::Stmt) {
        self.scopes.push(false);
        self.stmt(s);
        self.scopes.pop();
    }

    /// `Some(None)`: no cone; `Some(Some(..))`: lowered cone; `None`: error.
    #[allow(clippy::option_option)]
    fn cone(&mut self, cone: Option<&(ast::Expr, ast::Expr)>) -> Option<Option<(H, H)>> {
        let Some((axis, angle)) = cone else {
            return Some(None);
        };
        let a = self
            .expr(axis, Some(Ty::Vector))
            .and_then(|h| self.coerce(h, Ty::Vector, axis.span));
        let b = self
            .expr(angle, Some(Ty::Float))
            .and_then(|h| self.coerce(h, Ty::Float, angle.span));
        Some(Some((a?, b?)))
    }

    fn lower_loop(
        &mut self,
        init: Option<&ast::Expr>,
        cond: Option<&ast::Expr>,
        step: Option<&ast::Expr>,
        body: &ast::Stmt,
        span: Span,
    ) {
        if let Some(i) = init {
            let _ = self.expr(i, None);
        }
        let mut c = None;
        let header = self.sub_block(|l| {
            c = match cond {
                Some(e) => l.condition(e),
                None => Some(l.push_expr(Expr::Const(Const::Bool(true)), Ty::Bool, true, span)),
            };
        });
        // Loop-carried values may make the condition varying on later iterations; any local
        // assigned in the loop is varying unless declared uniform, so the first-iteration
        // uniformity of the condition is the loop's.
        let varying = c.map_or(true, |c| !self.uniform(c));
        self.varying_depth += u32::from(varying);
        self.frame().loops += 1;
        let body_block = self.sub_block(|l| l.branch(body));
        let step_block = self.sub_block(|l| {
            if let Some(s) = step {
                let _ = l.expr(s, None);
            }
        });
        self.frame().loops -= 1;
        self.varying_depth -= u32::from(varying);
        if let Some(cond) = c {
            self.emit(
                Stmt::Loop {
                    header,
                    cond,
                    body: body_block,
                    step: step_block,
                },
                span,
            );
        }
    }

    // ----- expressions ----------------------------------------------------------------------

    /// Lowers an expression; `hint` is the type the context expects (for tuples and
    /// return-polymorphic calls).
    fn expr(&mut self, e: &ast::Expr, hint: Option<Ty>) -> Option<H> {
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
                let ha = self.expr(a, hint);
                let hb = self.expr(b, ha.map(|h| self.ty(h)).or(hint));
                self.binary(*op, ha?, hb?, span)
            }
            ExprKind::Ternary(c, a, b) => {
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
            ExprKind::Call(name, args) => self.call_expr(name, args, hint, span),
        }
    }

    fn tuple(&mut self, elems: &[ast::Expr], hint: Option<Ty>, span: Span) -> Option<H> {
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
    fn unify(&mut self, a: H, b: H, span: Span) -> Option<(H, H, Ty)> {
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

    fn binary(&mut self, op: ast::BinaryOp, a: H, b: H, span: Span) -> Option<H> {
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

    fn assign(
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

    fn cast_expr(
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
        } else {
            self.error(format!("a space name cannot qualify a {}", ty.name()), span);
            None
        }
    }

    fn lower_args(&mut self, args: &[ast::Expr]) -> Option<Vec<H>> {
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

    fn call_expr(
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
        match n {
            "environment" | "shadow" | "printf" | "random" | "ptlined" | "depth" | "bump"
            | "textureinfo" | "lightsource" | "attribute" | "option" | "incident" | "opposite"
            | "surface" | "displacement" | "atmosphere" => {
                self.error(format!("built-in `{n}` is not supported yet"), name.span);
                return None;
            }
            _ => {}
        }
        match n {
            "setxcomp" | "setycomp" | "setzcomp" => return self.setcomp_named(n, args, span),
            "setcomp" => return self.setcomp(args, span),
            "fresnel" => return self.fresnel(args, span),
            "spline" => return self.spline(args, hint, span),
            _ => {}
        }
        let mut lowered = self.lower_args(args)?;
        // Implicit arguments.
        if n == "texture" && lowered.len() == 1 {
            let s = self.global(Global::S, span)?;
            let t = self.global(Global::T, span)?;
            lowered.push(self.load(s, span));
            lowered.push(self.load(t, span));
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

    fn builtin_call(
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
                        ) =>
                {
                    score += 10
                }
                _ => {}
            }
            if best.map_or(true, |(b, _)| score < b) {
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
        Some(self.call(b, conv, ret, span))
    }

    fn target_local(&mut self, e: &ast::Expr, what: &str) -> Option<Handle<Local>> {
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

    fn setcomp_named(&mut self, n: &str, args: &[ast::Expr], span: Span) -> Option<H> {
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

    fn setcomp(&mut self, args: &[ast::Expr], span: Span) -> Option<H> {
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

    fn fresnel(&mut self, args: &[ast::Expr], span: Span) -> Option<H> {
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

    fn spline(&mut self, args: &[ast::Expr], hint: Option<Ty>, span: Span) -> Option<H> {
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
        let knots = rest.len() - 1;
        if let Err(e) = basis.spans(knots) {
            self.error(e.to_string(), span);
            return None;
        }
        let x = self
            .expr(&rest[0], Some(Ty::Float))
            .and_then(|h| self.coerce(h, Ty::Float, rest[0].span));
        let ks = self.lower_args(&rest[1..]);
        let (x, ks) = (x?, ks?);
        let triple = ks
            .iter()
            .map(|&h| self.ty(h))
            .find(|t| t.is_triple())
            .or(hint.filter(|h| h.is_triple()));
        let kty = triple.unwrap_or(Ty::Float);
        let mut all = vec![x];
        for (&k, a) in ks.iter().zip(&rest[1..]) {
            all.push(self.coerce(k, kty, a.span)?);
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
