//! Public compiler entry point: source (or a path) to a verified [`CompiledShader`], or the
//! [`Diagnostics`] saying why not.
//!
//! Pipeline: preprocess (with include path) → lex → parse → lower with checks → verify.
//! Diagnostics from every stage are collected; lowering runs only on a clean parse, so the
//! reported errors are real ones, not follow-ups of a syntax error.
//!
//! Invariants: never panics; `Ok` implies the IR passed [`crate::ir::verify::verify`].

use std::path::{Path, PathBuf};
use std::rc::Rc;
use std::sync::Arc;

use crate::diag::{Diagnostic, Diagnostics, Severity};
use crate::front::ast::Item;
use crate::front::preprocess::{preprocess, FsLoader, SourceLoader};
use crate::front::{lexer, lower, parser};
use crate::ir::{self, print, Shader};
use crate::source::{SourceMap, Span};

/// What to compile.
#[derive(Clone, Copy, Debug)]
pub enum Input<'a> {
    /// A file on disk.
    Path(&'a Path),
    /// Text with a display name (includes resolve relative to the name's folder).
    Source {
        /// Display name, e.g. `rings.sl`.
        name: &'a str,
        /// Shader text.
        text: &'a str,
    },
}

/// A compiled shader with the sources it came from.
#[derive(Clone, Debug)]
pub struct CompiledShader {
    /// The verified IR.
    pub ir: Shader,
    /// Original sources, for runtime error locations.
    pub source_map: Arc<SourceMap>,
    /// Warnings (never errors).
    pub warnings: Diagnostics,
}

impl CompiledShader {
    /// The IR as text (`shadermaps sl ir`).
    pub fn ir_text(&self) -> String {
        print::print_shader(&self.ir)
    }

    /// `file:line:col` of a span in this shader's sources.
    pub fn describe(&self, span: Span) -> String {
        self.source_map.describe(span)
    }
}

/// Compiles a shader file or text, reading includes from the file system.
pub fn compile(input: Input<'_>, include_paths: &[PathBuf]) -> Result<CompiledShader, Diagnostics> {
    compile_with_loader(input, include_paths, &FsLoader)
}

/// Compiles with a custom include loader (tests, embedded shaders).
pub fn compile_with_loader(
    input: Input<'_>,
    include_paths: &[PathBuf],
    loader: &dyn SourceLoader,
) -> Result<CompiledShader, Diagnostics> {
    let (name, text) = match input {
        Input::Path(p) => match crate::source::read_source(p) {
            Ok(t) => (p.display().to_string(), t),
            Err(e) => {
                let mut map = SourceMap::default();
                let f = map.add_file(p.display().to_string(), String::new());
                let d = Diagnostic::error(format!("cannot read {}: {e}", p.display()), f, 0..0);
                return Err(Diagnostics::new(Arc::new(map), vec![d]));
            }
        },
        Input::Source { name, text } => (name.to_owned(), text.to_owned()),
    };
    let pre = preprocess(&name, &text, include_paths, loader);
    let map = pre.map;
    let mut diags = pre.diagnostics;
    let tokens = lexer::lex(&pre.text, &map, &mut diags);
    let unit = parser::parse(&tokens, &map, &mut diags);
    let has_errors = |d: &[Diagnostic]| d.iter().any(|d| d.severity == Severity::Error);
    if has_errors(&diags) {
        return Err(Diagnostics::new(Arc::new(map), diags));
    }
    let functions: Vec<Rc<_>> = unit
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Function(f) => Some(Rc::new(f.clone())),
            Item::Shader(_) => None,
        })
        .collect();
    let shaders: Vec<_> = unit
        .items
        .iter()
        .filter_map(|i| match i {
            Item::Shader(s) => Some(s),
            Item::Function(_) => None,
        })
        .collect();
    let shader = match shaders.as_slice() {
        [s] => *s,
        [] => {
            let f = crate::source::FileId(0);
            diags.push(Diagnostic::error("no shader defined in this file", f, 0..0));
            return Err(Diagnostics::new(Arc::new(map), diags));
        }
        [_, second, ..] => {
            diags.push(Diagnostic::error_at(
                "a file defines exactly one shader; this is a second one",
                &map,
                second.name.span,
            ));
            return Err(Diagnostics::new(Arc::new(map), diags));
        }
    };
    let lowered = lower::lower_shader(shader, &functions, &map, &mut diags);
    let Some(ir) = lowered.filter(|_| !has_errors(&diags)) else {
        return Err(Diagnostics::new(Arc::new(map), diags));
    };
    if let Err(errors) = ir::verify::verify(&ir) {
        for e in errors {
            diags.push(Diagnostic::error_at(
                format!("internal compiler error: {e}"),
                &map,
                e.span,
            ));
        }
        return Err(Diagnostics::new(Arc::new(map), diags));
    }
    let map = Arc::new(map);
    Ok(CompiledShader {
        ir,
        warnings: Diagnostics::new(map.clone(), diags),
        source_map: map,
    })
}
