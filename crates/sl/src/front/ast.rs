//! Abstract syntax tree of RSL (RISpec 3.2 Appendix B) with spans.
//!
//! The AST is what the parser saw, before any name resolution or typing: identifiers are
//! strings, calls are unresolved, casts keep their optional space name. Every node carries the
//! [`Span`] of its source text in the preprocessed input.
//!
//! Invariant: the AST is a tree (no sharing); nested function definitions appear as statements
//! where they were written.

use crate::source::Span;

/// A name with its position.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    /// The name.
    pub name: String,
    /// Where it was written.
    pub span: Span,
}

/// RSL's basic types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BaseType {
    /// `float`
    Float,
    /// `color`
    Color,
    /// `point`
    Point,
    /// `vector`
    Vector,
    /// `normal`
    Normal,
    /// `matrix`
    Matrix,
    /// `string`
    String,
    /// `void` (function results only)
    Void,
}

impl BaseType {
    /// The type for a keyword.
    pub fn from_keyword(s: &str) -> Option<Self> {
        Some(match s {
            "float" => Self::Float,
            "color" => Self::Color,
            "point" => Self::Point,
            "vector" => Self::Vector,
            "normal" => Self::Normal,
            "matrix" => Self::Matrix,
            "string" => Self::String,
            "void" => Self::Void,
            _ => return None,
        })
    }
}

/// `uniform` / `varying` as written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Detail {
    /// `uniform`
    Uniform,
    /// `varying`
    Varying,
}

pub use crate::ir::ShaderKind;
/// One declared variable or parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct VarDecl {
    /// `output` (parameters only).
    pub output: bool,
    /// `extern` (nested functions only).
    pub is_extern: bool,
    /// Written storage class, if any.
    pub detail: Option<Detail>,
    /// Written `static` / `dynamic`, if any.
    pub phase: Option<crate::ir::PhaseQualifier>,
    /// Element type.
    pub ty: BaseType,
    /// Span of the type keyword.
    pub ty_span: Span,
    /// Variable name.
    pub name: Ident,
    /// Fixed array length, if an array.
    pub array: Option<u32>,
    /// Initialiser or default value.
    pub init: Option<Expr>,
}

/// A function (top-level or nested).
#[derive(Clone, Debug, PartialEq)]
pub struct FunctionDef {
    /// Result type (`Void` when none).
    pub ret: BaseType,
    /// Name.
    pub name: Ident,
    /// Formal parameters.
    pub params: Vec<VarDecl>,
    /// Body.
    pub body: Vec<Stmt>,
    /// Whole definition.
    pub span: Span,
}

/// A shader definition.
#[derive(Clone, Debug, PartialEq)]
pub struct ShaderDef {
    /// Shader type.
    pub kind: ShaderKind,
    /// Name.
    pub name: Ident,
    /// Instance parameters (all have defaults in valid RSL, except strings may not).
    pub params: Vec<VarDecl>,
    /// Body.
    pub body: Vec<Stmt>,
    /// Whole definition.
    pub span: Span,
}

/// A top-level item.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// A shader.
    Shader(ShaderDef),
    /// A function.
    Function(FunctionDef),
}

/// A parsed file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SourceUnit {
    /// Items in source order.
    pub items: Vec<Item>,
}

/// A statement.
#[derive(Clone, Debug, PartialEq)]
pub struct Stmt {
    /// What it is.
    pub kind: StmtKind,
    /// Where.
    pub span: Span,
}

/// Statement kinds.
#[derive(Clone, Debug, PartialEq)]
pub enum StmtKind {
    /// Variable declarations.
    Decl(Vec<VarDecl>),
    /// Expression (assignment or call).
    Expr(Expr),
    /// `return [e];`
    Return(Option<Expr>),
    /// `break [n];`
    Break(u32),
    /// `continue [n];`
    Continue(u32),
    /// `if (c) a [else b]`
    If(Expr, Box<Stmt>, Option<Box<Stmt>>),
    /// `while (c) body`
    While(Expr, Box<Stmt>),
    /// `for (init; cond; step) body`
    For(Option<Expr>, Option<Expr>, Option<Expr>, Box<Stmt>),
    /// `illuminance ([category,] position [, axis, angle]) body`
    Illuminance {
        /// Light category string.
        category: Option<Expr>,
        /// Surface position.
        position: Expr,
        /// Cone axis and half-angle.
        cone: Option<(Expr, Expr)>,
        /// Loop body.
        body: Box<Stmt>,
    },
    /// `illuminate (position [, axis, angle]) body`
    Illuminate {
        /// Light position.
        position: Expr,
        /// Cone axis and half-angle.
        cone: Option<(Expr, Expr)>,
        /// Body.
        body: Box<Stmt>,
    },
    /// `solar ([axis, angle]) body`
    Solar {
        /// Direction and half-angle.
        cone: Option<(Expr, Expr)>,
        /// Body.
        body: Box<Stmt>,
    },
    /// `{ … }`
    Block(Vec<Stmt>),
    /// Nested function definition.
    Function(Box<FunctionDef>),
    /// `;`
    Empty,
}

/// Unary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnaryOp {
    /// `-`
    Neg,
    /// `!`
    Not,
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinaryOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `.` (dot product)
    Dot,
    /// `^` (cross product)
    Cross,
    /// `==`
    Eq,
    /// `!=`
    Ne,
    /// `<`
    Lt,
    /// `<=`
    Le,
    /// `>`
    Gt,
    /// `>=`
    Ge,
    /// `&&`
    And,
    /// `||`
    Or,
}

impl BinaryOp {
    /// The operator as written.
    pub fn symbol(self) -> &'static str {
        match self {
            Self::Add => "+",
            Self::Sub => "-",
            Self::Mul => "*",
            Self::Div => "/",
            Self::Dot => ".",
            Self::Cross => "^",
            Self::Eq => "==",
            Self::Ne => "!=",
            Self::Lt => "<",
            Self::Le => "<=",
            Self::Gt => ">",
            Self::Ge => ">=",
            Self::And => "&&",
            Self::Or => "||",
        }
    }
}

/// An expression.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// Where.
    pub span: Span,
}

/// Expression kinds.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// Float literal.
    Number(f32),
    /// String literal.
    Str(String),
    /// Variable reference.
    Ident(Ident),
    /// `a[i]` (arrays are named variables; on a string, `texture()`'s channel selection).
    Index(Ident, Box<Expr>),
    /// `"name"[c]`: a string literal with a channel, `texture()`'s first argument only.
    Channel(String, Box<Expr>),
    /// Function call.
    Call(Ident, Vec<Expr>),
    /// Unary operation.
    Unary(UnaryOp, Box<Expr>),
    /// Binary operation.
    Binary(BinaryOp, Box<Expr>, Box<Expr>),
    /// `c ? a : b`
    Ternary(Box<Expr>, Box<Expr>, Box<Expr>),
    /// Assignment `target op= value`; `op` is `None` for plain `=`.
    Assign(Option<BinaryOp>, Box<Expr>, Box<Expr>),
    /// Type cast / typed constructor: `color "hsv" (…)`, `float shadermap(…)`.
    Cast(BaseType, Option<String>, Box<Expr>),
    /// Parenthesised tuple of 3 or 16 elements.
    Tuple(Vec<Expr>),
    /// Array initialiser `{a, b, …}`.
    ArrayLit(Vec<Expr>),
}
