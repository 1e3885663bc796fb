//! Built-in functions of the IR: the enum the interpreters dispatch on, the overload table the
//! front end resolves calls against, and per-built-in properties (FLOP cost, availability in
//! the static phase, results that are always varying).
//!
//! Each [`Signature`] names one overload: parameter kinds, result kind and the [`Builtin`] it
//! lowers to. Return-type-polymorphic RSL functions (`noise`, `shadermap`, `texture`,
//! `cellnoise`) have a float overload and a triple overload; a type cast in the source
//! (`color noise(P)`) selects the triple one.
//!
//! FLOP costs are estimates per lane in the spirit of the paper's Table 2 (one per arithmetic
//! operation on a float, noise ≈ 50, one light ≈ 15 for diffuse); they make the interpreter's
//! FLOP counter comparable between shaders, not exact.
//!
//! Invariant: every `Builtin` appearing in the table has an implementation in
//! `interp::builtins`, and its argument count there equals the signature's parameter count.

use crate::stdlib::SplineBasis;

/// How a texture lookup wraps coordinates outside [0, 1] on one axis: the built-in's wrap
/// arguments are these names (`texture(…, "wrap", "periodic")`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TextureWrap {
    /// Repeat the edge texels.
    #[default]
    Clamp,
    /// Tile the texture.
    Periodic,
}

impl TextureWrap {
    /// Every mode, by name.
    pub const ALL: [TextureWrap; 2] = [TextureWrap::Clamp, TextureWrap::Periodic];

    /// The option value naming this mode.
    pub fn name(self) -> &'static str {
        match self {
            TextureWrap::Clamp => "clamp",
            TextureWrap::Periodic => "periodic",
        }
    }

    /// The mode an option value names.
    pub fn from_name(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|w| w.name() == s)
    }
}

/// Space transforms' flavours.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TransformKind {
    /// Points (translation applies).
    Point,
    /// Vectors (no translation).
    Vector,
    /// Normals (inverse transpose).
    Normal,
}

/// How the transform is given.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TransformForm {
    /// `(tospace, x)`: from "current" to a named space.
    To,
    /// `(fromspace, tospace, x)`.
    FromTo,
    /// `(matrix, x)`.
    Matrix,
}

/// Built-in operations.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[allow(missing_docs)]
pub enum Builtin {
    // Float maths.
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Sqrt,
    InverseSqrt,
    Exp,
    Log,
    LogBase,
    Pow,
    Abs,
    Floor,
    Ceil,
    Round,
    Sign,
    Radians,
    Degrees,
    Mod,
    Min,
    Max,
    Clamp,
    Mix,
    Step,
    Smoothstep,
    Boxstep,
    // Componentwise triple maths (result has the first argument's type).
    MinV,
    MaxV,
    ClampV,
    MixV,
    // Geometry and components.
    Length,
    Normalize,
    Distance,
    XComp,
    YComp,
    ZComp,
    Comp,
    SetComp,
    Faceforward,
    Reflect,
    Refract,
    /// Outputs `Kr, Kt` (and `R, T` with [`Builtin::FresnelRt`]).
    Fresnel,
    FresnelRt,
    Transform(TransformKind, TransformForm),
    /// `ctransform(tospace, c)`.
    CTransformTo,
    /// `ctransform(fromspace, tospace, c)`.
    CTransformFromTo,
    // Matrices (RSL row-vector order: `translate(m, t)` applies `t` before `m`).
    Determinant,
    Translate,
    Rotate,
    /// `rotate(q, angle, P0, P1)`: `q` rotated by `angle` about the axis through P0 and P1.
    RotatePoint,
    Scale,
    MatrixComp,
    /// `matrix "space" m`: `m` given in `space`, expressed in "current".
    MatrixInSpace,
    // Noise.
    Noise1,
    Noise2,
    Noise3,
    Noise1V,
    Noise3V,
    SNoise3,
    PNoise1,
    PNoise3,
    CellNoise1,
    CellNoise2,
    CellNoise3,
    CellNoise3V,
    // Filtering (explicit widths).
    FilterStep,
    FilteredSnoise,
    Fbm,
    Turbulence,
    FilteredPulseTrain,
    /// `sincbox(w)`: the box-filter factor of `cos(2πx)` over width `w`.
    SincBox,
    /// `spline([basis,] x, k1, …, kn)` over floats or triples.
    Spline {
        basis: SplineBasis,
        knots: u16,
        triple: bool,
    },
    // Derivatives by differencing neighbouring lanes of a grid batch (batched interpreter).
    DuF,
    DuV,
    DvF,
    DvV,
    Deriv,
    /// `random()`: a hash of (P, u, v, call site, draw, the host's seed) in [0, 1); the
    /// lowering passes P, u, v, the call site and the lane's draw number (how many `random()`
    /// calls the lane has executed, this one included), so values differ per call site, per
    /// loop iteration and per sample, and are reproducible.
    Random,
    /// `random()` as a colour or point, three hashes.
    RandomV,
    /// `Deriv(triple, float)`, per component.
    DerivV,
    Area,
    CalculateNormal,
    FilterWidth,
    FilterWidthP,
    /// `filterstep(edge, x)` with the width `filterwidth(x)`.
    FilterStepAuto,
    // Lighting (dynamic phase only).
    Ambient,
    Diffuse,
    Specular,
    Phong,
    /// `specularbrdf(L, N, V, roughness)`: one light's `specular()` weight (no `Cl`), the term
    /// `specular()` sums, for shaders that loop over lights themselves.
    SpecularBrdf,
    // Shadermaps and textures.
    Shadermap,
    ShadermapV,
    ShadermapStore,
    ShadermapStoreV,
    Texture,
    TextureV,
    /// `environment(name, channel, D, dD_u, dD_v)`: a lat-long map looked up in direction D
    /// over the region with axes dD_u, dD_v ([`latlong_region`](crate::stdlib::latlong_region)),
    /// answered by the host's `texture()` with s periodic and t clamped.
    Environment,
    EnvironmentV,
    /// `match(pattern, subject)`: 1 where the regular expression matches anywhere in the
    /// subject, else 0.
    Match,
}

/// Parameter kinds in signatures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ParamKind {
    /// float
    F,
    /// string
    S,
    /// matrix
    M,
    /// color
    C,
    /// point, vector or normal
    P,
    /// any triple
    T,
}

/// Result kinds in signatures.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RetKind {
    /// float
    F,
    /// color
    C,
    /// vector
    V,
    /// point
    P,
    /// The type of the first triple argument.
    SameAsTriple,
    /// A triple whose type a cast chooses (point when none).
    Triple,
    /// matrix
    M,
    /// No value.
    Void,
}

/// One overload of a built-in.
#[derive(Clone, Copy, Debug)]
pub struct Signature {
    /// RSL name.
    pub name: &'static str,
    /// Parameter kinds.
    pub params: &'static [ParamKind],
    /// Result kind.
    pub ret: RetKind,
    /// What it lowers to.
    pub builtin: Builtin,
}

macro_rules! sigs {
    ($( $name:literal ( $($p:ident),* ) -> $r:ident = $b:expr ;)*) => {
        &[ $( Signature { name: $name, params: &[$(ParamKind::$p),*], ret: RetKind::$r, builtin: $b } ),* ]
    };
}

use Builtin as B;
use TransformForm as Tf;
use TransformKind as Tk;

/// The overload table (spline is handled separately: it is variadic).
pub const SIGNATURES: &[Signature] = sigs! {
    "sin"(F) -> F = B::Sin;
    "cos"(F) -> F = B::Cos;
    "tan"(F) -> F = B::Tan;
    "asin"(F) -> F = B::Asin;
    "acos"(F) -> F = B::Acos;
    "atan"(F) -> F = B::Atan;
    "atan"(F, F) -> F = B::Atan2;
    "sqrt"(F) -> F = B::Sqrt;
    "inversesqrt"(F) -> F = B::InverseSqrt;
    "exp"(F) -> F = B::Exp;
    "log"(F) -> F = B::Log;
    "log"(F, F) -> F = B::LogBase;
    "pow"(F, F) -> F = B::Pow;
    "abs"(F) -> F = B::Abs;
    "floor"(F) -> F = B::Floor;
    "ceil"(F) -> F = B::Ceil;
    "round"(F) -> F = B::Round;
    "sign"(F) -> F = B::Sign;
    "radians"(F) -> F = B::Radians;
    "degrees"(F) -> F = B::Degrees;
    "mod"(F, F) -> F = B::Mod;
    "min"(F, F) -> F = B::Min;
    "max"(F, F) -> F = B::Max;
    "clamp"(F, F, F) -> F = B::Clamp;
    "mix"(F, F, F) -> F = B::Mix;
    "step"(F, F) -> F = B::Step;
    "smoothstep"(F, F, F) -> F = B::Smoothstep;
    "boxstep"(F, F, F) -> F = B::Boxstep;
    "min"(T, T) -> SameAsTriple = B::MinV;
    "max"(T, T) -> SameAsTriple = B::MaxV;
    "clamp"(T, T, T) -> SameAsTriple = B::ClampV;
    "mix"(T, T, F) -> SameAsTriple = B::MixV;
    "length"(P) -> F = B::Length;
    "normalize"(P) -> SameAsTriple = B::Normalize;
    "distance"(P, P) -> F = B::Distance;
    "xcomp"(P) -> F = B::XComp;
    "ycomp"(P) -> F = B::YComp;
    "zcomp"(P) -> F = B::ZComp;
    "comp"(T, F) -> F = B::Comp;
    "setcomp"(T, F, F) -> SameAsTriple = B::SetComp;
    "faceforward"(P, P, P) -> SameAsTriple = B::Faceforward;
    "reflect"(P, P) -> V = B::Reflect;
    "refract"(P, P, F) -> V = B::Refract;
    "transform"(S, P) -> P = B::Transform(Tk::Point, Tf::To);
    "transform"(S, S, P) -> P = B::Transform(Tk::Point, Tf::FromTo);
    "transform"(M, P) -> P = B::Transform(Tk::Point, Tf::Matrix);
    "vtransform"(S, P) -> V = B::Transform(Tk::Vector, Tf::To);
    "vtransform"(S, S, P) -> V = B::Transform(Tk::Vector, Tf::FromTo);
    "vtransform"(M, P) -> V = B::Transform(Tk::Vector, Tf::Matrix);
    "ntransform"(S, P) -> SameAsTriple = B::Transform(Tk::Normal, Tf::To);
    "ntransform"(S, S, P) -> SameAsTriple = B::Transform(Tk::Normal, Tf::FromTo);
    "ntransform"(M, P) -> SameAsTriple = B::Transform(Tk::Normal, Tf::Matrix);
    "ctransform"(S, C) -> C = B::CTransformTo;
    "ctransform"(S, S, C) -> C = B::CTransformFromTo;
    "determinant"(M) -> F = B::Determinant;
    "translate"(M, P) -> M = B::Translate;
    "rotate"(M, F, P) -> M = B::Rotate;
    "rotate"(T, F, P, P) -> SameAsTriple = B::RotatePoint;
    "scale"(M, P) -> M = B::Scale;
    "comp"(M, F, F) -> F = B::MatrixComp;
    "noise"(F) -> F = B::Noise1;
    "noise"(F, F) -> F = B::Noise2;
    "noise"(P) -> F = B::Noise3;
    "noise"(F) -> Triple = B::Noise1V;
    "noise"(P) -> Triple = B::Noise3V;
    "snoise"(P) -> F = B::SNoise3;
    "pnoise"(F, F) -> F = B::PNoise1;
    "pnoise"(P, P) -> F = B::PNoise3;
    "cellnoise"(F) -> F = B::CellNoise1;
    "cellnoise"(F, F) -> F = B::CellNoise2;
    "cellnoise"(P) -> F = B::CellNoise3;
    "cellnoise"(P) -> Triple = B::CellNoise3V;
    "filterstep"(F, F, F) -> F = B::FilterStep;
    "filteredsnoise"(P, F) -> F = B::FilteredSnoise;
    "fbm"(P, F, F, F, F) -> F = B::Fbm;
    "turbulence"(P, F, F, F, F) -> F = B::Turbulence;
    "filteredpulsetrain"(F, F, F, F) -> F = B::FilteredPulseTrain;
    "sincbox"(F) -> F = B::SincBox;
    "Du"(F) -> F = B::DuF;
    "Du"(T) -> SameAsTriple = B::DuV;
    "Dv"(F) -> F = B::DvF;
    "Dv"(T) -> SameAsTriple = B::DvV;
    "Deriv"(F, F) -> F = B::Deriv;
    "Deriv"(T, F) -> SameAsTriple = B::DerivV;
    "random"(P, F, F, F, F) -> F = B::Random;
    "random"(P, F, F, F, F) -> Triple = B::RandomV;
    "area"(P) -> F = B::Area;
    "calculatenormal"(P) -> V = B::CalculateNormal;
    "filterwidth"(F) -> F = B::FilterWidth;
    "filterwidthp"(P) -> F = B::FilterWidthP;
    "filterstep"(F, F) -> F = B::FilterStepAuto;
    "ambient"() -> C = B::Ambient;
    "diffuse"(P) -> C = B::Diffuse;
    "specular"(P, P, F) -> C = B::Specular;
    "specularbrdf"(T, T, T, F) -> C = B::SpecularBrdf;
    "phong"(P, P, F) -> C = B::Phong;
    "shadermap"(S, F) -> F = B::Shadermap;
    "shadermap"(S, F) -> Triple = B::ShadermapV;
    "shadermap_store"(S, F, F) -> Void = B::ShadermapStore;
    "shadermap_store"(S, F, T) -> Void = B::ShadermapStoreV;
    // (name, channel, swrap, twrap, s, t, ds_u, dt_u, ds_v, dt_v): see `front::lower::texture`.
    "texture"(S, F, S, S, F, F, F, F, F, F) -> F = B::Texture;
    "texture"(S, F, S, S, F, F, F, F, F, F) -> Triple = B::TextureV;
    "environment"(S, F, T, T, T) -> F = B::Environment;
    "environment"(S, F, T, T, T) -> Triple = B::EnvironmentV;
    "match"(S, S) -> F = B::Match;
};

impl Builtin {
    /// Estimated floating-point operations per lane.
    pub fn flops(self) -> u64 {
        match self {
            B::Abs | B::Sign | B::Radians | B::Degrees | B::Min | B::Max | B::Step => 1,
            B::Floor | B::Ceil | B::Round | B::Sqrt | B::InverseSqrt | B::XComp | B::YComp => 1,
            B::ZComp | B::Comp | B::SetComp => 1,
            B::Mod | B::Clamp | B::Mix | B::Boxstep => 3,
            B::MinV | B::MaxV => 3,
            B::ClampV | B::MixV => 9,
            B::Sin | B::Cos | B::Tan | B::Asin | B::Acos | B::Atan | B::Atan2 => 10,
            B::Exp | B::Log | B::LogBase | B::Pow => 10,
            B::Smoothstep => 6,
            B::Length | B::Distance => 6,
            B::Normalize => 9,
            B::Faceforward => 7,
            B::Reflect => 9,
            B::Refract => 20,
            B::Fresnel | B::FresnelRt => 40,
            B::Transform(..) => 20,
            B::Determinant => 40,
            B::Translate | B::Scale => 64,
            B::Rotate => 90,
            B::RotatePoint => 40,
            B::MatrixComp => 1,
            B::MatrixInSpace => 64,
            B::CTransformTo | B::CTransformFromTo => 20,
            B::Noise1 | B::Noise2 | B::Noise3 | B::SNoise3 | B::PNoise1 | B::PNoise3 => 50,
            B::Noise1V | B::Noise3V => 150,
            B::CellNoise1 | B::CellNoise2 | B::CellNoise3 => 10,
            B::CellNoise3V => 30,
            B::FilterStep => 5,
            B::FilteredSnoise => 56,
            B::Fbm | B::Turbulence => 0, // counted per evaluated octave at run time
            B::FilteredPulseTrain => 15,
            B::SincBox => 13,
            B::Spline { knots, triple, .. } => {
                let per = 4 * 2 + 10;
                if triple {
                    3 * per + u64::from(knots)
                } else {
                    per + u64::from(knots)
                }
            }
            B::DuF | B::DvF => 2,
            B::DuV | B::DvV => 6,
            B::Deriv => 6,
            B::DerivV => 14,
            B::Random => 8,
            B::RandomV => 24,
            B::Area => 20,
            B::CalculateNormal => 18,
            B::FilterWidth => 8,
            B::FilterWidthP => 22,
            B::FilterStepAuto => 13,
            B::Ambient => 3,
            B::Diffuse | B::Specular | B::Phong => 0, // counted per light at run time
            B::Shadermap | B::ShadermapV | B::Texture | B::TextureV => 0, // host reports cost
            B::Environment | B::EnvironmentV => 60, // the lat-long region; filtering is the host's
            B::Match => 0,
            B::SpecularBrdf => 30,
            B::ShadermapStore | B::ShadermapStoreV => 0,
        }
    }

    /// Per-octave or per-light cost for built-ins whose cost depends on the data.
    pub fn flops_per_unit(self) -> u64 {
        match self {
            B::Fbm => 60,
            B::Turbulence => 66,
            B::Diffuse => 12,
            B::Specular => 30,
            B::Phong => 25,
            _ => 0,
        }
    }

    /// Uses lights: forbidden in the static phase.
    pub fn is_lighting(self) -> bool {
        matches!(self, B::Ambient | B::Diffuse | B::Specular | B::Phong)
    }

    /// `shadermap()` lookups: dynamic phase only.
    pub fn is_shadermap_lookup(self) -> bool {
        matches!(self, B::Shadermap | B::ShadermapV)
    }

    /// `shadermap_store`: static phase only.
    pub fn is_shadermap_store(self) -> bool {
        matches!(self, B::ShadermapStore | B::ShadermapStoreV)
    }

    /// Result differs per lane even for uniform arguments (host lookups, lighting).
    pub fn is_always_varying(self) -> bool {
        self.is_lighting()
            || self.is_shadermap_lookup()
            || matches!(
                self,
                B::Texture | B::TextureV | B::Environment | B::EnvironmentV
            )
    }

    /// Needs the values of neighbouring lanes (derivatives): evaluated over the whole batch.
    pub fn is_grid_op(self) -> bool {
        matches!(
            self,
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
                | B::FilterStepAuto
        )
    }

    /// Number of values a `CallOut` of this built-in stores.
    pub fn outputs(self) -> usize {
        match self {
            B::Fresnel => 2,
            B::FresnelRt => 4,
            _ => 0,
        }
    }
}
