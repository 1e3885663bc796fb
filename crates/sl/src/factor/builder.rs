//! Building a phase's expressions: deep copies of the original's trees into a fresh arena
//! (children first, so the verifier's tree invariants hold), the `shadermap` /
//! `shadermap_store` calls the split adds, whole-statement copies ([`copy_into`]) and
//! [`compact`], which keeps only what a pruned shader still reaches.
//!
//! Invariant: every handle a builder returns is used once by its caller (expression trees).

use crate::ir::{
    Arena, Block, Builtin, Const, Expr, ExprInfo, Handle, Local, Param, Shader, ShaderKind,
    Statement, Stmt, Ty,
};
use crate::source::Span;

/// Expressions of one phase under construction.
pub(crate) struct Builder<'a> {
    src: &'a Shader,
    exprs: Arena<Expr>,
    info: Vec<ExprInfo>,
}

impl<'a> Builder<'a> {
    pub(crate) fn new(src: &'a Shader) -> Self {
        Builder {
            src,
            exprs: Arena::default(),
            info: Vec::new(),
        }
    }

    pub(crate) fn push(&mut self, e: Expr, info: ExprInfo) -> Handle<Expr> {
        self.info.push(info);
        self.exprs.push(e)
    }

    /// A deep copy of the original's expression `h`.
    pub(crate) fn copy(&mut self, h: Handle<Expr>) -> Handle<Expr> {
        self.map(h, Self::copy)
    }

    /// The original's node `h` with its children replaced by `f(child)`.
    pub(crate) fn map(
        &mut self,
        h: Handle<Expr>,
        f: fn(&mut Self, Handle<Expr>) -> Handle<Expr>,
    ) -> Handle<Expr> {
        let info = self.src.info(h);
        let e = match self.src.exprs.get(h) {
            Some(e) => e.clone(),
            None => Expr::Const(Const::Float(0.0)),
        };
        let e = match e {
            Expr::Const(_) | Expr::Load(_) => e,
            Expr::LoadIndex(l, i) => Expr::LoadIndex(l, f(self, i)),
            Expr::Unary(op, a) => Expr::Unary(op, f(self, a)),
            Expr::Splat(a) => Expr::Splat(f(self, a)),
            Expr::Retag(a) => Expr::Retag(f(self, a)),
            Expr::Binary(op, a, b) => {
                let a = f(self, a);
                Expr::Binary(op, a, f(self, b))
            }
            Expr::Select(c, a, b) => {
                let c = f(self, c);
                let a = f(self, a);
                Expr::Select(c, a, f(self, b))
            }
            Expr::Construct(hs) => Expr::Construct(hs.into_iter().map(|h| f(self, h)).collect()),
            Expr::Call(b, hs) => Expr::Call(b, hs.into_iter().map(|h| f(self, h)).collect()),
        };
        self.push(e, info)
    }

    pub(crate) fn constant(&mut self, c: Const, ty: Ty, span: Span) -> Handle<Expr> {
        self.push(
            Expr::Const(c),
            ExprInfo {
                ty,
                uniform: true,
                span,
            },
        )
    }

    /// `shadermap(map, index)` of type `ty`.
    pub(crate) fn lookup(&mut self, map: &str, index: u32, ty: Ty, span: Span) -> Handle<Expr> {
        let name = self.constant(Const::Str(map.into()), Ty::String, span);
        let k = self.constant(Const::Float(index as f32), Ty::Float, span);
        let b = if ty == Ty::Float {
            Builtin::Shadermap
        } else {
            Builtin::ShadermapV
        };
        self.push(
            Expr::Call(b, vec![name, k]),
            ExprInfo {
                ty,
                uniform: false,
                span,
            },
        )
    }

    /// `shadermap_store(map, index, value)` as a statement.
    pub(crate) fn store(
        &mut self,
        map: &str,
        index: u32,
        value: Handle<Expr>,
        span: Span,
    ) -> Statement {
        let ty = self.info.get(value.index()).map_or(Ty::Float, |i| i.ty);
        let name = self.constant(Const::Str(map.into()), Ty::String, span);
        let k = self.constant(Const::Float(index as f32), Ty::Float, span);
        let b = if ty == Ty::Float {
            Builtin::ShadermapStore
        } else {
            Builtin::ShadermapStoreV
        };
        let call = self.push(
            Expr::Call(b, vec![name, k, value]),
            ExprInfo {
                ty: Ty::Float,
                uniform: false,
                span,
            },
        );
        Statement {
            kind: Stmt::Eval(call),
            span,
        }
    }

    pub(crate) fn load(&mut self, l: Handle<Local>, span: Span) -> Handle<Expr> {
        let (ty, uniform) = self
            .src
            .locals
            .get(l)
            .map_or((Ty::Float, false), |l| (l.ty, l.uniform));
        self.push(Expr::Load(l), ExprInfo { ty, uniform, span })
    }

    pub(crate) fn finish(self, kind: ShaderKind, name: String, body: Block) -> Shader {
        let mut b = self;
        let params = b
            .src
            .params
            .iter()
            .map(|p| Param {
                local: p.local,
                default: p.default.map(|d| b.copy(d)),
                output: p.output,
            })
            .collect();
        Shader {
            kind,
            name,
            params,
            locals: b.src.locals.clone(),
            exprs: b.exprs,
            info: b.info,
            body,
        }
    }
}

/// `st` rebuilt with every expression it holds through `expr` and every nested block through
/// `block`, visited in evaluation order: the walk shared by copying a statement into a phase
/// ([`copy_into`]) and cutting one for the dynamic phase.
pub(crate) fn rebuild<C>(
    bl: &mut C,
    st: &Statement,
    expr: fn(&mut C, Handle<Expr>) -> Handle<Expr>,
    block: fn(&mut C, &Block) -> Block,
) -> Statement {
    let kind = match &st.kind {
        Stmt::Store {
            local,
            index,
            value,
        } => {
            let index = index.map(|i| expr(bl, i));
            Stmt::Store {
                local: *local,
                index,
                value: expr(bl, *value),
            }
        }
        Stmt::Eval(e) => Stmt::Eval(expr(bl, *e)),
        Stmt::CallOut {
            builtin,
            args,
            outputs,
        } => Stmt::CallOut {
            builtin: *builtin,
            args: args.iter().map(|a| expr(bl, *a)).collect(),
            outputs: outputs.clone(),
        },
        Stmt::If {
            cond,
            accept,
            reject,
        } => {
            let cond = expr(bl, *cond);
            Stmt::If {
                cond,
                accept: block(bl, accept),
                reject: block(bl, reject),
            }
        }
        Stmt::Loop {
            header,
            cond,
            body,
            step,
        } => {
            let header = block(bl, header);
            let cond = expr(bl, *cond);
            Stmt::Loop {
                header,
                cond,
                body: block(bl, body),
                step: block(bl, step),
            }
        }
        Stmt::Scope(b) => Stmt::Scope(block(bl, b)),
        Stmt::Illuminance {
            category,
            position,
            cone,
            body,
        } => {
            let category = category.map(|c| expr(bl, c));
            let position = expr(bl, *position);
            let cone = cone.map(|(a, b)| (expr(bl, a), expr(bl, b)));
            Stmt::Illuminance {
                category,
                position,
                cone,
                body: block(bl, body),
            }
        }
        Stmt::Illuminate {
            position,
            cone,
            body,
        } => {
            let position = expr(bl, *position);
            let cone = cone.map(|(a, b)| (expr(bl, a), expr(bl, b)));
            Stmt::Illuminate {
                position,
                cone,
                body: block(bl, body),
            }
        }
        Stmt::Solar { cone, body } => {
            let cone = cone.map(|(a, b)| (expr(bl, a), expr(bl, b)));
            Stmt::Solar {
                cone,
                body: block(bl, body),
            }
        }
        Stmt::Break(n) => Stmt::Break(*n),
        Stmt::Continue(n) => Stmt::Continue(*n),
        Stmt::Return => Stmt::Return,
    };
    Statement {
        kind,
        span: st.span,
    }
}

/// A copy of `st` into `bl`'s phase.
pub(crate) fn copy_into(bl: &mut Builder<'_>, st: &Statement) -> Statement {
    rebuild(
        bl,
        st,
        |bl, h| bl.copy(h),
        |bl, b| b.iter().map(|s| copy_into(bl, s)).collect(),
    )
}

/// `s` with only the expressions its body and parameter defaults reach (pruning leaves the
/// removed statements' trees in the arena, where whole-arena analyses such as
/// `shadermap_lookups` would still see them).
pub(crate) fn compact(s: &Shader) -> Shader {
    let mut b = Builder::new(s);
    let body = s.body.iter().map(|st| copy_into(&mut b, st)).collect();
    b.finish(s.kind, s.name.clone(), body)
}
