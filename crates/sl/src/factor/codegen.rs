//! Code generation: one `surface` shader and its [`Staticness`] become a `shadermap_shader`
//! (the static phase: the static statements, then `shadermap_store` of every boundary value)
//! and a `surface` (the dynamic phase: the dynamic statements, reading the boundary with
//! `shadermap()`), both as IR the interpreters run and the verifier accepts.
//!
//! One forward walk builds both phases side by side, so a boundary value is stored by the
//! static phase at the program point where the dynamic phase reads it: after a static
//! statement for its locals, before a dynamic statement for its static subexpressions (a
//! dynamic loop or illuminance reads only values assigned before it, so the store before it
//! holds for every iteration). Mixed `if`s and scopes appear in both phases, each with its own
//! statements. Every channel starts as a candidate; dead-store removal
//! ([`super::liveness::prune`]) of the dynamic phase keeps only the lookups it reads, the
//! static phase then keeps only the stores of those channels (and the work they need), and
//! channels are numbered in order from 0.
//!
//! Both phases keep the original's locals arena (handles unchanged) and parameters; the map
//! is named by a string literal, since a phase uses exactly one map.

use std::collections::HashSet;

use crate::ir::{Block, Const, Expr, Handle, Local, Shader, ShaderKind, Statement, Stmt, Ty};
use crate::source::Span;

use super::builder::{compact, copy_into, rebuild, Builder};
use super::cut::{floats_read, materializable, recomputable, storable};
use super::liveness::prune;
use super::staticness::{Class, Note, Staticness};
use super::walk::{block_reads, defs, outputs, stmt_blocks, stmt_reads, stmt_roots};

/// Where a boundary channel's value comes from in the original shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Source {
    /// A local's value after the static statement at `span`.
    Local(Handle<Local>),
    /// A static subexpression of a dynamic statement.
    Expr(Handle<Expr>),
}

/// One generated channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BoundaryChannel {
    /// Channel index in both phases.
    pub index: u32,
    /// Its type (float or a triple).
    pub ty: Ty,
    /// What it holds.
    pub source: Source,
    /// Where, in the original's sources (the statement or expression).
    pub span: Span,
}

/// The generated phases and their channels.
#[derive(Clone, Debug)]
pub struct Phases {
    /// The `shadermap_shader`.
    pub static_phase: Shader,
    /// The `surface`.
    pub dynamic_phase: Shader,
    /// The boundary, by index.
    pub channels: Vec<BoundaryChannel>,
}

struct Generator<'a> {
    src: &'a Shader,
    stat: &'a Staticness,
    map: String,
    st: Builder<'a>,
    dy: Builder<'a>,
    channels: Vec<BoundaryChannel>,
    /// Channels the dynamic statement being cut reads: (index, original expression).
    pending: Vec<(u32, Handle<Expr>)>,
    /// Loads of each local in the whole shader (outputs count as read).
    reads: Vec<u32>,
    /// FLOPs the dynamic phase may recompute to save channels.
    budget: u64,
}

impl<'a> Generator<'a> {
    fn channel(&mut self, ty: Ty, source: Source, span: Span) -> u32 {
        let index = self.channels.len() as u32;
        self.channels.push(BoundaryChannel {
            index,
            ty,
            source,
            span,
        });
        index
    }

    /// The dynamic phase's copy of expression `h` of a dynamic statement, its boundary
    /// subexpressions replaced by lookups.
    fn cut(&mut self, h: Handle<Expr>) -> Handle<Expr> {
        if !self.stat.is_static(h) {
            return self.cut_children(h);
        }
        let info = self.src.info(h);
        if info.uniform {
            return self.dy.copy(h);
        }
        if info.ty == Ty::Bool {
            return self.cut_children(h);
        }
        if storable(info.ty) && !recomputable(self.src, h, true, self.budget) {
            let k = self.channel(info.ty, Source::Expr(h), info.span);
            self.pending.push((k, h));
            let map = self.map.clone();
            return self.dy.lookup(&map, k, info.ty, info.span);
        }
        self.dy.copy(h)
    }

    fn cut_children(&mut self, h: Handle<Expr>) -> Handle<Expr> {
        // `Builder::map` takes a plain function of the builder; the cut needs the generator,
        // so children are cut first and the node rebuilt from them.
        let kids: Vec<Handle<Expr>> = match self.src.exprs.get(h) {
            Some(Expr::LoadIndex(_, i)) => vec![*i],
            Some(Expr::Unary(_, a) | Expr::Splat(a) | Expr::Retag(a)) => vec![*a],
            Some(Expr::Binary(_, a, b)) => vec![*a, *b],
            Some(Expr::Select(c, a, b)) => vec![*c, *a, *b],
            Some(Expr::Construct(hs) | Expr::Call(_, hs)) => hs.clone(),
            Some(Expr::Const(_) | Expr::Load(_)) | None => Vec::new(),
        };
        let new: Vec<Handle<Expr>> = kids.into_iter().map(|k| self.cut(k)).collect();
        let e = match self.src.exprs.get(h) {
            Some(Expr::LoadIndex(l, _)) => Expr::LoadIndex(*l, new[0]),
            Some(Expr::Unary(op, _)) => Expr::Unary(*op, new[0]),
            Some(Expr::Splat(_)) => Expr::Splat(new[0]),
            Some(Expr::Retag(_)) => Expr::Retag(new[0]),
            Some(Expr::Binary(op, _, _)) => Expr::Binary(*op, new[0], new[1]),
            Some(Expr::Select(..)) => Expr::Select(new[0], new[1], new[2]),
            Some(Expr::Construct(_)) => Expr::Construct(new),
            Some(Expr::Call(b, _)) => Expr::Call(*b, new),
            Some(e) => e.clone(),
            None => Expr::Const(Const::Float(0.0)),
        };
        self.dy.push(e, self.src.info(h))
    }

    /// Static-phase stores of the channels the last cut statement reads.
    fn flush(&mut self, out: &mut Block) {
        let map = self.map.clone();
        for (k, h) in std::mem::take(&mut self.pending) {
            let v = self.st.copy(h);
            let span = self.src.info(h).span;
            out.push(self.st.store(&map, k, v, span));
        }
    }

    /// Both phases of a block: (static, dynamic).
    fn block(&mut self, b: &Block, notes: &[Note]) -> (Block, Block) {
        let (mut sb, mut db) = (Vec::new(), Vec::new());
        for (st, note) in b.iter().zip(notes) {
            match note.class {
                Class::Static => self.static_stmt(st, &mut sb, &mut db),
                Class::Dynamic => {
                    let d = self.dynamic_stmt(st);
                    self.flush(&mut sb);
                    db.push(d);
                }
                Class::Control => {
                    sb.push(st.clone());
                    db.push(st.clone());
                }
                Class::Mixed => self.mixed_stmt(st, note, &mut sb, &mut db),
            }
        }
        (sb, db)
    }

    /// A static statement: kept by the static phase; the dynamic phase reads the locals it
    /// defines from channels (or recomputes a cheap store, or keeps a statement whose values
    /// cannot be stored).
    fn static_stmt(&mut self, st: &Statement, sb: &mut Block, db: &mut Block) {
        sb.push(self.copy_stmt(st, true));
        let mut ds = Vec::new();
        defs(&st.kind, &mut ds);
        let mut seen = HashSet::new();
        ds.retain(|l| seen.insert(*l));
        if let Stmt::Store {
            local,
            index: None,
            value,
        } = &st.kind
        {
            let width = self
                .src
                .locals
                .get(*local)
                .map_or(0, |l| if l.ty.is_triple() { 3 } else { 1 });
            if recomputable(self.src, *value, false, self.budget)
                || (materializable(self.src, *local)
                    && floats_read(self.src, *value) < width
                    && recomputable(self.src, *value, true, self.budget))
            {
                db.push(self.copy_stmt(st, false));
                return;
            }
        }
        let mut inside = vec![0u32; self.src.locals.len()];
        stmt_reads(self.src, &st.kind, &mut inside);
        let read_after = |l: &Handle<Local>| {
            self.reads.get(l.index()).copied().unwrap_or(1)
                > inside.get(l.index()).copied().unwrap_or(0)
        };
        if ds
            .iter()
            .any(|l| !materializable(self.src, *l) && read_after(l))
        {
            db.push(self.copy_stmt(st, false));
            return;
        }
        let map = self.map.clone();
        for l in ds.into_iter().filter(|l| materializable(self.src, *l)) {
            let ty = self.src.locals.get(l).map_or(Ty::Float, |l| l.ty);
            let k = self.channel(ty, Source::Local(l), st.span);
            let v = self.st.load(l, st.span);
            sb.push(self.st.store(&map, k, v, st.span));
            let value = self.dy.lookup(&map, k, ty, st.span);
            db.push(Statement {
                kind: Stmt::Store {
                    local: l,
                    index: None,
                    value,
                },
                span: st.span,
            });
        }
    }

    /// A mixed `if` or scope: in both phases, each with its own statements.
    fn mixed_stmt(&mut self, st: &Statement, note: &Note, sb: &mut Block, db: &mut Block) {
        let empty = Vec::new();
        let notes = |i: usize| note.blocks.get(i).unwrap_or(&empty);
        match &st.kind {
            Stmt::If {
                cond,
                accept,
                reject,
            } => {
                let dc = self.cut(*cond);
                self.flush(sb);
                let sc = self.st.copy(*cond);
                let (sa, da) = self.block(accept, notes(0));
                let (sr, dr) = self.block(reject, notes(1));
                sb.push(Statement {
                    kind: Stmt::If {
                        cond: sc,
                        accept: sa,
                        reject: sr,
                    },
                    span: st.span,
                });
                db.push(Statement {
                    kind: Stmt::If {
                        cond: dc,
                        accept: da,
                        reject: dr,
                    },
                    span: st.span,
                });
            }
            Stmt::Scope(b) => {
                let (s, d) = self.block(b, notes(0));
                sb.push(Statement {
                    kind: Stmt::Scope(s),
                    span: st.span,
                });
                db.push(Statement {
                    kind: Stmt::Scope(d),
                    span: st.span,
                });
            }
            // Only ifs and scopes are mixed; anything else is kept whole by the dynamic phase.
            _ => {
                let d = self.dynamic_stmt(st);
                self.flush(sb);
                db.push(d);
            }
        }
    }

    /// A dynamic statement for the dynamic phase, its static subexpressions cut.
    fn dynamic_stmt(&mut self, st: &Statement) -> Statement {
        rebuild(self, st, |g, h| g.cut(h), |g, b| g.dynamic_block(b))
    }

    fn dynamic_block(&mut self, b: &Block) -> Block {
        b.iter().map(|s| self.dynamic_stmt(s)).collect()
    }

    /// A plain copy of a statement into the static (`to_static`) or dynamic phase.
    fn copy_stmt(&mut self, st: &Statement, to_static: bool) -> Statement {
        let bl = if to_static {
            &mut self.st
        } else {
            &mut self.dy
        };
        copy_into(bl, st)
    }
}

/// The `(map, channel)` of a `shadermap`/`shadermap_store` call, if `h` is one.
fn channel_of(s: &Shader, h: Handle<Expr>) -> Option<Handle<Expr>> {
    match s.exprs.get(h) {
        Some(Expr::Call(b, args)) if b.is_shadermap_lookup() || b.is_shadermap_store() => {
            args.get(1).copied()
        }
        _ => None,
    }
}

/// Channels a phase still uses (every lookup or store reachable from its body).
fn used_channels(s: &Shader, b: &[Statement], out: &mut HashSet<u32>) {
    fn visit(s: &Shader, h: Handle<Expr>, out: &mut HashSet<u32>) {
        if let Some(k) = channel_of(s, h) {
            if let Some(Expr::Const(Const::Float(f))) = s.exprs.get(k) {
                out.insert(*f as u32);
            }
        }
        match s.exprs.get(h) {
            Some(Expr::LoadIndex(_, a) | Expr::Unary(_, a) | Expr::Splat(a) | Expr::Retag(a)) => {
                visit(s, *a, out)
            }
            Some(Expr::Binary(_, a, b)) => {
                visit(s, *a, out);
                visit(s, *b, out);
            }
            Some(Expr::Select(c, a, b)) => {
                for k in [c, a, b] {
                    visit(s, *k, out);
                }
            }
            Some(Expr::Construct(hs) | Expr::Call(_, hs)) => {
                for k in hs {
                    visit(s, *k, out);
                }
            }
            _ => {}
        }
    }
    for st in b {
        for h in stmt_roots(&st.kind) {
            visit(s, h, out);
        }
        for c in stmt_blocks(&st.kind) {
            used_channels(s, c, out);
        }
    }
}

/// Drops stores of channels not in `keep`.
fn drop_stores(s: &Shader, b: Block, keep: &HashSet<u32>) -> Block {
    b.into_iter()
        .filter(|st| {
            if !matches!(st.kind, Stmt::Eval(_)) {
                return true;
            }
            let mut used = HashSet::new();
            used_channels(s, std::slice::from_ref(st), &mut used);
            used.is_subset(keep)
        })
        .map(|mut st| {
            match &mut st.kind {
                Stmt::If { accept, reject, .. } => {
                    *accept = drop_stores(s, std::mem::take(accept), keep);
                    *reject = drop_stores(s, std::mem::take(reject), keep);
                }
                Stmt::Scope(b) => *b = drop_stores(s, std::mem::take(b), keep),
                _ => {}
            }
            st
        })
        .collect()
}

/// Renumbers channel constants by `remap` (old index → new).
fn renumber(s: &mut Shader, remap: &[Option<u32>]) {
    let calls: Vec<Handle<Expr>> = s
        .exprs
        .iter()
        .filter_map(|(h, _)| channel_of(s, h))
        .collect();
    for k in calls {
        if let Some(Expr::Const(Const::Float(f))) = s.exprs.get_mut(k) {
            if let Some(Some(n)) = remap.get(*f as usize) {
                *f = *n as f32;
            }
        }
    }
}

/// Generates both phases of `src` (a surface shader) from its staticness, recomputing at most
/// `budget` FLOPs per value to save channels.
pub fn generate(src: &Shader, stat: &Staticness, map: &str, budget: u64) -> Phases {
    let mut reads = vec![0u32; src.locals.len()];
    block_reads(src, &src.body, &mut reads);
    for l in outputs(src) {
        if let Some(r) = reads.get_mut(l.index()) {
            *r += 1;
        }
    }
    let mut g = Generator {
        src,
        stat,
        map: map.into(),
        st: Builder::new(src),
        dy: Builder::new(src),
        channels: Vec::new(),
        pending: Vec::new(),
        reads,
        budget,
    };
    let (sb, db) = g.block(&src.body, &stat.body);
    let Generator {
        st, dy, channels, ..
    } = g;
    let mut dynamic_phase = dy.finish(ShaderKind::Surface, format!("{}_dynamic", src.name), db);
    prune(&mut dynamic_phase, &outputs(src));
    let dynamic_phase = compact(&dynamic_phase);
    let mut used = HashSet::new();
    used_channels(&dynamic_phase, &dynamic_phase.body, &mut used);
    let mut static_phase = st.finish(
        ShaderKind::ShadermapShader,
        format!("{}_static", src.name),
        sb,
    );
    let body = std::mem::take(&mut static_phase.body);
    static_phase.body = drop_stores(&static_phase, body, &used);
    prune(&mut static_phase, &[]);
    let mut static_phase = compact(&static_phase);
    let mut dynamic_phase = dynamic_phase;
    let mut remap = vec![None; channels.len()];
    let mut kept = Vec::new();
    for c in channels {
        if used.contains(&c.index) {
            remap[c.index as usize] = Some(kept.len() as u32);
            kept.push(BoundaryChannel {
                index: kept.len() as u32,
                ..c
            });
        }
    }
    renumber(&mut dynamic_phase, &remap);
    renumber(&mut static_phase, &remap);
    Phases {
        static_phase,
        dynamic_phase,
        channels: kept,
    }
}
