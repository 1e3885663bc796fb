//! `sl`: the shadermaps shading language and the shading stdlib.
//!
//! # Layout (one stage per module, naga style)
//! - [`stdlib`]: RSL built-ins (noise, filtering, spline, colour, lighting, standard lights) as
//!   pure f32 functions shared by native Rust shaders and the language.
//! - [`front`]: [`front::preprocess`] (includes, macros, conditionals, source map) →
//!   [`front::lexer`] → [`front::parser`] ([`front::ast`]) → [`front::lower`] (name resolution,
//!   types, uniform/varying, per-shader-type rules, inlining) → IR.
//! - [`ir`]: arenas with typed handles, the [`ir::verify`] contract, the [`ir::print`] text.
//! - [`factor`]: automatic factoring of a surface shader into a static and a dynamic phase.
//! - [`interp`]: the batched SoA interpreter, the scalar oracle, the [`interp::ShadingHost`]
//!   trait through which shaders reach the renderer, light-shader evaluation.
//! - [`compile()`]: the pipeline; [`Diagnostics`] render with codespan-reporting.
//!
//! # Using it
//! ```
//! use sl::interp::{BatchInterpreter, ShadingBatch, StandardHost, Value};
//! let src = "surface red(float k = 1) { Ci = k * color(1, 0, 0); }";
//! let shader = sl::compile(sl::Input::Source { name: "red.sl", text: src }, &[]).unwrap();
//! println!("{}", shader.ir_text()); // `shadermaps sl ir`
//! let interp = BatchInterpreter::new(&shader, &[("k", Value::Float(0.5))]).unwrap();
//! let mut batch = ShadingBatch::new(16);
//! let stats = interp.run(&mut batch, &mut StandardHost::default()).unwrap();
//! assert_eq!(batch.ci[3].x, 0.5);
//! assert!(stats.flops_per_evaluation() > 0.0);
//! let err = sl::compile(sl::Input::Source { name: "bad.sl", text: "surface b() { Ci = Nf; }" }, &[])
//!     .unwrap_err();
//! assert!(err.render_to_string().contains("undefined variable `Nf`")); // `shadermaps sl check`
//! ```
//!
//! # Main entry points
//! - [`compile()`] / [`compile_with_loader`] → [`CompiledShader`] (`ir`, `source_map`,
//!   `warnings`, [`CompiledShader::ir_text`]) or [`Diagnostics`]
//!   ([`Diagnostics::render_to_string`]).
//! - [`interp::BatchInterpreter`] (`new(&shader, &[("param", Value)])`, `run`,
//!   `run_with_outputs`, `fuel`), [`interp::ScalarInterpreter`] (oracle),
//!   [`interp::ShadingBatch`] (globals in, Ci/Oi/P/N/Cl/L out; `grid(nu, nv)` for
//!   derivatives), [`interp::RunStats`] (FLOPs per evaluation), [`interp::RuntimeError`].
//! - [`interp::ShadingHost`]: lights, `shadermap`/`shadermap_store`, `texture` (an
//!   [`interp::TextureLookup`]: name, channel, wrap modes, filter region; the forms are in
//!   `front::lower::texture`), named spaces; [`interp::StandardHost`] implements it for tests
//!   and tools (without textures).
//! - [`interp::light::light_samples`]: a compiled light shader as [`stdlib::LightSample`]s.
//! - [`ir::analysis::shadermap_layout`] / [`ir::analysis::shadermap_lookups`]: the channel
//!   layout a static phase writes and a dynamic phase reads.
//! - [`factor::factor`]: an unfactored `surface` split automatically into both phases
//!   ([`factor::Factoring`]: the generated shaders, channels, verdict; [`factor::report`]).
//!
//! # Not supported (compile errors, never silent)
//! `shadow`, `ptlined`, `depth`, `bump`, `textureinfo`,
//! `lightsource`, `attribute`, `option`, `incident`, `opposite`, message passing
//! (`surface()`, `displacement()`, `atmosphere()`), ray tracing and point clouds (`trace`,
//! `transmission`, `gather`, `occlusion`, `indirectdiffuse`, `bake3d`, …), array parameters,
//! local function definitions, volume and imager
//! shaders, `concat` of non-constant strings. `printf` and texture options other than `"wrap"`, `"swrap"`, `"twrap"`,
//! `"width"`, `"swidth"`, `"twidth"` are
//! accepted with a warning and have no effect. Both operands of `?:`, `&&`
//! and `||` are always evaluated (lane semantics), so assignments inside their conditional
//! operands are rejected.
//!
//! # Architecture invariants
//! - Architecture invariant: no stage panics on any input; problems are typed errors
//!   ([`Diagnostics`] at compile time, [`interp::RuntimeError`] at run time). No `unsafe`.
//! - Architecture invariant: IR returned by [`compile()`] has passed [`ir::verify::verify`], and
//!   verified IR never makes an interpreter panic.
//! - Architecture invariant: a `shadermap_shader` (the static phase) can read only P, N, dPdu,
//!   dPdv, s, t, u, v, du, dv (Ci, Oi are scratch): camera, lights and time are compile errors,
//!   so its output is a pure function of surface, texel and parameters (DESIGN §3).
//! - Architecture invariant: the batched interpreter and the scalar reference agree lane by lane
//!   and in FLOP count (property-tested on generated shaders with divergent control flow).
//! - Architecture invariant: SL and native shaders share one implementation of every built-in
//!   ([`stdlib`]); the standard SL shaders are tested against the stdlib formulas.

pub mod compile;
pub mod diag;
pub mod factor;
pub mod front;
pub mod interp;
pub mod ir;
pub mod source;
pub mod stdlib;

pub use compile::{compile, compile_with_loader, CompiledShader, Input};
pub use diag::{Diagnostic, Diagnostics};
pub use glam;
