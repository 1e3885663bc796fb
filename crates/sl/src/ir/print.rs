//! Human-readable IR text (what `shadermaps sl ir` prints and the IR snapshot tests compare).
//!
//! Format: a header line `<kind> <name>`, one line per parameter and per local
//! (`%n name: uniform|varying type[len] (origin)`), then the body as indented statements whose
//! expressions are printed as nested S-expressions with the result type of each statement's
//! root. Uniform expressions are marked with `u:`. The output is deterministic.
//!
//! Invariant: printing never fails, also for unverified IR (bad handles print as `<bad #n>`).

use std::fmt::Write;

use super::{BinaryOp, Block, Const, Expr, Handle, LocalOrigin, Shader, Stmt, UnaryOp};

/// The IR of a shader as text.
pub fn print_shader(s: &Shader) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "{} {}", s.kind.keyword(), s.name);
    for (h, l) in s.locals.iter() {
        let storage = if l.uniform { "uniform" } else { "varying" };
        let arr = l.array.map(|n| format!("[{n}]")).unwrap_or_default();
        let origin = match l.origin {
            LocalOrigin::Global(_) => "global".to_string(),
            LocalOrigin::Param(i) => format!("param {i}"),
            LocalOrigin::Var => "var".to_string(),
            LocalOrigin::Temp => "temp".to_string(),
        };
        let _ = writeln!(
            out,
            "  %{} {}: {storage} {}{arr} ({origin})",
            h.index(),
            l.name,
            l.ty.name()
        );
    }
    for p in &s.params {
        if let Some(d) = p.default {
            let _ = writeln!(out, "  default %{} = {}", p.local.index(), expr(s, d));
        }
    }
    out.push_str("body:\n");
    block(s, &s.body, 1, &mut out);
    out
}

fn local_name(s: &Shader, l: Handle<super::Local>) -> String {
    s.locals.get(l).map_or_else(
        || format!("<bad {l:?}>"),
        |x| format!("{}%{}", x.name, l.index()),
    )
}

fn binop(op: BinaryOp) -> &'static str {
    match op {
        BinaryOp::Add => "add",
        BinaryOp::Sub => "sub",
        BinaryOp::Mul => "mul",
        BinaryOp::Div => "div",
        BinaryOp::Dot => "dot",
        BinaryOp::Cross => "cross",
        BinaryOp::Eq => "eq",
        BinaryOp::Ne => "ne",
        BinaryOp::Lt => "lt",
        BinaryOp::Le => "le",
        BinaryOp::Gt => "gt",
        BinaryOp::Ge => "ge",
        BinaryOp::And => "and",
        BinaryOp::Or => "or",
    }
}

/// One expression as an S-expression.
pub fn expr(s: &Shader, h: Handle<Expr>) -> String {
    expr_depth(s, h, 0)
}

fn expr_depth(s: &Shader, h: Handle<Expr>, depth: usize) -> String {
    if depth > 256 {
        return "…".into();
    }
    let Some(e) = s.exprs.get(h) else {
        return format!("<bad {h:?}>");
    };
    let sub = |c: Handle<Expr>| expr_depth(s, c, depth + 1);
    let list = |v: &[Handle<Expr>]| v.iter().map(|&c| sub(c)).collect::<Vec<_>>().join(" ");
    let ty = s.info(h).ty.name();
    match e {
        Expr::Const(Const::Float(f)) => format!("{f:?}"),
        Expr::Const(Const::Triple(v)) => format!("{ty}({}, {}, {})", v.x, v.y, v.z),
        Expr::Const(Const::Matrix(m)) => format!("matrix{:?}", m.to_cols_array()),
        Expr::Const(Const::Str(t)) => format!("{t:?}"),
        Expr::Const(Const::Bool(b)) => b.to_string(),
        Expr::Load(l) => local_name(s, *l),
        Expr::LoadIndex(l, i) => format!("{}[{}]", local_name(s, *l), sub(*i)),
        Expr::Unary(UnaryOp::Neg, a) => format!("(neg {})", sub(*a)),
        Expr::Unary(UnaryOp::Not, a) => format!("(not {})", sub(*a)),
        Expr::Binary(op, a, b) => format!("({} {} {})", binop(*op), sub(*a), sub(*b)),
        Expr::Select(c, a, b) => format!("(select {} {} {})", sub(*c), sub(*a), sub(*b)),
        Expr::Splat(a) => format!("({ty} {})", sub(*a)),
        Expr::Retag(a) => format!("(as-{ty} {})", sub(*a)),
        Expr::Construct(v) => format!("({ty} {})", list(v)),
        Expr::Call(b, v) => {
            let name = format!("{b:?}").to_lowercase();
            if v.is_empty() {
                format!("({name})")
            } else {
                format!("({name} {})", list(v))
            }
        }
    }
}

fn root(s: &Shader, h: Handle<Expr>) -> String {
    let i = s.info(h);
    let u = if i.uniform { "u:" } else { "" };
    format!("{}  : {u}{}", expr(s, h), i.ty.name())
}

fn block(s: &Shader, b: &Block, indent: usize, out: &mut String) {
    let pad = "  ".repeat(indent);
    for st in b {
        match &st.kind {
            Stmt::Store {
                local,
                index,
                value,
            } => {
                let idx = index
                    .map(|i| format!("[{}]", expr(s, i)))
                    .unwrap_or_default();
                let _ = writeln!(
                    out,
                    "{pad}{}{idx} = {}",
                    local_name(s, *local),
                    root(s, *value)
                );
            }
            Stmt::Eval(e) => {
                let _ = writeln!(out, "{pad}eval {}", root(s, *e));
            }
            Stmt::CallOut {
                builtin,
                args,
                outputs,
            } => {
                let outs: Vec<String> = outputs.iter().map(|&o| local_name(s, o)).collect();
                let a: Vec<String> = args.iter().map(|&x| expr(s, x)).collect();
                let _ = writeln!(
                    out,
                    "{pad}{} = {}({})",
                    outs.join(", "),
                    format!("{builtin:?}").to_lowercase(),
                    a.join(", ")
                );
            }
            Stmt::If {
                cond,
                accept,
                reject,
            } => {
                let _ = writeln!(out, "{pad}if {} {{", root(s, *cond));
                block(s, accept, indent + 1, out);
                if !reject.is_empty() {
                    let _ = writeln!(out, "{pad}}} else {{");
                    block(s, reject, indent + 1, out);
                }
                let _ = writeln!(out, "{pad}}}");
            }
            Stmt::Loop {
                header,
                cond,
                body,
                step,
            } => {
                let _ = writeln!(out, "{pad}loop {{");
                block(s, header, indent + 1, out);
                let _ = writeln!(out, "{pad}  while {}", root(s, *cond));
                block(s, body, indent + 1, out);
                if !step.is_empty() {
                    let _ = writeln!(out, "{pad}  step:");
                    block(s, step, indent + 1, out);
                }
                let _ = writeln!(out, "{pad}}}");
            }
            Stmt::Break(n) => {
                let _ = writeln!(out, "{pad}break {n}");
            }
            Stmt::Continue(n) => {
                let _ = writeln!(out, "{pad}continue {n}");
            }
            Stmt::Scope(b) => {
                let _ = writeln!(out, "{pad}scope {{");
                block(s, b, indent + 1, out);
                let _ = writeln!(out, "{pad}}}");
            }
            Stmt::Return => {
                let _ = writeln!(out, "{pad}return");
            }
            Stmt::Illuminance {
                category,
                position,
                cone,
                body,
            } => {
                let cat = category
                    .map(|c| format!("{} ", expr(s, c)))
                    .unwrap_or_default();
                let cone = cone
                    .map(|(a, b)| format!(" cone {} {}", expr(s, a), expr(s, b)))
                    .unwrap_or_default();
                let _ = writeln!(out, "{pad}illuminance {cat}{}{cone} {{", expr(s, *position));
                block(s, body, indent + 1, out);
                let _ = writeln!(out, "{pad}}}");
            }
            Stmt::Illuminate {
                position,
                cone,
                body,
            } => {
                let cone = cone
                    .map(|(a, b)| format!(" cone {} {}", expr(s, a), expr(s, b)))
                    .unwrap_or_default();
                let _ = writeln!(out, "{pad}illuminate {}{cone} {{", expr(s, *position));
                block(s, body, indent + 1, out);
                let _ = writeln!(out, "{pad}}}");
            }
            Stmt::Solar { cone, body } => {
                let cone = cone
                    .map(|(a, b)| format!(" cone {} {}", expr(s, a), expr(s, b)))
                    .unwrap_or_default();
                let _ = writeln!(out, "{pad}solar{cone} {{");
                block(s, body, indent + 1, out);
                let _ = writeln!(out, "{pad}}}");
            }
        }
    }
}
