//! [`SlProgram`]: what both SL phases hold — a compiled shader of the expected kind, its parameter
//! values, the channel offsets of the one shadermap it stores or reads, its fuel, and the first
//! runtime error of an infallible call (which wrote zeros instead).

use super::{ChannelOffsets, SlError};
use sl::front::ast::ShaderKind;
use sl::interp::{BatchInterpreter, RuntimeError, Value, DEFAULT_FUEL};
use sl::ir::analysis::{LayoutError, MapLayout};
use sl::ir::Shader;
use sl::CompiledShader;
use std::sync::{Arc, Mutex};

/// The channel layout a phase of some kind uses (stores or lookups).
pub(crate) type LayoutOf = fn(&Shader) -> Result<Vec<MapLayout>, LayoutError>;

/// A compiled shader ready to run as one phase.
pub(crate) struct SlProgram {
    pub(crate) shader: Arc<CompiledShader>,
    params: Vec<(String, Value)>,
    pub(crate) offsets: ChannelOffsets,
    pub(crate) fuel: u64,
    first_error: Mutex<Option<RuntimeError>>,
}

impl SlProgram {
    /// Check `shader` is a `kind` shader using exactly one shadermap (its layout from `layout`)
    /// and that `params` name its parameters with the right types — now, not at render time.
    pub(crate) fn new(
        shader: Arc<CompiledShader>,
        params: &[(&str, Value)],
        kind: ShaderKind,
        expected: &'static str,
        layout: LayoutOf,
    ) -> Result<Self, SlError> {
        let name = shader.ir.name.clone();
        if shader.ir.kind != kind {
            return Err(SlError::WrongKind {
                shader: name,
                expected,
            });
        }
        let layout = layout(&shader.ir).map_err(|source| SlError::Layout {
            shader: name.clone(),
            source,
        })?;
        let offsets = ChannelOffsets::of_single_map(&name, &layout)?;
        BatchInterpreter::new(&shader, params)?;
        Ok(SlProgram {
            params: params
                .iter()
                .map(|(n, v)| ((*n).to_owned(), v.clone()))
                .collect(),
            shader,
            offsets,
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
