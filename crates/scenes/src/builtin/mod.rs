//! The built-in scenes, by name.

pub mod bowling;
pub mod filtertest;
pub mod rings;
pub mod spinning;
pub mod walking;

use render::scene::Scene;

/// A built-in scene: name, one-line description, builder.
pub struct BuiltinScene {
    /// Name on the command line.
    pub name: &'static str,
    /// One line for `shadermaps scenes`.
    pub description: &'static str,
    /// Builds the scene at its default image size.
    pub build: fn() -> Scene,
    /// Frames that show what the animation is about (the paper's Figures 2 and 3: for Bowling,
    /// pins, ball and floor all in view); empty: any frames will do.
    pub figure_frames: &'static [u32],
}

/// Every built-in scene.
pub const SCENES: &[BuiltinScene] = &[
    BuiltinScene {
        name: "rings",
        description: "the paper's rings shader on a sphere, a cylinder and a floor; the camera moves and turns over 48 frames",
        build: rings::scene,
        figure_frames: &[],
    },
    BuiltinScene { name: "bowling", description: "after Textbook Strike: a low close-up at the pin deck, the camera creeping forward as a swirled ball strikes ten textured pins in slow motion (96 frames)", build: bowling::scene, figure_frames: &[56, 66, 80] },
    BuiltinScene { name: "bowling-approach", description: "stress case: camera down an oak-plank lane at a grazing angle; a swirled ball rolls into ten distant pins and knocks them over (96 frames)", build: bowling::approach, figure_frames: &[] },
    BuiltinScene { name: "spinning", description: "the Utah teapot (32 patches, blue-and-white marble) turning on a tiled floor (72 frames)", build: spinning::scene, figure_frames: &[] },
    BuiltinScene { name: "walking", description: "first-person walk down a hallway: tiled floor, oak wainscot, marble walls, plaster ceiling, a painting (96 frames)", build: walking::scene, figure_frames: &[] },
];

/// The built-in scene called `name`.
pub fn find(name: &str) -> Option<&'static BuiltinScene> {
    SCENES.iter().find(|s| s.name == name)
}
