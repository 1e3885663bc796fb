//! [`SlDynamicPhase`]: a compiled `surface` shader that reads one shadermap as the renderer's
//! [`DynamicPhase`].
//!
//! One `try_shade_batch` is one batched-interpreter run, one lane per sample (the renderer passes
//! the consecutive samples of one object in a screen tile); `try_shade` is a batch of one. Each
//! lane's P, N, Ng, I come from its [`DynamicInputs`] (world space), u, v (and s = u, t = v) from
//! the sample, and the uniform E = P − I from the first sample (the renderer's samples share one
//! eye). The host answers `shadermap(name, channel)` with the lane's static channels (already
//! reconstructed by the renderer's filter, so the map name is not checked) at the offsets of
//! [`shadermap_lookups`], and `illuminance` / `diffuse` / `specular` with the lane's light
//! samples (standard lights have no categories).
//!
//! Spaces: "world" and "current" are the identity. `DynamicInputs` carries no object, shader or
//! camera transform, so those spaces are a runtime error (the Appendix A dynamic phase uses
//! none). The samples of a batch are no grid (they are scattered over a screen tile), so
//! screen derivatives are 0, as for any batch without a grid. Textures are read by static phases
//! only (view-independent, and a batch of scattered samples has no footprint), so `texture()`
//! here is a runtime error. `random()` is seeded with the frame's seed
//! ([`DynamicInputs::seed`]), so it changes between frames and never between runs.

use super::program::SlProgram;
use super::{identity_space, ChannelOffsets, SlError};
use glam::{Mat4, Vec3};
use render::shading::{DynamicInputs, DynamicPhase, ShadingError};
use sl::interp::{HostError, RunStats, RuntimeError, ShadingBatch, ShadingHost, Value};
use sl::ir::analysis::shadermap_lookups;
use sl::ir::ShaderKind;
use sl::stdlib::LightSample;
use sl::CompiledShader;
use std::sync::Arc;

/// A `surface` shader reading one shadermap, with its parameter values.
pub struct SlDynamicPhase {
    program: SlProgram,
    offsets: ChannelOffsets,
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
        let program = SlProgram::new(shader, params, ShaderKind::Surface, "surface shader")?;
        let offsets = ChannelOffsets::of_phase(&program.shader.ir, shadermap_lookups)?;
        Ok(SlDynamicPhase { program, offsets })
    }

    /// The same phase with `fuel` statements per batch.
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
        let mut ci = [Vec3::ZERO];
        let stats = self.run_batch(std::slice::from_ref(x), statics, &mut ci)?;
        Ok((ci[0], stats))
    }

    /// Shade `xs` in one interpreter run (lanes = samples) into `out`, `statics` holding one
    /// row of static channels per sample (rows of `statics.len() / xs.len()` floats), and
    /// return the interpreter's counters.
    pub fn run_batch(
        &self,
        xs: &[DynamicInputs],
        statics: &[f32],
        out: &mut [Vec3],
    ) -> Result<RunStats, RuntimeError> {
        let interp = self.program.interpreter()?;
        let mut b = ShadingBatch::new(xs.len());
        for (k, x) in xs.iter().enumerate() {
            b.p[k] = x.p;
            b.n[k] = x.n;
            b.ng[k] = x.ng;
            b.i[k] = x.i;
            b.u[k] = x.uv.x;
            b.v[k] = x.uv.y;
            b.s[k] = x.uv.x;
            b.t[k] = x.uv.y;
        }
        b.e = xs.first().map_or(Vec3::ZERO, |x| x.p - x.i);
        let mut host = DynamicHost {
            offsets: &self.offsets,
            xs,
            statics,
            row: statics.len().checked_div(xs.len()).unwrap_or(0),
        };
        let stats = interp.run(&mut b, &mut host)?;
        for (o, c) in out.iter_mut().zip(&b.ci) {
            *o = *c;
        }
        Ok(stats)
    }
}

impl DynamicPhase for SlDynamicPhase {
    fn name(&self) -> &str {
        &self.program.shader.ir.name
    }

    fn static_channels(&self) -> usize {
        self.offsets.floats()
    }

    /// From its `shadermap()` reads, named as SL static phases name what they store.
    fn expected_channels(&self) -> Option<&[&'static str]> {
        Some(self.offsets.names())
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

    fn try_shade_batch(
        &self,
        xs: &[DynamicInputs],
        statics: &[f32],
        out: &mut [Vec3],
    ) -> Result<(), ShadingError> {
        self.run_batch(xs, statics, out).map(|_| ()).map_err(|e| {
            out.fill(Vec3::ZERO);
            Box::new(e) as ShadingError
        })
    }
}

/// The host of a dynamic phase over a batch of samples (lane k is sample k).
struct DynamicHost<'a> {
    offsets: &'a ChannelOffsets,
    xs: &'a [DynamicInputs<'a>],
    /// One row of `row` static floats per sample.
    statics: &'a [f32],
    row: usize,
}

impl ShadingHost for DynamicHost<'_> {
    fn role(&self) -> &'static str {
        "dynamic phase"
    }

    fn light_samples(&mut self, lane: usize, _: Vec3, _: Option<&str>, out: &mut Vec<LightSample>) {
        if let Some(x) = self.xs.get(lane) {
            out.extend_from_slice(x.lights);
        }
    }

    fn shadermap(
        &mut self,
        lane: usize,
        _name: &str,
        channel: u32,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        let (off, width) = self.offsets.slot(channel).ok_or_else(|| {
            HostError(format!("shadermap channel {channel} is not in the layout"))
        })?;
        let src = self
            .statics
            .get(lane * self.row..(lane + 1) * self.row)
            .and_then(|row| row.get(off..off + width))
            .ok_or_else(|| HostError(format!("shadermap channel {channel} was not passed")))?;
        for (o, v) in out
            .iter_mut()
            .zip(src.iter().chain(std::iter::repeat(&0.0)))
        {
            *o = *v;
        }
        Ok(())
    }

    /// The frame's seed (the samples of a batch share one frame), folded to 32 bits.
    fn random_seed(&self) -> u32 {
        let seed = self.xs.first().map_or(0, |x| x.seed);
        (seed ^ (seed >> 32)) as u32
    }

    fn space_transform(&mut self, from: &str, to: &str) -> Result<Mat4, HostError> {
        identity_space(from, to, "world", "dynamic")
    }
}
