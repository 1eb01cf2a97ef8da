//! Loading image files into linear float tables: PNG (8 and 16 bit), JPEG, OpenEXR.
//!
//! | file data | channels | default colour space | value |
//! | --- | --- | --- | --- |
//! | 8-bit RGB / RGBA (PNG, JPEG) | 3 / 4 | sRGB | `srgb_to_linear(b / 255)` |
//! | 8-bit grey / grey+alpha | 1 / 2 | linear (data: heights, masks) | `b / 255` |
//! | 16-bit (PNG) | 1–4 | linear | `w / 65535` |
//! | float (EXR) | 3 / 4 | linear (EXR is linear by definition) | as stored |
//!
//! [`LoadOptions::color_space`] overrides the default for the colour channels of integer
//! images ([`ColorSpace::Srgb`] decodes them with the IEC 61966-2-1 curve,
//! [`ColorSpace::Linear`] keeps `b / max`); float data and alpha are always linear. PNG
//! `gAMA`/`sRGB`/`iCCP` chunks are not interpreted. Rows come top row first, which is the
//! [`Table`] memory order, so no flip is needed here.
//!
//! Decoding is done by the `image` crate. Every failure is a [`LoadError`] naming the file
//! and the reason; nothing panics.
//!
//! The data may come from anyone (an upload to a web server), so the size an image declares
//! in its header is checked before any pixel buffer is allocated: at most [`MAX_SIDE`] texels
//! along either axis and [`MAX_TEXELS`] in all, else [`LoadError::TooLarge`]. The decoder's
//! own allocations are capped at [`MAX_DECODE_BYTES`].

use crate::color_space::{srgb_to_linear, ColorSpace};
use crate::table::Table;
use core::fmt;
use image::{DynamicImage, ImageReader, Limits};
use std::io::Cursor;
use std::path::{Path, PathBuf};

/// The largest width or height a loaded image may declare.
pub const MAX_SIDE: u32 = 16_384;

/// The largest number of texels a loaded image may declare (8192 × 8192): a 4-channel table
/// of that size is 1 GiB of `f32`.
pub const MAX_TEXELS: u64 = 1 << 26;

/// The most the decoder may allocate for one image (its output buffer included).
pub const MAX_DECODE_BYTES: u64 = 1 << 30;

/// The largest image file [`load_table`] reads.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// Why a file could not be loaded.
#[derive(Debug)]
pub enum LoadError {
    /// The file could not be opened or read.
    Io {
        /// The file.
        file: PathBuf,
        /// The operating-system error.
        source: std::io::Error,
    },
    /// The data is not a readable image (unknown format, corrupt or truncated data).
    Decode {
        /// The file (`<memory>` for in-memory data).
        file: PathBuf,
        /// The decoder's message.
        reason: String,
    },
    /// The image was decoded but cannot become a table (a zero size, or a pixel layout the
    /// tables do not hold).
    Unsupported {
        /// The file.
        file: PathBuf,
        /// What was wrong.
        reason: String,
    },
    /// The image declares a size beyond [`MAX_SIDE`] or [`MAX_TEXELS`]; refused before its
    /// pixels are allocated or decoded.
    TooLarge {
        /// The file.
        file: PathBuf,
        /// The declared width.
        width: u64,
        /// The declared height.
        height: u64,
    },
}

impl LoadError {
    /// The file the error is about.
    #[must_use]
    pub fn file(&self) -> &Path {
        match self {
            LoadError::Io { file, .. }
            | LoadError::Decode { file, .. }
            | LoadError::Unsupported { file, .. }
            | LoadError::TooLarge { file, .. } => file,
        }
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoadError::Io { file, source } => {
                write!(f, "{}: cannot read the file: {source}", file.display())
            }
            LoadError::Decode { file, reason } => {
                write!(f, "{}: not a readable image: {reason}", file.display())
            }
            LoadError::Unsupported { file, reason } => {
                write!(f, "{}: unsupported image: {reason}", file.display())
            }
            LoadError::TooLarge {
                file,
                width,
                height,
            } => write!(
                f,
                "{}: image too large: {width}x{height} texels (the limit is {MAX_SIDE} per side \
                 and {MAX_TEXELS} in all)",
                file.display()
            ),
        }
    }
}

impl std::error::Error for LoadError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            LoadError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// Options for [`load_table`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoadOptions {
    /// Colour space of the colour channels of integer images; `None` for the default of the
    /// table in the module documentation.
    pub color_space: Option<ColorSpace>,
}

/// Loads an image file (PNG, JPEG or EXR; the format is guessed from the content) into a
/// linear float table.
///
/// # Errors
/// [`LoadError::Io`] when the file cannot be read (or is not a regular file, or is larger
/// than [`MAX_FILE_BYTES`]), [`LoadError::Decode`] when it is not a
/// readable image, [`LoadError::Unsupported`] for an empty image, [`LoadError::TooLarge`]
/// for one that declares more than [`MAX_SIDE`] texels per side or [`MAX_TEXELS`] in all.
pub fn load_table(path: impl AsRef<Path>, options: LoadOptions) -> Result<Table, LoadError> {
    let path = path.as_ref();
    let bytes = read_file(path).map_err(|source| LoadError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    decode(&bytes, path, options)
}

/// Reads a regular file of at most [`MAX_FILE_BYTES`]: a device such as `/dev/zero` or a
/// FIFO (which a document's path may name) is refused instead of being read forever.
fn read_file(path: &Path) -> std::io::Result<Vec<u8>> {
    use std::io::{Error, ErrorKind, Read};
    let not_regular = || Error::new(ErrorKind::InvalidInput, "not a regular file");
    // Checked before opening too: opening a FIFO blocks until someone writes to it.
    if !std::fs::metadata(path)?.is_file() {
        return Err(not_regular());
    }
    let file = std::fs::File::open(path)?;
    let meta = file.metadata()?;
    if !meta.is_file() {
        return Err(not_regular());
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(Error::new(
            ErrorKind::InvalidInput,
            format!(
                "the file is {} bytes, more than the {MAX_FILE_BYTES} an image may have",
                meta.len()
            ),
        ));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    // `take`: a file that grows while it is read still stops at the limit.
    file.take(MAX_FILE_BYTES).read_to_end(&mut bytes)?;
    Ok(bytes)
}

/// Decodes an image held in memory; errors name the file `<memory>`.
///
/// ```
/// use proctex_tables::load::{load_table_from_memory, LoadError, LoadOptions};
/// // A 1×1 8-bit RGB PNG holding sRGB (255, 128, 0).
/// let mut bytes = Vec::new();
/// let mut enc = png::Encoder::new(&mut bytes, 1, 1);
/// enc.set_color(png::ColorType::Rgb);
/// enc.write_header().unwrap().write_image_data(&[255, 128, 0]).unwrap();
/// let t = load_table_from_memory(&bytes, LoadOptions::default()).unwrap();
/// assert_eq!(t.texel(0, 0)[0], 1.0);
/// assert!((t.texel(0, 0)[1] - 0.2158605).abs() < 1e-6); // decoded to linear
/// // Garbage is an error, not a panic.
/// let e = load_table_from_memory(b"not an image", LoadOptions::default()).unwrap_err();
/// assert!(matches!(e, LoadError::Decode { .. }));
/// ```
///
/// # Errors
/// As for [`load_table`], without [`LoadError::Io`].
pub fn load_table_from_memory(bytes: &[u8], options: LoadOptions) -> Result<Table, LoadError> {
    decode(bytes, Path::new("<memory>"), options)
}

/// Refuses a declared size beyond the limits, before anything is allocated for it.
fn check_size(width: u64, height: u64, path: &Path) -> Result<(), LoadError> {
    let side = u64::from(MAX_SIDE);
    if width > side || height > side || width.saturating_mul(height) > MAX_TEXELS {
        return Err(LoadError::TooLarge {
            file: path.to_path_buf(),
            width,
            height,
        });
    }
    Ok(())
}

/// Reads a grey (`Y`, optionally with `A`) OpenEXR image — the form the writer uses for
/// scalar data, which the `image` crate does not decode. `None` for any other layout (or a
/// file the `image` crate should report on).
fn decode_grey_exr(bytes: &[u8], path: &Path) -> Option<Result<Table, LoadError>> {
    use exr::prelude::*;
    if !bytes.starts_with(&[0x76, 0x2f, 0x31, 0x01]) {
        return None;
    }
    // The headers first: every layer's declared size is checked before the pixel data is
    // read (the reader allocates whole layers).
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false).ok()?;
    for header in &meta.headers {
        let size = header.layer_size;
        if let Err(e) = check_size(size.width() as u64, size.height() as u64, path) {
            return Some(Err(e));
        }
    }
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
        .ok()?;
    let layer = &image.layer_data;
    let names: Vec<String> = layer
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    // Channels are stored sorted by name.
    let order: Vec<usize> = match names
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["Y"] => vec![0],
        ["A", "Y"] => vec![1, 0],
        _ => return None,
    };
    let (w, h) = (layer.size.width(), layer.size.height());
    let planes: Vec<Vec<f32>> = order
        .iter()
        .map(|&k| {
            layer.channel_data.list[k]
                .sample_data
                .values_as_f32()
                .collect()
        })
        .collect();
    let mut data = Vec::with_capacity(w * h * planes.len());
    for i in 0..w * h {
        for p in &planes {
            data.push(p.get(i).copied().unwrap_or(0.0));
        }
    }
    Some(
        Table::new(w, h, planes.len(), data).map_err(|e| LoadError::Unsupported {
            file: path.to_path_buf(),
            reason: e.to_string(),
        }),
    )
}

/// Decodes with the `image` crate under the size limits: the declared size is read from the
/// header and checked first, then the decoder runs with [`MAX_DECODE_BYTES`] as its budget.
fn decode_image(bytes: &[u8], path: &Path) -> Result<DynamicImage, LoadError> {
    let decode_error = |e: &dyn fmt::Display| LoadError::Decode {
        file: path.to_path_buf(),
        reason: e.to_string(),
    };
    let reader = || -> Result<ImageReader<Cursor<&[u8]>>, LoadError> {
        let mut reader = ImageReader::new(Cursor::new(bytes))
            .with_guessed_format()
            .map_err(|e| decode_error(&e))?;
        let mut limits = Limits::default();
        limits.max_image_width = Some(MAX_SIDE);
        limits.max_image_height = Some(MAX_SIDE);
        limits.max_alloc = Some(MAX_DECODE_BYTES);
        reader.limits(limits);
        Ok(reader)
    };
    // Without limits, to report the declared size rather than the decoder's limit message.
    let mut probe = reader()?;
    probe.no_limits();
    let (w, h) = probe.into_dimensions().map_err(|e| decode_error(&e))?;
    check_size(u64::from(w), u64::from(h), path)?;
    reader()?.decode().map_err(|e| decode_error(&e))
}

fn decode(bytes: &[u8], path: &Path, options: LoadOptions) -> Result<Table, LoadError> {
    if let Some(t) = decode_grey_exr(bytes, path) {
        return t;
    }
    let img = decode_image(bytes, path)?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    let unsupported = |reason: String| LoadError::Unsupported {
        file: path.to_path_buf(),
        reason,
    };
    if w == 0 || h == 0 {
        return Err(unsupported(format!("empty image {w}x{h}")));
    }
    // Integer data: (values normalised to [0, 1], channels, bits).
    let (raw, channels, colour_default): (Vec<f32>, usize, ColorSpace) = match img {
        DynamicImage::ImageLuma8(b) => (norm8(b.as_raw()), 1, ColorSpace::Linear),
        DynamicImage::ImageLumaA8(b) => (norm8(b.as_raw()), 2, ColorSpace::Linear),
        DynamicImage::ImageRgb8(b) => (norm8(b.as_raw()), 3, ColorSpace::Srgb),
        DynamicImage::ImageRgba8(b) => (norm8(b.as_raw()), 4, ColorSpace::Srgb),
        DynamicImage::ImageLuma16(b) => (norm16(b.as_raw()), 1, ColorSpace::Linear),
        DynamicImage::ImageLumaA16(b) => (norm16(b.as_raw()), 2, ColorSpace::Linear),
        DynamicImage::ImageRgb16(b) => (norm16(b.as_raw()), 3, ColorSpace::Linear),
        DynamicImage::ImageRgba16(b) => (norm16(b.as_raw()), 4, ColorSpace::Linear),
        // Float data moves into the table as it is: no second copy of a large image.
        DynamicImage::ImageRgb32F(b) => {
            return Table::new(w, h, 3, b.into_raw()).map_err(|e| unsupported(e.to_string()))
        }
        DynamicImage::ImageRgba32F(b) => {
            return Table::new(w, h, 4, b.into_raw()).map_err(|e| unsupported(e.to_string()))
        }
        other => {
            let b = other.to_rgba32f();
            drop(other);
            return Table::new(w, h, 4, b.into_raw()).map_err(|e| unsupported(e.to_string()));
        }
    };
    let space = options.color_space.unwrap_or(colour_default);
    let mut data = raw;
    if space == ColorSpace::Srgb {
        // Colour channels only: alpha (channel 1 of grey+alpha, 3 of RGBA) stays linear.
        let colour = if channels == 2 || channels == 4 {
            channels - 1
        } else {
            channels
        };
        for px in data.chunks_exact_mut(channels) {
            for v in &mut px[..colour] {
                *v = srgb_to_linear(*v);
            }
        }
    }
    Table::new(w, h, channels, data).map_err(|e| unsupported(e.to_string()))
}

fn norm8(b: &[u8]) -> Vec<f32> {
    b.iter().map(|&x| f32::from(x) / 255.0).collect()
}

fn norm16(b: &[u16]) -> Vec<f32> {
    b.iter().map(|&x| f32::from(x) / 65535.0).collect()
}
