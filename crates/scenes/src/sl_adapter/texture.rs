//! `texture()` for SL shaders: image textures found on the scene's texture search path and read
//! through the crate's [`texture`](crate::texture) maps — the same box-filtered pyramid, tile
//! cache and FELINE filter as the native pin's textures, so an SL lookup with the native
//! footprint returns the native value bit for bit.
//!
//! - **Resolution.** A name is a relative path of plain components: an absolute path, a root
//!   or drive prefix, or a `..` component is [`TextureLookupError::OutsidePath`]. It resolves to
//!   the first `dir/name` over the path's directories that is a file and that, with symbolic
//!   links resolved, still lies inside `dir`; none is [`TextureLookupError::NotFound`]. Nothing
//!   outside the search path is ever opened.
//! - **Registration.** Each (resolved file, wrap modes) is read once (`read_png`, linear RGB,
//!   power-of-two sides) into an [`ImageTexture`] with three channels (a
//!   [`TextureMap`](crate::texture::TextureMap) in a tile cache of its own, the native pin's
//!   and painting's kind of texture), kept in one of the set's [`MAX_TEXTURES`] write-once
//!   slots for the life of the [`SlTextures`]; loading happens under the set's lock, so
//!   concurrent first lookups load a file once.
//! - **Lookup.** The [`TextureLookup`]'s region is the footprint:
//!   `Footprint::new(s, t, along_u, along_v)` (centre and the two axes), filtered with
//!   [`Filter::default`](shadermap::Filter::default) (FELINE, [`ImageTexture::lookup`]). A
//!   float lookup reads channel `c`, a colour `c..c+3`; more than the three channels is
//!   [`TextureLookupError::Channels`].
//!
//! A [`TextureReader`] is one interpreter run's view: it keeps a [`Sampler`] per texture it
//! opened (by name and wrap modes), so a tile's lookups resolve and lock once per texture and
//! then read through the sampler's micro-cache like the native pin's.

pub use crate::error::TextureLookupError;
use crate::texture::ImageTexture;
use shadermap::{Footprint, Sampler, Wrap};
use sl::interp::{TextureLookup, TextureWrap};
use std::collections::HashMap;
use std::path::{Component, Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// Channels of every texture (images are RGB).
const CHANNELS: usize = 3;

/// Most (file, wrap modes) textures one [`SlTextures`] loads.
pub const MAX_TEXTURES: usize = 256;

/// A texture's identity: the resolved file and the wrap modes of s and t.
type TextureKey = (PathBuf, [Wrap; 2]);

/// The textures SL shaders of one scene read: the search path and every texture loaded so far
/// (slot `k` is written once, under `index`'s lock, before `index` names it).
pub struct SlTextures {
    dirs: Vec<PathBuf>,
    index: Mutex<HashMap<TextureKey, usize>>,
    slots: Vec<OnceLock<ImageTexture>>,
}

impl std::fmt::Debug for SlTextures {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "SlTextures({:?})", self.dirs)
    }
}

impl SlTextures {
    /// Textures found in `dirs`, searched in order.
    pub fn new(dirs: Vec<PathBuf>) -> Self {
        SlTextures {
            dirs,
            index: Mutex::default(),
            slots: (0..MAX_TEXTURES).map(|_| OnceLock::new()).collect(),
        }
    }

    /// The search path.
    pub fn dirs(&self) -> &[PathBuf] {
        &self.dirs
    }

    /// How many (file, wrap modes) textures are loaded.
    pub fn loaded(&self) -> usize {
        self.index.lock().map_or(0, |m| m.len())
    }

    /// FLOPs spent filtering textures so far: every trilinear probe at its FLOP-equivalent cost
    /// per channel ([`PROBE_FLOPS_PER_CHANNEL`](render::renderer::binding::PROBE_FLOPS_PER_CHANNEL))
    /// — texture filtering is the host's work, which
    /// the interpreter does not count.
    pub fn filtering_flops(&self) -> f64 {
        self.slots
            .iter()
            .filter_map(OnceLock::get)
            .map(ImageTexture::filtering_flops)
            .sum()
    }

    /// The file `name` resolves to on the search path.
    pub fn resolve(&self, name: &str) -> Result<PathBuf, TextureLookupError> {
        let rel = Path::new(name);
        let plain = rel
            .components()
            .all(|c| matches!(c, Component::Normal(_) | Component::CurDir));
        if !plain || name.is_empty() {
            return Err(TextureLookupError::OutsidePath { name: name.into() });
        }
        self.dirs
            .iter()
            .find_map(|d| {
                let root = d.canonicalize().ok()?;
                let file = d.join(rel).canonicalize().ok()?;
                (file.is_file() && file.starts_with(&root)).then_some(file)
            })
            .ok_or_else(|| TextureLookupError::NotFound {
                name: name.into(),
                searched: self
                    .dirs
                    .iter()
                    .map(|d| d.display().to_string())
                    .collect::<Vec<_>>()
                    .join(":"),
            })
    }

    /// A reader for one interpreter run.
    pub fn reader(&self) -> TextureReader<'_> {
        TextureReader {
            set: self,
            open: Vec::new(),
        }
    }

    /// The texture `name` with `wrap`, loaded on first use.
    fn open(&self, name: &str, wrap: [Wrap; 2]) -> Result<&ImageTexture, TextureLookupError> {
        let key = (self.resolve(name)?, wrap);
        let mut index = self
            .index
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some(t) = index.get(&key).and_then(|&k| self.slots.get(k)?.get()) {
            return Ok(t);
        }
        let slot = self
            .slots
            .get(index.len())
            .ok_or_else(|| TextureLookupError::TooMany {
                name: name.into(),
                max: MAX_TEXTURES,
            })?;
        let t =
            ImageTexture::load(name, &key.0, CHANNELS, (wrap[0], wrap[1])).map_err(|source| {
                TextureLookupError::Load {
                    name: name.into(),
                    path: key.0.clone(),
                    source,
                }
            })?;
        let t = slot.get_or_init(|| t);
        let k = index.len();
        index.insert(key, k);
        Ok(t)
    }
}

/// One run's lookups: a sampler of every texture it opened, by (name, wrap modes).
pub struct TextureReader<'a> {
    set: &'a SlTextures,
    open: Vec<OpenTexture<'a>>,
}

/// A texture a reader opened.
struct OpenTexture<'a> {
    name: String,
    wrap: [Wrap; 2],
    texture: &'a ImageTexture,
    sampler: Sampler<'a>,
}

impl TextureReader<'_> {
    /// Filter `lookup` into `out` (1 or 3 values from the lookup's channel on).
    pub fn lookup(
        &mut self,
        lookup: &TextureLookup<'_>,
        out: &mut [f32],
    ) -> Result<(), TextureLookupError> {
        let name = lookup.name;
        let first = lookup.channel as usize;
        if first + out.len() > CHANNELS {
            return Err(TextureLookupError::Channels {
                name: name.into(),
                first,
                count: out.len(),
                has: CHANNELS,
            });
        }
        let wrap = lookup.wrap.map(|w| match w {
            TextureWrap::Clamp => Wrap::Clamp,
            TextureWrap::Periodic => Wrap::Periodic,
        });
        let k = match self
            .open
            .iter()
            .position(|o| o.name == name && o.wrap == wrap)
        {
            Some(k) => k,
            None => {
                let t = self.set.open(name, wrap)?;
                self.open.push(OpenTexture {
                    name: name.into(),
                    wrap,
                    texture: t,
                    sampler: t.sampler(),
                });
                self.open.len() - 1
            }
        };
        let tex = &mut self.open[k];
        let [s, t] = lookup.st;
        let fp = Footprint::new(
            s,
            t,
            lookup.along_u[0],
            lookup.along_u[1],
            lookup.along_v[0],
            lookup.along_v[1],
        );
        let mut texel = [0.0f32; CHANNELS];
        tex.texture.lookup(&mut tex.sampler, &fp, &mut texel);
        if let Some(source) = tex.sampler.take_error() {
            return Err(TextureLookupError::Sample {
                name: name.into(),
                source,
            });
        }
        out.copy_from_slice(&texel[first..first + out.len()]);
        Ok(())
    }
}
