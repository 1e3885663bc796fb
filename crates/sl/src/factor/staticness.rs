//! Staticness analysis: which values of a `surface` shader are computable from static inputs
//! alone (the paper's §2 "static" computation, which the static phase can cache in a
//! shadermap), and which depend on dynamic ones (camera, lights, time, animated parameters).
//!
//! A forward abstract interpretation over the structured IR. The state is one flag per local,
//! *static at this point*: a local is static after a store of a static value under static
//! control and dynamic after any other store (a value assigned under a dynamic condition is
//! dynamic). Joins (after `if`, at loop heads, after `break`/`continue`/`return`) are the
//! conjunction; loops iterate to the fixpoint. An expression is static when every operand is
//! and its operation is ([`builtin_staticness`], an exhaustive table over [`Builtin`]).
//!
//! Statements are classified ([`Class`]) in a tree of [`Note`]s that mirrors the IR's blocks:
//! - a **loop** is wholly static or wholly dynamic: one with any dynamic part is analysed again
//!   under dynamic control, so every value it assigns is dynamic (a static value that changes
//!   per iteration cannot be stored in a fixed channel);
//! - an **if** on a static condition whose branches mix static and dynamic statements is
//!   *mixed*: both phases keep it (the dynamic phase recomputes the condition);
//! - an inlined function body (**scope**) likewise; a `return` under dynamic control makes the
//!   whole scope dynamic (the lanes that run its remaining statements are a dynamic set).
//!
//! Invariant: marking a value dynamic is always safe (it is just computed later); the analysis
//! only marks static what provably depends on static inputs alone.

use std::collections::HashSet;

use crate::ir::builtin::{TransformForm, TransformKind};
use crate::ir::{
    Block, Builtin, Const, Expr, Global, Handle, Local, LocalOrigin, PhaseQualifier, Shader, Stmt,
};
use crate::source::Span;

/// Inputs taken as static: by default the static globals a `shadermap_shader` may read that
/// mean the same in both phases (`s`, `t`, `u`, `v`, `du`, `dv`), shader-space `P`, `N`,
/// `dPdu`, `dPdv` (written `transform("shader", P)` etc. on the current-space global), and
/// every instance parameter not named dynamic.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StaticContext {
    /// Globals whose *current-space* value is taken as static (`--static P`): an assertion by
    /// the user that current space is shader space for this shader's use of them.
    pub static_globals: Vec<Global>,
    /// Parameters that animate (dynamic), by name.
    pub dynamic_params: Vec<String>,
    /// The cut's budget: at most this many FLOPs per lane of static work are recomputed by
    /// the dynamic phase when that saves channels ([`super::cut`]).
    pub recompute_flops: u64,
    /// The lights are fixed (`--static-lights`, the paper's §2 "static lighting
    /// conditions"): `ambient`, `diffuse`, `specular` and `phong` are pure functions of their
    /// arguments, so diffuse lighting of a static normal moves into the static phase. The
    /// static phase then needs the lights (its host's `light_samples`) and the same space as
    /// the lights (take `P` and `N` as static); `illuminance` loops stay dynamic.
    pub static_lights: bool,
}

/// The cut's default budget ([`StaticContext::recompute_flops`]): at most this many FLOPs per
/// lane are recomputed by the dynamic phase instead of stored.
pub const RECOMPUTE_FLOPS: u64 = 8;

impl Default for StaticContext {
    fn default() -> Self {
        StaticContext {
            static_globals: vec![
                Global::S,
                Global::T,
                Global::U,
                Global::V,
                Global::Du,
                Global::Dv,
            ],
            dynamic_params: Vec::new(),
            recompute_flops: RECOMPUTE_FLOPS,
            static_lights: false,
        }
    }
}

/// The globals whose shader-space value a static phase may read (`--static` accepts these).
pub const SHADER_SPACE_GLOBALS: [Global; 4] = [Global::P, Global::N, Global::DPdu, Global::DPdv];

/// How a built-in's result relates to its arguments' staticness.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BuiltinStaticness {
    /// A pure function of its arguments: static when they all are (texture lookups and grid
    /// derivatives included: a static phase runs on a grid of texels and reads textures).
    Pure,
    /// A transform into a named space: static only as `transform("shader", G)` (or from
    /// "current" to "shader") of a current-space geometric global `G`, which is the static
    /// phase's own shader-space input.
    ToShaderSpace,
    /// Lighting: dynamic unless the context's lights are static ([`StaticContext`]).
    Lighting,
    /// Always dynamic: shadermap lookups and stores, per-sample random numbers, matrices in
    /// named spaces.
    Dynamic,
}

/// The staticness class of a built-in. Exhaustive on purpose: a new built-in must be classified.
pub fn builtin_staticness(b: Builtin) -> BuiltinStaticness {
    use BuiltinStaticness::{Dynamic, Lighting, Pure, ToShaderSpace};
    match b {
        Builtin::Sin
        | Builtin::Cos
        | Builtin::Tan
        | Builtin::Asin
        | Builtin::Acos
        | Builtin::Atan
        | Builtin::Atan2
        | Builtin::Sqrt
        | Builtin::InverseSqrt
        | Builtin::Exp
        | Builtin::Log
        | Builtin::LogBase
        | Builtin::Pow
        | Builtin::Abs
        | Builtin::Floor
        | Builtin::Ceil
        | Builtin::Round
        | Builtin::Sign
        | Builtin::Radians
        | Builtin::Degrees
        | Builtin::Mod
        | Builtin::Min
        | Builtin::Max
        | Builtin::Clamp
        | Builtin::Mix
        | Builtin::Step
        | Builtin::Smoothstep
        | Builtin::Boxstep
        | Builtin::MinV
        | Builtin::MaxV
        | Builtin::ClampV
        | Builtin::MixV
        | Builtin::Length
        | Builtin::Normalize
        | Builtin::Distance
        | Builtin::XComp
        | Builtin::YComp
        | Builtin::ZComp
        | Builtin::Comp
        | Builtin::SetComp
        | Builtin::Faceforward
        | Builtin::Reflect
        | Builtin::Refract
        | Builtin::Fresnel
        | Builtin::FresnelRt
        | Builtin::CTransformTo
        | Builtin::CTransformFromTo
        | Builtin::Determinant
        | Builtin::Translate
        | Builtin::Rotate
        | Builtin::RotatePoint
        | Builtin::Scale
        | Builtin::MatrixComp
        | Builtin::Noise1
        | Builtin::Noise2
        | Builtin::Noise3
        | Builtin::Noise1V
        | Builtin::Noise3V
        | Builtin::SNoise3
        | Builtin::PNoise1
        | Builtin::PNoise3
        | Builtin::CellNoise1
        | Builtin::CellNoise2
        | Builtin::CellNoise3
        | Builtin::CellNoise3V
        | Builtin::FilterStep
        | Builtin::FilteredSnoise
        | Builtin::Fbm
        | Builtin::Turbulence
        | Builtin::FilteredPulseTrain
        | Builtin::SincBox
        | Builtin::Spline { .. }
        | Builtin::DuF
        | Builtin::DuV
        | Builtin::DvF
        | Builtin::DvV
        | Builtin::Deriv
        | Builtin::DerivV
        | Builtin::Area
        | Builtin::CalculateNormal
        | Builtin::FilterWidth
        | Builtin::FilterWidthP
        | Builtin::FilterStepAuto
        | Builtin::Texture
        | Builtin::TextureV
        | Builtin::Environment
        | Builtin::EnvironmentV
        | Builtin::SpecularBrdf
        | Builtin::Match
        | Builtin::Transform(_, TransformForm::Matrix) => Pure,
        Builtin::Transform(_, TransformForm::To | TransformForm::FromTo) => ToShaderSpace,
        Builtin::Ambient | Builtin::Diffuse | Builtin::Specular | Builtin::Phong => Lighting,
        Builtin::MatrixInSpace
        | Builtin::Random
        | Builtin::RandomV
        | Builtin::Shadermap
        | Builtin::ShadermapV
        | Builtin::ShadermapStore
        | Builtin::ShadermapStoreV => Dynamic,
    }
}

/// What a statement is to the split.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Class {
    /// Computed by the static phase alone (compounds: everything inside is static and no
    /// `break`/`continue`/`return` leaves them).
    Static,
    /// Computed by the dynamic phase.
    Dynamic,
    /// A static-condition `if` or an inlined scope with both kinds inside: both phases keep it.
    Mixed,
    /// `return`/`break`/`continue` under static control: both phases keep it.
    Control,
}

/// One statement's class and its child blocks' notes (an `if`: accept, reject; a loop: header,
/// body, step; a scope or illuminance: body; others: none).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Note {
    /// The class.
    pub class: Class,
    /// Notes of the child blocks, in the IR's order.
    pub blocks: Vec<Vec<Note>>,
}

impl Note {
    fn leaf(class: Class) -> Note {
        Note {
            class,
            blocks: Vec::new(),
        }
    }

    /// Static or control throughout.
    fn all_static(notes: &[Note]) -> bool {
        notes
            .iter()
            .all(|n| matches!(n.class, Class::Static | Class::Control))
    }
}

/// The result: a flag per expression (static or not) and the statement notes of the body.
#[derive(Clone, Debug)]
pub struct Staticness {
    /// `expr_static[h.index()]`: the expression's value is static.
    pub expr_static: Vec<bool>,
    /// Notes of the shader body.
    pub body: Vec<Note>,
    /// Stores of dynamic values into variables declared `static` (the first per variable).
    pub violations: Vec<(Handle<Local>, Span)>,
}

impl Staticness {
    /// Whether expression `h` is static.
    pub fn is_static(&self, h: Handle<crate::ir::Expr>) -> bool {
        self.expr_static.get(h.index()).copied().unwrap_or(false)
    }
}

type State = Vec<bool>;

fn join(into: &mut State, other: &State) {
    for (a, b) in into.iter_mut().zip(other) {
        *a &= *b;
    }
}

/// Runs the analysis on `shader` in `ctx`.
pub fn analyse(shader: &Shader, ctx: &StaticContext) -> Staticness {
    let dynamic_params: HashSet<&str> = ctx.dynamic_params.iter().map(String::as_str).collect();
    let mut state: State = shader
        .locals
        .iter()
        .map(|(_, l)| match l.origin {
            LocalOrigin::Global(g) => ctx.static_globals.contains(&g),
            LocalOrigin::Param(_) => {
                !dynamic_params.contains(l.name.as_str())
                    && l.phase != Some(PhaseQualifier::Dynamic)
            }
            LocalOrigin::Var | LocalOrigin::Temp => l.phase != Some(PhaseQualifier::Dynamic),
        })
        .collect();
    let mut a = Analyser {
        s: shader,
        expr_static: vec![false; shader.exprs.len()],
        loops: Vec::new(),
        returns: Vec::new(),
        dynamic_return: false,
        violations: Vec::new(),
        static_lights: ctx.static_lights,
    };
    let body = a.scope(&shader.body, &mut state, true).1;
    Staticness {
        expr_static: a.expr_static,
        body,
        violations: a.violations,
    }
}

/// Whether a `break`/`continue` (beyond `loops` enclosing loops) or a `return` in `b` leaves it.
fn escapes(b: &Block, loops: u32) -> bool {
    b.iter().any(|st| match &st.kind {
        Stmt::Break(n) | Stmt::Continue(n) => *n > loops,
        Stmt::Return => true,
        Stmt::If { accept, reject, .. } => escapes(accept, loops) || escapes(reject, loops),
        Stmt::Loop {
            header, body, step, ..
        } => escapes(header, loops) || escapes(body, loops + 1) || escapes(step, loops + 1),
        Stmt::Illuminance { body, .. }
        | Stmt::Illuminate { body, .. }
        | Stmt::Solar { body, .. } => escapes(body, loops),
        // Returns inside target the scope; breaks cannot cross it.
        Stmt::Scope(_) => false,
        Stmt::Store { .. } | Stmt::Eval(_) | Stmt::CallOut { .. } => false,
    })
}

struct Analyser<'a> {
    s: &'a Shader,
    expr_static: Vec<bool>,
    /// Per enclosing loop: states at its `break`s and at its `continue`s.
    loops: Vec<(Vec<State>, Vec<State>)>,
    /// Per enclosing scope: states at its `return`s.
    returns: Vec<Vec<State>>,
    /// A `return` ran under dynamic control in the innermost scope.
    dynamic_return: bool,
    /// See [`Staticness::violations`].
    violations: Vec<(Handle<Local>, Span)>,
    /// See [`StaticContext::static_lights`].
    static_lights: bool,
}

impl Analyser<'_> {
    fn expr(&mut self, h: Handle<Expr>, st: &State) -> bool {
        let Some(e) = self.s.exprs.get(h) else {
            return false;
        };
        let r = match e {
            Expr::Const(_) => true,
            Expr::Load(l) => st.get(l.index()).copied().unwrap_or(false),
            Expr::LoadIndex(l, i) => {
                let i = self.expr(*i, st);
                i && st.get(l.index()).copied().unwrap_or(false)
            }
            Expr::Unary(_, a) | Expr::Splat(a) | Expr::Retag(a) => self.expr(*a, st),
            Expr::Binary(_, a, b) => {
                let a = self.expr(*a, st);
                let b = self.expr(*b, st);
                a && b
            }
            Expr::Select(c, a, b) => {
                let c = self.expr(*c, st);
                let a = self.expr(*a, st);
                let b = self.expr(*b, st);
                c && a && b
            }
            Expr::Construct(parts) => self.all(parts, st),
            Expr::Call(b, args) => {
                let all = self.all(args, st);
                match builtin_staticness(*b) {
                    BuiltinStaticness::Pure => all,
                    BuiltinStaticness::Lighting => all && self.static_lights,
                    BuiltinStaticness::Dynamic => false,
                    BuiltinStaticness::ToShaderSpace => all || self.to_shader_space(*b, args),
                }
            }
        };
        if let Some(f) = self.expr_static.get_mut(h.index()) {
            *f = r;
        }
        r
    }

    fn all(&mut self, hs: &[Handle<Expr>], st: &State) -> bool {
        // Every operand is analysed (its flag recorded), so no short circuit.
        let flags: Vec<bool> = hs.iter().map(|&h| self.expr(h, st)).collect();
        flags.into_iter().all(|f| f)
    }

    /// `transform("shader", G)` / `transform("current", "shader", G)` of the current-space
    /// geometric global `G` of the matching kind (a point `P`; a vector `dPdu`, `dPdv`; a
    /// normal `N`).
    fn to_shader_space(&self, b: Builtin, args: &[Handle<Expr>]) -> bool {
        let name = |h: Handle<Expr>| match self.s.exprs.get(h) {
            Some(Expr::Const(Const::Str(s))) => Some(s.as_str()),
            _ => None,
        };
        let (kind, spaces_ok, x) = match (b, args) {
            (Builtin::Transform(k, TransformForm::To), [to, x]) => {
                (k, name(*to) == Some("shader"), *x)
            }
            (Builtin::Transform(k, TransformForm::FromTo), [from, to, x]) => (
                k,
                name(*from) == Some("current") && name(*to) == Some("shader"),
                *x,
            ),
            _ => return false,
        };
        let Some(Expr::Load(l)) = self.s.exprs.get(x) else {
            return false;
        };
        let global = match self.s.locals.get(*l).map(|l| l.origin) {
            Some(LocalOrigin::Global(g)) => g,
            _ => return false,
        };
        spaces_ok
            && matches!(
                (kind, global),
                (TransformKind::Point, Global::P)
                    | (TransformKind::Vector, Global::DPdu | Global::DPdv)
                    | (TransformKind::Normal, Global::N)
            )
    }

    fn block(&mut self, b: &Block, st: &mut State, ctl: bool) -> Vec<Note> {
        b.iter()
            .map(|s| self.stmt(&s.kind, s.span, st, ctl))
            .collect()
    }

    /// An inlined scope (or the body): returns whether its control was static, and its notes.
    fn scope(&mut self, b: &Block, st: &mut State, ctl: bool) -> (bool, Vec<Note>) {
        let entry = st.clone();
        let outer_dynamic_return = std::mem::replace(&mut self.dynamic_return, false);
        self.returns.push(Vec::new());
        let mut notes = self.block(b, st, ctl);
        let mut returns = self.returns.pop().unwrap_or_default();
        let mut ctl = ctl;
        if self.dynamic_return {
            *st = entry;
            ctl = false;
            self.returns.push(Vec::new());
            notes = self.block(b, st, false);
            returns = self.returns.pop().unwrap_or_default();
        }
        for r in &returns {
            join(st, r);
        }
        self.dynamic_return = outer_dynamic_return;
        (ctl, notes)
    }

    /// A loop to its fixpoint: the exit state and the notes of header, body and step.
    fn looped(
        &mut self,
        header: &Block,
        cond: Handle<Expr>,
        body: &Block,
        step: &Block,
        entry: &State,
        ctl: bool,
    ) -> (State, Vec<Vec<Note>>) {
        let mut head = entry.clone();
        loop {
            let mut s = head.clone();
            let h = self.block(header, &mut s, ctl);
            let c = self.expr(cond, &s);
            let mut exit = s.clone();
            self.loops.push((Vec::new(), Vec::new()));
            let b = self.block(body, &mut s, ctl && c);
            let (breaks, continues) = self.loops.pop().unwrap_or_default();
            for c in &continues {
                join(&mut s, c);
            }
            self.loops.push((Vec::new(), Vec::new()));
            let t = self.block(step, &mut s, ctl && c);
            let (more_breaks, _) = self.loops.pop().unwrap_or_default();
            for b in breaks.iter().chain(&more_breaks) {
                join(&mut exit, b);
            }
            let mut next = entry.clone();
            join(&mut next, &s);
            if next == head {
                join(&mut exit, &s);
                return (exit, vec![h, b, t]);
            }
            head = next;
        }
    }

    /// A store's staticness under its local's qualifier: `dynamic` forces dynamic; a dynamic
    /// store into a `static` variable is recorded as a violation.
    fn qualified(&mut self, local: Handle<Local>, stat: bool, span: Span) -> bool {
        match self.s.locals.get(local).and_then(|l| l.phase) {
            Some(PhaseQualifier::Dynamic) => false,
            Some(PhaseQualifier::Static) if !stat => {
                if !self.violations.iter().any(|(l, _)| *l == local) {
                    self.violations.push((local, span));
                }
                false
            }
            _ => stat,
        }
    }

    fn stmt(&mut self, kind: &Stmt, span: Span, st: &mut State, ctl: bool) -> Note {
        match kind {
            Stmt::Store {
                local,
                index,
                value,
            } => {
                let i = index.is_none_or(|i| self.expr(i, st));
                let v = self.expr(*value, st);
                let stat = self.qualified(*local, ctl && i && v, span);
                if let Some(f) = st.get_mut(local.index()) {
                    *f = if index.is_some() { *f && stat } else { stat };
                }
                Note::leaf(if stat { Class::Static } else { Class::Dynamic })
            }
            Stmt::CallOut {
                builtin,
                args,
                outputs,
            } => {
                let a = self.all(args, st);
                let stat = ctl && a && builtin_staticness(*builtin) == BuiltinStaticness::Pure;
                for o in outputs {
                    let s = self.qualified(*o, stat, span);
                    if let Some(f) = st.get_mut(o.index()) {
                        *f = s;
                    }
                }
                Note::leaf(if stat { Class::Static } else { Class::Dynamic })
            }
            Stmt::Eval(e) => {
                self.expr(*e, st);
                Note::leaf(Class::Dynamic)
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } => {
                let c = self.expr(*cond, st);
                let inner = ctl && c;
                let mut other = st.clone();
                let a = self.block(accept, st, inner);
                let r = self.block(reject, &mut other, inner);
                join(st, &other);
                let class = if !inner {
                    Class::Dynamic
                } else if Note::all_static(&a)
                    && Note::all_static(&r)
                    && !escapes(accept, 0)
                    && !escapes(reject, 0)
                {
                    Class::Static
                } else {
                    Class::Mixed
                };
                Note {
                    class,
                    blocks: vec![a, r],
                }
            }
            Stmt::Loop {
                header,
                cond,
                body,
                step,
            } => {
                let entry = st.clone();
                let (exit, blocks) = self.looped(header, *cond, body, step, &entry, ctl);
                let static_loop = ctl
                    && blocks.iter().all(|b| Note::all_static(b))
                    && !escapes(header, 0)
                    && !escapes(body, 1)
                    && !escapes(step, 1);
                if static_loop {
                    *st = exit;
                    return Note {
                        class: Class::Static,
                        blocks,
                    };
                }
                let (exit, blocks) = self.looped(header, *cond, body, step, &entry, false);
                *st = exit;
                Note {
                    class: Class::Dynamic,
                    blocks,
                }
            }
            Stmt::Break(n) | Stmt::Continue(n) => {
                let depth = self.loops.len();
                let is_break = matches!(kind, Stmt::Break(_));
                if let Some(frame) = (*n as usize)
                    .checked_sub(1)
                    .and_then(|k| depth.checked_sub(k + 1))
                    .and_then(|i| self.loops.get_mut(i))
                {
                    if is_break {
                        frame.0.push(st.clone());
                    } else {
                        frame.1.push(st.clone());
                    }
                }
                Note::leaf(if ctl { Class::Control } else { Class::Dynamic })
            }
            Stmt::Return => {
                if let Some(r) = self.returns.last_mut() {
                    r.push(st.clone());
                }
                if !ctl {
                    self.dynamic_return = true;
                }
                Note::leaf(if ctl { Class::Control } else { Class::Dynamic })
            }
            Stmt::Scope(b) => {
                let (inner, notes) = self.scope(b, st, ctl);
                let class = if !inner {
                    Class::Dynamic
                } else if Note::all_static(&notes) {
                    Class::Static
                } else {
                    Class::Mixed
                };
                Note {
                    class,
                    blocks: vec![notes],
                }
            }
            Stmt::Illuminance {
                category,
                position,
                cone,
                body,
            } => {
                for h in category.iter().chain([position]) {
                    self.expr(*h, st);
                }
                if let Some((a, b)) = cone {
                    self.expr(*a, st);
                    self.expr(*b, st);
                }
                let notes = self.dynamic_body(body, st);
                Note {
                    class: Class::Dynamic,
                    blocks: vec![notes],
                }
            }
            Stmt::Illuminate {
                position,
                cone,
                body,
            } => {
                self.expr(*position, st);
                if let Some((a, b)) = cone {
                    self.expr(*a, st);
                    self.expr(*b, st);
                }
                let notes = self.dynamic_body(body, st);
                Note {
                    class: Class::Dynamic,
                    blocks: vec![notes],
                }
            }
            Stmt::Solar { cone, body } => {
                if let Some((a, b)) = cone {
                    self.expr(*a, st);
                    self.expr(*b, st);
                }
                let notes = self.dynamic_body(body, st);
                Note {
                    class: Class::Dynamic,
                    blocks: vec![notes],
                }
            }
        }
    }

    /// A body run any number of times per light (dynamic control), to its fixpoint.
    fn dynamic_body(&mut self, body: &Block, st: &mut State) -> Vec<Note> {
        loop {
            let mut s = st.clone();
            let notes = self.block(body, &mut s, false);
            let mut next = st.clone();
            join(&mut next, &s);
            if next == *st {
                return notes;
            }
            *st = next;
        }
    }
}
