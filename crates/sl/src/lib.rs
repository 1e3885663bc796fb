//! `sl`: the shadermaps shading language and the shading stdlib.
//!
//! - [`stdlib`]: RSL built-in functions (noise, filtering, spline, colour, lighting, standard
//!   lights) as pure f32 functions, shared by native shaders and the language.
//!
//! Invariant: no `unsafe`, no panics on bad input; fallible operations return typed errors.

pub mod compile;
pub mod diag;
pub mod front;
pub mod interp;
pub mod ir;
pub mod source;
pub mod stdlib;

pub use compile::{compile, compile_with_loader, CompiledShader, Input};
pub use diag::{Diagnostic, Diagnostics};
pub use glam;
