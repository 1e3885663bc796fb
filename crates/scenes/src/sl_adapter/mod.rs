//! Shading-language shaders as factored shaders: the adapter between the `sl` interpreter and the
//! renderer's [`StaticPhase`](super::StaticPhase) / [`DynamicPhase`](super::DynamicPhase)
//! (paper §3.4 and Appendix A: a `shadermap_shader` writes channels with `shadermap_store`, a
//! `surface` shader reads them back with `shadermap(name, channel)`).
//!
//! - [`static_phase`]: [`SlStaticPhase`] runs a `shadermap_shader` over a whole shadermap tile in
//!   one interpreter batch (grid derivatives when the tile is a grid); its host writes each lane's
//!   `shadermap_store` into the tile at the channel offsets of
//!   [`shadermap_layout`](sl::ir::analysis::shadermap_layout).
//! - [`dynamic_phase`]: [`SlDynamicPhase`] runs a `surface` shader over a batch of samples (one
//!   lane each); its host answers `shadermap()` with each sample's reconstructed static channels
//!   and `illuminance` with its light samples.
//! - [`light`]: [`SlLight`] runs a `light` shader over a batch of points (a scene light);
//!   [`use_sl_lights`] swaps a scene's standard lights for the standard light shaders.
//! - [`auto`]: `--shaders sl-auto`: [`use_auto_factored_shaders`] factors the unfactored
//!   original of each native (static, dynamic) pair automatically (`sl::factor`).
//! - [`library`]: the shader search path, compilation, [`rings_from_sl`] and
//!   [`use_sl_shaders`] (swap every native phase that has an SL twin for it, phase by phase).
//! - [`texture`]: [`SlTextures`], `texture()` for static phases: names resolved only on the
//!   scene's texture search path, each file registered once, read through the same FELINE
//!   texture maps as native shaders.
//!
//! Named spaces: the static phase's inputs are already in shader space, so "shader" and
//! "current" are the identity there; the dynamic phase's inputs are in world space, so "world"
//! and "current" are the identity there. Any other space (e.g. "object" or "camera" in a dynamic
//! phase, whose inputs carry no object or camera transform) is a runtime error naming the space,
//! never a silently wrong matrix.
//!
//! Architecture invariant: an SL shader failure (out of fuel, a host error) is a
//! [`ShadingError`](super::ShadingError) returned from `try_eval_batch` / `try_shade_batch`, which the
//! renderer turns into a typed render error; the infallible `eval` / `shade` write zeros (never
//! NaN) and keep the first error for [`SlStaticPhase::take_error`] /
//! [`SlDynamicPhase::take_error`].

pub mod auto;
pub mod dynamic_phase;
pub mod flops;
pub mod library;
pub mod light;
mod program;
pub mod static_phase;
pub mod texture;

pub use crate::error::{SlError, TextureLookupError};
pub use auto::{
    factor_surface, use_auto_factored_shaders, AutoFactored, AutoSplit, SL_AUTO_ORIGINALS,
};
pub use dynamic_phase::SlDynamicPhase;
pub use flops::{count_static_flops, sl_phase_flops, static_phase_flops};
pub use library::{rings_from_sl, use_sl_shaders, ShaderPath, SL_DYNAMIC_TWINS, SL_STATIC_TWINS};
pub use light::{use_sl_lights, SlLight};
pub use static_phase::SlStaticPhase;
pub use texture::SlTextures;

use render::shading::MAX_STATIC_CHANNELS;
use sl::ir::analysis::{LayoutError, MapLayout};
use sl::ir::Shader;
use std::sync::OnceLock;

/// Where each channel of a map lives in a texel: `(channel index, float offset, width)`, and the
/// floats per texel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct ChannelOffsets {
    slots: Vec<(u32, usize, usize)>,
    floats: usize,
    /// Each float's name ([`channel_name`]).
    names: Vec<&'static str>,
}

/// The channel layout a phase of some kind uses (stores or lookups).
pub(crate) type LayoutOf = fn(&Shader) -> Result<Vec<MapLayout>, LayoutError>;

impl ChannelOffsets {
    /// Offsets of the one map `shader` stores or reads (its layouts from `layout_of`; a phase
    /// uses exactly one map).
    pub(crate) fn of_phase(shader: &Shader, layout_of: LayoutOf) -> Result<Self, SlError> {
        let layouts = layout_of(shader).map_err(|source| SlError::Layout {
            shader: shader.name.clone(),
            source,
        })?;
        let shader = &shader.name;
        let [layout] = &layouts[..] else {
            return Err(SlError::MapCount {
                shader: shader.into(),
                maps: layouts.len(),
            });
        };
        let mut slots = Vec::with_capacity(layout.channels.len());
        let mut floats = 0;
        for c in &layout.channels {
            slots.push((c.index, floats, c.width()));
            floats += c.width();
        }
        if floats > MAX_STATIC_CHANNELS {
            return Err(SlError::TooManyChannels {
                shader: shader.into(),
                floats,
                max: MAX_STATIC_CHANNELS,
            });
        }
        let names = slots
            .iter()
            .enumerate()
            .flat_map(|(k, &(_, _, width))| {
                (0..width).map(move |j| channel_name(k, (width > 1).then_some(j)))
            })
            .collect();
        Ok(ChannelOffsets {
            slots,
            floats,
            names,
        })
    }

    /// Each float's name, in order (`c0`, `c1.0`, `c1.1`, `c1.2`, …).
    pub(crate) fn names(&self) -> &[&'static str] {
        &self.names
    }

    /// Floats per texel.
    pub(crate) fn floats(&self) -> usize {
        self.floats
    }

    /// `(offset, width)` of channel `index`.
    pub(crate) fn slot(&self, index: u32) -> Option<(usize, usize)> {
        self.slots
            .iter()
            .find(|s| s.0 == index)
            .map(|&(_, off, w)| (off, w))
    }
}

/// The name of float `component` (`None`: a one-float channel) of the channel at position `k`
/// of an SL layout: `c{k}`, or `c{k}.{component}` for a triple's floats. The SL layout has
/// channel indices and types, not names; these names tell the renderer each channel's width and
/// position (`render::shading::channel_groups`), so static and dynamic phases, SL or native,
/// are checked channel by channel. Made once, for k and component below
/// [`MAX_STATIC_CHANNELS`].
fn channel_name(k: usize, component: Option<usize>) -> &'static str {
    const M: usize = MAX_STATIC_CHANNELS;
    static NAMES: OnceLock<Vec<String>> = OnceLock::new();
    let names = NAMES.get_or_init(|| {
        (0..M)
            .flat_map(|k| {
                std::iter::once(format!("c{k}")).chain((0..M).map(move |j| format!("c{k}.{j}")))
            })
            .collect()
    });
    &names[k * (M + 1) + component.map_or(0, |j| j + 1)]
}

/// A phase's inputs live in one space (`native`), which is also "current": the transform between
/// the two is the identity, and any other space is a runtime error naming it.
pub(crate) fn identity_space(
    from: &str,
    to: &str,
    native: &str,
    phase: &str,
) -> Result<glam::Mat4, sl::interp::HostError> {
    for s in [from, to] {
        if s != native && s != "current" {
            return Err(sl::interp::HostError(format!(
                "space \"{s}\" is not available to a {phase} phase (its inputs are in {native} space)"
            )));
        }
    }
    Ok(glam::Mat4::IDENTITY)
}
