//! The shading stdlib: the built-in functions of the RenderMan Shading Language that both native
//! Rust shaders and the shading language's interpreter call, so the two always agree.
//!
//! Semantics are those of `shared/reference/shading-stdlib.md` (RISpec 3.2 with our decisions
//! where renderers disagree). Everything here is a pure function of its arguments on f32 /
//! [`glam::Vec3`] values: no allocation, no global state, no panics on any input.
//!
//! # API overview
//!
//! | module | functions |
//! |---|---|
//! | [`math`] | `mix`, `mix_vec3`, `step`, `smoothstep`, `clamp`, `clamp_vec3`, `rmod` (RSL `mod`), `sign`, `radians`, `degrees`, `boxstep`, `inversesqrt`, `PI` |
//! | [`noise`] | `snoise1/2/3`, `noise1/2/3` (= ½(1+snoise)), `snoise3_f64` (reference path), `vsnoise3`, `vnoise3` (vector/colour noise at `VNOISE_OFFSETS`), `psnoise3`, `pnoise1/2/3` (periodic), `cellnoise1/2/3`, `vcellnoise3` |
//! | [`filter`] | `filterwidth(dx_du, dx_dv, du, dv)`, `filterwidthp(area)`, `filteredsnoise(p, w)`, `fbm(p, w, octaves, lacunarity, gain)`, `turbulence(…)`, `OctaveSchedule` (the octaves a call evaluates: its cost), `filteredabs(x, w)`, `filterstep(edge, x, w)`, `filteredpulsetrain(edge, period, x, dx)`, `sincbox(w)` (box-filter factor of a cosine) |
//! | [`spline`](mod@spline) | `spline(basis, x, &[K]) -> Result<K, SplineError>` for `K` = f32 or Vec3, `spline_f32`, `spline_vec3`, `SplineBasis` (CatmullRom default, BSpline, Bezier, Hermite, Linear; `from_name`) |
//! | [`color`] | `rgb_to_hsv`, `hsv_to_rgb`, `rgb_to_hsl`, `hsl_to_rgb`, `luminance`, `ctransform(from, to, c)`, `ColorSpace` |
//! | [`lighting`] | `LightSample { cl, l, ambient }`, `diffuse(&[LightSample], n)`, `specular(&[…], n, v, roughness)`, `phong(&[…], n, v, size)`, `ambient(&[…])`, per-light `diffuse_term`, `specular_term`, `phong_term`, `faceforward(n, i, nref)`, `reflect`, `refract`, `fresnel -> Fresnel`, `SPECULAR_ROUGHNESS_SCALE` |
//! | [`environment`] | `latlong_region(d, d_u, d_v)`: a direction and its footprint as lat-long (s, t) and `texture()` axes (+z up, s periodic from +x); `cube_face_region` the same on a cube face (+x, −x, +y, −y, +z, −z) |
//! | [`lights`] | `AmbientLight`, `DistantLight`, `PointLight`, `SpotLight` (RISpec parameters and defaults via `Default`), each `.sample(p) -> LightSample`; `StandardLight` enum over them |
//!
//! The only fallible functions are the spline and name lookups, which return typed errors.

pub mod color;
pub mod environment;
pub mod filter;
pub mod lighting;
pub mod lights;
pub mod math;
pub mod noise;
pub mod spline;

pub use color::{
    ctransform, hsl_to_rgb, hsv_to_rgb, luminance, rgb_to_hsl, rgb_to_hsv, ColorSpace,
    UnknownColorSpace,
};
pub use environment::{cube_face_region, latlong_region};
pub use filter::{
    fbm, filteredabs, filteredpulsetrain, filteredsnoise, filterstep, filterwidth, filterwidthp,
    sincbox, turbulence, Octave, OctaveSchedule,
};
pub use lighting::{
    ambient, diffuse, diffuse_specular, diffuse_specular_samples, diffuse_term, faceforward,
    fresnel, phong, phong_term, reflect, refract, specular, specular_exponent, specular_term,
    unit_pow, Fresnel, LightSample, SPECULAR_ROUGHNESS_SCALE,
};
pub use lights::{AmbientLight, DistantLight, PointLight, SpotLight, StandardLight};
pub use math::{
    boxstep, clamp, clamp_vec3, degrees, inversesqrt, mix, mix_vec3, radians, rmod, sign,
    smoothstep, step, PI,
};
pub use noise::{
    cellnoise1, cellnoise2, cellnoise3, hash_unit, noise1, noise2, noise3, pnoise1, pnoise2,
    pnoise3, psnoise3, snoise1, snoise2, snoise3, snoise3_f64, vcellnoise3, vnoise3, vsnoise3,
};
pub use spline::{spline, spline_f32, spline_vec3, Knot, SplineBasis, SplineError};
