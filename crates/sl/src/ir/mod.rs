//! The shader IR: what the front end produces and the interpreters run.
//!
//! One [`Shader`] per compiled shader. User functions are inlined at their call sites (RSL has
//! no recursion), so the IR has a single body of structured statements ([`Stmt`]) over
//! expression trees ([`Expr`]) stored in an arena, plus a side table of [`ExprInfo`] (type,
//! uniform/varying, source span) indexed by the same handles.
//!
//! Contract (checked by [`verify::verify`], documented there invariant by invariant): IR that
//! passes verification never makes the interpreters panic or index out of bounds.
//! In particular: expressions form trees (each handle used once) whose children precede their
//! parent in the arena; every operation is applied to operand types it is defined for; stores
//! match the local's type; uniform locals never receive varying values.

mod shader_kind;
pub use shader_kind::ShaderKind;
pub mod analysis;
pub mod arena;
pub mod builtin;
pub mod print;
pub mod reference;
pub mod verify;

use glam::{Mat4, Vec3};

pub use arena::{Arena, Handle};
pub use builtin::Builtin;

use crate::source::Span;

/// Value types of the IR. Arrays exist only as locals ([`Local::array`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Ty {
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
    /// `string` (always uniform)
    String,
    /// Result of comparisons and logic; not storable.
    Bool,
}

impl Ty {
    /// Three-component types.
    pub fn is_triple(self) -> bool {
        matches!(self, Ty::Color | Ty::Point | Ty::Vector | Ty::Normal)
    }

    /// Point, vector, normal.
    pub fn is_pointlike(self) -> bool {
        matches!(self, Ty::Point | Ty::Vector | Ty::Normal)
    }

    /// RSL spelling.
    pub fn name(self) -> &'static str {
        match self {
            Ty::Float => "float",
            Ty::Color => "color",
            Ty::Point => "point",
            Ty::Vector => "vector",
            Ty::Normal => "normal",
            Ty::Matrix => "matrix",
            Ty::String => "string",
            Ty::Bool => "bool",
        }
    }
}

/// The shader globals of RISpec (and `Ps` of light shaders).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Global {
    P,
    N,
    Ng,
    I,
    E,
    S,
    T,
    U,
    V,
    Du,
    Dv,
    DPdu,
    DPdv,
    Cs,
    Os,
    Ci,
    Oi,
    L,
    Cl,
    Ol,
    Ps,
    Time,
}

impl Global {
    /// Every global, in a fixed order.
    pub const ALL: [Global; 22] = [
        Global::P,
        Global::N,
        Global::Ng,
        Global::I,
        Global::E,
        Global::S,
        Global::T,
        Global::U,
        Global::V,
        Global::Du,
        Global::Dv,
        Global::DPdu,
        Global::DPdv,
        Global::Cs,
        Global::Os,
        Global::Ci,
        Global::Oi,
        Global::L,
        Global::Cl,
        Global::Ol,
        Global::Ps,
        Global::Time,
    ];

    /// Name in RSL source.
    pub fn name(self) -> &'static str {
        match self {
            Global::P => "P",
            Global::N => "N",
            Global::Ng => "Ng",
            Global::I => "I",
            Global::E => "E",
            Global::S => "s",
            Global::T => "t",
            Global::U => "u",
            Global::V => "v",
            Global::Du => "du",
            Global::Dv => "dv",
            Global::DPdu => "dPdu",
            Global::DPdv => "dPdv",
            Global::Cs => "Cs",
            Global::Os => "Os",
            Global::Ci => "Ci",
            Global::Oi => "Oi",
            Global::L => "L",
            Global::Cl => "Cl",
            Global::Ol => "Ol",
            Global::Ps => "Ps",
            Global::Time => "time",
        }
    }

    /// The global with this source name.
    pub fn from_name(s: &str) -> Option<Global> {
        Global::ALL.into_iter().find(|g| g.name() == s)
    }

    /// Its type.
    pub fn ty(self) -> Ty {
        match self {
            Global::P | Global::E | Global::Ps => Ty::Point,
            Global::N | Global::Ng => Ty::Normal,
            Global::I | Global::DPdu | Global::DPdv | Global::L => Ty::Vector,
            Global::Cs | Global::Os | Global::Ci | Global::Oi | Global::Cl | Global::Ol => {
                Ty::Color
            }
            Global::S
            | Global::T
            | Global::U
            | Global::V
            | Global::Du
            | Global::Dv
            | Global::Time => Ty::Float,
        }
    }

    /// Uniform over a batch (only `time` and the eye position `E`).
    pub fn is_uniform(self) -> bool {
        matches!(self, Global::Time | Global::E)
    }
}

/// Where a local comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LocalOrigin {
    /// A shader global.
    Global(Global),
    /// The `n`-th shader instance parameter.
    Param(u32),
    /// A declared variable (also inlined function parameters).
    Var,
    /// A compiler temporary (function results).
    Temp,
}

/// A `static` / `dynamic` qualifier as written on a parameter or variable (automatic
/// factoring, `crate::factor`: parameters are static unless `dynamic`; a `static` variable
/// must be computable by the static phase).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PhaseQualifier {
    /// `static`
    Static,
    /// `dynamic`
    Dynamic,
}

/// A storage location: variable, parameter, global or temporary.
#[derive(Clone, Debug, PartialEq)]
pub struct Local {
    /// Source name (temporaries get a descriptive one).
    pub name: String,
    /// Element type.
    pub ty: Ty,
    /// Fixed array length.
    pub array: Option<u32>,
    /// One value per batch instead of one per lane.
    pub uniform: bool,
    /// What it is.
    pub origin: LocalOrigin,
    /// Declaration site.
    pub span: Span,
    /// `static` / `dynamic` as written.
    pub phase: Option<PhaseQualifier>,
}

/// Constant values.
#[derive(Clone, Debug, PartialEq)]
pub enum Const {
    /// A float.
    Float(f32),
    /// A triple (its type is in the expression info).
    Triple(Vec3),
    /// A matrix.
    Matrix(Mat4),
    /// A string.
    Str(String),
    /// A bool (`for (;;)` conditions).
    Bool(bool),
}

/// Unary operations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnaryOp {
    /// Negation of a float, triple or matrix.
    Neg,
    /// Logical not of a bool.
    Not,
}

/// Binary operations. Operand types: see [`verify`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum BinaryOp {
    /// Same-type float/triple (componentwise) or matrix (componentwise).
    Add,
    /// As `Add`.
    Sub,
    /// Float/triple componentwise, matrix product for matrices.
    Mul,
    /// Float/triple componentwise; for matrices `a · inverse(b)`.
    Div,
    /// Point-like dot product, float result.
    Dot,
    /// Point-like cross product, vector result.
    Cross,
    /// Equality of same-type values, bool result.
    Eq,
    /// Inequality, bool result.
    Ne,
    /// Float comparison.
    Lt,
    /// Float comparison.
    Le,
    /// Float comparison.
    Gt,
    /// Float comparison.
    Ge,
    /// Bool conjunction (both sides evaluated).
    And,
    /// Bool disjunction (both sides evaluated).
    Or,
}

impl BinaryOp {
    /// `+ − · /`: componentwise on floats and triples (the result has the operands' type).
    pub fn is_arithmetic(self) -> bool {
        matches!(
            self,
            BinaryOp::Add | BinaryOp::Sub | BinaryOp::Mul | BinaryOp::Div
        )
    }
}

/// An expression node. Children are handles into the same arena.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// A constant.
    Const(Const),
    /// Reads a (non-array) local.
    Load(Handle<Local>),
    /// Reads an array element (an index outside the array is a runtime error).
    LoadIndex(Handle<Local>, Handle<Expr>),
    /// Unary operation.
    Unary(UnaryOp, Handle<Expr>),
    /// Binary operation.
    Binary(BinaryOp, Handle<Expr>, Handle<Expr>),
    /// `cond ? accept : reject`, per lane (both sides evaluated).
    Select(Handle<Expr>, Handle<Expr>, Handle<Expr>),
    /// Float to triple (all components) or to matrix (scaled identity).
    Splat(Handle<Expr>),
    /// A triple reinterpreted as another triple type (no value change).
    Retag(Handle<Expr>),
    /// Three floats to a triple, or sixteen to a matrix. RSL writes matrices row-major for
    /// row vectors (`p' = p·M`, translation in the last row); the glam matrix is built from the
    /// sixteen values as columns, so glam's `M * p` equals RSL's `p·M`.
    Construct(Vec<Handle<Expr>>),
    /// A built-in function.
    Call(Builtin, Vec<Handle<Expr>>),
}

/// Side information of one expression.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExprInfo {
    /// Result type.
    pub ty: Ty,
    /// Same value on every lane.
    pub uniform: bool,
    /// Source span.
    pub span: Span,
}

/// A statement with its source span (runtime errors name the line).
#[derive(Clone, Debug, PartialEq)]
pub struct Statement {
    /// What it does.
    pub kind: Stmt,
    /// Where it came from.
    pub span: Span,
}

/// A sequence of statements.
pub type Block = Vec<Statement>;

/// Statements. Control flow is structured; masks handle divergence at run time.
#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// `local[index] = value` on active lanes.
    Store {
        /// Destination.
        local: Handle<Local>,
        /// Element, for arrays.
        index: Option<Handle<Expr>>,
        /// Value, of the local's type.
        value: Handle<Expr>,
    },
    /// Evaluates an expression for its effect (`shadermap_store`).
    Eval(Handle<Expr>),
    /// Built-in with output arguments: evaluates `call` and stores its results in `outputs`
    /// (see [`Builtin::outputs`]).
    CallOut {
        /// The built-in.
        builtin: Builtin,
        /// Input arguments.
        args: Vec<Handle<Expr>>,
        /// Output destinations, in the built-in's output order.
        outputs: Vec<Handle<Local>>,
    },
    /// Two-way branch on a bool.
    If {
        /// Condition.
        cond: Handle<Expr>,
        /// Taken where true.
        accept: Block,
        /// Taken where false.
        reject: Block,
    },
    /// `header; while (cond) { body; step; header }`.
    Loop {
        /// Evaluated before each test (hoisted side effects of the condition).
        header: Block,
        /// Loop condition (bool).
        cond: Handle<Expr>,
        /// Loop body.
        body: Block,
        /// `for` step.
        step: Block,
    },
    /// Leaves the `n`-th enclosing loop (1 = innermost).
    Break(u32),
    /// Next iteration of the `n`-th enclosing loop.
    Continue(u32),
    /// An inlined function body; [`Stmt::Return`] leaves the innermost one.
    Scope(Block),
    /// Leaves the innermost [`Stmt::Scope`] (the shader body is one).
    Return,
    /// Runs `body` once per light sample with `L` and `Cl` set (surface shaders).
    Illuminance {
        /// Light category filter.
        category: Option<Handle<Expr>>,
        /// Surface point.
        position: Handle<Expr>,
        /// Cone axis and half-angle; lights outside are skipped.
        cone: Option<(Handle<Expr>, Handle<Expr>)>,
        /// Loop body.
        body: Block,
    },
    /// Light shader emission from a position: sets `L = Ps − position` and runs `body` on
    /// lanes inside the cone.
    Illuminate {
        /// Light position.
        position: Handle<Expr>,
        /// Cone axis and half-angle.
        cone: Option<(Handle<Expr>, Handle<Expr>)>,
        /// Body.
        body: Block,
    },
    /// Light shader emission from a direction: sets `L = axis` and runs `body`.
    Solar {
        /// Direction and half-angle.
        cone: Option<(Handle<Expr>, Handle<Expr>)>,
        /// Body.
        body: Block,
    },
}

/// A shader instance parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// Its local.
    pub local: Handle<Local>,
    /// Default value expression (uniform unless the parameter is varying).
    pub default: Option<Handle<Expr>>,
    /// `output` parameter.
    pub output: bool,
}

/// A compiled shader.
#[derive(Clone, Debug)]
pub struct Shader {
    /// Shader type.
    pub kind: ShaderKind,
    /// Name.
    pub name: String,
    /// Instance parameters in declaration order.
    pub params: Vec<Param>,
    /// Every storage location.
    pub locals: Arena<Local>,
    /// Every expression.
    pub exprs: Arena<Expr>,
    /// Side table: `info[h.index()]` describes `exprs[h]`.
    pub info: Vec<ExprInfo>,
    /// Body (an implicit scope: `return` ends the shader).
    pub body: Block,
}

impl Shader {
    /// Info of an expression (a default for out-of-range handles; verified IR has none).
    pub fn info(&self, h: Handle<Expr>) -> ExprInfo {
        self.info.get(h.index()).copied().unwrap_or(ExprInfo {
            ty: Ty::Float,
            uniform: true,
            span: Span::default(),
        })
    }

    /// The local of a global, if the shader uses it.
    pub fn global_local(&self, g: Global) -> Option<Handle<Local>> {
        self.locals
            .iter()
            .find(|(_, l)| l.origin == LocalOrigin::Global(g))
            .map(|(h, _)| h)
    }

    /// The parameter with this name.
    pub fn param(&self, name: &str) -> Option<&Param> {
        self.params
            .iter()
            .find(|p| self.locals.get(p.local).is_some_and(|l| l.name == name))
    }
}
