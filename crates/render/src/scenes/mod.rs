//! The built-in scenes, by name.

pub mod filtertest;
pub mod rings;

use crate::scene::Scene;

/// A built-in scene: name, one-line description, builder.
pub struct BuiltinScene {
    /// Name on the command line.
    pub name: &'static str,
    /// One line for `shadermaps scenes`.
    pub description: &'static str,
    /// Builds the scene at its default image size.
    pub build: fn() -> Scene,
}

/// Every built-in scene.
pub const SCENES: &[BuiltinScene] = &[BuiltinScene {
    name: "rings",
    description: "the paper's rings shader on a sphere, a cylinder and a floor; the camera moves and turns over 48 frames",
    build: rings::scene,
}];

/// The built-in scene called `name`.
pub fn find(name: &str) -> Option<&'static BuiltinScene> {
    SCENES.iter().find(|s| s.name == name)
}
