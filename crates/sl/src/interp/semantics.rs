//! Rules both interpreters follow — parameter overrides by name, the FLOP cost of an operator,
//! the light cone of `illuminance`/`illuminate` — written once, outside the batched interpreter,
//! so the scalar oracle it is tested against does not borrow from the code it checks.

use glam::Vec3;

use super::{RuntimeError, Value};
use crate::compile::CompiledShader;
use crate::ir::{BinaryOp, Ty};

/// Resolves parameter overrides by name, checking types.
pub(crate) fn resolve_overrides(
    shader: &CompiledShader,
    params: &[(&str, Value)],
) -> Result<Vec<Option<Value>>, RuntimeError> {
    let ir = &shader.ir;
    let mut out = vec![None; ir.params.len()];
    for (name, v) in params {
        let idx = ir
            .params
            .iter()
            .position(|p| ir.locals.get(p.local).is_some_and(|l| l.name == *name))
            .ok_or_else(|| RuntimeError::UnknownParameter {
                shader: ir.name.clone(),
                name: (*name).to_owned(),
            })?;
        let ty = ir
            .locals
            .get(ir.params[idx].local)
            .map_or(Ty::Float, |l| l.ty);
        out[idx] = Some(v.convert(ty).ok_or_else(|| RuntimeError::ParameterType {
            shader: ir.name.clone(),
            name: (*name).to_owned(),
            expected: ty.name(),
        })?);
    }
    Ok(out)
}

/// FLOPs of a binary operation on one lane.
pub(crate) fn binary_flops(op: BinaryOp, ty: Ty) -> u64 {
    match (op, ty) {
        (BinaryOp::Dot, _) => 5,
        (BinaryOp::Cross, _) => 9,
        (BinaryOp::Mul, Ty::Matrix) => 112,
        (BinaryOp::Div, Ty::Matrix) => 250,
        (_, Ty::Matrix) => 16,
        (_, t) if t.is_triple() => 3,
        _ => 1,
    }
}

/// Cone test of illuminance/illuminate: `dir` within `angle` of `axis`.
pub(crate) fn in_cone(dir: Vec3, axis: Vec3, angle: f32) -> bool {
    let d = dir.normalize_or_zero();
    let a = axis.normalize_or_zero();
    d.dot(a) >= angle.cos() - 1e-6
}
