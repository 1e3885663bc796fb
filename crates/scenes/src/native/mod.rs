//! Native (Rust) shaders, factored into static and dynamic phases. They call the shading stdlib
//! (`sl::stdlib`) for every built-in, so the shading language computes the same values.

pub mod bowling_ball;
pub mod bowling_pin;
pub mod checker;
pub mod constant;
pub mod domain;
pub mod glossy;
pub mod highlights;
pub mod marble;
pub mod matte;
pub mod metal;
pub mod oakplank;
pub mod painted;
pub mod plastic;
pub mod rings;
pub mod tiles;

pub use bowling_ball::{BowlingBallDynamic, BowlingBallStatic};
pub use bowling_pin::{BowlingPinStatic, PinTextures};
pub use checker::CheckerStatic;
pub use constant::{ConstantDynamic, ConstantStatic};
pub use glossy::GlossyDynamic;
pub use marble::MarbleStatic;
pub use matte::MatteDynamic;
pub use metal::MetalDynamic;
pub use oakplank::OakplankStatic;
pub use painted::{NamedTexture, PaintedStatic};
pub use plastic::PlasticDynamic;
pub use rings::{RingsDynamic, RingsStatic};
pub use tiles::TilesStatic;

/// The channels of a static phase storing a colour `Cs` (what the standard surfaces read).
pub const CS: &[&str] = &["Cs.r", "Cs.g", "Cs.b"];

/// The channels of a static phase storing a colour `Cs` and a specular weight `spec` (what
/// `glossy` reads).
pub const CS_SPEC: &[&str] = &["Cs.r", "Cs.g", "Cs.b", "spec"];
