//! [`SlProgram`]: what every SL shader the renderer runs holds (both phases and lights) — a
//! compiled shader of the expected kind, its parameter values, its fuel, and the first runtime
//! error of an infallible call (which wrote zeros instead).

use super::SlError;
use sl::interp::{BatchInterpreter, RuntimeError, Value, DEFAULT_FUEL};
use sl::ir::ShaderKind;
use sl::CompiledShader;
use std::sync::{Arc, Mutex};

/// A compiled shader ready to run as one phase or light.
pub(crate) struct SlProgram {
    pub(crate) shader: Arc<CompiledShader>,
    params: Vec<(String, Value)>,
    pub(crate) fuel: u64,
    first_error: Mutex<Option<RuntimeError>>,
}

impl SlProgram {
    /// Check `shader` is a `kind` shader and that `params` name its parameters with the right
    /// types — now, not at render time.
    pub(crate) fn new(
        shader: Arc<CompiledShader>,
        params: &[(&str, Value)],
        kind: ShaderKind,
        expected: &'static str,
    ) -> Result<Self, SlError> {
        if shader.ir.kind != kind {
            return Err(SlError::WrongKind {
                shader: shader.ir.name.clone(),
                expected,
            });
        }
        BatchInterpreter::new(&shader, params)?;
        Ok(SlProgram {
            params: params
                .iter()
                .map(|(n, v)| ((*n).to_owned(), v.clone()))
                .collect(),
            shader,
            fuel: DEFAULT_FUEL,
            first_error: Mutex::new(None),
        })
    }

    /// An interpreter with this program's parameters and fuel.
    pub(crate) fn interpreter(&self) -> Result<BatchInterpreter<'_>, RuntimeError> {
        let params: Vec<(&str, Value)> = self
            .params
            .iter()
            .map(|(n, v)| (n.as_str(), v.clone()))
            .collect();
        let mut interp = BatchInterpreter::new(&self.shader, &params)?;
        interp.fuel = self.fuel;
        Ok(interp)
    }

    /// Keep `e` if it is the first error of an infallible call.
    pub(crate) fn record(&self, e: RuntimeError) {
        if let Ok(mut slot) = self.first_error.lock() {
            slot.get_or_insert(e);
        }
    }

    /// The first kept error, clearing it.
    pub(crate) fn take_error(&self) -> Option<RuntimeError> {
        self.first_error.lock().ok().and_then(|mut e| e.take())
    }
}
