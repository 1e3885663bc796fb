//! Structural walks over IR statements shared by the factoring stages: a statement's own
//! expression roots and child blocks, the locals it defines, loads per local, and the outputs
//! a surface shader's caller reads.

use crate::ir::{Block, Expr, Global, Handle, Local, LocalOrigin, Shader, Stmt};

/// Locals a statement stores into (deep).
pub(crate) fn defs(st: &Stmt, out: &mut Vec<Handle<Local>>) {
    let block = |b: &Block, out: &mut Vec<Handle<Local>>| {
        for s in b {
            defs(&s.kind, out);
        }
    };
    match st {
        Stmt::Store { local, .. } => out.push(*local),
        Stmt::CallOut { outputs, .. } => out.extend(outputs.iter().copied()),
        Stmt::If { accept, reject, .. } => {
            block(accept, out);
            block(reject, out);
        }
        Stmt::Loop {
            header, body, step, ..
        } => {
            block(header, out);
            block(body, out);
            block(step, out);
        }
        Stmt::Scope(b)
        | Stmt::Illuminance { body: b, .. }
        | Stmt::Illuminate { body: b, .. }
        | Stmt::Solar { body: b, .. } => block(b, out),
        Stmt::Eval(_) | Stmt::Break(_) | Stmt::Continue(_) | Stmt::Return => {}
    }
}

/// Expression roots of a statement itself (not of its child blocks).
pub(crate) fn stmt_roots(st: &Stmt) -> Vec<Handle<Expr>> {
    match st {
        Stmt::Store { index, value, .. } => index.iter().copied().chain([*value]).collect(),
        Stmt::Eval(e) => vec![*e],
        Stmt::CallOut { args, .. } => args.clone(),
        Stmt::If { cond, .. } | Stmt::Loop { cond, .. } => vec![*cond],
        Stmt::Illuminance {
            category,
            position,
            cone,
            ..
        } => category
            .iter()
            .copied()
            .chain([*position])
            .chain(cone.iter().flat_map(|&(a, b)| [a, b]))
            .collect(),
        Stmt::Illuminate { position, cone, .. } => std::iter::once(*position)
            .chain(cone.iter().flat_map(|&(a, b)| [a, b]))
            .collect(),
        Stmt::Solar { cone, .. } => cone.iter().flat_map(|&(a, b)| [a, b]).collect(),
        Stmt::Scope(_) | Stmt::Break(_) | Stmt::Continue(_) | Stmt::Return => Vec::new(),
    }
}

/// Loads per local in expression `h` (deep).
fn count_reads(s: &Shader, h: Handle<Expr>, counts: &mut [u32]) {
    let mut bump = |l: Handle<Local>| {
        if let Some(c) = counts.get_mut(l.index()) {
            *c += 1;
        }
    };
    match s.exprs.get(h) {
        Some(Expr::Load(l)) => bump(*l),
        Some(Expr::LoadIndex(l, i)) => {
            bump(*l);
            count_reads(s, *i, counts);
        }
        Some(Expr::Unary(_, a) | Expr::Splat(a) | Expr::Retag(a)) => count_reads(s, *a, counts),
        Some(Expr::Binary(_, a, b)) => {
            count_reads(s, *a, counts);
            count_reads(s, *b, counts);
        }
        Some(Expr::Select(c, a, b)) => {
            for k in [c, a, b] {
                count_reads(s, *k, counts);
            }
        }
        Some(Expr::Construct(hs) | Expr::Call(_, hs)) => {
            for k in hs {
                count_reads(s, *k, counts);
            }
        }
        Some(Expr::Const(_)) | None => {}
    }
}

pub(crate) fn block_reads(s: &Shader, b: &Block, counts: &mut [u32]) {
    for st in b {
        stmt_reads(s, &st.kind, counts);
    }
}

pub(crate) fn stmt_reads(s: &Shader, st: &Stmt, counts: &mut [u32]) {
    for h in stmt_roots(st) {
        count_reads(s, h, counts);
    }
    for b in stmt_blocks(st) {
        block_reads(s, b, counts);
    }
}

pub(crate) fn stmt_blocks(st: &Stmt) -> Vec<&Block> {
    match st {
        Stmt::If { accept, reject, .. } => vec![accept, reject],
        Stmt::Loop {
            header, body, step, ..
        } => vec![header, body, step],
        Stmt::Scope(b)
        | Stmt::Illuminance { body: b, .. }
        | Stmt::Illuminate { body: b, .. }
        | Stmt::Solar { body: b, .. } => vec![b],
        _ => Vec::new(),
    }
}

/// The locals a surface shader's caller reads: `Ci`, `Oi` and output parameters.
pub fn outputs(s: &Shader) -> Vec<Handle<Local>> {
    s.locals
        .iter()
        .filter(|(_, l)| {
            matches!(
                l.origin,
                LocalOrigin::Global(Global::Ci) | LocalOrigin::Global(Global::Oi)
            )
        })
        .map(|(h, _)| h)
        .chain(s.params.iter().filter(|p| p.output).map(|p| p.local))
        .collect()
}
