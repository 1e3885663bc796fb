//! Running light shaders: a compiled `light` shader evaluated at surface points yields the
//! [`LightSample`]s that surface shaders' `illuminance`, `diffuse` and `specular` consume — the
//! same type the stdlib's standard lights produce, so a renderer can mix both.
//!
//! Conventions: `Ps` (and `P`) of the light shader are the surface points; RSL's `L` inside a
//! light shader points from the light to the surface, so the sample's `l` is `−L`; a light
//! shader with no `illuminate`/`solar` statement is ambient.
//!
//! Invariant: one sample per point, in point order; runtime failures are typed errors.

use glam::Vec3;

use crate::ir::ShaderKind;
use crate::ir::{Block, Shader, Stmt};
use crate::stdlib::LightSample;

use super::host::ShadingHost;
use super::{BatchInterpreter, RuntimeError, ShadingBatch};

/// Whether a light shader never emits from a position or direction (ambient light).
pub fn is_ambient(shader: &Shader) -> bool {
    fn emits(b: &Block) -> bool {
        b.iter().any(|s| match &s.kind {
            Stmt::Illuminate { .. } | Stmt::Solar { .. } => true,
            Stmt::If { accept, reject, .. } => emits(accept) || emits(reject),
            Stmt::Loop {
                header, body, step, ..
            } => emits(header) || emits(body) || emits(step),
            Stmt::Scope(b) | Stmt::Illuminance { body: b, .. } => emits(b),
            _ => false,
        })
    }
    shader.kind == ShaderKind::Light && !emits(&shader.body)
}

/// Evaluates a light shader at `points`, one sample each.
pub fn light_samples(
    interp: &BatchInterpreter<'_>,
    points: &[Vec3],
    host: &mut dyn ShadingHost,
) -> Result<Vec<LightSample>, RuntimeError> {
    let mut batch = ShadingBatch::new(points.len());
    batch.ps = points.to_vec();
    batch.p = points.to_vec();
    batch.cl = vec![Vec3::ZERO; points.len()];
    interp.run(&mut batch, host)?;
    let ambient = is_ambient(&interp.shader().ir);
    Ok((0..points.len())
        .filter_map(|i| batch.light_sample(i, ambient))
        .collect())
}
