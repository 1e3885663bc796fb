//! Space and colour transforms of varying values whose matrix is the same for every lane: the
//! host is asked once per batch.

use super::*;

/// One value (`once`) or one per lane.
pub(super) fn lanes_of<T: Copy + Default>(v: Vec<T>, once: bool) -> Lanes<T> {
    if once {
        Lanes::U(v.first().copied().unwrap_or_default())
    } else {
        Lanes::varying(v)
    }
}

impl Run<'_, '_> {
    /// `transform("space", x)` / `transform("from", "to", x)` on varying `x`: the matrix is
    /// the same for every lane, so the host is asked once per batch instead of once per lane.
    pub(super) fn uniform_space_transform(
        &mut self,
        b: Builtin,
        regs: &[Reg],
        span: Span,
    ) -> Result<Option<Reg>, RuntimeError> {
        use crate::ir::builtin::TransformForm;
        let Builtin::Transform(kind, form) = b else {
            return Ok(None);
        };
        let (from, to, x) = match (form, regs) {
            (TransformForm::To, [Reg::S(to), Reg::V(x @ Lanes::V(_))]) => {
                ("current", to.as_str(), x)
            }
            (TransformForm::FromTo, [Reg::S(from), Reg::S(to), Reg::V(x @ Lanes::V(_))]) => {
                (from.as_str(), to.as_str(), x)
            }
            _ => return Ok(None),
        };
        let active = self.active() as u64;
        if active == 0 {
            return Ok(Some(Reg::V(x.clone())));
        }
        let m = self
            .host
            .space_transform(from, to)
            .map_err(|e| RuntimeError::Host {
                shader: self.shader.ir.name.clone(),
                location: self.shader.describe(span),
                message: e.0,
            })?;
        self.stats.flops += b.flops() * active;
        if m == Mat4::IDENTITY {
            // `transform_apply` returns its argument unchanged: share the lanes.
            return Ok(Some(Reg::V(x.clone())));
        }
        let mask = (!self.all_active()).then_some(&self.mask[..]);
        let out = x.map_active(mask, |p| {
            crate::interp::builtins::transform_apply(kind, m, p)
        });
        Ok(Some(Reg::V(out)))
    }

    /// `ctransform("to", c)` / `ctransform("from", "to", c)`: the colour spaces are named once
    /// per batch, so they are resolved once instead of once per lane.
    pub(super) fn uniform_color_transform(
        &mut self,
        b: Builtin,
        regs: &[Reg],
        span: Span,
    ) -> Result<Option<Reg>, RuntimeError> {
        use crate::stdlib::{ctransform, ColorSpace};
        let space = |name: &str| {
            ColorSpace::from_name(name).map_err(|e| self.host_error(span, e.to_string()))
        };
        let (from, to, c) = match (b, regs) {
            (Builtin::CTransformTo, [Reg::S(to), Reg::V(c)]) => (ColorSpace::Rgb, space(to)?, c),
            (Builtin::CTransformFromTo, [Reg::S(from), Reg::S(to), Reg::V(c)]) => {
                (space(from)?, space(to)?, c)
            }
            _ => return Ok(None),
        };
        self.stats.flops += b.flops() * self.active() as u64;
        let mask = (!self.all_active()).then_some(&self.mask[..]);
        Ok(Some(Reg::V(
            c.map_active(mask, |c| ctransform(from, to, c)),
        )))
    }
}
