//! Interpreters for the IR: a batched SoA interpreter ([`batch`]) for production use and a
//! scalar reference interpreter ([`scalar`]) used only as a test oracle; both call the same
//! per-lane built-in implementations ([`builtins`]) and the renderer through [`ShadingHost`].
//!
//! A [`ShadingBatch`] holds the shader globals of `len` shading points (one *lane* each) as
//! arrays, and receives the outputs (Ci, Oi; P, N for displacement; Cl, Ol, L for lights).
//!
//! Derivative semantics (`Du`, `Dv`, `Deriv`, `area`, `calculatenormal`, `filterwidth`,
//! `filterwidthp`, two-argument `filterstep`): *grid differencing* over the batch, as in Reyes.
//! A batch may declare itself a `nu × nv` grid of lanes ([`ShadingBatch::grid`], lane
//! `j·nu + i`, u varying fastest) — a shadermap tile is exactly that, with `du`, `dv` the texel
//! spacing. `Du(x)` at lane (i, j) is `(x[i+1, j] − x[i, j]) / (u[i+1, j] − u[i, j])` (backward
//! difference in the last column), `Dv` likewise along rows; differences use the current values
//! of *all* lanes, also those masked off by divergent control flow (Reyes semantics). Without a
//! grid, or along an axis of one lane, derivatives are 0 (so `filterwidth` is its 1e-6 floor).
//! Only the batched interpreter can difference lanes; the scalar oracle reports an error.
//!
//! Array indices are floats; `a[x]` reads element `⌊x⌋`, and an index whose floor is outside
//! the array (or NaN) on an active lane is [`RuntimeError::IndexOutOfRange`] at that source line.
//!
//! Invariants: running verified IR never panics; a runaway loop ends with
//! [`RuntimeError::OutOfFuel`] naming the shader and source line; FLOPs are counted per active
//! lane, so [`RunStats::flops_per_evaluation`] is the average cost of one shading point.

pub mod batch;
pub mod builtins;
pub mod host;
pub mod lanes;
pub mod light;
pub mod scalar;
pub(crate) mod semantics;

use glam::{Mat4, Vec3};
use thiserror::Error;

pub use batch::BatchInterpreter;
pub use host::{
    EnvironmentLookup, HostError, ShadingHost, StandardHost, TextureLookup, TextureWrap,
};
pub use scalar::ScalarInterpreter;

use crate::ir::{Global, Ty};
use crate::stdlib::LightSample;

/// The element `a[x]` of an array of `len` reads: `⌊x⌋`, if inside the array.
pub(crate) fn array_element(x: f32, len: usize) -> Option<usize> {
    let k = x.floor();
    (k >= 0.0 && k < len as f32).then_some(k as usize)
}

/// Default fuel: statements (and loop iterations) one run may execute.
pub const DEFAULT_FUEL: u64 = 1_000_000;

/// A uniform value (parameter overrides, scalar interpreter).
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// float
    Float(f32),
    /// any triple
    Triple(Vec3),
    /// matrix
    Matrix(Mat4),
    /// string
    Str(String),
    /// bool (conditions only)
    Bool(bool),
}

impl Value {
    /// The zero value of a type.
    pub fn zero(ty: Ty) -> Value {
        match ty {
            Ty::Float => Value::Float(0.0),
            Ty::Color | Ty::Point | Ty::Vector | Ty::Normal => Value::Triple(Vec3::ZERO),
            Ty::Matrix => Value::Matrix(Mat4::ZERO),
            Ty::String => Value::Str(String::new()),
            Ty::Bool => Value::Bool(false),
        }
    }

    /// Converts a parameter override to `ty` (floats widen to triples and matrices).
    pub fn convert(&self, ty: Ty) -> Option<Value> {
        Some(match (self, ty) {
            (Value::Float(f), Ty::Float) => Value::Float(*f),
            (Value::Float(f), t) if t.is_triple() => Value::Triple(Vec3::splat(*f)),
            (Value::Float(f), Ty::Matrix) => Value::Matrix(Mat4::IDENTITY * *f),
            (Value::Triple(v), t) if t.is_triple() => Value::Triple(*v),
            (Value::Matrix(m), Ty::Matrix) => Value::Matrix(*m),
            (Value::Str(s), Ty::String) => Value::Str(s.clone()),
            _ => return None,
        })
    }
}

/// Why a run failed.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum RuntimeError {
    /// The fuel ran out (a runaway loop).
    #[error("shader `{shader}` ran out of fuel at {location} (runaway loop?)")]
    OutOfFuel {
        /// Shader name.
        shader: String,
        /// `file:line:col` of the statement being executed.
        location: String,
    },
    /// An array index outside the array on some active lane.
    #[error("shader `{shader}` at {location}: array index {index} is outside 0..{len}")]
    IndexOutOfRange {
        /// Shader name.
        shader: String,
        /// `file:line:col` of the indexing expression or statement.
        location: String,
        /// The index (a float in RSL; its floor must lie in `0..len`).
        index: f32,
        /// Array length.
        len: usize,
    },
    /// The host failed a request.
    #[error("shader `{shader}` at {location}: {message}")]
    Host {
        /// Shader name.
        shader: String,
        /// `file:line:col`.
        location: String,
        /// Host message.
        message: String,
    },
    /// A parameter override names no parameter.
    #[error("shader `{shader}` has no parameter `{name}`")]
    UnknownParameter {
        /// Shader name.
        shader: String,
        /// Override name.
        name: String,
    },
    /// A parameter override has the wrong type.
    #[error("parameter `{name}` of shader `{shader}` is a {expected}")]
    ParameterType {
        /// Shader name.
        shader: String,
        /// Parameter.
        name: String,
        /// Its type.
        expected: &'static str,
    },
    /// The batch arrays do not all have `len` entries.
    #[error("batch array `{field}` has {got} entries, expected {expected}")]
    BatchShape {
        /// Offending global.
        field: &'static str,
        /// Entries present.
        got: usize,
        /// Batch length.
        expected: usize,
    },
}

/// Counters of one run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunStats {
    /// Shading points evaluated.
    pub evaluations: u64,
    /// Floating-point operations over all lanes (estimates for built-ins).
    pub flops: u64,
    /// Statements executed (per batch, not per lane).
    pub statements: u64,
}

impl RunStats {
    /// Average FLOPs of one shading point.
    pub fn flops_per_evaluation(&self) -> f64 {
        if self.evaluations == 0 {
            0.0
        } else {
            self.flops as f64 / self.evaluations as f64
        }
    }
}

/// The globals of `len` shading points, and the outputs written back.
#[derive(Clone, Debug, PartialEq)]
#[allow(missing_docs)]
pub struct ShadingBatch {
    pub len: usize,
    pub p: Vec<Vec3>,
    pub n: Vec<Vec3>,
    pub ng: Vec<Vec3>,
    pub i: Vec<Vec3>,
    pub dpdu: Vec<Vec3>,
    pub dpdv: Vec<Vec3>,
    pub cs: Vec<Vec3>,
    pub os: Vec<Vec3>,
    pub ci: Vec<Vec3>,
    pub oi: Vec<Vec3>,
    pub l: Vec<Vec3>,
    pub cl: Vec<Vec3>,
    pub ol: Vec<Vec3>,
    pub ps: Vec<Vec3>,
    pub s: Vec<f32>,
    pub t: Vec<f32>,
    pub u: Vec<f32>,
    pub v: Vec<f32>,
    pub du: Vec<f32>,
    pub dv: Vec<f32>,
    /// `Some((nu, nv))` when the lanes form a grid (`nu·nv == len`, lane `j·nu + i`):
    /// enables derivatives.
    pub grid: Option<(usize, usize)>,
    /// Eye position (uniform).
    pub e: Vec3,
    /// Shutter time (uniform).
    pub time: f32,
}

impl ShadingBatch {
    /// A batch of `len` points at the origin facing +z, Cs = Os = 1, everything else 0.
    pub fn new(len: usize) -> Self {
        let z = vec![Vec3::ZERO; len];
        let f = vec![0.0; len];
        Self {
            len,
            p: z.clone(),
            n: vec![Vec3::Z; len],
            ng: vec![Vec3::Z; len],
            i: vec![-Vec3::Z; len],
            dpdu: vec![Vec3::X; len],
            dpdv: vec![Vec3::Y; len],
            cs: vec![Vec3::ONE; len],
            os: vec![Vec3::ONE; len],
            ci: z.clone(),
            oi: z.clone(),
            l: z.clone(),
            cl: z.clone(),
            ol: z.clone(),
            ps: z,
            s: f.clone(),
            t: f.clone(),
            u: f.clone(),
            v: f.clone(),
            du: f.clone(),
            dv: f,
            grid: None,
            e: Vec3::ZERO,
            time: 0.0,
        }
    }

    /// The array of a triple global.
    pub fn triple(&self, g: Global) -> Option<&Vec<Vec3>> {
        Some(match g {
            Global::P => &self.p,
            Global::N => &self.n,
            Global::Ng => &self.ng,
            Global::I => &self.i,
            Global::DPdu => &self.dpdu,
            Global::DPdv => &self.dpdv,
            Global::Cs => &self.cs,
            Global::Os => &self.os,
            Global::Ci => &self.ci,
            Global::Oi => &self.oi,
            Global::L => &self.l,
            Global::Cl => &self.cl,
            Global::Ol => &self.ol,
            Global::Ps => &self.ps,
            _ => return None,
        })
    }

    /// Mutable array of a triple global.
    pub fn triple_mut(&mut self, g: Global) -> Option<&mut Vec<Vec3>> {
        Some(match g {
            Global::P => &mut self.p,
            Global::N => &mut self.n,
            Global::Ng => &mut self.ng,
            Global::I => &mut self.i,
            Global::DPdu => &mut self.dpdu,
            Global::DPdv => &mut self.dpdv,
            Global::Cs => &mut self.cs,
            Global::Os => &mut self.os,
            Global::Ci => &mut self.ci,
            Global::Oi => &mut self.oi,
            Global::L => &mut self.l,
            Global::Cl => &mut self.cl,
            Global::Ol => &mut self.ol,
            Global::Ps => &mut self.ps,
            _ => return None,
        })
    }

    /// The array of a float global (`time` is uniform: see the field).
    pub fn float(&self, g: Global) -> Option<&Vec<f32>> {
        Some(match g {
            Global::S => &self.s,
            Global::T => &self.t,
            Global::U => &self.u,
            Global::V => &self.v,
            Global::Du => &self.du,
            Global::Dv => &self.dv,
            _ => return None,
        })
    }

    /// A grid batch of `nu × nv` lanes with u, v at texel centres `((i+½)/nu, (j+½)/nv)`,
    /// `du = 1/nu`, `dv = 1/nv`, and `s = u`, `t = v` (the layout of a shadermap tile spanning
    /// the unit square; callers offset and scale for a real tile).
    pub fn grid(nu: usize, nv: usize) -> Self {
        let mut b = Self::new(nu * nv);
        b.grid = Some((nu, nv));
        for j in 0..nv {
            for i in 0..nu {
                let k = j * nu + i;
                b.u[k] = (i as f32 + 0.5) / nu as f32;
                b.v[k] = (j as f32 + 0.5) / nv as f32;
                b.du[k] = 1.0 / nu as f32;
                b.dv[k] = 1.0 / nv as f32;
                b.s[k] = b.u[k];
                b.t[k] = b.v[k];
            }
        }
        b
    }

    /// Checks that every array has `len` entries (and the grid, if any, `len` lanes).
    pub fn check(&self) -> Result<(), RuntimeError> {
        if let Some((nu, nv)) = self.grid {
            if nu.checked_mul(nv) != Some(self.len) {
                return Err(RuntimeError::BatchShape {
                    field: "grid",
                    got: nu.saturating_mul(nv),
                    expected: self.len,
                });
            }
        }
        for g in Global::ALL {
            let got = self
                .triple(g)
                .map(Vec::len)
                .or_else(|| self.float(g).map(Vec::len));
            if let Some(got) = got {
                if got != self.len {
                    return Err(RuntimeError::BatchShape {
                        field: g.name(),
                        got,
                        expected: self.len,
                    });
                }
            }
        }
        Ok(())
    }

    /// After running a light shader: the sample it produced for `lane` (`L` points from the
    /// light to the surface in RSL, so the sample's `l` is `−L`). `ambient` for light shaders
    /// without `illuminate`/`solar`.
    pub fn light_sample(&self, lane: usize, ambient: bool) -> Option<LightSample> {
        Some(LightSample {
            cl: *self.cl.get(lane)?,
            l: -*self.l.get(lane)?,
            ambient,
        })
    }
}
