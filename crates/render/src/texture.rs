//! Image texture maps served by the shadermap machinery: the same sparse tiled pyramid,
//! [`TileCache`] and FELINE filter as shadermaps (paper §3.4: "the dynamic phase accesses the
//! shadermap data as if it were a texture" — here, conversely, a texture is a map whose tiles come
//! from an image instead of a static phase).
//!
//! A [`TextureMap`] is a [`Producer`]: level 0 is the image itself (W×H, powers of two), and
//! level L+1 is the 2×2 box filter of level L (`t_{L+1}(i, j) = ¼·Σ t_L(2i+a, 2j+b)`, a, b ∈ {0, 1},
//! indices clamped where a level is one texel wide), i.e. level L is the box filter of the image
//! over 2^L × 2^L pixels. The levels are built once in [`TextureMap::new`]; producing a tile copies
//! texels out, so a tile is a pure function of (image, level, tx, ty) as the cache requires.
//!
//! [`register_texture`] adds a texture to a caller-owned [`TileCache`] (kept apart from the
//! renderer's shadermap cache, so a static phase that reads textures sees no camera or light).
//!
//! Invariants: no allocation while producing; bad sizes are typed errors, never panics.

use crate::image::Image;
use shadermap::{
    ChannelLayout, MapId, Producer, ProducerError, Pyramid, ShadermapDesc, TileCache, TileGrid,
    Wrap,
};

/// What can go wrong building a texture.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    /// Width or height is not a power of two.
    #[error("texture `{name}` is {width}×{height}; sides must be powers of two")]
    NotPowerOfTwo {
        /// Texture name.
        name: String,
        /// Image width.
        width: u32,
        /// Image height.
        height: u32,
    },
    /// One or three channels only.
    #[error("texture `{name}`: {channels} channels requested (1 or 3 allowed)")]
    Channels {
        /// Texture name.
        name: String,
        /// Requested channels.
        channels: usize,
    },
    /// The image could not be read.
    #[error(transparent)]
    Image(#[from] crate::error::ImageError),
    /// The map could not be registered.
    #[error(transparent)]
    Shadermap(#[from] shadermap::Error),
}

/// A box-filtered image pyramid that produces tiles on demand.
#[derive(Debug, Clone)]
pub struct TextureMap {
    width: u32,
    height: u32,
    channels: usize,
    /// Level L: `max(1, W>>L) × max(1, H>>L)` texels, row-major, channels interleaved.
    levels: Vec<Vec<f32>>,
}

impl TextureMap {
    /// The pyramid of `image` with 1 (red) or 3 (RGB) channels.
    pub fn new(name: &str, image: &Image, channels: usize) -> Result<Self, TextureError> {
        let (width, height) = (image.width(), image.height());
        if !width.is_power_of_two() || !height.is_power_of_two() {
            return Err(TextureError::NotPowerOfTwo {
                name: name.into(),
                width,
                height,
            });
        }
        if channels != 1 && channels != 3 {
            return Err(TextureError::Channels {
                name: name.into(),
                channels,
            });
        }
        let base: Vec<f32> = image
            .pixels()
            .iter()
            .flat_map(|p| [p.x, p.y, p.z].into_iter().take(channels))
            .collect();
        let mut levels = vec![base];
        let (mut w, mut h) = (width, height);
        while w > 1 || h > 1 {
            let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
            let prev = &levels[levels.len() - 1];
            let mut next = vec![0.0; (nw * nh) as usize * channels];
            for j in 0..nh {
                for i in 0..nw {
                    for (a, b) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                        let (x, y) = ((2 * i + a).min(w - 1), (2 * j + b).min(h - 1));
                        let src = (y * w + x) as usize * channels;
                        let dst = (j * nw + i) as usize * channels;
                        for c in 0..channels {
                            next[dst + c] += 0.25 * prev[src + c];
                        }
                    }
                }
            }
            levels.push(next);
            (w, h) = (nw, nh);
        }
        Ok(TextureMap {
            width,
            height,
            channels,
            levels,
        })
    }

    /// Level-0 width.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Level-0 height.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Channels per texel.
    pub fn channels(&self) -> usize {
        self.channels
    }

    /// Number of levels (down to 1×1).
    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    /// Texel (i, j) of `level`, or `None` outside it.
    pub fn texel(&self, level: usize, i: u32, j: u32) -> Option<&[f32]> {
        let w = (self.width >> level).max(1);
        let h = (self.height >> level).max(1);
        if i >= w || j >= h {
            return None;
        }
        let k = (j * w + i) as usize * self.channels;
        self.levels.get(level)?.get(k..k + self.channels)
    }
}

impl Producer for TextureMap {
    fn produce(&self, g: &TileGrid, out: &mut [f32]) -> Result<(), ProducerError> {
        let c = self.channels.min(g.channels);
        for y in 0..g.ny {
            for x in 0..g.nx {
                let k = (y * g.nx + x) as usize * g.channels;
                let texel = self.texel(g.level as usize, g.x0 + x, g.y0 + y);
                if let (Some(t), Some(o)) = (texel, out.get_mut(k..k + c)) {
                    o.copy_from_slice(&t[..c]);
                }
            }
        }
        Ok(())
    }
}

/// Register `image` as texture `name` in `cache` (tile side 16), with the given wrap modes.
pub fn register_texture(
    cache: &mut TileCache,
    name: &str,
    image: &Image,
    channels: usize,
    wrap: (Wrap, Wrap),
) -> Result<MapId, TextureError> {
    let map = TextureMap::new(name, image, channels)?;
    let names: &[&str] = if channels == 1 {
        &["value"]
    } else {
        &["r", "g", "b"]
    };
    let desc = ShadermapDesc {
        name: name.into(),
        channels: ChannelLayout::new(names.iter().copied())?,
        pyramid: Pyramid::new(map.width, map.height, 16, wrap.0, wrap.1)?,
    };
    Ok(cache.register(desc, map)?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;
    use shadermap::{CacheConfig, Filter, Footprint};

    fn gradient(w: u32, h: u32) -> Image {
        let px = (0..w * h)
            .map(|k| Vec3::new((k % w) as f32 / w as f32, (k / w) as f32 / h as f32, 0.5))
            .collect();
        Image::from_pixels(w, h, px).unwrap()
    }

    #[test]
    fn levels_are_box_filters_and_keep_the_mean() {
        let t = TextureMap::new("g", &gradient(8, 4), 3).unwrap();
        assert_eq!(t.levels(), 4);
        let mean0: f32 = t.levels[0].iter().step_by(3).sum::<f32>() / 32.0;
        let top = t.texel(3, 0, 0).unwrap();
        assert!((top[0] - mean0).abs() < 1e-5, "{top:?} vs {mean0}");
        assert!((top[2] - 0.5).abs() < 1e-6);
        assert!(t.texel(3, 1, 0).is_none());
    }

    #[test]
    fn bad_sizes_are_errors() {
        assert!(matches!(
            TextureMap::new("x", &gradient(6, 4), 3),
            Err(TextureError::NotPowerOfTwo { .. })
        ));
        assert!(matches!(
            TextureMap::new("x", &gradient(4, 4), 2),
            Err(TextureError::Channels { .. })
        ));
    }

    #[test]
    fn a_lookup_through_feline_reads_the_image() {
        let mut cache = TileCache::new(CacheConfig::default());
        let img = Image::filled(32, 32, Vec3::new(0.2, 0.4, 0.6));
        let id = register_texture(&mut cache, "c", &img, 3, (Wrap::Clamp, Wrap::Clamp)).unwrap();
        let mut s = cache.sampler();
        let mut out = [0.0; 3];
        let fp = Footprint::new(0.3, 0.7, 0.05, 0.0, 0.0, 0.01);
        s.lookup(id, &Filter::default(), &fp, &mut out);
        for (o, e) in out.iter().zip([0.2, 0.4, 0.6]) {
            assert!((o - e).abs() < 1e-5, "{out:?}");
        }
    }
}
