//! Front end: source text to checked IR. Stages, each in its own file: [`preprocess`]
//! (includes, macros, conditionals, source map), [`lexer`], [`parser`] (to the [`ast`]),
//! then lowering with semantic checks.

pub mod ast;
pub mod lexer;
pub mod lower;
pub mod parser;
pub mod preprocess;
pub mod scope;
