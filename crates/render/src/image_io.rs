//! Image files: 8-bit sRGB PNG (write, read) and linear f32 OpenEXR (write, read).
//!
//! Owns [`write_png`], [`write_png_gray`], [`write_apng`], [`read_png`], [`write_exr`],
//! [`read_exr`], and [`write_atomic`], through which every file is written.
//!
//! Conventions: [`Image`] values are linear. PNG output applies the exact sRGB transfer function
//! ([`srgb_encode`]) after clamping to [0, 1], rounds to 8 bits and tags the file sRGB. PNG input
//! (gray, gray+alpha, RGB, RGBA, palette; 1–16 bits) is decoded to linear with [`srgb_decode`];
//! alpha is dropped. Grey data pictures ([`write_png_gray`]) are written **without** the sRGB
//! curve: value v ∈ [0, 1] maps to round(255·v), since they are data, not colour.
//! OpenEXR files hold linear f32 R, G, B.
//!
//! Every failure is a typed [`ImageError`] naming the path (unwritable directory, bad file...).
//!
//! Files are written to a temporary name in the target's directory and renamed over it when
//! complete ([`write_atomic`]): a failed or interrupted write leaves no partial file under the
//! final name. OpenEXR files are encoded on one thread, blocks in increasing line order, so
//! their bytes are a function of the pixels alone (not of the run or the thread count).

use std::fs::File;
use std::io::{BufReader, BufWriter, Write};
use std::path::Path;

use glam::Vec3;

use crate::error::ImageError;
use crate::image::{srgb_decode, srgb_encode_u8, GrayImage, Image};

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> ImageError + '_ {
    move |source| ImageError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Write a file through `fill`: to a temporary name in `path`'s directory, then renamed to
/// `path` once `fill` and the flush succeeded. On failure the temporary is removed and `path`
/// is untouched. Errors name `path`.
pub fn write_atomic(
    path: impl AsRef<Path>,
    fill: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), ImageError> {
    write_atomic_with(path.as_ref(), |w| fill(w).map_err(io_err(path.as_ref())))
}

/// [`write_atomic`] for writers with their own error type (the encoders').
fn write_atomic_with(
    path: &Path,
    fill: impl FnOnce(&mut BufWriter<File>) -> Result<(), ImageError>,
) -> Result<(), ImageError> {
    let name = path.file_name().ok_or_else(|| ImageError::Io {
        path: path.to_path_buf(),
        source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"),
    })?;
    let mut temp_name = std::ffi::OsString::from(".");
    temp_name.push(name);
    temp_name.push(format!(".tmp{}", std::process::id()));
    let temp = path.with_file_name(temp_name);
    let mut w = BufWriter::new(File::create(&temp).map_err(io_err(path))?);
    let written = fill(&mut w)
        .and_then(|()| w.flush().map_err(io_err(path)))
        .and_then(|()| std::fs::rename(&temp, path).map_err(io_err(path)));
    if written.is_err() {
        drop(w);
        let _ = std::fs::remove_file(&temp);
    }
    written
}

fn encode_err(path: &Path) -> impl Fn(png::EncodingError) -> ImageError + '_ {
    move |e| match e {
        png::EncodingError::IoError(source) => ImageError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => ImageError::PngEncode {
            path: path.to_path_buf(),
            message: other.to_string(),
        },
    }
}

fn to_u8(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

fn write_png_bytes(
    path: &Path,
    width: u32,
    height: u32,
    color: png::ColorType,
    data: &[u8],
    srgb: bool,
) -> Result<(), ImageError> {
    write_atomic_with(path, |file| {
        let mut encoder = png::Encoder::new(file, width, height);
        encoder.set_color(color);
        encoder.set_depth(png::BitDepth::Eight);
        if srgb {
            encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        }
        let enc_err = encode_err(path);
        let mut writer = encoder.write_header().map_err(&enc_err)?;
        writer.write_image_data(data).map_err(&enc_err)?;
        writer.finish().map_err(&enc_err)
    })
}

/// Writes a linear RGB image as an 8-bit sRGB PNG.
pub fn write_png(path: impl AsRef<Path>, image: &Image) -> Result<(), ImageError> {
    let path = path.as_ref();
    let mut data = Vec::with_capacity(image.pixels().len() * 3);
    for c in image.pixels() {
        data.extend_from_slice(&[
            srgb_encode_u8(c.x),
            srgb_encode_u8(c.y),
            srgb_encode_u8(c.z),
        ]);
    }
    write_png_bytes(
        path,
        image.width(),
        image.height(),
        png::ColorType::Rgb,
        &data,
        true,
    )
}

/// Writes a single-channel image as an 8-bit greyscale PNG, `round(255·clamp(v, 0, 1))`, no sRGB curve.
pub fn write_png_gray(path: impl AsRef<Path>, image: &GrayImage) -> Result<(), ImageError> {
    let path = path.as_ref();
    let data: Vec<u8> = image
        .pixels()
        .iter()
        .map(|&v| to_u8(if v.is_nan() { 0.0 } else { v }))
        .collect();
    write_png_bytes(
        path,
        image.width(),
        image.height(),
        png::ColorType::Grayscale,
        &data,
        false,
    )
}

/// Reads a PNG into linear RGB (sRGB-decoded; alpha dropped).
pub fn read_png(path: impl AsRef<Path>) -> Result<Image, ImageError> {
    let path = path.as_ref();
    let dec_err = |e: png::DecodingError| match e {
        png::DecodingError::IoError(source) => ImageError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => ImageError::PngDecode {
            path: path.to_path_buf(),
            message: other.to_string(),
        },
    };
    let file = File::open(path).map_err(io_err(path))?;
    let mut decoder = png::Decoder::new(BufReader::new(file));
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(dec_err)?;
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).map_err(dec_err)?;
    let channels = match info.color_type {
        png::ColorType::Grayscale => 1,
        png::ColorType::GrayscaleAlpha => 2,
        png::ColorType::Rgb => 3,
        png::ColorType::Rgba => 4,
        png::ColorType::Indexed => {
            return Err(ImageError::PngDecode {
                path: path.to_path_buf(),
                message: "palette was not expanded".into(),
            })
        }
    };
    let bytes_per_sample = match info.bit_depth {
        png::BitDepth::Sixteen => 2,
        _ => 1,
    };
    let (w, h) = (info.width as usize, info.height as usize);
    let sample = |row: &[u8], i: usize| -> f32 {
        if bytes_per_sample == 2 {
            f32::from(u16::from_be_bytes([row[2 * i], row[2 * i + 1]])) / 65535.0
        } else {
            f32::from(row[i]) / 255.0
        }
    };
    let mut pixels = Vec::with_capacity(w * h);
    for y in 0..h {
        let row = &buf[y * info.line_size..(y + 1) * info.line_size];
        for x in 0..w {
            let base = x * channels;
            let c = if channels < 3 {
                Vec3::splat(srgb_decode(sample(row, base)))
            } else {
                Vec3::new(
                    srgb_decode(sample(row, base)),
                    srgb_decode(sample(row, base + 1)),
                    srgb_decode(sample(row, base + 2)),
                )
            };
            pixels.push(c);
        }
    }
    Image::from_pixels(info.width, info.height, pixels)
}

fn exr_err(path: &Path, e: exr::error::Error) -> ImageError {
    match e {
        exr::error::Error::Io(source) => ImageError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => ImageError::Exr {
            path: path.to_path_buf(),
            message: other.to_string(),
        },
    }
}

/// Writes a linear RGB image as OpenEXR with f32 channels.
pub fn write_exr(path: impl AsRef<Path>, image: &Image) -> Result<(), ImageError> {
    let path = path.as_ref();
    let w = image.width() as usize;
    use exr::prelude::{Image as ExrImage, SpecificChannels, Vec2, WritableImage};
    let channels = SpecificChannels::rgb(|Vec2(x, y): Vec2<usize>| {
        let c = image.pixels()[y * w + x];
        (c.x, c.y, c.z)
    });
    let exr = ExrImage::from_channels((w, image.height() as usize), channels);
    // One thread: blocks in increasing line order, so the bytes depend on the pixels only.
    write_atomic_with(path, |file| {
        exr.write()
            .non_parallel()
            .to_buffered(file)
            .map_err(|e| exr_err(path, e))
    })
}

/// Reads the first RGB(A) layer of an OpenEXR file as linear RGB (alpha dropped).
pub fn read_exr(path: impl AsRef<Path>) -> Result<Image, ImageError> {
    let path = path.as_ref();
    let img = exr::prelude::read_first_rgba_layer_from_file(
        path,
        |res, _| (res.width(), vec![Vec3::ZERO; res.width() * res.height()]),
        |(w, px): &mut (usize, Vec<Vec3>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * *w + pos.x()] = Vec3::new(r, g, b);
        },
    )
    .map_err(|e| exr_err(path, e))?;
    let size = img.layer_data.size;
    let (_, pixels) = img.layer_data.channel_data.pixels;
    Image::from_pixels(size.width() as u32, size.height() as u32, pixels)
}

/// Write frames of equal size as an animated PNG (APNG, sRGB 8-bit) playing at `fps`, looping.
pub fn write_apng(path: impl AsRef<Path>, frames: &[Image], fps: u16) -> Result<(), ImageError> {
    let path = path.as_ref();
    let Some(first) = frames.first() else {
        return Err(ImageError::PngEncode {
            path: path.to_path_buf(),
            message: "an animation needs at least one frame".into(),
        });
    };
    let (w, h) = (first.width(), first.height());
    for f in frames {
        if (f.width(), f.height()) != (w, h) {
            return Err(ImageError::PngEncode {
                path: path.to_path_buf(),
                message: "animation frames differ in size".into(),
            });
        }
    }
    let enc_err = encode_err(path);
    write_atomic_with(path, |file| {
        let mut encoder = png::Encoder::new(file, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        encoder
            .set_animated(frames.len() as u32, 0)
            .map_err(&enc_err)?;
        encoder.set_frame_delay(1, fps.max(1)).map_err(&enc_err)?;
        let mut writer = encoder.write_header().map_err(&enc_err)?;
        for f in frames {
            let data: Vec<u8> = f
                .pixels()
                .iter()
                .flat_map(|c| c.to_array().map(srgb_encode_u8))
                .collect();
            writer.write_image_data(&data).map_err(&enc_err)?;
        }
        writer.finish().map_err(&enc_err)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::image::srgb_encode;

    fn temp(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("render-image-io-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join(name)
    }

    fn gradient() -> Image {
        let mut img = Image::filled(7, 5, Vec3::ZERO);
        for y in 0..5 {
            for x in 0..7 {
                img.set(x, y, Vec3::new(x as f32 / 6.0, y as f32 / 4.0, 0.25));
            }
        }
        img
    }

    #[test]
    fn png_round_trip_within_quantization() {
        let path = temp("rt.png");
        let img = gradient();
        write_png(&path, &img).unwrap();
        let back = read_png(&path).unwrap();
        assert_eq!((back.width(), back.height()), (7, 5));
        for (a, b) in img.pixels().iter().zip(back.pixels()) {
            // One 8-bit step in sRGB space is at most ~0.5% of linear range near white.
            let ea = Vec3::new(srgb_encode(a.x), srgb_encode(a.y), srgb_encode(a.z));
            let eb = Vec3::new(srgb_encode(b.x), srgb_encode(b.y), srgb_encode(b.z));
            assert!(
                (ea - eb).abs().max_element() <= 0.5 / 255.0 + 1e-4,
                "{a} vs {b}"
            );
        }
        // Mid grey 0.5 linear is stored as sRGB 188, not 128.
        write_png(&path, &Image::filled(1, 1, Vec3::splat(0.5))).unwrap();
        let raw = std::fs::read(&path).unwrap();
        assert!(raw.starts_with(b"\x89PNG"));
        assert!((read_png(&path).unwrap().get(0, 0).x - srgb_decode(188.0 / 255.0)).abs() < 1e-6);
    }

    #[test]
    fn gray_png_is_linear_data() {
        let path = temp("gray.png");
        let g = GrayImage::from_pixels(3, 1, vec![0.0, 0.5, 1.0]).unwrap();
        write_png_gray(&path, &g).unwrap();
        let back = read_png(&path).unwrap();
        // Reading applies sRGB decode; undo it to see the stored bytes.
        let stored: Vec<u8> = back
            .pixels()
            .iter()
            .map(|c| to_u8(srgb_encode(c.x)))
            .collect();
        assert_eq!(stored, vec![0, 128, 255]);
    }

    #[test]
    fn sixteen_bit_gray_alpha_png_is_decoded() {
        let path = temp("g16.png");
        {
            let file = File::create(&path).unwrap();
            let mut enc = png::Encoder::new(BufWriter::new(file), 2, 1);
            enc.set_color(png::ColorType::GrayscaleAlpha);
            enc.set_depth(png::BitDepth::Sixteen);
            let mut w = enc.write_header().unwrap();
            // Pixel 0: grey 65535 (white), alpha 0; pixel 1: grey 0x8000, alpha 65535.
            w.write_image_data(&[0xff, 0xff, 0, 0, 0x80, 0x00, 0xff, 0xff])
                .unwrap();
        }
        let img = read_png(&path).unwrap();
        assert_eq!(img.get(0, 0), Vec3::ONE);
        let expected = srgb_decode(32768.0 / 65535.0);
        assert!((img.get(1, 0) - Vec3::splat(expected)).abs().max_element() < 1e-6);
    }

    #[test]
    fn exr_round_trip_is_exact() {
        let path = temp("rt.exr");
        let mut img = gradient();
        img.set(0, 0, Vec3::new(12.5, -0.25, 1e-4));
        write_exr(&path, &img).unwrap();
        let back = read_exr(&path).unwrap();
        assert_eq!(back, img);
    }

    /// A noisy image of many EXR blocks, so a parallel writer could reorder them.
    fn noisy(width: u32, height: u32) -> Image {
        let mut img = Image::filled(width, height, Vec3::ZERO);
        let mut h = 0x9e37_79b9u32;
        for y in 0..height {
            for x in 0..width {
                h = h.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                img.set(
                    x,
                    y,
                    Vec3::new(h as f32 / u32::MAX as f32, x as f32, y as f32),
                );
            }
        }
        img
    }

    #[test]
    fn exr_bytes_do_not_depend_on_runs_or_threads() {
        let img = noisy(96, 256);
        let bytes: Vec<Vec<u8>> = [1, 2, 4, 8, 1, 8]
            .into_iter()
            .enumerate()
            .map(|(k, threads)| {
                let path = temp(&format!("repro_{k}.exr"));
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                pool.install(|| write_exr(&path, &img)).unwrap();
                std::fs::read(&path).unwrap()
            })
            .collect();
        for b in &bytes[1..] {
            assert!(b == &bytes[0], "EXR bytes differ between runs");
        }
        assert_eq!(read_exr(temp("repro_0.exr")).unwrap(), img);
    }

    #[test]
    fn a_failed_write_leaves_neither_the_file_nor_a_temporary() {
        let dir = temp("atomic");
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("out.png");
        let failed = write_atomic(&path, |w| {
            w.write_all(b"half a file")?;
            Err(std::io::Error::other("disk full"))
        });
        assert!(matches!(failed, Err(ImageError::Io { .. })), "{failed:?}");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "nothing left");
        // An old file survives a failed rewrite untouched.
        write_png(&path, &gradient()).unwrap();
        let before = std::fs::read(&path).unwrap();
        let failed = write_atomic(&path, |_| Err(std::io::Error::other("disk full")));
        assert!(failed.is_err());
        assert_eq!(std::fs::read(&path).unwrap(), before);
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        // A directory in the way is an error naming the path, not a panic.
        assert!(matches!(
            write_png(&dir, &gradient()),
            Err(ImageError::Io { .. })
        ));
    }

    #[test]
    fn unwritable_and_missing_paths_are_typed_errors() {
        let img = Image::filled(2, 2, Vec3::ONE);
        let bad = Path::new("/nonexistent-dir/x/out.png");
        assert!(matches!(write_png(bad, &img), Err(ImageError::Io { .. })));
        assert!(matches!(
            write_exr("/nonexistent-dir/x/out.exr", &img),
            Err(ImageError::Io { .. })
        ));
        let g = img.luminance();
        assert!(matches!(
            write_png_gray(bad, &g),
            Err(ImageError::Io { .. })
        ));
        assert!(matches!(
            read_png("/nonexistent-dir/in.png"),
            Err(ImageError::Io { .. })
        ));
        let junk = temp("junk.png");
        std::fs::write(&junk, b"not a png").unwrap();
        assert!(matches!(read_png(&junk), Err(ImageError::PngDecode { .. })));
    }

    #[test]
    fn apng_has_every_frame() {
        let dir = std::env::temp_dir().join(format!("render-apng-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.png");
        let frames: Vec<Image> = (0..3)
            .map(|k| Image::filled(4, 3, Vec3::splat(k as f32 / 2.0)))
            .collect();
        write_apng(&path, &frames, 24).unwrap();
        let decoder = png::Decoder::new(BufReader::new(File::open(&path).unwrap()));
        let reader = decoder.read_info().unwrap();
        assert_eq!(reader.info().animation_control().unwrap().num_frames, 3);
        assert!(write_apng(&path, &[], 24).is_err());
        let _ = std::fs::remove_dir_all(dir);
    }
}
