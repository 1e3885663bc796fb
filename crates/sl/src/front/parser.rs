//! Recursive-descent parser for RSL (RISpec 3.2 Appendix B) plus `shadermap_shader`.
//!
//! Operator precedence, lowest first: assignment (`= += -= *= /=`, right), `?:` (right), `||`,
//! `&&`, `== !=`, `< <= > >=`, `+ -`, `^` (cross), `* /`, `.` (dot, binds tighter than `*`),
//! unary `- !`, type casts (`float e`, `color "hsv" (…)`), primaries. Parameter groups are
//! separated by `;` as in RISpec (`float Ks = .6, Kd = .6; color c = 1;`); a `,` followed by a
//! type also starts a new group.
//!
//! Errors are recovered from at statement and item boundaries so one run reports several.
//! Invariants: never panics and never overflows the stack (nesting is limited to
//! [`MAX_NESTING`]); at most [`MAX_ERRORS`] parse errors are reported.

use crate::diag::Diagnostic;
use crate::source::{SourceMap, Span};

use super::ast::*;
use super::lexer::{Token, TokenKind};

/// Deepest nesting of expressions/statements accepted.
pub const MAX_NESTING: usize = 200;
/// Parse errors reported before giving up.
pub const MAX_ERRORS: usize = 50;
/// Most elements of an array variable.
pub const MAX_ARRAY_LEN: u32 = 65536;

/// Parses a token list (ending in `Eof`) into a [`SourceUnit`].
pub fn parse(tokens: &[Token], map: &SourceMap, diags: &mut Vec<Diagnostic>) -> SourceUnit {
    let mut p = Parser {
        tokens,
        pos: 0,
        map,
        diags,
        depth: 0,
        errors: 0,
    };
    let mut unit = SourceUnit::default();
    while !p.at_eof() && p.errors < MAX_ERRORS {
        match p.item() {
            Ok(item) => unit.items.push(item),
            Err(()) => p.recover_item(),
        }
    }
    unit
}

type PResult<T> = Result<T, ()>;

struct Parser<'a> {
    tokens: &'a [Token],
    pos: usize,
    map: &'a SourceMap,
    diags: &'a mut Vec<Diagnostic>,
    depth: usize,
    errors: usize,
}

fn is_type_keyword(s: &str) -> bool {
    BaseType::from_keyword(s).is_some()
}

impl Parser<'_> {
    fn peek(&self) -> &TokenKind {
        self.peek_at(0)
    }

    fn peek_at(&self, k: usize) -> &TokenKind {
        let i = (self.pos + k).min(self.tokens.len().saturating_sub(1));
        self.tokens.get(i).map_or(&TokenKind::Eof, |t| &t.kind)
    }

    fn span(&self) -> Span {
        let i = self.pos.min(self.tokens.len().saturating_sub(1));
        self.tokens.get(i).map_or_else(Span::default, |t| t.span)
    }

    fn prev_span(&self) -> Span {
        self.pos
            .checked_sub(1)
            .and_then(|i| self.tokens.get(i))
            .map_or_else(|| self.span(), |t| t.span)
    }

    fn at_eof(&self) -> bool {
        matches!(self.peek(), TokenKind::Eof)
    }

    fn bump(&mut self) {
        if !self.at_eof() {
            self.pos += 1;
        }
    }

    fn is_punct(&self, p: &str) -> bool {
        matches!(self.peek(), TokenKind::Punct(q) if *q == p)
    }

    fn is_ident(&self, s: &str) -> bool {
        matches!(self.peek(), TokenKind::Ident(q) if q == s)
    }

    fn eat_punct(&mut self, p: &str) -> bool {
        if self.is_punct(p) {
            self.bump();
            true
        } else {
            false
        }
    }

    fn error<T>(&mut self, msg: impl Into<String>) -> PResult<T> {
        self.error_at(msg, self.span())
    }

    fn error_at<T>(&mut self, msg: impl Into<String>, span: Span) -> PResult<T> {
        self.errors += 1;
        if self.errors <= MAX_ERRORS {
            self.diags.push(Diagnostic::error_at(msg, self.map, span));
        }
        Err(())
    }

    fn describe(&self) -> String {
        match self.peek() {
            TokenKind::Ident(s) => format!("`{s}`"),
            TokenKind::Number(n) => format!("number `{n}`"),
            TokenKind::Str(_) => "string literal".into(),
            TokenKind::Punct(p) => format!("`{p}`"),
            TokenKind::Error => "invalid token".into(),
            TokenKind::Eof => "end of input".into(),
        }
    }

    fn expect_punct(&mut self, p: &str) -> PResult<()> {
        if self.eat_punct(p) {
            Ok(())
        } else {
            let found = self.describe();
            self.error(format!("expected `{p}`, found {found}"))
        }
    }

    fn ident(&mut self, what: &str) -> PResult<Ident> {
        if let TokenKind::Ident(name) = self.peek() {
            let id = Ident {
                name: name.clone(),
                span: self.span(),
            };
            self.bump();
            Ok(id)
        } else {
            let found = self.describe();
            self.error(format!("expected {what}, found {found}"))
        }
    }

    fn enter(&mut self) -> PResult<()> {
        self.depth += 1;
        if self.depth > MAX_NESTING {
            self.depth -= 1;
            return self.error("nesting too deep");
        }
        Ok(())
    }

    fn leave(&mut self) {
        self.depth = self.depth.saturating_sub(1);
    }

    /// Skips to just after the end of the current top-level item.
    fn recover_item(&mut self) {
        let mut depth = 0usize;
        let start = self.pos;
        while !self.at_eof() {
            if self.is_punct("{") {
                depth += 1;
            } else if self.is_punct("}") {
                self.bump();
                if depth <= 1 {
                    return;
                }
                depth -= 1;
                continue;
            } else if depth == 0 && self.pos > start {
                if let TokenKind::Ident(s) = self.peek() {
                    if ShaderKind::from_keyword(s).is_some() {
                        return;
                    }
                }
            }
            self.bump();
        }
    }

    /// Skips to the end of the current statement.
    fn recover_stmt(&mut self) {
        let mut depth = 0usize;
        while !self.at_eof() {
            if self.is_punct(";") && depth == 0 {
                self.bump();
                return;
            }
            if self.is_punct("{") {
                depth += 1;
            } else if self.is_punct("}") {
                if depth == 0 {
                    return;
                }
                depth -= 1;
                if depth == 0 {
                    self.bump();
                    return;
                }
            }
            self.bump();
        }
    }

    fn item(&mut self) -> PResult<Item> {
        let start = self.span();
        if let TokenKind::Ident(s) = self.peek() {
            if let Some(kind) = ShaderKind::from_keyword(s) {
                self.bump();
                let name = self.ident("shader name")?;
                let params = self.formals()?;
                let body = self.block_body()?;
                return Ok(Item::Shader(ShaderDef {
                    kind,
                    name,
                    params,
                    body,
                    span: start.to(self.prev_span()),
                }));
            }
        }
        self.function_def().map(Item::Function)
    }

    fn function_def(&mut self) -> PResult<FunctionDef> {
        let start = self.span();
        let ret = match self.peek() {
            TokenKind::Ident(s)
                if is_type_keyword(s) && matches!(self.peek_at(1), TokenKind::Ident(_)) =>
            {
                let t = BaseType::from_keyword(s).unwrap_or(BaseType::Void);
                self.bump();
                t
            }
            TokenKind::Ident(_) if matches!(self.peek_at(1), TokenKind::Punct("(")) => {
                BaseType::Void
            }
            _ => {
                let found = self.describe();
                return self.error(format!(
                    "expected a shader or function definition, found {found}"
                ));
            }
        };
        let name = self.ident("function name")?;
        let params = self.formals()?;
        let body = self.block_body()?;
        Ok(FunctionDef {
            ret,
            name,
            params,
            body,
            span: start.to(self.prev_span()),
        })
    }

    /// `( groups )`
    fn formals(&mut self) -> PResult<Vec<VarDecl>> {
        self.expect_punct("(")?;
        let mut params = Vec::new();
        while !self.is_punct(")") {
            let output = if self.is_ident("output") {
                self.bump();
                true
            } else {
                false
            };
            let (detail, phase) = self.qualifiers();
            let (ty, ty_span) = self.type_keyword()?;
            loop {
                let mut d = self.def_expression(ty, ty_span, detail)?;
                d.output = output;
                d.phase = phase;
                params.push(d);
                if self.is_punct(",") {
                    // `, type name` starts a new group (C style).
                    let next_is_group = matches!(self.peek_at(1), TokenKind::Ident(s)
                        if is_type_keyword(s) || matches!(s.as_str(), "output" | "uniform" | "varying" | "static" | "dynamic"));
                    self.bump();
                    if next_is_group {
                        break;
                    }
                    continue;
                }
                break;
            }
            if self.eat_punct(";") {
                continue;
            }
            if !self.is_punct(")") && !matches!(self.peek(), TokenKind::Ident(_)) {
                let found = self.describe();
                return self.error(format!(
                    "expected `;` or `)` in parameter list, found {found}"
                ));
            }
            if self.at_eof() {
                return self.error("unterminated parameter list");
            }
        }
        self.bump();
        Ok(params)
    }

    /// `uniform`/`varying` and `static`/`dynamic`, in either order.
    fn qualifiers(&mut self) -> (Option<Detail>, Option<crate::ir::PhaseQualifier>) {
        let first = self.phase();
        let detail = self.detail();
        (detail, first.or_else(|| self.phase()))
    }

    fn phase(&mut self) -> Option<crate::ir::PhaseQualifier> {
        let q = if self.is_ident("static") {
            crate::ir::PhaseQualifier::Static
        } else if self.is_ident("dynamic") {
            crate::ir::PhaseQualifier::Dynamic
        } else {
            return None;
        };
        self.bump();
        Some(q)
    }

    fn detail(&mut self) -> Option<Detail> {
        if self.is_ident("uniform") {
            self.bump();
            Some(Detail::Uniform)
        } else if self.is_ident("varying") {
            self.bump();
            Some(Detail::Varying)
        } else {
            None
        }
    }

    fn type_keyword(&mut self) -> PResult<(BaseType, Span)> {
        if let TokenKind::Ident(s) = self.peek() {
            if let Some(t) = BaseType::from_keyword(s) {
                let span = self.span();
                self.bump();
                return Ok((t, span));
            }
        }
        let found = self.describe();
        self.error(format!("expected a type, found {found}"))
    }

    fn def_expression(
        &mut self,
        ty: BaseType,
        ty_span: Span,
        detail: Option<Detail>,
    ) -> PResult<VarDecl> {
        let name = self.ident("variable name")?;
        let array = if self.eat_punct("[") {
            let len = match self.peek() {
                TokenKind::Number(n) if *n > MAX_ARRAY_LEN as f32 && n.fract() == 0.0 => {
                    let n = *n;
                    return self.error(format!(
                        "array length {n} exceeds the limit of {MAX_ARRAY_LEN} elements"
                    ));
                }
                TokenKind::Number(n) if *n >= 1.0 && n.fract() == 0.0 => *n as u32,
                _ => return self.error("array length must be a positive integer constant"),
            };
            self.bump();
            self.expect_punct("]")?;
            Some(len)
        } else {
            None
        };
        let init = if self.eat_punct("=") {
            if self.is_punct("{") {
                let start = self.span();
                self.bump();
                let mut elems = Vec::new();
                while !self.is_punct("}") {
                    elems.push(self.expr()?);
                    if !self.eat_punct(",") {
                        break;
                    }
                }
                self.expect_punct("}")?;
                Some(Expr {
                    kind: ExprKind::ArrayLit(elems),
                    span: start.to(self.prev_span()),
                })
            } else {
                Some(self.expr()?)
            }
        } else {
            None
        };
        Ok(VarDecl {
            output: false,
            is_extern: false,
            detail,
            phase: None,
            ty,
            ty_span,
            name,
            array,
            init,
        })
    }

    fn block_body(&mut self) -> PResult<Vec<Stmt>> {
        self.expect_punct("{")?;
        let mut stmts = Vec::new();
        while !self.is_punct("}") {
            if self.at_eof() {
                return self.error("unterminated block: expected `}`");
            }
            if self.errors >= MAX_ERRORS {
                return Err(());
            }
            match self.stmt() {
                Ok(s) => stmts.push(s),
                Err(()) => self.recover_stmt(),
            }
        }
        self.bump();
        Ok(stmts)
    }

    fn paren_expr(&mut self) -> PResult<Expr> {
        self.expect_punct("(")?;
        let e = self.expr()?;
        self.expect_punct(")")?;
        Ok(e)
    }

    fn paren_args(&mut self) -> PResult<Vec<Expr>> {
        self.expect_punct("(")?;
        let mut args = Vec::new();
        while !self.is_punct(")") {
            args.push(self.expr()?);
            if !self.eat_punct(",") {
                break;
            }
        }
        self.expect_punct(")")?;
        Ok(args)
    }

    fn stmt(&mut self) -> PResult<Stmt> {
        self.enter()?;
        let r = self.stmt_inner();
        self.leave();
        r
    }

    fn stmt_inner(&mut self) -> PResult<Stmt> {
        let start = self.span();
        let kind = match self.peek().clone() {
            TokenKind::Punct("{") => StmtKind::Block(self.block_body()?),
            TokenKind::Punct(";") => {
                self.bump();
                StmtKind::Empty
            }
            TokenKind::Ident(kw) => match kw.as_str() {
                "if" => {
                    self.bump();
                    let c = self.paren_expr()?;
                    let a = self.stmt()?;
                    let b = if self.is_ident("else") {
                        self.bump();
                        Some(Box::new(self.stmt()?))
                    } else {
                        None
                    };
                    StmtKind::If(c, Box::new(a), b)
                }
                "while" => {
                    self.bump();
                    let c = self.paren_expr()?;
                    StmtKind::While(c, Box::new(self.stmt()?))
                }
                "for" => {
                    self.bump();
                    self.expect_punct("(")?;
                    let init = if self.is_punct(";") {
                        None
                    } else {
                        Some(self.expr()?)
                    };
                    self.expect_punct(";")?;
                    let cond = if self.is_punct(";") {
                        None
                    } else {
                        Some(self.expr()?)
                    };
                    self.expect_punct(";")?;
                    let step = if self.is_punct(")") {
                        None
                    } else {
                        Some(self.expr()?)
                    };
                    self.expect_punct(")")?;
                    StmtKind::For(init, cond, step, Box::new(self.stmt()?))
                }
                "return" => {
                    self.bump();
                    let e = if self.is_punct(";") {
                        None
                    } else {
                        Some(self.expr()?)
                    };
                    self.expect_punct(";")?;
                    StmtKind::Return(e)
                }
                "break" | "continue" => {
                    self.bump();
                    let levels = match self.peek() {
                        TokenKind::Number(n) if *n >= 1.0 && n.fract() == 0.0 && *n < 1000.0 => {
                            let n = *n as u32;
                            self.bump();
                            n
                        }
                        _ => 1,
                    };
                    self.expect_punct(";")?;
                    if kw == "break" {
                        StmtKind::Break(levels)
                    } else {
                        StmtKind::Continue(levels)
                    }
                }
                "illuminance" => {
                    self.bump();
                    let args_span = self.span();
                    let mut args = self.paren_args()?;
                    let category = if args.len() >= 2 && matches!(args[0].kind, ExprKind::Str(_)) {
                        Some(args.remove(0))
                    } else {
                        None
                    };
                    let (position, cone) = match args.len() {
                        1 => (args.remove(0), None),
                        3 => {
                            let p = args.remove(0);
                            let a = args.remove(0);
                            (p, Some((a, args.remove(0))))
                        }
                        _ => {
                            return self.error_at(
                                "illuminance takes ([category,] position [, axis, angle])",
                                args_span,
                            )
                        }
                    };
                    StmtKind::Illuminance {
                        category,
                        position,
                        cone,
                        body: Box::new(self.stmt()?),
                    }
                }
                "illuminate" => {
                    self.bump();
                    let args_span = self.span();
                    let mut args = self.paren_args()?;
                    let (position, cone) = match args.len() {
                        1 => (args.remove(0), None),
                        3 => {
                            let p = args.remove(0);
                            let a = args.remove(0);
                            (p, Some((a, args.remove(0))))
                        }
                        _ => {
                            return self
                                .error_at("illuminate takes (position [, axis, angle])", args_span)
                        }
                    };
                    StmtKind::Illuminate {
                        position,
                        cone,
                        body: Box::new(self.stmt()?),
                    }
                }
                "solar" => {
                    self.bump();
                    let args_span = self.span();
                    let mut args = self.paren_args()?;
                    let cone = match args.len() {
                        0 => None,
                        2 => {
                            let a = args.remove(0);
                            Some((a, args.remove(0)))
                        }
                        _ => return self.error_at("solar takes () or (axis, angle)", args_span),
                    };
                    StmtKind::Solar {
                        cone,
                        body: Box::new(self.stmt()?),
                    }
                }
                "extern" | "uniform" | "varying" | "output" | "static" | "dynamic" => {
                    self.declaration()?
                }
                s if is_type_keyword(s) => {
                    // `type name (` is a nested function; otherwise declarations.
                    if matches!(self.peek_at(1), TokenKind::Ident(_))
                        && matches!(self.peek_at(2), TokenKind::Punct("("))
                    {
                        StmtKind::Function(Box::new(self.function_def()?))
                    } else {
                        self.declaration()?
                    }
                }
                _ => {
                    let e = self.expr()?;
                    self.expect_punct(";")?;
                    StmtKind::Expr(e)
                }
            },
            _ => {
                let e = self.expr()?;
                self.expect_punct(";")?;
                StmtKind::Expr(e)
            }
        };
        Ok(Stmt {
            kind,
            span: start.to(self.prev_span()),
        })
    }

    fn declaration(&mut self) -> PResult<StmtKind> {
        let mut is_extern = false;
        let mut output = false;
        loop {
            if self.is_ident("extern") {
                is_extern = true;
                self.bump();
            } else if self.is_ident("output") {
                output = true;
                self.bump();
            } else {
                break;
            }
        }
        let (detail, phase) = self.qualifiers();
        let (ty, ty_span) = self.type_keyword()?;
        if ty == BaseType::Void {
            return self.error_at("variables cannot have type void", ty_span);
        }
        let mut decls = Vec::new();
        loop {
            let mut d = self.def_expression(ty, ty_span, detail)?;
            d.is_extern = is_extern;
            d.output = output;
            d.phase = phase;
            decls.push(d);
            if !self.eat_punct(",") {
                break;
            }
        }
        self.expect_punct(";")?;
        Ok(StmtKind::Decl(decls))
    }

    /// Full expression including assignment.
    pub(crate) fn expr(&mut self) -> PResult<Expr> {
        self.enter()?;
        let r = self.assign();
        self.leave();
        r
    }

    fn assign(&mut self) -> PResult<Expr> {
        let lhs = self.ternary()?;
        let op = match self.peek() {
            TokenKind::Punct("=") => None,
            TokenKind::Punct("+=") => Some(BinaryOp::Add),
            TokenKind::Punct("-=") => Some(BinaryOp::Sub),
            TokenKind::Punct("*=") => Some(BinaryOp::Mul),
            TokenKind::Punct("/=") => Some(BinaryOp::Div),
            _ => return Ok(lhs),
        };
        if !matches!(lhs.kind, ExprKind::Ident(_) | ExprKind::Index(..)) {
            return self.error_at(
                "left side of assignment must be a variable or array element",
                lhs.span,
            );
        }
        self.bump();
        let rhs = self.expr()?;
        let span = lhs.span.to(rhs.span);
        Ok(Expr {
            kind: ExprKind::Assign(op, Box::new(lhs), Box::new(rhs)),
            span,
        })
    }

    fn ternary(&mut self) -> PResult<Expr> {
        let c = self.binary(0)?;
        if self.eat_punct("?") {
            let a = self.expr()?;
            self.expect_punct(":")?;
            self.enter()?;
            let b = self.ternary();
            self.leave();
            let b = b?;
            let span = c.span.to(b.span);
            return Ok(Expr {
                kind: ExprKind::Ternary(Box::new(c), Box::new(a), Box::new(b)),
                span,
            });
        }
        Ok(c)
    }

    fn binary(&mut self, level: usize) -> PResult<Expr> {
        const LEVELS: &[&[(&str, BinaryOp)]] = &[
            &[("||", BinaryOp::Or)],
            &[("&&", BinaryOp::And)],
            &[("==", BinaryOp::Eq), ("!=", BinaryOp::Ne)],
            &[
                ("<", BinaryOp::Lt),
                ("<=", BinaryOp::Le),
                (">", BinaryOp::Gt),
                (">=", BinaryOp::Ge),
            ],
            &[("+", BinaryOp::Add), ("-", BinaryOp::Sub)],
            &[("^", BinaryOp::Cross)],
            &[("*", BinaryOp::Mul), ("/", BinaryOp::Div)],
            &[(".", BinaryOp::Dot)],
        ];
        if level == LEVELS.len() {
            return self.unary();
        }
        let mut lhs = self.binary(level + 1)?;
        // Each operator of a left-associative chain deepens the tree by one, and later stages
        // recurse over the tree: count it as nesting so `1+1+…` cannot overflow their stacks.
        let mut chain = 0;
        let result = loop {
            let Some(&(_, op)) = LEVELS[level].iter().find(|(p, _)| self.is_punct(p)) else {
                break Ok(lhs);
            };
            if let Err(()) = self.enter() {
                break Err(());
            }
            chain += 1;
            self.bump();
            let rhs = match self.binary(level + 1) {
                Ok(r) => r,
                Err(()) => break Err(()),
            };
            let span = lhs.span.to(rhs.span);
            lhs = Expr {
                kind: ExprKind::Binary(op, Box::new(lhs), Box::new(rhs)),
                span,
            };
        };
        for _ in 0..chain {
            self.leave();
        }
        result
    }

    fn unary(&mut self) -> PResult<Expr> {
        self.enter()?;
        let r = self.unary_inner();
        self.leave();
        r
    }

    fn unary_inner(&mut self) -> PResult<Expr> {
        let start = self.span();
        let op = if self.is_punct("-") {
            Some(UnaryOp::Neg)
        } else if self.is_punct("!") {
            Some(UnaryOp::Not)
        } else {
            None
        };
        if let Some(op) = op {
            self.bump();
            let e = self.unary()?;
            let span = start.to(e.span);
            return Ok(Expr {
                kind: ExprKind::Unary(op, Box::new(e)),
                span,
            });
        }
        if self.is_punct("+") {
            self.bump();
            return self.unary();
        }
        if let TokenKind::Ident(s) = self.peek() {
            if let Some(ty) = BaseType::from_keyword(s).filter(|t| *t != BaseType::Void) {
                self.bump();
                let space = if let TokenKind::Str(s) = self.peek() {
                    let s = s.clone();
                    self.bump();
                    Some(s)
                } else {
                    None
                };
                let e = self.unary()?;
                let span = start.to(e.span);
                return Ok(Expr {
                    kind: ExprKind::Cast(ty, space, Box::new(e)),
                    span,
                });
            }
        }
        self.primary()
    }

    fn primary(&mut self) -> PResult<Expr> {
        let start = self.span();
        let kind = match self.peek().clone() {
            TokenKind::Number(n) => {
                self.bump();
                ExprKind::Number(n)
            }
            TokenKind::Str(s) => {
                self.bump();
                if self.eat_punct("[") {
                    let c = self.expr()?;
                    self.expect_punct("]")?;
                    ExprKind::Channel(s, Box::new(c))
                } else {
                    ExprKind::Str(s)
                }
            }
            TokenKind::Ident(name) => {
                if matches!(
                    name.as_str(),
                    "if" | "else"
                        | "while"
                        | "for"
                        | "return"
                        | "break"
                        | "continue"
                        | "illuminance"
                        | "illuminate"
                        | "solar"
                        | "uniform"
                        | "varying"
                        | "extern"
                        | "output"
                        | "void"
                ) {
                    // Shader kinds (`light`, `surface`, …) are keywords only where a shader is
                    // defined: elsewhere they name variables (`color light`) and the
                    // message-passing calls (`surface("Kd", x)`), as in other RSL compilers.
                    return self.error(format!("expected an expression, found keyword `{name}`"));
                }
                let id = Ident { name, span: start };
                self.bump();
                if self.is_punct("(") {
                    let args = self.paren_args()?;
                    ExprKind::Call(id, args)
                } else if self.eat_punct("[") {
                    let i = self.expr()?;
                    self.expect_punct("]")?;
                    ExprKind::Index(id, Box::new(i))
                } else {
                    ExprKind::Ident(id)
                }
            }
            TokenKind::Punct("(") => {
                self.bump();
                let first = self.expr()?;
                if self.eat_punct(")") {
                    return Ok(Expr {
                        kind: first.kind,
                        span: start.to(self.prev_span()),
                    });
                }
                let mut elems = vec![first];
                while self.eat_punct(",") {
                    elems.push(self.expr()?);
                }
                self.expect_punct(")")?;
                let span = start.to(self.prev_span());
                if elems.len() != 3 && elems.len() != 16 {
                    return self.error_at(
                        format!(
                            "a tuple has 3 (point/colour) or 16 (matrix) elements, not {}",
                            elems.len()
                        ),
                        span,
                    );
                }
                ExprKind::Tuple(elems)
            }
            _ => {
                let found = self.describe();
                return self.error(format!("expected an expression, found {found}"));
            }
        };
        Ok(Expr {
            kind,
            span: start.to(self.prev_span()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::front::lexer::lex;

    fn parse_str(src: &str) -> (SourceUnit, Vec<Diagnostic>) {
        let map = SourceMap::default();
        let mut d = Vec::new();
        let t = lex(src, &map, &mut d);
        let u = parse(&t, &map, &mut d);
        (u, d)
    }

    fn expr_of(src: &str) -> Expr {
        let (u, d) = parse_str(&format!("surface s() {{ x = {src}; }}"));
        assert!(d.is_empty(), "{d:?}");
        let Item::Shader(s) = &u.items[0] else {
            panic!()
        };
        let StmtKind::Expr(Expr {
            kind: ExprKind::Assign(_, _, rhs),
            ..
        }) = &s.body[0].kind
        else {
            panic!()
        };
        (**rhs).clone()
    }

    fn shape(e: &Expr) -> String {
        match &e.kind {
            ExprKind::Binary(op, a, b) => format!("({} {} {})", shape(a), op.symbol(), shape(b)),
            ExprKind::Ident(i) => i.name.clone(),
            ExprKind::Number(n) => n.to_string(),
            ExprKind::Unary(UnaryOp::Neg, a) => format!("-{}", shape(a)),
            ExprKind::Cast(t, s, a) => format!("{t:?}{}[{}]", s.as_deref().unwrap_or(""), shape(a)),
            ExprKind::Call(f, args) => format!(
                "{}({})",
                f.name,
                args.iter().map(shape).collect::<Vec<_>>().join(",")
            ),
            ExprKind::Tuple(v) => {
                format!("<{}>", v.iter().map(shape).collect::<Vec<_>>().join(","))
            }
            other => format!("{other:?}"),
        }
    }

    #[test]
    fn precedence() {
        assert_eq!(shape(&expr_of("a * N . L")), "(a * (N . L))");
        assert_eq!(shape(&expr_of("a + b ^ c * d")), "(a + (b ^ (c * d)))");
        assert_eq!(shape(&expr_of("a - b - c")), "((a - b) - c)");
        assert_eq!(
            shape(&expr_of("a < b && c == d || e")),
            "(((a < b) && (c == d)) || e)"
        );
        assert_eq!(shape(&expr_of("-a * b")), "(-a * b)");
        assert_eq!(shape(&expr_of("float f(1) * 2")), "(Float[f(1)] * 2)");
        assert_eq!(
            shape(&expr_of("point \"shader\" (0,0,1)")),
            "Pointshader[<0,0,1>]"
        );
    }

    #[test]
    fn statements_and_params() {
        let (u, d) = parse_str(
            "surface s(float Ks = .6, Kd = .6; output varying color c = 1; float a[2] = {1, 2})
             { float x, y = 1; if (x > 0) y = 2; else { y = 3; }
               for (x = 0; x < 3; x += 1) { if (x == 1) continue; break; }
               while (x > 0) x -= 1;
               illuminance (P, N, 1.57) { y += 1; }
               float f(float q) { extern float y; return q + y; }
               return; }",
        );
        assert!(d.is_empty(), "{d:?}");
        let Item::Shader(s) = &u.items[0] else {
            panic!()
        };
        assert_eq!(s.params.len(), 4);
        assert!(s.params[2].output);
        assert_eq!(s.params[3].array, Some(2));
        assert_eq!(s.body.len(), 7);
    }

    #[test]
    fn several_errors_are_reported() {
        let (_, d) = parse_str("surface s() { x = ; y = 1 +; z = (1,2); }\nsurface t() { float; }");
        assert_eq!(d.len(), 4, "{d:?}");
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let src = format!(
            "surface s() {{ x = {}1{}; }}",
            "(".repeat(5000),
            ")".repeat(5000)
        );
        let (_, d) = parse_str(&src);
        assert!(!d.is_empty());
        let src = format!("surface s() {{ x = {}1; }}", "-".repeat(5000));
        let (_, d) = parse_str(&src);
        assert!(!d.is_empty());
        // Long operator chains are deep trees too.
        let src = format!("surface s() {{ x = 1{}; }}", "+1".repeat(100_000));
        let (_, d) = parse_str(&src);
        assert!(!d.is_empty());
        let src = format!("surface s() {{ x = 1{}; }}", "+1".repeat(100));
        let (_, d) = parse_str(&src);
        assert!(d.is_empty(), "{d:?}");
    }
}
