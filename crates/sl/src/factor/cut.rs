//! The cut: which static values cross the boundary as shadermap channels, and which the dynamic
//! phase recomputes instead (paper §3.4: the static phase stores "intermediate results"; fewer
//! channels mean less memory per texel and less to filter).
//!
//! The boundary is every static value the dynamic phase reads. Two kinds of static value
//! reach it:
//! - **a local defined by a static statement** (a store, a `fresnel` call, or a whole static
//!   `if`/loop/scope) and read later by dynamic code: the dynamic phase replaces the statement
//!   by a lookup of the local ([`materializable`]), and dead-store removal then drops every
//!   lookup nobody reads, so a local overwritten before any dynamic read costs no channel;
//! - **a static subexpression of a dynamic expression** (`noise(PP) * diffuse(Nf)`): stored
//!   as its own channel unless [`recomputable`].
//!
//! The rule (a documented simplification of a min-cut over FLOP costs): an expression is
//! recomputed in the dynamic phase when it is cheap (at most [`RECOMPUTE_FLOPS`] per lane by
//! default, `StaticContext::recompute_flops`) and means the same there (no named-space transforms, texture lookups or grid derivatives,
//! and of the globals only `s`, `t`, `u`, `v`, which both phases get), its static locals
//! being read from their own channels. So `dist * specularcolor * Ks` (rings) costs the one
//! channel of `dist` (shared with every other reader) rather than three, and a copy of a
//! parameter or a constant costs none; anything dearer than a few FLOPs is stored, so no real
//! work moves into the dynamic phase. Uniform values are always recomputed (a channel is
//! varying), as are booleans (a condition is recomputed from its stored operands: see the
//! filtering note in the module docs of `factor`), strings and matrices.
//!
//! A static store `x = e` is recomputed instead of stored on the same budget when the
//! locals `e` reads need fewer floats than `x` ([`floats_read`]): `Cs = spline(index, …)`
//! with a budget above the spline's cost stores the float index, not the colour.
//!
//! Invariant: a recomputable expression reads no global whose value differs between phases.

use crate::interp::semantics::binary_flops;
use crate::ir::{Builtin, Expr, Global, Handle, LocalOrigin, Shader, Ty};

pub use super::staticness::RECOMPUTE_FLOPS;
use super::staticness::{builtin_staticness, BuiltinStaticness};

/// The globals that mean the same in the static and the dynamic phase.
const PHASE_INVARIANT_GLOBALS: [Global; 4] = [Global::S, Global::T, Global::U, Global::V];

/// A channel type: a float or a triple (what `shadermap_store` takes).
pub fn storable(ty: Ty) -> bool {
    ty == Ty::Float || ty.is_triple()
}

/// Whether a static local's value can be read back from a channel: varying, not an array,
/// a float or triple.
pub fn materializable(s: &Shader, l: Handle<crate::ir::Local>) -> bool {
    s.locals
        .get(l)
        .is_some_and(|l| !l.uniform && l.array.is_none() && storable(l.ty))
}

/// FLOPs of the operation at `h` itself (children excluded), as the interpreters count them.
pub fn op_flops(s: &Shader, h: Handle<Expr>) -> u64 {
    let info = s.info(h);
    match s.exprs.get(h) {
        Some(Expr::Unary(..)) => {
            if info.ty.is_triple() {
                3
            } else if info.ty == Ty::Matrix {
                16
            } else {
                1
            }
        }
        Some(Expr::Binary(op, a, _)) => binary_flops(*op, s.info(*a).ty),
        Some(Expr::Call(b, _)) => b.flops() + 4 * b.flops_per_unit(),
        _ => 0,
    }
}

/// Whether the dynamic phase may recompute expression `h`: at most `budget` FLOPs and
/// phase-invariant (module docs). `varying_locals`: whether reading varying locals is allowed.
pub fn recomputable(s: &Shader, h: Handle<Expr>, varying_locals: bool, budget: u64) -> bool {
    let mut budget = budget;
    invariant(s, h, varying_locals, &mut budget)
}

/// Floats of the distinct varying locals `h` reads: the channels recomputing `h` needs.
pub fn floats_read(s: &Shader, h: Handle<Expr>) -> usize {
    fn visit(s: &Shader, h: Handle<Expr>, seen: &mut Vec<Handle<crate::ir::Local>>) {
        match s.exprs.get(h) {
            Some(Expr::Load(l)) if !seen.contains(l) && materializable(s, *l) => seen.push(*l),
            Some(Expr::LoadIndex(_, a) | Expr::Unary(_, a) | Expr::Splat(a) | Expr::Retag(a)) => {
                visit(s, *a, seen)
            }
            Some(Expr::Binary(_, a, b)) => {
                visit(s, *a, seen);
                visit(s, *b, seen);
            }
            Some(Expr::Select(c, a, b)) => {
                for k in [c, a, b] {
                    visit(s, *k, seen);
                }
            }
            Some(Expr::Construct(hs) | Expr::Call(_, hs)) => {
                for k in hs {
                    visit(s, *k, seen);
                }
            }
            _ => {}
        }
    }
    let mut seen = Vec::new();
    visit(s, h, &mut seen);
    seen.iter()
        .filter_map(|l| s.locals.get(*l))
        .map(|l| if l.ty.is_triple() { 3 } else { 1 })
        .sum()
}

fn invariant(s: &Shader, h: Handle<Expr>, varying_locals: bool, budget: &mut u64) -> bool {
    let cost = op_flops(s, h);
    if cost > *budget {
        return false;
    }
    *budget -= cost;
    let local_ok = |l: Handle<crate::ir::Local>| match s.locals.get(l) {
        Some(local) => match local.origin {
            // Ci and Oi start dynamic: static only after a static store, whose value the
            // dynamic phase reads back like any local's.
            LocalOrigin::Global(Global::Ci | Global::Oi) => varying_locals,
            LocalOrigin::Global(g) => PHASE_INVARIANT_GLOBALS.contains(&g),
            LocalOrigin::Param(_) => true,
            LocalOrigin::Var | LocalOrigin::Temp => varying_locals || local.uniform,
        },
        None => false,
    };
    let kids = |hs: &[Handle<Expr>], budget: &mut u64| {
        hs.iter().all(|&k| invariant(s, k, varying_locals, budget))
    };
    match s.exprs.get(h) {
        None => false,
        Some(Expr::Const(_)) => true,
        Some(Expr::Load(l)) => local_ok(*l),
        Some(Expr::LoadIndex(l, i)) => local_ok(*l) && kids(&[*i], budget),
        Some(Expr::Unary(_, a) | Expr::Splat(a) | Expr::Retag(a)) => kids(&[*a], budget),
        Some(Expr::Binary(_, a, b)) => kids(&[*a, *b], budget),
        Some(Expr::Select(c, a, b)) => kids(&[*c, *a, *b], budget),
        Some(Expr::Construct(hs)) => kids(hs, budget),
        Some(Expr::Call(b, args)) => {
            builtin_staticness(*b) == BuiltinStaticness::Pure
                && !b.is_grid_op()
                && !matches!(
                    b,
                    Builtin::Texture | Builtin::TextureV | Builtin::Transform(..)
                )
                && kids(args, budget)
        }
    }
}
