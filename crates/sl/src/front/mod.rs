//! Front end: source text to checked IR. Stages, each in its own file: [`preprocess`]
//! (includes, macros, conditionals, source map), then lexing, parsing and lowering.

pub mod preprocess;
