//! [`SlStaticPhase`]: a compiled `shadermap_shader` as the renderer's [`StaticPhase`].
//!
//! One `try_eval_batch` is one interpreter run over the whole batch (a shadermap tile, or one
//! sample in direct mode). The batch's globals are the [`StaticInputs`] — P, N (= Ng), dPdu, dPdv
//! in shader space, u, v, s = u, t = v, du, dv — and when the points form a row-major grid (a
//! tile's texel centres, rows of equal v) the batch is a grid so `Du`/`Dv`/`area` difference
//! neighbouring texels. The host's `shadermap_store` writes each lane's channel at its offset in
//! the texel (the layout of [`shadermap_layout`]); the map name is not checked, since a static
//! phase writes exactly one map (the object's).
//!
//! Spaces: "shader" and "current" are the identity (the inputs are in shader space); other
//! spaces are a runtime error.
//!
//! Textures: a phase given the scene's [`SlTextures`] ([`SlStaticPhase::with_textures`]) answers
//! `texture()` from them, one [`TextureReader`] per run; without them `texture()` is a runtime
//! error.
//!
//! `random()`: the host keeps the default seed 0, whatever the frame. A tile's content must be
//! a pure function of (producer, level, tx, ty) — tiles are kept and reused across frames — so
//! a static phase's `random()` depends on the texel (P, u, v), the call site and the draw only,
//! never on the frame.

use super::program::SlProgram;
use super::texture::{SlTextures, TextureReader};
use super::{identity_space, ChannelOffsets, SlError};
use glam::{Mat4, Vec3};
use render::shading::{ShadingError, StaticInputs, StaticPhase};
use sl::interp::{
    EnvironmentLookup, HostError, RunStats, RuntimeError, ShadingBatch, ShadingHost, TextureLookup,
    Value,
};
use sl::ir::analysis::{differences_grid, shadermap_layout};
use sl::ir::ShaderKind;
use sl::CompiledShader;
use std::sync::Arc;

/// A `shadermap_shader` with its parameter values, run by the batched interpreter.
pub struct SlStaticPhase {
    program: SlProgram,
    offsets: ChannelOffsets,
    textures: Option<Arc<SlTextures>>,
    /// Whether its IR calls no grid built-in (`Du`, `area`, `texture()`): each texel from its
    /// own inputs alone ([`StaticPhase::pointwise`]).
    pointwise: bool,
}

impl std::fmt::Debug for SlStaticPhase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SlStaticPhase({})", self.program.shader.ir.name)
    }
}

impl SlStaticPhase {
    /// Wrap `shader` (must be a `shadermap_shader` storing into one map) with parameter
    /// overrides by name; unknown names and wrong types are errors now, not at render time.
    pub fn new(shader: Arc<CompiledShader>, params: &[(&str, Value)]) -> Result<Self, SlError> {
        let program = SlProgram::new(
            shader,
            params,
            ShaderKind::ShadermapShader,
            "shadermap_shader",
        )?;
        let offsets = ChannelOffsets::of_phase(&program.shader.ir, shadermap_layout)?;
        let pointwise = !differences_grid(&program.shader.ir);
        Ok(SlStaticPhase {
            program,
            offsets,
            textures: None,
            pointwise,
        })
    }

    /// The textures it reads, if any.
    pub fn textures(&self) -> Option<&SlTextures> {
        self.textures.as_deref()
    }

    /// The same phase reading `texture()` from `textures` (the scene's search path).
    pub fn with_textures(mut self, textures: Arc<SlTextures>) -> Self {
        self.textures = Some(textures);
        self
    }

    /// The same phase with `fuel` statements per batch (a runaway loop stops with an error).
    pub fn with_fuel(mut self, fuel: u64) -> Self {
        self.program.fuel = fuel;
        self
    }

    /// The compiled shader.
    pub fn shader(&self) -> &CompiledShader {
        &self.program.shader
    }

    /// The first runtime error of an infallible [`StaticPhase::eval`] / `eval_batch` call
    /// (which wrote zeros instead), clearing it.
    pub fn take_error(&self) -> Option<RuntimeError> {
        self.program.take_error()
    }

    /// Run the shader over `xs` into `out` (point-major, channels interleaved) and return the
    /// interpreter's counters (FLOPs per evaluation).
    pub fn run(&self, xs: &[StaticInputs], out: &mut [f32]) -> Result<RunStats, RuntimeError> {
        let interp = self.program.interpreter()?;
        let mut batch = static_batch(xs);
        let mut host = StaticHost {
            offsets: &self.offsets,
            out,
            textures: self.textures.as_deref().map(SlTextures::reader),
        };
        interp.run(&mut batch, &mut host)
    }
}

impl StaticPhase for SlStaticPhase {
    fn name(&self) -> &str {
        &self.program.shader.ir.name
    }

    fn channels(&self) -> &[&'static str] {
        self.offsets.names()
    }

    fn eval(&self, x: &StaticInputs, out: &mut [f32]) {
        self.eval_batch(std::slice::from_ref(x), out);
    }

    /// Unless it differences its batch's grid (`Du`, `area`, `texture()`).
    fn pointwise(&self) -> bool {
        self.pointwise
    }

    fn eval_batch(&self, xs: &[StaticInputs], out: &mut [f32]) {
        if let Err(e) = self.run(xs, out) {
            out.fill(0.0);
            self.program.record(e);
        }
    }

    fn try_eval_batch(&self, xs: &[StaticInputs], out: &mut [f32]) -> Result<(), ShadingError> {
        self.run(xs, out).map(|_| ()).map_err(|e| {
            out.fill(0.0);
            Box::new(e) as ShadingError
        })
    }
}

/// The interpreter batch of `xs`: a grid when the points are rows of equal v of equal length.
fn static_batch(xs: &[StaticInputs]) -> ShadingBatch {
    let mut b = ShadingBatch::new(xs.len());
    for (k, x) in xs.iter().enumerate() {
        b.p[k] = x.p;
        b.n[k] = x.n;
        b.ng[k] = x.n;
        b.dpdu[k] = x.dpdu;
        b.dpdv[k] = x.dpdv;
        b.u[k] = x.u;
        b.v[k] = x.v;
        b.s[k] = x.u;
        b.t[k] = x.v;
        b.du[k] = x.du;
        b.dv[k] = x.dv;
        b.i[k] = Vec3::ZERO;
    }
    b.grid = grid_shape(xs);
    b
}

/// `(nu, nv)` when `xs` is `nv` rows of `nu ≥ 2` points, each row of one v, u increasing.
fn grid_shape(xs: &[StaticInputs]) -> Option<(usize, usize)> {
    let v0 = xs.first()?.v;
    let nu = xs.iter().take_while(|x| x.v == v0).count();
    if nu < 2 || xs.len() % nu != 0 || xs.len() / nu < 2 {
        return None;
    }
    let rows_ok = xs
        .chunks_exact(nu)
        .all(|row| row.iter().all(|x| x.v == row[0].v) && row.windows(2).all(|w| w[0].u < w[1].u));
    rows_ok.then_some((nu, xs.len() / nu))
}

/// The host of a static phase: stores into the tile being produced, reads the scene's textures.
struct StaticHost<'a> {
    offsets: &'a ChannelOffsets,
    out: &'a mut [f32],
    textures: Option<TextureReader<'a>>,
}

impl ShadingHost for StaticHost<'_> {
    fn role(&self) -> &'static str {
        "static phase"
    }

    fn shadermap_store(
        &mut self,
        lane: usize,
        _name: &str,
        channel: u32,
        values: &[f32],
    ) -> Result<(), HostError> {
        let (off, width) = self.offsets.slot(channel).ok_or_else(|| {
            HostError(format!("shadermap channel {channel} is not in the layout"))
        })?;
        let start = lane * self.offsets.floats() + off;
        let dst = self
            .out
            .get_mut(start..start + width)
            .ok_or_else(|| HostError(format!("lane {lane} is outside the tile")))?;
        for (d, v) in dst.iter_mut().zip(values) {
            *d = *v;
        }
        Ok(())
    }

    fn texture(
        &mut self,
        _: usize,
        lookup: &TextureLookup<'_>,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        let reader = self.textures.as_mut().ok_or_else(|| {
            HostError(format!(
                "texture \"{}\": a static phase without a texture path reads no textures",
                lookup.name
            ))
        })?;
        reader
            .lookup(lookup, out)
            .map_err(|e| HostError(e.to_string()))
    }

    fn environment(
        &mut self,
        _: usize,
        lookup: &EnvironmentLookup<'_>,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        let reader = self.textures.as_mut().ok_or_else(|| {
            HostError(format!(
                "environment \"{}\": a static phase without a texture path reads no maps",
                lookup.name
            ))
        })?;
        reader
            .environment(lookup, out)
            .map_err(|e| HostError(e.to_string()))
    }

    fn space_transform(&mut self, from: &str, to: &str) -> Result<Mat4, HostError> {
        identity_space(from, to, "shader", "static")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(u: f32, v: f32) -> StaticInputs {
        StaticInputs {
            u,
            v,
            ..StaticInputs::default()
        }
    }

    #[test]
    fn grids_are_inferred_only_from_rows_of_equal_v() {
        let tile: Vec<StaticInputs> = (0..2)
            .flat_map(|j| (0..4).map(move |i| at(i as f32, j as f32)))
            .collect();
        assert_eq!(grid_shape(&tile), Some((4, 2)));
        assert_eq!(grid_shape(&tile[..4]), None);
        assert_eq!(grid_shape(&[at(0.0, 0.0)]), None);
        assert_eq!(grid_shape(&tile[..6]), None);
    }
}
