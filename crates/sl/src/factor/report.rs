//! The split as text (`shadermaps sl factor`): the verdict, each channel with its type and the
//! source line of the value it holds, estimated FLOPs per evaluation of each phase, and the
//! original's source lines marked with the phase that runs them, codespan style
//! (`file:line`, a gutter, the line).
//!
//! FLOP estimates are static: every operation reachable from the body counted once (a loop
//! body once, lighting per light, `fbm`/`turbulence` at four octaves), with the interpreters'
//! per-operation costs ([`super::cut::op_flops`]), so phases compare on the same scale.

use std::collections::BTreeMap;
use std::fmt::Write;

use crate::ir::{Block, Expr, Handle, Shader, Stmt};
use crate::CompiledShader;

use super::codegen::Source;
use super::cut::op_flops;
use super::staticness::{Class, Note};
use super::{Factoring, Verdict, WORTH_FLOPS};

fn expr_flops(s: &Shader, h: Handle<Expr>) -> u64 {
    let kids: u64 = match s.exprs.get(h) {
        Some(Expr::LoadIndex(_, a) | Expr::Unary(_, a) | Expr::Splat(a) | Expr::Retag(a)) => {
            expr_flops(s, *a)
        }
        Some(Expr::Binary(_, a, b)) => expr_flops(s, *a) + expr_flops(s, *b),
        Some(Expr::Select(c, a, b)) => [c, a, b].iter().map(|k| expr_flops(s, **k)).sum(),
        Some(Expr::Construct(hs) | Expr::Call(_, hs)) => hs.iter().map(|k| expr_flops(s, *k)).sum(),
        _ => 0,
    };
    kids + op_flops(s, h)
}

fn block_flops(s: &Shader, b: &Block) -> u64 {
    b.iter()
        .map(|st| {
            let own: u64 = super::codegen::stmt_roots(&st.kind)
                .into_iter()
                .map(|h| expr_flops(s, h))
                .sum();
            let kids: u64 = super::codegen::stmt_blocks(&st.kind)
                .into_iter()
                .map(|b| block_flops(s, b))
                .sum();
            own + kids
        })
        .sum()
}

/// Estimated FLOPs per evaluation of a shader (module docs).
pub fn estimate_flops(s: &Shader) -> u64 {
    block_flops(s, &s.body)
}

/// Marks the source lines of `span` with `class` (a line with two classes runs in both).
fn mark(
    shader: &CompiledShader,
    span: crate::source::Span,
    class: Class,
    out: &mut BTreeMap<(u32, usize), Class>,
) {
    let (file, range) = shader.source_map.resolve(span);
    let (first, _) = shader.source_map.line_col(file, range.start);
    let (last, _) = shader
        .source_map
        .line_col(file, range.end.max(range.start + 1) - 1);
    for line in first..=last.max(first) {
        out.entry((file.0, line))
            .and_modify(|c| {
                if *c != class {
                    *c = Class::Mixed;
                }
            })
            .or_insert(class);
    }
}

/// Source lines (file index, 1-based line) of each class, from the notes: scopes (inlined
/// functions) and mixed statements by their parts, other statements whole.
fn lines(
    shader: &CompiledShader,
    b: &Block,
    notes: &[Note],
    out: &mut BTreeMap<(u32, usize), Class>,
) {
    for (st, note) in b.iter().zip(notes) {
        match (&st.kind, note.class) {
            (Stmt::Scope(body), _) => {
                if let Some(n) = note.blocks.first() {
                    lines(shader, body, n, out);
                }
            }
            (Stmt::If { cond, .. }, Class::Mixed) => {
                mark(shader, shader.ir.info(*cond).span, Class::Mixed, out);
                for (cb, cn) in super::codegen::stmt_blocks(&st.kind)
                    .into_iter()
                    .zip(&note.blocks)
                {
                    lines(shader, cb, cn, out);
                }
            }
            _ => mark(shader, st.span, note.class, out),
        }
    }
}

/// The report of `f`, a factoring of `original`.
pub fn report(original: &CompiledShader, f: &Factoring) -> String {
    let mut out = String::new();
    let name = &original.ir.name;
    let _ = match f.verdict {
        Verdict::Factored => writeln!(
            out,
            "{name}: factored: {} channels, {} floats per texel",
            f.channels.len(),
            f.floats()
        ),
        Verdict::NoStaticWork => writeln!(
            out,
            "{name}: no static work reaches the dynamic phase: no shadermap (the shader runs unfactored)"
        ),
        Verdict::NotWorthIt => writeln!(
            out,
            "{name}: not worth a shadermap: its static phase costs {} FLOPs per texel (below {WORTH_FLOPS}, no textures); {} channels, {} floats per texel",
            f.static_flops,
            f.channels.len(),
            f.floats()
        ),
    };
    for c in &f.channels {
        let what = match c.source {
            Source::Local(l) => original
                .ir
                .locals
                .get(l)
                .map_or_else(|| "?".to_owned(), |l| l.name.clone()),
            Source::Expr(_) => "expression".to_owned(),
        };
        let _ = writeln!(
            out,
            "  channel {}: {:<6} {:<12} {}",
            c.index,
            c.ty.name(),
            what,
            original.describe(c.span)
        );
    }
    let _ = writeln!(
        out,
        "FLOPs per evaluation (estimated, loops once, lighting per light): unfactored {}, static {}, dynamic {}",
        estimate_flops(&original.ir),
        f.static_flops,
        f.dynamic_flops
    );
    let mut marks = BTreeMap::new();
    lines(original, &original.ir.body, &f.staticness.body, &mut marks);
    let files = original.source_map.files();
    let mut last_file = None;
    for ((file, line), class) in marks {
        let Some(src) = files.get(file as usize) else {
            continue;
        };
        if last_file != Some(file) {
            let _ = writeln!(out, "  --> {}", src.name);
            last_file = Some(file);
        }
        let tag = match class {
            Class::Static => "static ",
            Class::Dynamic => "dynamic",
            Class::Mixed | Class::Control => "both   ",
        };
        let text = src.text.lines().nth(line - 1).unwrap_or("");
        let _ = writeln!(out, "{tag} {line:>4} | {text}");
    }
    out
}
