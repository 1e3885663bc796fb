//! The host interface: what the interpreter asks the renderer for because it does not own it —
//! light samples, shadermap lookups and stores, textures, and named-space transforms.
//!
//! Lanes are identified by their index in the [`ShadingBatch`](super::ShadingBatch); the host
//! knows what each lane is (its (u,v), screen derivatives, surface), so a `shadermap()` lookup
//! gets only the map name and channel, exactly as in the paper's Appendix A (the (u,v) of the
//! point is an implicit argument).
//!
//! [`StandardHost`] is a small complete host for tests and command-line tools: standard lights,
//! identity or given space matrices, in-memory shadermap channels per lane.
//!
//! Invariant: host methods report failures as [`HostError`]; the interpreter turns them into a
//! runtime error naming the shader and source line, never a panic.

use std::collections::HashMap;

use glam::{Mat4, Vec3};
use thiserror::Error;

pub use crate::ir::builtin::TextureWrap;
use crate::stdlib::{LightSample, StandardLight};

/// A failure inside the host.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{0}")]
pub struct HostError(pub String);

/// One `texture()` lookup: which channels of which texture, and the filter region — the
/// parallelogram centred on (s, t) with axes `along_u` (the change of (s, t) over one `du` step)
/// and `along_v` (over one `dv` step). (s, t) = (0, 0) is the top-left corner of the image.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextureLookup<'a> {
    /// The texture name as the shader wrote it (the host resolves it).
    pub name: &'a str,
    /// The first channel read (`texture("name"[channel])`).
    pub channel: u32,
    /// Wrap modes of s and t.
    pub wrap: [TextureWrap; 2],
    /// Centre of the region.
    pub st: [f32; 2],
    /// (ds, dt) over one du step.
    pub along_u: [f32; 2],
    /// (ds, dt) over one dv step.
    pub along_v: [f32; 2],
}

/// One `environment()` lookup: which channels of which map, and the region of directions —
/// centred on `dir`, with axes `along_u` and `along_v` (the change of the direction over one
/// `du` and one `dv` step).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EnvironmentLookup<'a> {
    /// The map name as the shader wrote it (the host resolves it).
    pub name: &'a str,
    /// The first channel read (`environment("name"[channel], …)`).
    pub channel: u32,
    /// Centre of the region (any length).
    pub dir: Vec3,
    /// Change of the direction over one du step.
    pub along_u: Vec3,
    /// Change of the direction over one dv step.
    pub along_v: Vec3,
}

impl<'a> EnvironmentLookup<'a> {
    /// The lookup as a `texture()` of a lat-long map
    /// ([`latlong_region`](crate::stdlib::latlong_region): s periodic, t clamped).
    pub fn latlong(&self) -> TextureLookup<'a> {
        let [s, t, su, tu, sv, tv] =
            crate::stdlib::latlong_region(self.dir, self.along_u, self.along_v);
        TextureLookup {
            name: self.name,
            channel: self.channel,
            wrap: [TextureWrap::Periodic, TextureWrap::Clamp],
            st: [s, t],
            along_u: [su, tu],
            along_v: [sv, tv],
        }
    }
}

/// Services the renderer provides to shaders. A host provides what its kind of shader may use;
/// the others keep the default answers — no lights, and an error naming the host's
/// [`role`](ShadingHost::role) for shadermaps and textures.
pub trait ShadingHost {
    /// What the host runs ("static phase", "light shader", …), for its error messages.
    fn role(&self) -> &'static str {
        "shader"
    }

    /// Appends the light samples reaching surface point `p` of `lane` (ambient ones included,
    /// flagged) to `out`. `category` is the light category of an `illuminance("cat", …)`
    /// loop (RISpec: a name, or `"-name"` for every light not in it); `None` means all lights.
    fn light_samples(
        &mut self,
        _lane: usize,
        _p: Vec3,
        _category: Option<&str>,
        _out: &mut Vec<LightSample>,
    ) {
    }

    /// Reconstructs channel `channel` of shadermap `name` at the lane's point into `out`
    /// (1 value for a float channel, 3 for a triple).
    fn shadermap(
        &mut self,
        _lane: usize,
        name: &str,
        _channel: u32,
        _out: &mut [f32],
    ) -> Result<(), HostError> {
        Err(HostError(format!(
            "a {} cannot read shadermap \"{name}\"",
            self.role()
        )))
    }

    /// Stores channel `channel` of shadermap `name` at the lane's texel (static phase).
    fn shadermap_store(
        &mut self,
        _lane: usize,
        name: &str,
        _channel: u32,
        _values: &[f32],
    ) -> Result<(), HostError> {
        Err(HostError(format!(
            "a {} cannot store into shadermap \"{name}\"",
            self.role()
        )))
    }

    /// Filtered texture lookup for the lane into `out`: 1 value (a float `texture()`) or 3 (a
    /// colour), starting at the lookup's channel.
    fn texture(
        &mut self,
        _lane: usize,
        lookup: &TextureLookup<'_>,
        _out: &mut [f32],
    ) -> Result<(), HostError> {
        Err(HostError(format!(
            "texture \"{}\": a {} reads no textures",
            lookup.name,
            self.role()
        )))
    }

    /// Filtered environment lookup for the lane into `out` (1 or 3 values from the lookup's
    /// channel). By default the map is lat-long, read through [`texture`](Self::texture); a
    /// host that knows other layouts (cube maps) overrides this.
    fn environment(
        &mut self,
        lane: usize,
        lookup: &EnvironmentLookup<'_>,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        self.texture(lane, &lookup.latlong(), out)
    }

    /// The seed of `random()` (which hashes it with the lane's P, u, v): a renderer varies it
    /// per frame, so noise differs between frames while every image stays reproducible.
    fn random_seed(&self) -> u32 {
        0
    }

    /// The matrix taking points from space `from` to space `to` ("current", "shader",
    /// "object", "world", "camera", …).
    fn space_transform(&mut self, from: &str, to: &str) -> Result<Mat4, HostError>;
}

/// A self-contained host: standard lights, fixed space matrices, shadermap channels stored per
/// (name, channel, lane), textures absent.
#[derive(Clone, Debug, Default)]
pub struct StandardHost {
    /// Lights, positions in "current" space.
    pub lights: Vec<StandardLight>,
    /// `current_from_space` matrices by space name ("current" is always the identity; a space
    /// not listed is an error).
    pub spaces: HashMap<String, Mat4>,
    /// Shadermap channel data: `(name, channel) → per-lane values`.
    pub maps: HashMap<(String, u32), Vec<Vec<f32>>>,
}

impl StandardHost {
    /// A host whose named spaces are all the identity.
    pub fn identity_spaces(lights: Vec<StandardLight>) -> Self {
        let mut spaces = HashMap::new();
        for s in ["current", "shader", "object", "world", "camera"] {
            spaces.insert(s.to_owned(), Mat4::IDENTITY);
        }
        Self {
            lights,
            spaces,
            maps: HashMap::new(),
        }
    }

    fn current_from(&self, space: &str) -> Result<Mat4, HostError> {
        if space == "current" {
            return Ok(Mat4::IDENTITY);
        }
        self.spaces
            .get(space)
            .copied()
            .ok_or_else(|| HostError(format!("unknown space \"{space}\"")))
    }
}

impl ShadingHost for StandardHost {
    /// Standard lights have no categories: every category selects all of them.
    fn light_samples(
        &mut self,
        _lane: usize,
        p: Vec3,
        _category: Option<&str>,
        out: &mut Vec<LightSample>,
    ) {
        out.extend(self.lights.iter().map(|l| l.sample(p)));
    }

    fn shadermap(
        &mut self,
        lane: usize,
        name: &str,
        channel: u32,
        out: &mut [f32],
    ) -> Result<(), HostError> {
        let data = self
            .maps
            .get(&(name.to_owned(), channel))
            .ok_or_else(|| HostError(format!("no shadermap \"{name}\" channel {channel}")))?;
        let v = data
            .get(lane)
            .ok_or_else(|| HostError(format!("shadermap \"{name}\" has no lane {lane}")))?;
        for (o, x) in out.iter_mut().zip(v.iter().chain(std::iter::repeat(&0.0))) {
            *o = *x;
        }
        Ok(())
    }

    fn shadermap_store(
        &mut self,
        lane: usize,
        name: &str,
        channel: u32,
        values: &[f32],
    ) -> Result<(), HostError> {
        let data = self.maps.entry((name.to_owned(), channel)).or_default();
        if data.len() <= lane {
            data.resize(lane + 1, Vec::new());
        }
        data[lane] = values.to_vec();
        Ok(())
    }

    fn texture(
        &mut self,
        _lane: usize,
        lookup: &TextureLookup<'_>,
        _out: &mut [f32],
    ) -> Result<(), HostError> {
        Err(HostError(format!(
            "no texture \"{}\" in this host",
            lookup.name
        )))
    }

    fn space_transform(&mut self, from: &str, to: &str) -> Result<Mat4, HostError> {
        let current_from_from = self.current_from(from)?;
        let current_from_to = self.current_from(to)?;
        Ok(current_from_to.inverse() * current_from_from)
    }
}
