//! Grid derivatives (Reyes style): `Du`, `Dv`, `area`, `calculatenormal` and friends by
//! differencing neighbouring lanes of a grid batch.

use super::*;

impl Run<'_, '_> {
    /// The lane next to `lane` along `axis` (0 = u, 1 = v): forward, or backward at the edge.
    pub(super) fn neighbour(&self, lane: usize, axis: usize) -> Option<usize> {
        let (nu, nv) = self.input.grid?;
        let (i, j) = (lane % nu, lane / nu);
        match axis {
            0 if nu >= 2 => Some(if i + 1 < nu { lane + 1 } else { lane - 1 }),
            1 if nv >= 2 => Some(if j + 1 < nv { lane + nu } else { lane - nu }),
            _ => None,
        }
    }

    /// `d x / d(u or v)` on every lane by differencing neighbours.
    pub(super) fn diff<T>(&self, x: &Lanes<T>, axis: usize) -> Vec<T>
    where
        T: Copy + Default + std::ops::Sub<Output = T> + std::ops::Div<f32, Output = T>,
    {
        (0..self.n)
            .map(|lane| match (x, self.neighbour(lane, axis)) {
                (Lanes::V(_), Some(o)) => {
                    let uv = if axis == 0 {
                        &self.input.u
                    } else {
                        &self.input.v
                    };
                    let dp = uv[o] - uv[lane];
                    if dp != 0.0 {
                        (x.at(o) - x.at(lane)) / dp
                    } else {
                        T::default()
                    }
                }
                _ => T::default(),
            })
            .collect()
    }

    /// Derivative built-ins over the whole batch (see the module doc of [`super`]).
    pub(super) fn grid_op(&mut self, b: Builtin, regs: &[Reg]) -> Reg {
        use crate::stdlib::{filterstep, filterwidth, filterwidthp};
        self.stats.flops += b.flops() * self.active() as u64;
        let n = self.n;
        let uniform = regs.iter().all(Reg::is_uniform);
        let zf = Lanes::U(0.0f32);
        let zv = Lanes::U(Vec3::ZERO);
        let f = |k: usize| match regs.get(k) {
            Some(Reg::F(l)) => l,
            _ => &zf,
        };
        let v = |k: usize| match regs.get(k) {
            Some(Reg::V(l)) => l,
            _ => &zv,
        };
        let (du, dv) = (&self.input.du, &self.input.dv);
        let width = |dxdu: &[f32], dxdv: &[f32]| -> Vec<f32> {
            (0..n)
                .map(|i| filterwidth(dxdu[i], dxdv[i], du[i], dv[i]))
                .collect()
        };
        let area = |dpdu: &[Vec3], dpdv: &[Vec3]| -> Vec<f32> {
            (0..n)
                .map(|i| (dpdu[i] * du[i]).cross(dpdv[i] * dv[i]).length())
                .collect()
        };
        let out = match b {
            Builtin::DuF => Reg::F(Lanes::varying(self.diff(f(0), 0))),
            Builtin::DvF => Reg::F(Lanes::varying(self.diff(f(0), 1))),
            Builtin::DuV => Reg::V(Lanes::varying(self.diff(v(0), 0))),
            Builtin::DvV => Reg::V(Lanes::varying(self.diff(v(0), 1))),
            Builtin::Deriv => {
                let (nu_, nv_) = (self.diff(f(0), 0), self.diff(f(0), 1));
                let (du_, dv_) = (self.diff(f(1), 0), self.diff(f(1), 1));
                let q = |a: f32, b: f32| if b != 0.0 { a / b } else { 0.0 };
                Reg::F(Lanes::from_iter(
                    (0..n).map(|i| q(nu_[i], du_[i]) + q(nv_[i], dv_[i])),
                ))
            }
            Builtin::DerivV => {
                let (nu_, nv_) = (self.diff(v(0), 0), self.diff(v(0), 1));
                let (du_, dv_) = (self.diff(f(1), 0), self.diff(f(1), 1));
                let q = |a: Vec3, b: f32| if b != 0.0 { a / b } else { Vec3::ZERO };
                Reg::V(Lanes::from_iter(
                    (0..n).map(|i| q(nu_[i], du_[i]) + q(nv_[i], dv_[i])),
                ))
            }
            Builtin::Area => Reg::F(Lanes::varying(area(
                &self.diff(v(0), 0),
                &self.diff(v(0), 1),
            ))),
            Builtin::CalculateNormal => {
                let (a, c) = (self.diff(v(0), 0), self.diff(v(0), 1));
                Reg::V(Lanes::varying((0..n).map(|i| a[i].cross(c[i])).collect()))
            }
            Builtin::FilterWidth => Reg::F(Lanes::varying(width(
                &self.diff(f(0), 0),
                &self.diff(f(0), 1),
            ))),
            Builtin::FilterWidthP => {
                let a = area(&self.diff(v(0), 0), &self.diff(v(0), 1));
                Reg::F(Lanes::varying(a.into_iter().map(filterwidthp).collect()))
            }
            _ => {
                // FilterStepAuto(edge, x).
                let w = width(&self.diff(f(1), 0), &self.diff(f(1), 1));
                let (e, x) = (f(0), f(1));
                Reg::F(Lanes::varying(
                    (0..n).map(|i| filterstep(e.at(i), x.at(i), w[i])).collect(),
                ))
            }
        };
        if uniform {
            // Derivatives of uniform values are zero everywhere: keep the result uniform.
            match out {
                Reg::F(l) => Reg::F(Lanes::U(l.at(0))),
                Reg::V(l) => Reg::V(Lanes::U(l.at(0))),
                other => other,
            }
        } else {
            out
        }
    }
}
