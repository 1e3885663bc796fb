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
//! This file holds the driver, conversions, declarations, name resolution and statements;
//! `lower/expr.rs` lowers expressions and `lower/call.rs` calls (user-function inlining, built-ins).
//!
//! Errors poison the expression (`None`) so one mistake does not cascade into many.
//! Nested functions are checked where they are defined; top-level functions (libraries) at
//! their first call, so an unused library function that reads `I` does not break a static
//! shader. Later inlinings are quiet and report call-site-dependent problems at the call. Invariant: when no error was reported, the produced IR passes
//! [`crate::ir::verify::verify`].

use std::rc::Rc;

use crate::diag::Diagnostic;
use crate::ir::{
    self, Arena, Block, Builtin, Const, Expr, ExprInfo, Global, Handle, Local, LocalOrigin, Param,
    Statement, Stmt, Ty,
};
use crate::source::{SourceMap, Span};

use super::ast::{self, BaseType, Detail, ExprKind, FunctionDef, ShaderDef, ShaderKind, StmtKind};
use super::scope::{global_access, Access, Scopes, STATIC_GLOBALS};

mod call;
mod expr;
mod texture;

type H = Handle<Expr>;

/// Most lowering passes [`lower_shader`] makes while it finds `uniform` variables that must be
/// varying.
const MAX_DEMOTION_PASSES: usize = 8;

/// Lowers one shader (with the file's top-level functions) to IR.
///
/// A declared `uniform` variable that the shader assigns a varying value or assigns under a
/// varying condition is lowered as varying, with a warning, as aqsl accepts such shaders: the
/// shader is lowered again with those declarations varying until no new one is found (at
/// most [`MAX_DEMOTION_PASSES`] passes; the last reports what remains as errors).
pub fn lower_shader(
    shader: &ShaderDef,
    functions: &[Rc<FunctionDef>],
    map: &SourceMap,
    diags: &mut Vec<Diagnostic>,
) -> Option<ir::Shader> {
    let mut varying_decls = Vec::new();
    for pass in 1..=MAX_DEMOTION_PASSES {
        let last = pass == MAX_DEMOTION_PASSES;
        let mut pass_diags = Vec::new();
        let (lowered, demote) = lower_pass(
            shader,
            functions,
            map,
            &mut pass_diags,
            &varying_decls,
            !last,
        );
        if demote.is_empty() || last {
            diags.append(&mut pass_diags);
            return lowered;
        }
        varying_decls.extend(demote);
    }
    None
}

/// One lowering pass with the declarations at `varying_decls` (their name spans) varying;
/// with `demoting`, returns the uniform declarations found to need varying storage instead
/// of reporting them.
fn lower_pass(
    shader: &ShaderDef,
    functions: &[Rc<FunctionDef>],
    map: &SourceMap,
    diags: &mut Vec<Diagnostic>,
    varying_decls: &[Span],
    demoting: bool,
) -> (Option<ir::Shader>, Vec<Span>) {
    let mut l = Lowerer {
        varying_decls,
        demoting,
        demote: Vec::new(),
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
            loops: Vec::new(),
            body_depth: 0,
            divergent: false,
        }],
        inlining: Vec::new(),
        quiet_errors: Vec::new(),
        void_results: Vec::new(),
        checked: Vec::new(),
        last_call_divergent: false,
        too_large: false,
        random_sites: 0,
        random_counter: None,
    };
    let unsupported = match shader.kind {
        ShaderKind::Volume => Some("shadermaps renders no atmosphere or interior volumes"),
        ShaderKind::Imager => Some("shadermaps has no imager (pixel) pass"),
        _ => None,
    };
    if let Some(why) = unsupported {
        l.error(
            format!("{} shaders are not supported: {why}", shader.kind.keyword()),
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
    if !l.demote.is_empty() {
        return (None, l.demote);
    }
    if failed {
        return (None, Vec::new());
    }
    let shader = ir::Shader {
        kind: shader.kind,
        name: shader.name.name.clone(),
        params,
        locals: l.locals,
        exprs: l.exprs,
        info: l.info,
        body,
    };
    (Some(shader), Vec::new())
}

/// Per inlined function: result slot and loop nesting (for break/continue checks).
struct Frame {
    ret: Option<Ty>,
    result: Option<Handle<Local>>,
    loops: Vec<LoopInfo>,
    /// `varying_depth` of the function body.
    body_depth: u32,
    /// A `return` happens under a varying condition relative to the body.
    divergent: bool,
}

/// A loop being lowered.
struct LoopInfo {
    /// `varying_depth` of the loop body.
    body_depth: u32,
    /// Some lanes may leave the loop (break/continue/return) under a varying condition, so
    /// the rest of the body runs for fewer lanes than entered: the body is varying control
    /// flow even when the loop condition is uniform.
    divergent: bool,
}

/// Arena and output lengths to roll a speculative lowering back to.
struct Snapshot {
    locals: usize,
    exprs: usize,
    diags: usize,
    void_results: usize,
    checked: usize,
    quiet_errors: usize,
    out: usize,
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
    /// The last inlined body returned early under a varying condition.
    last_call_divergent: bool,
    /// [`call::MAX_IR_EXPRS`] was exceeded (reported once).
    too_large: bool,
    /// Name spans of `uniform` declarations lowered as varying ([`lower_shader`]).
    varying_decls: &'a [Span],
    /// Collect uniform declarations that need varying storage instead of reporting them.
    demoting: bool,
    /// The declarations found so far (name spans).
    demote: Vec<Span>,
    /// `random()` calls lowered so far (each call site hashes its own number).
    random_sites: u32,
    /// The hidden per-lane count of `random()` calls executed ([`Self::random_draw`]).
    random_counter: Option<Handle<Local>>,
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

    /// Inside a function inlined under varying control flow. There its `uniform` parameters
    /// and variables are lowered as varying (as aqsl accepts such calls): every active lane
    /// computes the same value, and a uniform store under the caller's condition would be
    /// illegal.
    fn in_varying_call(&self) -> bool {
        self.frames.last().is_some_and(|f| f.body_depth > 0)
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
            phase: None,
            name: name.to_owned(),
            ty,
            array,
            uniform,
            origin,
            span,
        })
    }

    /// Records a written `static` / `dynamic` on a declared local.
    fn set_phase(&mut self, local: Handle<Local>, phase: Option<crate::ir::PhaseQualifier>) {
        if let Some(l) = self.locals.get_mut(local) {
            l.phase = phase;
        }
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
            self.set_phase(local, d.phase);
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
        let demoted = self.varying_decls.contains(&d.name.span);
        if demoted && d.detail == Some(Detail::Uniform) && self.quiet == 0 {
            self.diags.push(
                Diagnostic::error_at(
                    format!(
                        "uniform variable `{}` takes varying values: lowered as varying (as aqsl does)",
                        d.name.name
                    ),
                    self.map,
                    d.name.span,
                )
                .warning(),
            );
        }
        let uniform = d.detail == Some(Detail::Uniform) && !self.in_varying_call() && !demoted;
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
        self.set_phase(local, d.phase);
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
            let needs_varying = !self.uniform(value) || index_varying || self.varying_depth > 0;
            if needs_varying && self.demoting && l.origin == LocalOrigin::Var && l.ty != Ty::String
            {
                let at = l.span;
                if !self.demote.contains(&at) {
                    self.demote.push(at);
                }
                return;
            }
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
                let depth = self.varying_depth;
                let frame = self.frame();
                for li in frame.loops.iter_mut() {
                    li.divergent |= depth > li.body_depth;
                }
                frame.divergent |= depth > frame.body_depth;
                self.emit(Stmt::Return, s.span);
            }
            StmtKind::Break(n) | StmtKind::Continue(n) => {
                let loops = self.frame().loops.len() as u32;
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
                let depth = self.varying_depth;
                for li in self.frame().loops.iter_mut().rev().take(*n as usize) {
                    li.divergent |= depth > li.body_depth;
                }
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

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            locals: self.locals.len(),
            exprs: self.exprs.len(),
            diags: self.diags.len(),
            void_results: self.void_results.len(),
            checked: self.checked.len(),
            quiet_errors: self.quiet_errors.len(),
            out: self.out.last().map_or(0, Vec::len),
        }
    }

    fn roll_back(&mut self, s: Snapshot) {
        self.locals.truncate(s.locals);
        self.exprs.truncate(s.exprs);
        self.info.truncate(s.exprs);
        self.diags.truncate(s.diags);
        self.void_results.truncate(s.void_results);
        self.checked.truncate(s.checked);
        self.quiet_errors.truncate(s.quiet_errors);
        if let Some(b) = self.out.last_mut() {
            b.truncate(s.out);
        }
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
        // A loop with a uniform condition whose lanes can leave it under a varying condition
        // is lowered again as varying control flow (so uniform stores after such an exit are
        // rejected instead of silently reaching lanes that left).
        let snap = self.snapshot();
        if self.lower_loop_once(cond, step, body, span, false) {
            self.roll_back(snap);
            self.lower_loop_once(cond, step, body, span, true);
        }
    }

    /// Lowers and emits one loop; returns whether it must be lowered again as varying.
    fn lower_loop_once(
        &mut self,
        cond: Option<&ast::Expr>,
        step: Option<&ast::Expr>,
        body: &ast::Stmt,
        span: Span,
        force_varying: bool,
    ) -> bool {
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
        let varying = force_varying || c.is_none_or(|c| !self.uniform(c));
        self.varying_depth += u32::from(varying);
        let body_depth = self.varying_depth;
        self.frame().loops.push(LoopInfo {
            body_depth,
            divergent: false,
        });
        let body_block = self.sub_block(|l| l.branch(body));
        let step_block = self.sub_block(|l| {
            if let Some(s) = step {
                let _ = l.expr(s, None);
            }
        });
        let divergent = self.frame().loops.pop().is_some_and(|li| li.divergent);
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
        divergent && !varying
    }
}
