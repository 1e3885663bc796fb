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

use super::host::{ShadingHost, TextureLookup, TextureWrap};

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

fn triple_index(i: f32) -> usize {
    if i >= 1.5 {
        if i >= 2.5 {
            2
        } else {
            1
        }
    } else {
        0
    }
}

fn set_index(mut v: Vec3, i: usize, x: f32) -> Vec3 {
    v[i.min(2)] = x;
    v
}

/// Applies a point/vector/normal transform.
pub(crate) fn transform_apply(kind: TransformKind, m: Mat4, x: Vec3) -> Vec3 {
    match kind {
        TransformKind::Point => m.transform_point3(x),
        TransformKind::Vector => m.transform_vector3(x),
        TransformKind::Normal => m.inverse().transpose().transform_vector3(x),
    }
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
    Ok(match b {
        B::Sin => Out::F(f(0).sin()),
        B::Cos => Out::F(f(0).cos()),
        B::Tan => Out::F(f(0).tan()),
        B::Asin => Out::F(f(0).asin()),
        B::Acos => Out::F(f(0).acos()),
        B::Atan => Out::F(f(0).atan()),
        B::Atan2 => Out::F(f(0).atan2(f(1))),
        B::Sqrt => Out::F(f(0).sqrt()),
        B::InverseSqrt => Out::F(sl::inversesqrt(f(0))),
        B::Exp => Out::F(f(0).exp()),
        B::Log => Out::F(f(0).ln()),
        B::LogBase => Out::F(f(0).ln() / f(1).ln()),
        B::Pow => Out::F(f(0).powf(f(1))),
        B::Abs => Out::F(f(0).abs()),
        B::Floor => Out::F(f(0).floor()),
        B::Ceil => Out::F(f(0).ceil()),
        B::Round => Out::F(f(0).round()),
        B::Sign => Out::F(sl::sign(f(0))),
        B::Radians => Out::F(sl::radians(f(0))),
        B::Degrees => Out::F(sl::degrees(f(0))),
        B::Mod => Out::F(sl::rmod(f(0), f(1))),
        B::Min => Out::F(f(0).min(f(1))),
        B::Max => Out::F(f(0).max(f(1))),
        B::Clamp => Out::F(sl::clamp(f(0), f(1), f(2))),
        B::Mix => Out::F(sl::mix(f(0), f(1), f(2))),
        B::Step => Out::F(sl::step(f(0), f(1))),
        B::Smoothstep => Out::F(sl::smoothstep(f(0), f(1), f(2))),
        B::Boxstep => Out::F(sl::boxstep(f(0), f(1), f(2))),
        B::MinV => Out::V(v(0).min(v(1))),
        B::MaxV => Out::V(v(0).max(v(1))),
        B::ClampV => Out::V(sl::clamp_vec3(v(0), v(1), v(2))),
        B::MixV => Out::V(sl::mix_vec3(v(0), v(1), f(2))),
        B::Length => Out::F(v(0).length()),
        B::Normalize => Out::V(v(0).normalize_or_zero()),
        B::Distance => Out::F(v(0).distance(v(1))),
        B::XComp => Out::F(v(0).x),
        B::YComp => Out::F(v(0).y),
        B::ZComp => Out::F(v(0).z),
        B::Comp => Out::F(v(0)[triple_index(f(1))]),
        B::SetComp => Out::V(set_index(v(0), triple_index(f(1)), f(2))),
        B::Faceforward => Out::V(sl::faceforward(v(0), v(1), v(2))),
        B::Reflect => Out::V(sl::reflect(v(0), v(1))),
        B::Refract => Out::V(sl::refract(v(0), v(1), f(2))),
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
        B::Noise1 => Out::F(sl::noise1(f(0))),
        B::Noise2 => Out::F(sl::noise2(f(0), f(1))),
        B::Noise3 => Out::F(sl::noise3(v(0))),
        B::Noise1V => Out::V(sl::vnoise3(Vec3::new(f(0), 0.0, 0.0))),
        B::Noise3V => Out::V(sl::vnoise3(v(0))),
        B::SNoise3 => Out::F(sl::snoise3(v(0))),
        B::PNoise1 => Out::F(sl::pnoise1(f(0), f(1))),
        B::PNoise3 => Out::F(sl::pnoise3(v(0), v(1))),
        B::CellNoise1 => Out::F(sl::cellnoise1(f(0))),
        B::CellNoise2 => Out::F(sl::cellnoise2(f(0), f(1))),
        B::CellNoise3 => Out::F(sl::cellnoise3(v(0))),
        B::CellNoise3V => Out::V(sl::vcellnoise3(v(0))),
        B::FilterStep => Out::F(sl::filterstep(f(0), f(1), f(2))),
        B::FilteredSnoise => Out::F(sl::filteredsnoise(v(0), f(1))),
        B::Fbm | B::Turbulence => {
            let octaves = OctaveSchedule::new(f(1), f(2), f(3), f(4)).count() as u64;
            *ctx.flops += octaves * b.flops_per_unit();
            if b == B::Fbm {
                Out::F(sl::fbm(v(0), f(1), f(2), f(3), f(4)))
            } else {
                Out::F(sl::turbulence(v(0), f(1), f(2), f(3), f(4)))
            }
        }
        B::FilteredPulseTrain => Out::F(sl::filteredpulsetrain(f(0), f(1), f(2), f(3))),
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
        | B::Area
        | B::CalculateNormal
        | B::FilterWidth
        | B::FilterWidthP
        | B::FilterStepAuto => {
            return Err(format!(
                "{b:?} needs neighbouring lanes: derivatives are only available in the batched interpreter"
            ))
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
            if n == 1 {
                Out::F(out[0])
            } else {
                Out::V(Vec3::from_array(out))
            }
        }
    })
}

/// A channel argument of a `what` (shadermap, texture) call as an index.
fn channel_index(c: f32, what: &str) -> Result<u32, String> {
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
