//! Shared by the tests that run an unfactored SL shader beside its factored pair on a batch: a
//! [`ShadingHost`] with the standard host's lights, spaces and in-memory shadermap that answers
//! `texture()` through the renderer's [`TextureReader`] (the textures the scenes read), and a
//! scene's standard lights.

use glam::Vec3;
use scenes::sl_adapter::texture::TextureReader;
use sl::glam::Mat4;
use sl::interp::{HostError, ShadingHost, StandardHost, TextureLookup};
use sl::stdlib::LightSample;

/// A test host: the standard host's lights, spaces and in-memory shadermap, and textures
/// through the renderer's `texture()`.
pub struct TextureHost<'a> {
    /// Lights, spaces and the shadermap.
    pub inner: StandardHost,
    /// The textures.
    pub textures: TextureReader<'a>,
}

impl ShadingHost for TextureHost<'_> {
    fn light_samples(
        &mut self,
        lane: usize,
        p: Vec3,
        cat: Option<&str>,
        out: &mut Vec<LightSample>,
    ) {
        self.inner.light_samples(lane, p, cat, out);
    }
    fn shadermap(
        &mut self,
        lane: usize,
        name: &str,
        ch: u32,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        self.inner.shadermap(lane, name, ch, out)
    }
    fn shadermap_store(
        &mut self,
        lane: usize,
        name: &str,
        ch: u32,
        v: &[f32],
    ) -> Result<(), HostError> {
        self.inner.shadermap_store(lane, name, ch, v)
    }
    fn texture(
        &mut self,
        _: usize,
        l: &TextureLookup<'_>,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        self.textures
            .lookup(l, out)
            .map_err(|e| HostError(e.to_string()))
    }
    fn space_transform(&mut self, from: &str, to: &str) -> Result<Mat4, HostError> {
        self.inner.space_transform(from, to)
    }
}

/// The scene's lights (all native standard lights in the built-in scenes).
pub fn standard_lights(scene: &render::scene::Scene) -> Vec<sl::stdlib::StandardLight> {
    scene
        .lights
        .iter()
        .map(|l| match l {
            render::light::Light::Standard(s) => *s,
            other => panic!("not a standard light: {}", other.name()),
        })
        .collect()
}
