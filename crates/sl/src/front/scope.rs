//! Name resolution state for lowering: nested scopes of variables and functions, and which
//! shader globals each shader type may read or write.
//!
//! Function bodies are inlined, so a call opens a *boundary* scope: names declared outside the
//! function are invisible past it except shader globals, functions, and variables the function
//! names in an `extern` declaration.
//!
//! Invariant: the static phase (`shadermap_shader`) sees only P, N, dPdu, dPdv, s, t, u, v, du,
//! dv (read) and Ci, Oi (scratch); nothing else from the camera, lights or time (DESIGN §3).

use std::collections::HashMap;
use std::rc::Rc;

use crate::front::ast::FunctionDef;
use crate::ir::ShaderKind;
use crate::ir::{Global, Handle, Local};

/// What a shader may do with a global.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Access {
    /// Not available in this shader type.
    None,
    /// Readable.
    Read,
    /// Readable and writable.
    ReadWrite,
    /// Only inside `illuminance` (surface) or `illuminate`/`solar` (light).
    InLightLoop,
}

/// Access of `g` in a shader of kind `kind`.
pub fn global_access(kind: ShaderKind, g: Global) -> Access {
    use Global::*;
    match kind {
        ShaderKind::ShadermapShader => match g {
            P | N | DPdu | DPdv | S | T | U | V | Du | Dv => Access::Read,
            Ci | Oi => Access::ReadWrite,
            _ => Access::None,
        },
        // A surface may write P and N (aqsl and PRMan accept it); the renderer reads only Ci and
        // Oi back, so the writes affect later reads within the shader only.
        ShaderKind::Surface => match g {
            Ng | I | E | S | T | U | V | Du | Dv | DPdu | DPdv | Cs | Os | Time => Access::Read,
            P | N | Ci | Oi => Access::ReadWrite,
            L | Cl => Access::InLightLoop,
            Ol | Ps => Access::None,
        },
        ShaderKind::Light => match g {
            P | Ps | N | Ng | E | S | T | U | V | Du | Dv | DPdu | DPdv | Time => Access::Read,
            // `L` may also be set outside illuminate/solar (aqsl accepts it); those set it anew.
            L | Cl | Ol => Access::ReadWrite,
            _ => Access::None,
        },
        ShaderKind::Displacement => match g {
            P | N => Access::ReadWrite,
            Ng | I | E | S | T | U | V | Du | Dv | DPdu | DPdv | Time => Access::Read,
            _ => Access::None,
        },
        ShaderKind::Volume | ShaderKind::Imager => Access::None,
    }
}

/// The globals a static phase may read, for error messages.
pub const STATIC_GLOBALS: &str = "P, N, dPdu, dPdv, s, t, u, v, du, dv (and Ci, Oi as scratch)";

#[derive(Default)]
struct Scope {
    vars: HashMap<String, Handle<Local>>,
    funcs: HashMap<String, Vec<Rc<FunctionDef>>>,
    boundary: bool,
}

/// A stack of scopes.
#[derive(Default)]
pub struct Scopes {
    stack: Vec<Scope>,
}

impl Scopes {
    /// Opens a scope; `boundary` for an inlined function body.
    pub fn push(&mut self, boundary: bool) {
        self.stack.push(Scope {
            boundary,
            ..Scope::default()
        });
    }

    /// Closes the innermost scope.
    pub fn pop(&mut self) {
        self.stack.pop();
    }

    /// Whether `name` is a variable of the innermost scope.
    pub fn declared_here(&self, name: &str) -> bool {
        self.stack.last().is_some_and(|s| s.vars.contains_key(name))
    }

    /// Binds a variable in the innermost scope.
    pub fn bind(&mut self, name: &str, local: Handle<Local>) {
        if let Some(s) = self.stack.last_mut() {
            s.vars.insert(name.to_owned(), local);
        }
    }

    /// Binds a function in the innermost scope.
    pub fn bind_function(&mut self, def: Rc<FunctionDef>) {
        if let Some(s) = self.stack.last_mut() {
            s.funcs.entry(def.name.name.clone()).or_default().push(def);
        }
    }

    /// Variable lookup, stopping at the innermost function boundary.
    pub fn lookup(&self, name: &str) -> Option<Handle<Local>> {
        for s in self.stack.iter().rev() {
            if let Some(&h) = s.vars.get(name) {
                return Some(h);
            }
            if s.boundary {
                return None;
            }
        }
        None
    }

    /// Variable lookup through function boundaries (for `extern`), skipping the innermost
    /// function's own scopes.
    pub fn lookup_extern(&self, name: &str) -> Option<Handle<Local>> {
        let mut past_boundary = false;
        for s in self.stack.iter().rev() {
            if past_boundary {
                if let Some(&h) = s.vars.get(name) {
                    return Some(h);
                }
            }
            if s.boundary {
                past_boundary = true;
            }
        }
        None
    }

    /// Function overloads visible under `name`, innermost first.
    pub fn functions(&self, name: &str) -> Vec<Rc<FunctionDef>> {
        let mut out = Vec::new();
        for s in self.stack.iter().rev() {
            if let Some(f) = s.funcs.get(name) {
                out.extend(f.iter().cloned());
            }
        }
        out
    }
}
