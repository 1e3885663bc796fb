//! [`SlDynamicPhase`]: a compiled `surface` shader that reads one shadermap as the renderer's
//! [`DynamicPhase`].
//!
//! One `try_shade` is one single-lane interpreter run: P, N, Ng, I from the [`DynamicInputs`]
//! (world space), E = P − I, u, v (and s = u, t = v) from the sample. The host answers
//! `shadermap(name, channel)` with the sample's static channels (already reconstructed by the
//! renderer's filter, so the map name is not checked) at the offsets of
//! [`shadermap_lookups`], and `illuminance` / `diffuse` / `specular` with the renderer's light
//! samples at P (standard lights have no categories).
//!
//! Spaces: "world" and "current" are the identity. `DynamicInputs` carries no object, shader or
//! camera transform, so those spaces are a runtime error (the Appendix A dynamic phase uses
//! none); screen derivatives are not available either (a single lane is no grid). Textures are
//! read by static phases only (view-independent, and a single lane has no footprint), so
//! `texture()` here is a runtime error.

use super::program::SlProgram;
use super::{identity_space, no_texture, ChannelOffsets, SlError};
use crate::shading::{DynamicInputs, DynamicPhase, ShadingError};
use glam::{Mat4, Vec3};
use sl::front::ast::ShaderKind;
use sl::interp::{
    HostError, RunStats, RuntimeError, ShadingBatch, ShadingHost, TextureLookup, Value,
};
use sl::ir::analysis::shadermap_lookups;
use sl::stdlib::LightSample;
use sl::CompiledShader;
use std::sync::Arc;

/// A `surface` shader reading one shadermap, with its parameter values.
pub struct SlDynamicPhase {
    program: SlProgram,
}

impl std::fmt::Debug for SlDynamicPhase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SlDynamicPhase({})", self.program.shader.ir.name)
    }
}

impl SlDynamicPhase {
    /// Wrap `shader` (a `surface` shader reading exactly one shadermap) with parameter
    /// overrides by name; unknown names and wrong types are errors now.
    pub fn new(shader: Arc<CompiledShader>, params: &[(&str, Value)]) -> Result<Self, SlError> {
        Ok(SlDynamicPhase {
            program: SlProgram::new(
                shader,
                params,
                ShaderKind::Surface,
                "surface shader",
                shadermap_lookups,
            )?,
        })
    }

    /// The same phase with `fuel` statements per sample.
    pub fn with_fuel(mut self, fuel: u64) -> Self {
        self.program.fuel = fuel;
        self
    }

    /// The compiled shader.
    pub fn shader(&self) -> &CompiledShader {
        &self.program.shader
    }

    /// The first runtime error of an infallible [`DynamicPhase::shade`] call (which returned
    /// black instead), clearing it.
    pub fn take_error(&self) -> Option<RuntimeError> {
        self.program.take_error()
    }

    /// Shade one sample and return `Ci` and the interpreter's counters.
    pub fn run(
        &self,
        x: &DynamicInputs,
        statics: &[f32],
    ) -> Result<(Vec3, RunStats), RuntimeError> {
        let interp = self.program.interpreter()?;
        let mut b = ShadingBatch::new(1);
        b.p[0] = x.p;
        b.n[0] = x.n;
        b.ng[0] = x.ng;
        b.i[0] = x.i;
        b.e = x.p - x.i;
        b.u[0] = x.uv.x;
        b.v[0] = x.uv.y;
        b.s[0] = x.uv.x;
        b.t[0] = x.uv.y;
        let mut host = DynamicHost {
            offsets: &self.program.offsets,
            statics,
            lights: x.lights,
        };
        let stats = interp.run(&mut b, &mut host)?;
        Ok((b.ci[0], stats))
    }
}

impl DynamicPhase for SlDynamicPhase {
    fn name(&self) -> &str {
        &self.program.shader.ir.name
    }

    fn static_channels(&self) -> usize {
        self.program.offsets.floats()
    }

    fn shade(&self, x: &DynamicInputs, statics: &[f32]) -> Vec3 {
        match self.run(x, statics) {
            Ok((c, _)) => c,
            Err(e) => {
                self.program.record(e);
                Vec3::ZERO
            }
        }
    }

    fn try_shade(&self, x: &DynamicInputs, statics: &[f32]) -> Result<Vec3, ShadingError> {
        self.run(x, statics)
            .map(|(c, _)| c)
            .map_err(|e| Box::new(e) as ShadingError)
    }
}

/// The host of a dynamic phase at one sample.
struct DynamicHost<'a> {
    offsets: &'a ChannelOffsets,
    statics: &'a [f32],
    lights: &'a [LightSample],
}

impl ShadingHost for DynamicHost<'_> {
    fn light_samples(&mut self, _: usize, _: Vec3, _: Option<&str>, out: &mut Vec<LightSample>) {
        out.extend_from_slice(self.lights);
    }

    fn shadermap(
        &mut self,
        _lane: usize,
        _name: &str,
        channel: u32,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        let (off, width) = self.offsets.slot(channel).ok_or_else(|| {
            HostError(format!("shadermap channel {channel} is not in the layout"))
        })?;
        let src = self
            .statics
            .get(off..off + width)
            .ok_or_else(|| HostError(format!("shadermap channel {channel} was not passed")))?;
        for (o, v) in out
            .iter_mut()
            .zip(src.iter().chain(std::iter::repeat(&0.0)))
        {
            *o = *v;
        }
        Ok(())
    }

    fn shadermap_store(
        &mut self,
        _: usize,
        name: &str,
        _: u32,
        _: &[f32],
    ) -> Result<(), HostError> {
        Err(HostError(format!(
            "a dynamic phase cannot store into shadermap \"{name}\""
        )))
    }

    fn texture(
        &mut self,
        _: usize,
        lookup: &TextureLookup<'_>,
        _: &mut [f32],
    ) -> Result<(), HostError> {
        Err(no_texture(lookup.name, "dynamic phase"))
    }

    fn space_transform(&mut self, from: &str, to: &str) -> Result<Mat4, HostError> {
        identity_space(from, to, "world", "dynamic")
    }
}
