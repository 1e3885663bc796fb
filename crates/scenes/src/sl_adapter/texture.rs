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
//! - **Registration.** Each (resolved file, wrap modes, cube face) is read once (`read_png`, linear RGB,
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
//! - **Environments.** `environment()` reads a file as a cube map when it is six square
//!   faces side by side (width = 6 × height, the faces +x, −x, +y, −y, +z, −z, each a power
//!   of two), each face its own texture (clamped: a wide filter does not cross to the next
//!   face), the face and region from [`sl::stdlib::cube_face_region`]; any other file is a
//!   lat-long map read as `texture()` with s periodic and t clamped
//!   ([`EnvironmentLookup::latlong`]). The file is read once either way.
//!
//! A [`TextureReader`] is one interpreter run's view: it keeps a [`Sampler`] per texture it
//! opened (by name and wrap modes), so a tile's lookups resolve and lock once per texture and
//! then read through the sampler's micro-cache like the native pin's.

pub use crate::error::TextureLookupError;
use crate::texture::ImageTexture;
use render::image::Image;
use shadermap::{Footprint, Sampler, Wrap};
use sl::interp::{EnvironmentLookup, TextureLookup, TextureWrap};
use std::collections::HashMap;
use std::path::{Component, Path, PathBuf};
use std::sync::{Mutex, OnceLock};

/// Channels of every texture (images are RGB).
const CHANNELS: usize = 3;

/// Most (file, wrap modes) textures one [`SlTextures`] loads.
pub const MAX_TEXTURES: usize = 256;

/// A texture's identity: the resolved file, the wrap modes of s and t, and the cube face
/// (`Some(0..6)`) or the whole image (`None`).
type TextureKey = (PathBuf, [Wrap; 2], Option<u8>);

/// The wrap modes of a lat-long environment: s periodic, t clamped.
const LATLONG_WRAP: [Wrap; 2] = [Wrap::Periodic, Wrap::Clamp];

/// The wrap modes of a cube face.
const FACE_WRAP: [Wrap; 2] = [Wrap::Clamp, Wrap::Clamp];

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

    /// The texture `name` with `wrap` (cube face `face`, or the whole image), loaded on
    /// first use.
    fn open(
        &self,
        name: &str,
        wrap: [Wrap; 2],
        face: Option<u8>,
    ) -> Result<&ImageTexture, TextureLookupError> {
        let key = (self.resolve(name)?, wrap, face);
        let mut index = self.lock();
        if let Some(t) = self.slot(&index, &key) {
            return Ok(t);
        }
        let image = read(name, &key.0)?;
        self.register(&mut index, &key.0, name, &image, wrap, face.is_some())?;
        self.slot(&index, &key)
            .ok_or_else(|| TextureLookupError::NotCube {
                name: name.into(),
                width: image.width(),
                height: image.height(),
            })
    }

    /// Whether environment `name` is a cube map (width = 6 × height). The first call reads
    /// the file and registers it as what it is (six faces, or a lat-long map).
    fn is_cube(&self, name: &str) -> Result<bool, TextureLookupError> {
        let path = self.resolve(name)?;
        let mut index = self.lock();
        if index.contains_key(&(path.clone(), FACE_WRAP, Some(0))) {
            return Ok(true);
        }
        if index.contains_key(&(path.clone(), LATLONG_WRAP, None)) {
            return Ok(false);
        }
        let image = read(name, &path)?;
        let cube = image.width() == 6 * image.height();
        let wrap = if cube { FACE_WRAP } else { LATLONG_WRAP };
        self.register(&mut index, &path, name, &image, wrap, cube)?;
        Ok(cube)
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, HashMap<TextureKey, usize>> {
        self.index
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    fn slot(&self, index: &HashMap<TextureKey, usize>, key: &TextureKey) -> Option<&ImageTexture> {
        index.get(key).and_then(|&k| self.slots.get(k)?.get())
    }

    /// Registers `image` (read from `path`) with `wrap`: whole (face `None`) or, for a
    /// `cube`, as its six faces (faces `Some(0..6)`), each in the next free slot.
    fn register(
        &self,
        index: &mut HashMap<TextureKey, usize>,
        path: &Path,
        name: &str,
        image: &Image,
        wrap: [Wrap; 2],
        cube: bool,
    ) -> Result<(), TextureLookupError> {
        let faces = if cube {
            cube_faces(image).ok_or_else(|| TextureLookupError::NotCube {
                name: name.into(),
                width: image.width(),
                height: image.height(),
            })?
        } else {
            vec![image.clone()]
        };
        for (k, f) in faces.iter().enumerate() {
            let t = ImageTexture::new(name, f, CHANNELS, (wrap[0], wrap[1])).map_err(|source| {
                TextureLookupError::Load {
                    name: name.into(),
                    path: path.to_path_buf(),
                    source,
                }
            })?;
            let slot = self
                .slots
                .get(index.len())
                .ok_or_else(|| TextureLookupError::TooMany {
                    name: name.into(),
                    max: MAX_TEXTURES,
                })?;
            slot.get_or_init(|| t);
            let face = cube.then_some(k as u8);
            let at = index.len();
            index.insert((path.to_path_buf(), wrap, face), at);
        }
        Ok(())
    }
}

/// The PNG at `path` (linear RGB), the texture `name`.
fn read(name: &str, path: &Path) -> Result<Image, TextureLookupError> {
    render::image_io::read_png(path).map_err(|e| TextureLookupError::Load {
        name: name.into(),
        path: path.to_path_buf(),
        source: e.into(),
    })
}

/// The six faces of a cube map image (width = 6 × height), or `None` for another shape.
fn cube_faces(image: &Image) -> Option<Vec<Image>> {
    let (w, h) = (image.width(), image.height());
    if w != 6 * h {
        return None;
    }
    (0..6)
        .map(|f| {
            let px = (0..h)
                .flat_map(|y| (0..h).map(move |x| image.get(f * h + x, y)))
                .collect();
            Image::from_pixels(h, h, px).ok()
        })
        .collect()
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
    face: Option<u8>,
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
        let wrap = lookup.wrap.map(|w| match w {
            TextureWrap::Clamp => Wrap::Clamp,
            TextureWrap::Periodic => Wrap::Periodic,
        });
        self.filter(lookup, wrap, None, out)
    }

    /// Filter environment `lookup` into `out`: a cube map's face, or a lat-long map.
    pub fn environment(
        &mut self,
        lookup: &EnvironmentLookup<'_>,
        out: &mut [f32],
    ) -> Result<(), TextureLookupError> {
        if !self.set.is_cube(lookup.name)? {
            return self.filter(&lookup.latlong(), LATLONG_WRAP, None, out);
        }
        let (face, [s, t, su, tu, sv, tv]) =
            sl::stdlib::cube_face_region(lookup.dir, lookup.along_u, lookup.along_v);
        let on_face = TextureLookup {
            name: lookup.name,
            channel: lookup.channel,
            wrap: [TextureWrap::Clamp; 2],
            st: [s, t],
            along_u: [su, tu],
            along_v: [sv, tv],
        };
        self.filter(&on_face, FACE_WRAP, Some(face as u8), out)
    }

    /// Filter `lookup`'s region of texture (name, `wrap`, `face`) into `out`.
    fn filter(
        &mut self,
        lookup: &TextureLookup<'_>,
        wrap: [Wrap; 2],
        face: Option<u8>,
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
        let k = match self
            .open
            .iter()
            .position(|o| o.name == name && o.wrap == wrap && o.face == face)
        {
            Some(k) => k,
            None => {
                let t = self.set.open(name, wrap, face)?;
                self.open.push(OpenTexture {
                    name: name.into(),
                    wrap,
                    face,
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
