//! Per-lane implementations of the IR built-ins, shared by the batched and the scalar
//! interpreter so both compute identical values. Each built-in calls Part 1's
//! [`stdlib`](crate::stdlib) or the [`ShadingHost`].
//!
//! Invariants: arguments arrive in the kinds of the built-in's signature (verified IR
//! guarantees it; a mismatch yields zero rather than a panic); FLOPs are added to
//! [`LaneCtx::flops`] per call; host failures become `Err(message)`.

use glam::{Mat4, Vec3};

use crate::ir::builtin::{TransformForm, TransformKind};
use crate::ir::Builtin;
use crate::stdlib::{self as sl, ColorSpace, LightSample, OctaveSchedule, SplineBasis};

use super::host::{EnvironmentLookup, ShadingHost, TextureLookup, TextureWrap};

/// A borrowed argument value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Arg<'a> {
    /// float
    F(f32),
    /// triple
    V(Vec3),
    /// matrix
    M(Mat4),
    /// string
    S(&'a str),
    /// bool
    B(bool),
}

/// A built-in's result.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Out {
    /// float
    F(f32),
    /// triple
    V(Vec3),
    /// matrix
    M(Mat4),
    /// no value
    Void,
}

impl Arg<'_> {
    fn f(self) -> f32 {
        match self {
            Arg::F(x) => x,
            _ => 0.0,
        }
    }
    fn v(self) -> Vec3 {
        match self {
            Arg::V(x) => x,
            Arg::F(x) => Vec3::splat(x),
            _ => Vec3::ZERO,
        }
    }
}

fn as_str<'a>(a: Arg<'a>) -> &'a str {
    match a {
        Arg::S(s) => s,
        _ => "",
    }
}

/// What a built-in may use besides its arguments.
pub struct LaneCtx<'h> {
    /// The renderer.
    pub host: &'h mut dyn ShadingHost,
    /// Lane index in the batch.
    pub lane: usize,
    /// Surface point of the lane (for lighting built-ins).
    pub p: Vec3,
    /// Scratch for light samples (reused, no allocation per call once grown).
    pub lights: &'h mut Vec<LightSample>,
    /// FLOP counter.
    pub flops: &'h mut u64,
}

/// The component a `comp`/`setcomp` index names: the nearest of 0, 1, 2 (NaN is 0).
fn triple_index(i: f32) -> usize {
    if i >= 1.5 {
        2
    } else if i >= 0.5 {
        1
    } else {
        0
    }
}

fn set_index(mut v: Vec3, i: usize, x: f32) -> Vec3 {
    v[i.min(2)] = x;
    v
}

/// Applies a point/vector/normal transform; the identity returns `x` itself (also where `0·∞`
/// would make a matrix product NaN).
pub(crate) fn transform_apply(kind: TransformKind, m: Mat4, x: Vec3) -> Vec3 {
    if m == Mat4::IDENTITY {
        return x;
    }
    match kind {
        TransformKind::Point => m.transform_point3(x),
        TransformKind::Vector => m.transform_vector3(x),
        TransformKind::Normal => m.inverse().transpose().transform_vector3(x),
    }
}

/// A pure built-in as a plain function of its arguments, by signature (`F` float, `V` triple,
/// arguments before `to`, result after). This is the one implementation of each such built-in:
/// the scalar interpreter applies it to one lane ([`Kernel::apply`], through [`eval_lane`]), the
/// batched one runs it over whole lanes at once.
#[derive(Clone, Copy)]
pub(crate) enum Kernel {
    FtoF(fn(f32) -> f32),
    FFtoF(fn(f32, f32) -> f32),
    FFFtoF(fn(f32, f32, f32) -> f32),
    FFFFtoF(fn(f32, f32, f32, f32) -> f32),
    FtoV(fn(f32) -> Vec3),
    VtoF(fn(Vec3) -> f32),
    VtoV(fn(Vec3) -> Vec3),
    VFtoF(fn(Vec3, f32) -> f32),
    VVtoF(fn(Vec3, Vec3) -> f32),
    VVtoV(fn(Vec3, Vec3) -> Vec3),
    VVFtoV(fn(Vec3, Vec3, f32) -> Vec3),
    VFFtoV(fn(Vec3, f32, f32) -> Vec3),
    VVVtoV(fn(Vec3, Vec3, Vec3) -> Vec3),
    /// `fbm`/`turbulence(p, width, octaves, lacunarity, gain)`: its cost is per evaluated
    /// octave (`per_octave` FLOPs each, [`octave_flops`]).
    Octaves {
        f: fn(Vec3, f32, f32, f32, f32) -> f32,
        per_octave: u64,
    },
}

/// FLOPs of the octaves an `fbm`/`turbulence` call evaluates (frequency clamping included).
#[inline]
pub(crate) fn octave_flops(
    per_octave: u64,
    w: f32,
    octaves: f32,
    lacunarity: f32,
    gain: f32,
) -> u64 {
    OctaveSchedule::new(w, octaves, lacunarity, gain).count() as u64 * per_octave
}

impl Kernel {
    /// Applies the kernel to one lane's arguments, adding any data-dependent cost to `flops`.
    pub(crate) fn apply(self, a: &[Arg<'_>], flops: &mut u64) -> Out {
        let f = |i: usize| a.get(i).map_or(0.0, |x| x.f());
        let v = |i: usize| a.get(i).map_or(Vec3::ZERO, |x| x.v());
        match self {
            Kernel::FtoF(k) => Out::F(k(f(0))),
            Kernel::FFtoF(k) => Out::F(k(f(0), f(1))),
            Kernel::FFFtoF(k) => Out::F(k(f(0), f(1), f(2))),
            Kernel::FFFFtoF(k) => Out::F(k(f(0), f(1), f(2), f(3))),
            Kernel::FtoV(k) => Out::V(k(f(0))),
            Kernel::VtoF(k) => Out::F(k(v(0))),
            Kernel::VtoV(k) => Out::V(k(v(0))),
            Kernel::VFtoF(k) => Out::F(k(v(0), f(1))),
            Kernel::VVtoF(k) => Out::F(k(v(0), v(1))),
            Kernel::VVtoV(k) => Out::V(k(v(0), v(1))),
            Kernel::VVFtoV(k) => Out::V(k(v(0), v(1), f(2))),
            Kernel::VFFtoV(k) => Out::V(k(v(0), f(1), f(2))),
            Kernel::VVVtoV(k) => Out::V(k(v(0), v(1), v(2))),
            Kernel::Octaves { f: k, per_octave } => {
                *flops += octave_flops(per_octave, f(1), f(2), f(3), f(4));
                Out::F(k(v(0), f(1), f(2), f(3), f(4)))
            }
        }
    }
}

/// The kernel of a pure built-in (no host, no lights, no neighbouring lanes, a cost that does
/// not depend on the data); `None` for the others.
pub(crate) fn kernel(b: Builtin) -> Option<Kernel> {
    use Builtin as B;
    use Kernel as K;
    Some(match b {
        B::Sin => K::FtoF(f32::sin),
        B::Cos => K::FtoF(f32::cos),
        B::Tan => K::FtoF(f32::tan),
        B::Asin => K::FtoF(f32::asin),
        B::Acos => K::FtoF(f32::acos),
        B::Atan => K::FtoF(f32::atan),
        B::Atan2 => K::FFtoF(f32::atan2),
        B::Sqrt => K::FtoF(f32::sqrt),
        B::InverseSqrt => K::FtoF(sl::inversesqrt),
        B::Exp => K::FtoF(f32::exp),
        B::Log => K::FtoF(f32::ln),
        B::LogBase => K::FFtoF(|x, base| x.ln() / base.ln()),
        B::Pow => K::FFtoF(f32::powf),
        B::Abs => K::FtoF(f32::abs),
        B::Floor => K::FtoF(f32::floor),
        B::Ceil => K::FtoF(f32::ceil),
        B::Round => K::FtoF(f32::round),
        B::Sign => K::FtoF(sl::sign),
        B::Radians => K::FtoF(sl::radians),
        B::Degrees => K::FtoF(sl::degrees),
        B::Mod => K::FFtoF(sl::rmod),
        B::Min => K::FFtoF(f32::min),
        B::Max => K::FFtoF(f32::max),
        B::Clamp => K::FFFtoF(sl::clamp),
        B::Mix => K::FFFtoF(sl::mix),
        B::Step => K::FFtoF(sl::step),
        B::Smoothstep => K::FFFtoF(sl::smoothstep),
        B::Boxstep => K::FFFtoF(sl::boxstep),
        B::MinV => K::VVtoV(Vec3::min),
        B::MaxV => K::VVtoV(Vec3::max),
        B::ClampV => K::VVVtoV(sl::clamp_vec3),
        B::MixV => K::VVFtoV(sl::mix_vec3),
        B::Length => K::VtoF(Vec3::length),
        B::Normalize => K::VtoV(Vec3::normalize_or_zero),
        B::Distance => K::VVtoF(Vec3::distance),
        B::XComp => K::VtoF(|v| v.x),
        B::YComp => K::VtoF(|v| v.y),
        B::ZComp => K::VtoF(|v| v.z),
        B::Comp => K::VFtoF(|v, i| v[triple_index(i)]),
        B::SetComp => K::VFFtoV(|v, i, x| set_index(v, triple_index(i), x)),
        B::Faceforward => K::VVVtoV(sl::faceforward),
        B::Reflect => K::VVtoV(sl::reflect),
        B::Refract => K::VVFtoV(sl::refract),
        B::Noise1 => K::FtoF(sl::noise1),
        B::Noise2 => K::FFtoF(sl::noise2),
        B::Noise3 => K::VtoF(sl::noise3),
        B::Noise1V => K::FtoV(|x| sl::vnoise3(Vec3::new(x, 0.0, 0.0))),
        B::Noise3V => K::VtoV(sl::vnoise3),
        B::SNoise3 => K::VtoF(sl::snoise3),
        B::PNoise1 => K::FFtoF(sl::pnoise1),
        B::PNoise3 => K::VVtoF(sl::pnoise3),
        B::CellNoise1 => K::FtoF(sl::cellnoise1),
        B::CellNoise2 => K::FFtoF(sl::cellnoise2),
        B::CellNoise3 => K::VtoF(sl::cellnoise3),
        B::CellNoise3V => K::VtoV(sl::vcellnoise3),
        B::FilterStep => K::FFFtoF(sl::filterstep),
        B::FilteredSnoise => K::VFtoF(sl::filteredsnoise),
        B::FilteredPulseTrain => K::FFFFtoF(sl::filteredpulsetrain),
        B::SincBox => K::FtoF(sl::sincbox),
        B::Fbm | B::Turbulence => K::Octaves {
            f: if b == B::Fbm { sl::fbm } else { sl::turbulence },
            per_octave: b.flops_per_unit(),
        },
        _ => return None,
    })
}

/// Evaluates one built-in for one lane.
pub fn eval_lane(b: Builtin, a: &[Arg<'_>], ctx: &mut LaneCtx<'_>) -> Result<Out, String> {
    *ctx.flops += b.flops();
    let f = |i: usize| a.get(i).map_or(0.0, |x| x.f());
    let v = |i: usize| a.get(i).map_or(Vec3::ZERO, |x| x.v());
    let s = |i: usize| a.get(i).map_or("", |x| as_str(*x));
    let m = |i: usize| match a.get(i) {
        Some(Arg::M(m)) => *m,
        Some(Arg::F(x)) => Mat4::IDENTITY * *x,
        _ => Mat4::IDENTITY,
    };
    use Builtin as B;
    if let Some(k) = kernel(b) {
        return Ok(k.apply(a, ctx.flops));
    }
    Ok(match b {
        B::Fresnel | B::FresnelRt => {
            // Outputs are produced by `eval_fresnel`; as a value it has none.
            Out::Void
        }
        B::Transform(kind, form) => {
            let (m, x) = match form {
                TransformForm::To => (
                    ctx.host.space_transform("current", s(0)).map_err(|e| e.0)?,
                    v(1),
                ),
                TransformForm::FromTo => {
                    (ctx.host.space_transform(s(0), s(1)).map_err(|e| e.0)?, v(2))
                }
                TransformForm::Matrix => match a.first() {
                    Some(Arg::M(m)) => (*m, v(1)),
                    _ => (Mat4::IDENTITY, v(1)),
                },
            };
            Out::V(transform_apply(kind, m, x))
        }
        B::Determinant => Out::F(m(0).determinant()),
        B::Translate => Out::M(m(0) * Mat4::from_translation(v(1))),
        B::Rotate => Out::M(m(0) * Mat4::from_axis_angle(v(2).normalize_or_zero(), f(1))),
        B::RotatePoint => {
            // A degenerate axis (P0 = P1) leaves the point where it is.
            let (q, p0, axis) = (v(0), v(2), (v(3) - v(2)).normalize_or_zero());
            if axis == Vec3::ZERO {
                Out::V(q)
            } else {
                Out::V(p0 + glam::Quat::from_axis_angle(axis, f(1)) * (q - p0))
            }
        }
        B::Scale => Out::M(m(0) * Mat4::from_scale(v(1))),
        B::MatrixComp => {
            // RSL comp(m, row, column) of the row-major matrix; glam stores it transposed.
            let (r, c) = (f(1), f(2));
            let idx = |x: f32| (x.max(0.0) as usize).min(3);
            Out::F(m(0).col(idx(r))[idx(c)])
        }
        B::MatrixInSpace => {
            // RSL: p·M in `space`, then to current; glam column form: S · M.
            let to_current = ctx.host.space_transform(s(0), "current").map_err(|e| e.0)?;
            Out::M(to_current * m(1))
        }
        B::CTransformTo => {
            let to = ColorSpace::from_name(s(0)).map_err(|e| e.to_string())?;
            Out::V(sl::ctransform(ColorSpace::Rgb, to, v(1)))
        }
        B::CTransformFromTo => {
            let from = ColorSpace::from_name(s(0)).map_err(|e| e.to_string())?;
            let to = ColorSpace::from_name(s(1)).map_err(|e| e.to_string())?;
            Out::V(sl::ctransform(from, to, v(2)))
        }
        B::Spline {
            basis,
            knots,
            triple,
        } => spline(basis, usize::from(knots), triple, a)?,
        B::DuF
        | B::DuV
        | B::DvF
        | B::DvV
        | B::Deriv
        | B::DerivV
        | B::Area
        | B::CalculateNormal
        | B::FilterWidth
        | B::FilterWidthP
        | B::FilterStepAuto => {
            return Err(format!(
                "{b:?} needs neighbouring lanes: derivatives are only available in the batched interpreter"
            ))
        }
        B::SpecularBrdf => {
            let (n, view) = (v(1).normalize_or_zero(), v(2).normalize_or_zero());
            Out::V(Vec3::splat(sl::specular_term(v(0), n, view, sl::specular_exponent(f(3)))))
        }
        B::Random | B::RandomV => {
            let seed = ctx.host.random_seed();
            let key = [v(0).x, v(0).y, v(0).z, f(1), f(2), f(3), f(4)].map(f32::to_bits);
            let r = |salt: u32| sl::hash_unit(&key, seed ^ salt);
            if b == B::Random {
                Out::F(r(0))
            } else {
                Out::V(Vec3::new(r(0), r(0x9e37_79b9), r(0x7f4a_7c15)))
            }
        }
        B::Ambient | B::Diffuse | B::Specular | B::Phong => {
            ctx.lights.clear();
            let p = ctx.p;
            ctx.host.light_samples(ctx.lane, p, None, ctx.lights);
            let n = ctx.lights.iter().filter(|l| !l.ambient).count() as u64;
            *ctx.flops += n * b.flops_per_unit();
            Out::V(match b {
                B::Ambient => sl::ambient(ctx.lights),
                B::Diffuse => sl::diffuse(ctx.lights, v(0)),
                B::Specular => sl::specular(ctx.lights, v(0), v(1), f(2)),
                _ => sl::phong(ctx.lights, v(0), v(1), f(2)),
            })
        }
        B::Shadermap | B::ShadermapV => {
            let channel = channel_index(f(1), "shadermap")?;
            let mut out = [0.0f32; 3];
            let n = if b == B::Shadermap { 1 } else { 3 };
            ctx.host
                .shadermap(ctx.lane, s(0), channel, &mut out[..n])
                .map_err(|e| e.0)?;
            if n == 1 {
                Out::F(out[0])
            } else {
                Out::V(Vec3::from_array(out))
            }
        }
        B::ShadermapStore | B::ShadermapStoreV => {
            let channel = channel_index(f(1), "shadermap")?;
            let r = if b == B::ShadermapStore {
                ctx.host.shadermap_store(ctx.lane, s(0), channel, &[f(2)])
            } else {
                ctx.host
                    .shadermap_store(ctx.lane, s(0), channel, &v(2).to_array())
            };
            r.map_err(|e| e.0)?;
            Out::Void
        }
        // Pure built-ins: answered by `kernel` above.
        B::Sin | B::Cos | B::Tan | B::Asin | B::Acos | B::Atan | B::Atan2 | B::Sqrt
        | B::InverseSqrt | B::Exp | B::Log | B::LogBase | B::Pow | B::Abs | B::Floor
        | B::Ceil | B::Round | B::Sign | B::Radians | B::Degrees | B::Mod | B::Min | B::Max
        | B::Clamp | B::Mix | B::Step | B::Smoothstep | B::Boxstep | B::MinV | B::MaxV
        | B::ClampV | B::MixV | B::Length | B::Normalize | B::Distance | B::XComp | B::YComp
        | B::ZComp | B::Comp | B::SetComp | B::Faceforward | B::Reflect | B::Refract
        | B::Noise1 | B::Noise2 | B::Noise3 | B::Noise1V | B::Noise3V | B::SNoise3
        | B::PNoise1 | B::PNoise3 | B::CellNoise1 | B::CellNoise2 | B::CellNoise3
        | B::CellNoise3V | B::FilterStep | B::FilteredSnoise | B::FilteredPulseTrain | B::Fbm
        | B::Turbulence | B::SincBox => Out::Void,
        B::Texture | B::TextureV => {
            let wrap = |k: usize| {
                TextureWrap::from_name(s(k)).ok_or_else(|| format!("unknown wrap mode \"{}\"", s(k)))
            };
            let lookup = TextureLookup {
                name: s(0),
                channel: channel_index(f(1), "texture")?,
                wrap: [wrap(2)?, wrap(3)?],
                st: [f(4), f(5)],
                along_u: [f(6), f(7)],
                along_v: [f(8), f(9)],
            };
            let mut out = [0.0f32; 3];
            let n = if b == B::Texture { 1 } else { 3 };
            ctx.host
                .texture(ctx.lane, &lookup, &mut out[..n])
                .map_err(|e| e.0)?;
            floats_out(&out, n)
        }
        B::Environment | B::EnvironmentV => {
            let lookup = EnvironmentLookup {
                name: s(0),
                channel: channel_index(f(1), "environment")?,
                dir: v(2),
                along_u: v(3),
                along_v: v(4),
            };
            let mut out = [0.0f32; 3];
            let n = if b == B::Environment { 1 } else { 3 };
            ctx.host
                .environment(ctx.lane, &lookup, &mut out[..n])
                .map_err(|e| e.0)?;
            floats_out(&out, n)
        }
        B::Match => {
            let re = regex::Regex::new(s(0))
                .map_err(|e| format!("match(): bad regular expression \"{}\": {e}", s(0)))?;
            Out::F(if re.is_match(s(1)) { 1.0 } else { 0.0 })
        }
    })
}

/// A host lookup's `n` values (1: a float, 3: a colour) as a result.
fn floats_out(out: &[f32; 3], n: usize) -> Out {
    if n == 1 {
        Out::F(out[0])
    } else {
        Out::V(Vec3::from_array(*out))
    }
}

/// A channel argument of a `what` (shadermap, texture) call as an index.
pub(crate) fn channel_index(c: f32, what: &str) -> Result<u32, String> {
    if c >= 0.0 && c.fract() == 0.0 && c < 65536.0 {
        Ok(c as u32)
    } else {
        Err(format!("{what} channel {c} is not a non-negative integer"))
    }
}

fn spline(basis: SplineBasis, knots: usize, triple: bool, a: &[Arg<'_>]) -> Result<Out, String> {
    let x = a.first().map_or(0.0, |x| x.f());
    let ks = a.get(1..1 + knots).unwrap_or(&[]);
    // Select the span here and evaluate its four-knot window (one span, so the window's
    // parameter is the local one): no buffer of all knots is needed.
    let spans = basis.spans(ks.len()).map_err(|e| e.to_string())?;
    let xc = if x > 0.0 { x.min(1.0) } else { 0.0 };
    let scaled = xc * spans as f32;
    let span = (scaled as usize).min(spans - 1);
    let local = scaled - span as f32;
    let start = span * basis.step();
    let window = ks
        .get(start..start + 4)
        .ok_or("spline window out of range")?;
    if triple {
        let k = [window[0].v(), window[1].v(), window[2].v(), window[3].v()];
        sl::spline(basis, local, &k)
            .map(Out::V)
            .map_err(|e| e.to_string())
    } else {
        let k = [window[0].f(), window[1].f(), window[2].f(), window[3].f()];
        sl::spline(basis, local, &k)
            .map(Out::F)
            .map_err(|e| e.to_string())
    }
}

/// `fresnel(I, N, eta)` outputs `[Kr, Kt, R, T]`.
pub fn eval_fresnel(a: &[Arg<'_>], flops: &mut u64) -> [Out; 4] {
    *flops += Builtin::Fresnel.flops();
    let i = a.first().map_or(Vec3::ZERO, |x| x.v());
    let n = a.get(1).map_or(Vec3::ZERO, |x| x.v());
    let eta = a.get(2).map_or(1.0, |x| x.f());
    let r = sl::fresnel(i, n, eta);
    [Out::F(r.kr), Out::F(r.kt), Out::V(r.r), Out::V(r.t)]
}

#[cfg(test)]
mod tests {
    use super::triple_index;

    #[test]
    fn comp_indices_name_the_nearest_component() {
        assert_eq!(triple_index(0.0), 0);
        assert_eq!(triple_index(1.0), 1);
        assert_eq!(triple_index(2.0), 2);
        assert_eq!(triple_index(0.9), 1);
        assert_eq!(triple_index(-3.0), 0);
        assert_eq!(triple_index(7.0), 2);
        assert_eq!(triple_index(f32::NAN), 0);
    }
}
