//! Encoding rasters to files: PNG (8/16-bit) and OpenEXR (32-bit float, linear).
//!
//! Every writer goes through [`AtomicFile`]: the bytes go to a temporary file in the target
//! folder, which is renamed over the target only once complete. A failed or interrupted write
//! leaves no partial file behind and never destroys an existing one.
//!
//! Rasters are row-major, top row first, `channels` interleaved floats per pixel (1 = grey,
//! 3 = RGB, 4 = RGBA), linear light. PNG encoding applies the sRGB transfer function to
//! colour data when asked ([`ColorSpace::Srgb`]); data (heights, masks) is written linearly.

use std::fmt;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use crate::color_space::{linear_to_srgb, linear_to_srgb8, ColorSpace};
use crate::png_data::ImageData;

/// Bit depth of an integer image format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Depth {
    /// 8 bits per channel.
    Eight,
    /// 16 bits per channel.
    Sixteen,
}

impl Depth {
    /// Bytes per sample: 1 or 2.
    #[must_use]
    pub fn bytes(self) -> usize {
        match self {
            Depth::Eight => 1,
            Depth::Sixteen => 2,
        }
    }
}

/// A file format chosen from a path's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// Portable Network Graphics.
    Png,
    /// OpenEXR.
    Exr,
}

impl Format {
    /// The format for `path`'s extension (case-insensitive), if supported.
    pub fn from_path(path: &Path) -> Result<Format, WriteError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => Ok(Format::Png),
            Some("exr") => Ok(Format::Exr),
            _ => Err(WriteError::UnsupportedFormat {
                path: path.to_path_buf(),
                extension: ext.unwrap_or_default(),
            }),
        }
    }
}

/// A borrowed raster to encode.
#[derive(Clone, Copy, Debug)]
pub struct RasterRef<'a> {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Channels per pixel (1, 2, 3 or 4).
    pub channels: usize,
    /// `width * height * channels` floats, top row first.
    pub data: &'a [f32],
}

/// Why a raster could not be written.
#[derive(Debug)]
pub enum WriteError {
    /// The extension names no supported format.
    UnsupportedFormat {
        /// Target path.
        path: PathBuf,
        /// The extension found (may be empty).
        extension: String,
    },
    /// The raster's shape is inconsistent.
    Shape(String),
    /// An I/O error on the temporary or final file.
    Io {
        /// The path involved.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The encoder failed.
    Encode {
        /// Target path.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
}

impl fmt::Display for WriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WriteError::UnsupportedFormat { path, extension } => write!(
                f,
                "cannot write '{}': unsupported extension '{}' (valid: png, exr)",
                path.display(),
                extension
            ),
            WriteError::Shape(m) => write!(f, "invalid raster: {m}"),
            WriteError::Io { path, source } => {
                write!(f, "cannot write '{}': {source}", path.display())
            }
            WriteError::Encode { path, message } => {
                write!(f, "cannot encode '{}': {message}", path.display())
            }
        }
    }
}

impl std::error::Error for WriteError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            WriteError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

/// A file written under a temporary name and renamed into place on [`AtomicFile::commit`].
/// Dropping it uncommitted removes the temporary file.
#[derive(Debug)]
pub struct AtomicFile {
    target: PathBuf,
    temp: PathBuf,
    file: Option<BufWriter<File>>,
}

impl AtomicFile {
    /// Creates the temporary file beside `target`. Fails if the folder does not exist or is
    /// not writable.
    pub fn create(target: &Path) -> Result<AtomicFile, WriteError> {
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        if name.is_empty() {
            return Err(WriteError::Io {
                path: target.to_path_buf(),
                source: std::io::Error::new(std::io::ErrorKind::InvalidInput, "no file name"),
            });
        }
        for attempt in 0..100u32 {
            let temp = dir.join(format!(".{name}.{}-{attempt}.tmp", std::process::id()));
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&temp)
            {
                Ok(f) => {
                    return Ok(AtomicFile {
                        target: target.to_path_buf(),
                        temp,
                        file: Some(BufWriter::new(f)),
                    })
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
                Err(e) => {
                    return Err(WriteError::Io {
                        path: target.to_path_buf(),
                        source: e,
                    })
                }
            }
        }
        Err(WriteError::Io {
            path: target.to_path_buf(),
            source: std::io::Error::other("could not create a temporary file"),
        })
    }

    /// The writer for the temporary file.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        self.file.as_mut().expect("writer used after commit")
    }

    /// The target path.
    #[must_use]
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Flushes, syncs and renames the temporary file over the target.
    pub fn commit(mut self) -> Result<(), WriteError> {
        let io = |e| WriteError::Io {
            path: self.target.clone(),
            source: e,
        };
        let file = self.file.take().expect("committed twice");
        let file = file.into_inner().map_err(|e| io(e.into_error()))?;
        file.sync_all().map_err(io)?;
        drop(file);
        std::fs::rename(&self.temp, &self.target).map_err(io)
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if self.file.take().is_some() {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

fn check(r: &RasterRef<'_>) -> Result<(), WriteError> {
    if r.width == 0 || r.height == 0 {
        return Err(WriteError::Shape(format!(
            "size {}x{} has a zero side",
            r.width, r.height
        )));
    }
    if !(1..=4).contains(&r.channels) {
        return Err(WriteError::Shape(format!(
            "{} channels (valid: 1 to 4)",
            r.channels
        )));
    }
    if r.data.len() != r.width * r.height * r.channels {
        return Err(WriteError::Shape(format!(
            "{} values for {}x{}x{}",
            r.data.len(),
            r.width,
            r.height,
            r.channels
        )));
    }
    Ok(())
}

/// Quantises a linear value to an integer code of `max` levels, encoding colour channels
/// (not alpha) as sRGB when `space` is [`ColorSpace::Srgb`]. Rounds to nearest.
#[must_use]
pub fn quantize(v: f32, space: ColorSpace, is_alpha: bool, max: u32) -> u32 {
    if space == ColorSpace::Srgb && !is_alpha && max == 255 {
        // The same code from a table (the formula below, without a `powf`).
        return u32::from(linear_to_srgb8(v));
    }
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    let e = if space == ColorSpace::Srgb && !is_alpha {
        linear_to_srgb(v)
    } else {
        v
    };
    (e * max as f32 + 0.5) as u32
}

/// A PNG encoder with the header fields of a `width × height × channels` image.
fn png_encoder<W: Write>(
    w: W,
    width: usize,
    height: usize,
    channels: usize,
    depth: Depth,
    space: ColorSpace,
) -> png::Encoder<'static, W> {
    let mut enc = png::Encoder::new(w, width as u32, height as u32);
    enc.set_color(match channels {
        1 => png::ColorType::Grayscale,
        2 => png::ColorType::GrayscaleAlpha,
        3 => png::ColorType::Rgb,
        _ => png::ColorType::Rgba,
    });
    enc.set_depth(match depth {
        Depth::Eight => png::BitDepth::Eight,
        Depth::Sixteen => png::BitDepth::Sixteen,
    });
    if space == ColorSpace::Srgb {
        enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
    } else {
        enc.set_source_gamma(png::ScaledFloat::new(1.0));
    }
    enc
}

/// Quantises interleaved linear floats into PNG sample bytes (big-endian for 16 bits) in
/// `bytes` (`data.len()` samples of [`Depth::bytes`] each).
fn quantize_into(data: &[f32], channels: usize, depth: Depth, space: ColorSpace, bytes: &mut [u8]) {
    use rayon::prelude::*;
    // Grey + alpha and RGBA carry alpha last, which stays linear.
    let alpha = channels.is_multiple_of(2);
    // Whole pixels per chunk, quantised pixel by pixel (the channel from the position in
    // the pixel, not a division per value); chunks in parallel, each value on its own, so
    // the bytes do not depend on the split.
    let chunk = channels * 4096;
    let sb = depth.bytes();
    bytes
        .par_chunks_mut(chunk * sb)
        .zip(data.par_chunks(chunk))
        .with_max_len(1)
        .for_each(|(out, vals)| {
            for (o, px) in out
                .chunks_exact_mut(channels * sb)
                .zip(vals.chunks_exact(channels))
            {
                for (c, &v) in px.iter().enumerate() {
                    let is_alpha = alpha && c == channels - 1;
                    match depth {
                        Depth::Eight => o[c] = quantize(v, space, is_alpha, 255) as u8,
                        Depth::Sixteen => o[2 * c..2 * c + 2].copy_from_slice(
                            &(quantize(v, space, is_alpha, 65535) as u16).to_be_bytes(),
                        ),
                    }
                }
            }
        });
}

/// Writes a `width × height × channels` PNG file atomically, band of rows by band of rows,
/// without ever holding the whole image: `fill(first_row, buf)` must fill `buf` with the
/// interleaved linear floats of the rows `first_row ..` (`buf.len()` is a whole number of
/// rows, at most `band_rows`; the last band may be shorter). Each band is quantised and
/// encoded while `fill` computes the next one (both in rayon's current pool). The file has
/// the same bytes as [`write_png`] of the whole raster, for any `band_rows`
/// ([`crate::png_data`] cuts the image data by the row length alone). Memory: two bands of
/// floats and one of quantised bytes, plus the encoder's pending rows (less than one
/// segment) and the segments in flight.
#[allow(clippy::too_many_arguments)]
pub fn write_png_bands<F>(
    path: &Path,
    width: usize,
    height: usize,
    channels: usize,
    depth: Depth,
    space: ColorSpace,
    band_rows: usize,
    mut fill: F,
) -> Result<(), WriteError>
where
    F: FnMut(usize, &mut [f32]) + Send,
{
    if width == 0 || height == 0 || !(1..=4).contains(&channels) {
        return Err(WriteError::Shape(format!(
            "{width}x{height} with {channels} channel(s) (valid: non-zero sides, 1 to 4 channels)"
        )));
    }
    let encode = |message: String| WriteError::Encode {
        path: path.to_path_buf(),
        message,
    };
    let mut file = AtomicFile::create(path)?;
    {
        let enc = png_encoder(file.writer(), width, height, channels, depth, space);
        let mut writer = enc.write_header().map_err(|e| encode(e.to_string()))?;
        let mut data = image_data(width, height, channels, depth);
        let band_rows = band_rows.max(1).min(height);
        let row = width * channels;
        let mut band = vec![0.0f32; band_rows * row];
        let mut next = vec![0.0f32; band_rows * row];
        let mut bytes = vec![0u8; band.len() * depth.bytes()];
        fill(0, &mut band);
        let mut y = 0;
        while y < height {
            let rows = band_rows.min(height - y);
            let next_y = y + rows;
            let next_rows = band_rows.min(height - next_y);
            let (pieces, ()) = rayon::join(
                || {
                    let bytes = &mut bytes[..rows * row * depth.bytes()];
                    quantize_into(&band[..rows * row], channels, depth, space, bytes);
                    data.push(bytes)
                },
                || {
                    if next_rows > 0 {
                        fill(next_y, &mut next[..next_rows * row]);
                    }
                },
            );
            write_pieces(&mut writer, pieces.map_err(encode)?).map_err(encode)?;
            std::mem::swap(&mut band, &mut next);
            y = next_y;
        }
        writer.finish().map_err(|e| encode(e.to_string()))?;
    }
    file.commit()
}

/// The image data encoder of a `width × height × channels` PNG at `depth`.
fn image_data(width: usize, height: usize, channels: usize, depth: Depth) -> ImageData {
    ImageData::new(width * channels * depth.bytes(), height)
}

/// Writes encoded image data segments as `IDAT` chunks.
fn write_pieces<W: Write>(writer: &mut png::Writer<W>, pieces: Vec<Vec<u8>>) -> Result<(), String> {
    for piece in pieces {
        writer
            .write_chunk(png::chunk::IDAT, &piece)
            .map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Encodes `r` into PNG bytes on `w`.
pub fn encode_png<W: Write>(
    w: W,
    r: RasterRef<'_>,
    depth: Depth,
    space: ColorSpace,
) -> Result<(), String> {
    let enc = png_encoder(w, r.width, r.height, r.channels, depth, space);
    let mut writer = enc.write_header().map_err(|e| e.to_string())?;
    // Zeroed by the allocator (fresh pages, faulted in by the threads that quantise).
    let mut bytes = vec![0u8; r.data.len() * depth.bytes()];
    quantize_into(r.data, r.channels, depth, space, &mut bytes);
    let mut data = image_data(r.width, r.height, r.channels, depth);
    write_pieces(&mut writer, data.push(&bytes)?)?;
    writer.finish().map_err(|e| e.to_string())
}

/// Writes `r` as a PNG file atomically.
pub fn write_png(
    path: &Path,
    r: RasterRef<'_>,
    depth: Depth,
    space: ColorSpace,
) -> Result<(), WriteError> {
    check(&r)?;
    let mut file = AtomicFile::create(path)?;
    encode_png(file.writer(), r, depth, space).map_err(|message| WriteError::Encode {
        path: path.to_path_buf(),
        message,
    })?;
    file.commit()
}

/// Writes `r` as a 32-bit float OpenEXR file atomically (channel `Y` for grey, `R G B` for
/// colour, plus `A` with four channels). Values are written as they are (linear).
pub fn write_exr(path: &Path, r: RasterRef<'_>) -> Result<(), WriteError> {
    check(&r)?;
    let mut file = AtomicFile::create(path)?;
    // Encoded straight into the (seekable) buffered temporary file: no copy of the encoded
    // image in memory.
    encode_exr(file.writer(), r).map_err(|message| WriteError::Encode {
        path: path.to_path_buf(),
        message,
    })?;
    file.commit()
}

/// Encodes `r` as a 32-bit float OpenEXR image on `w` (the bytes [`write_exr`] writes):
/// RLE-compressed 64² tiles in increasing order. The tiles are compressed in parallel (unless
/// the current rayon pool has one thread); the declared order makes the encoder write them
/// sorted, so the bytes do not depend on which tile finishes first (with the format's
/// "unspecified" order they would) nor on the threads.
pub fn encode_exr<W: Write + std::io::Seek>(w: &mut W, r: RasterRef<'_>) -> Result<(), String> {
    use exr::prelude::*;
    check(&r).map_err(|e| e.to_string())?;
    let encoding = Encoding {
        line_order: LineOrder::Increasing,
        ..Encoding::FAST_LOSSLESS
    };
    let (width, c, d) = (r.width, r.channels, r.data);
    let at = move |p: Vec2<usize>, k: usize| d[(p.1 * width + p.0) * c + k];
    let size = (r.width, r.height);
    // The exr crate compresses on threads of its own; in a one-thread pool (`--threads 1`)
    // it compresses on the caller's thread instead (the same bytes: the order is fixed).
    let parallel = rayon::current_num_threads() > 1;
    macro_rules! write_to {
        ($image:expr) => {{
            let image = $image;
            let writer = image.write();
            if parallel {
                writer.to_buffered(&mut *w)
            } else {
                writer.non_parallel().to_buffered(&mut *w)
            }
        }};
    }
    let result = match c {
        1 => write_to!(Image::from_encoded_channels(
            size,
            encoding,
            SpecificChannels::build()
                .with_channel("Y")
                .with_pixel_fn(move |p| (at(p, 0),)),
        )),
        2 => write_to!(Image::from_encoded_channels(
            size,
            encoding,
            SpecificChannels::build()
                .with_channel("Y")
                .with_channel("A")
                .with_pixel_fn(move |p| (at(p, 0), at(p, 1))),
        )),
        3 => write_to!(Image::from_encoded_channels(
            size,
            encoding,
            SpecificChannels::rgb(move |p: Vec2<usize>| (at(p, 0), at(p, 1), at(p, 2))),
        )),
        _ => write_to!(Image::from_encoded_channels(
            size,
            encoding,
            SpecificChannels::rgba(move |p: Vec2<usize>| (at(p, 0), at(p, 1), at(p, 2), at(p, 3))),
        )),
    };
    result.map_err(|e| e.to_string())
}

/// Options for [`write_image`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct WriteOptions {
    /// PNG bit depth (ignored for EXR).
    pub depth: Depth,
    /// Transfer function for PNG colour channels (ignored for EXR, which is always linear).
    pub space: ColorSpace,
}

/// Writes `r` to `path` in the format its extension names.
pub fn write_image(path: &Path, r: RasterRef<'_>, opts: WriteOptions) -> Result<(), WriteError> {
    match Format::from_path(path)? {
        Format::Png => write_png(path, r, opts.depth, opts.space),
        Format::Exr => write_exr(path, r),
    }
}
