//! # scenes — the content above the shadermaps engine
//!
//! The engine (`render`) knows the shading *contract* — [`StaticPhase`](render::shading::StaticPhase),
//! [`DynamicPhase`](render::shading::DynamicPhase), the light-shader trait — and nothing of any
//! particular shader or scene. This crate is what a studio would bring: the shaders, the textures
//! and the animations, the way vello keeps its example scenes apart from its renderer. The engine
//! cannot name anything here, so no import circle between the layers can come back.
//!
//! | module | owns |
//! |---|---|
//! | [`native`] | native (Rust) shaders, factored as the paper does: rings (Appendix A), oakplank, marble, tiles, the bowling ball and pin, the RISpec standard surfaces |
//! | [`sl_adapter`] | shading-language shaders as static/dynamic phases and light shaders, the shader search path, the twin swaps (`use_sl_shaders`, `rings_from_sl`, `use_sl_lights`) and Table 2's FLOP count (`static_phase_flops`) |
//! | [`texture`] | image textures read through the same FELINE code as shadermaps |
//! | [`builtin`] | the built-in animations by name ([`SCENES`], [`find`]) |
//! | [`rib`](mod@rib) | RenderMan RIB animations frame by frame, shadermaps kept across frames (the identity rule) |
//! | [`error`] | the layer's typed errors: textures, texture lookups, SL shaders |

pub mod builtin;
pub mod error;
pub mod native;
pub mod rib;
pub mod sl_adapter;
pub mod texture;

pub use builtin::{find, BuiltinScene, SCENES};
