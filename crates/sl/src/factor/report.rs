//! The split as text (`shadermaps sl factor`): the verdict, each channel with its type and the
//! source line of the value it holds, estimated FLOPs per evaluation of each phase, and the
//! original's source lines marked with the phase that runs them, codespan style
//! (`file:line`, a gutter, the line).
//!
//! FLOP estimates are static: every operation reachable from the body counted once (a loop
//! body once, lighting at four lights, `fbm`/`turbulence` at four octaves), with the interpreters'
//! per-operation costs ([`super::cut::op_flops`]), so phases compare on the same scale.
//! [`measure`] adds the interpreter's own count on a small grid ([`MeasureHost`]), which
//! runs loops and octaves as they are.

use std::collections::BTreeMap;
use std::fmt::Write;

use crate::glam::{Mat4, Vec3};
use crate::interp::{
    BatchInterpreter, HostError, ShadingBatch, ShadingHost, StandardHost, TextureLookup,
};
use crate::ir::{Block, Expr, Handle, Shader, Stmt};
use crate::stdlib::{DistantLight, LightSample, StandardLight};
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
            let own: u64 = super::walk::stmt_roots(&st.kind)
                .into_iter()
                .map(|h| expr_flops(s, h))
                .sum();
            let kids: u64 = super::walk::stmt_blocks(&st.kind)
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

/// The host of [`measure`]: identity spaces, one distant light, every texture 0.5.
pub struct MeasureHost(StandardHost);

impl Default for MeasureHost {
    fn default() -> Self {
        MeasureHost(StandardHost::identity_spaces(vec![StandardLight::Distant(
            DistantLight {
                to: Vec3::new(0.3, -0.2, -1.0),
                ..Default::default()
            },
        )]))
    }
}

impl ShadingHost for MeasureHost {
    fn role(&self) -> &'static str {
        "measurement"
    }
    fn light_samples(&mut self, lane: usize, p: Vec3, c: Option<&str>, out: &mut Vec<LightSample>) {
        self.0.light_samples(lane, p, c, out)
    }
    fn shadermap(
        &mut self,
        lane: usize,
        n: &str,
        ch: u32,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        self.0.shadermap(lane, n, ch, out)
    }
    fn shadermap_store(
        &mut self,
        lane: usize,
        n: &str,
        ch: u32,
        v: &[f32],
    ) -> Result<(), HostError> {
        self.0.shadermap_store(lane, n, ch, v)
    }
    fn texture(
        &mut self,
        _: usize,
        _: &TextureLookup<'_>,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        out.fill(0.5);
        Ok(())
    }
    fn space_transform(&mut self, from: &str, to: &str) -> Result<Mat4, HostError> {
        self.0.space_transform(from, to)
    }
}

/// FLOPs per evaluation counted by the batched interpreter, `[unfactored, static, dynamic]`,
/// on an 8×8 grid over the unit square of z = 0 seen from above ([`MeasureHost`]); `None`
/// when a run fails (a parameter without a default, a space the host lacks).
pub fn measure(original: &CompiledShader, f: &Factoring) -> Option<[f64; 3]> {
    let mut batch = ShadingBatch::grid(8, 8);
    for k in 0..batch.len {
        batch.p[k] = Vec3::new(batch.u[k], batch.v[k], 0.0);
        batch.n[k] = Vec3::Z;
        batch.ng[k] = Vec3::Z;
        batch.i[k] = batch.p[k] - Vec3::new(0.5, 0.5, 3.0);
        batch.dpdu[k] = Vec3::X;
        batch.dpdv[k] = Vec3::Y;
    }
    let mut host = MeasureHost::default();
    let mut run = |s: &CompiledShader| -> Option<f64> {
        let interp = BatchInterpreter::new(s, &[]).ok()?;
        let stats = interp.run(&mut batch.clone(), &mut host).ok()?;
        Some(stats.flops_per_evaluation())
    };
    let unfactored = run(original)?;
    let stat = match &f.static_phase {
        Some(s) => run(s)?,
        None => 0.0,
    };
    Some([unfactored, stat, run(&f.dynamic_phase)?])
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
                for (cb, cn) in super::walk::stmt_blocks(&st.kind)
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
        "FLOPs per evaluation (estimated: loops once, 4 lights, 4 octaves): unfactored {}, static {}, dynamic {}",
        estimate_flops(&original.ir),
        f.static_flops,
        f.dynamic_flops
    );
    if let Some([u, s, d]) = measure(original, f) {
        let _ = writeln!(
            out,
            "FLOPs per evaluation (interpreter, 8x8 grid, one distant light): unfactored {u:.0}, static {s:.0}, dynamic {d:.0}"
        );
    }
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
