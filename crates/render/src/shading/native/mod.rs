//! Native (Rust) shaders, factored into static and dynamic phases. They call the shading stdlib
//! (`sl::stdlib`) for every built-in, so the shading language computes the same values.

pub mod checker;
pub mod constant;
pub mod plastic;
pub mod rings;

pub use checker::{CheckerStatic, ConstantStatic};
pub use constant::ConstantDynamic;
pub use plastic::PlasticDynamic;
pub use rings::{RingsDynamic, RingsStatic};
