//! Animation writers: animated GIF, animated PNG (APNG) and numbered PNG frame sequences.
//!
//! Every writer takes the frames as row-major RGB8 buffers (`width · height · 3` bytes, top
//! row first) and a frame rate: all at once as a slice, or one at a time from a producer
//! ([`write_animation_streamed`]), encoded as they come so that memory holds one frame.
//! The size and options are checked before anything is written, and each file is first
//! written to a temporary file in the target folder, then renamed over the target: a reader
//! never sees a partial file, and a failed write leaves nothing behind.
//!
//! # Timing
//! - GIF stores a delay per frame in hundredths of a second. Frame `i` gets
//!   `round(100 (i + 1) / fps) − round(100 i / fps)` centiseconds, so the rounding never
//!   accumulates: the animation's total length is `round(100 n / fps)` cs. (Browsers treat
//!   delays below 2 cs as 10 cs; frame rates above 50 fps are therefore not portable.)
//! - APNG stores a delay per frame as a fraction `num/den` of a second: `1/fps` exactly for
//!   an integer frame rate, otherwise `round(1000 / fps)/1000`.
//! - A frame sequence has no timing in the files; [`write_frame_sequence`] returns the paths.
//!
//! # Colour
//! GIF holds at most 256 colours per frame. [`Quantizer::NeuQuant`] builds a palette per
//! frame with the `gif` crate's NeuQuant (Dekker 1994, "Kohonen neural networks for optimal
//! colour quantization"); [`Quantizer::WebSafe`] maps every pixel to the fixed 6 × 6 × 6
//! cube of levels `0, 51, …, 255` (one global palette, deterministic, fast, exact for
//! colours on the cube). APNG and PNG frames are lossless RGB8.
//!
//! # Example
//! ```
//! use proctex_tables::anim::{write_apng, AnimOptions};
//! let dir = std::env::temp_dir().join(format!("proctex-anim-doc-{}", std::process::id()));
//! std::fs::create_dir_all(&dir)?;
//! let frames: Vec<Vec<u8>> = (0..4u8).map(|i| vec![i * 60; 8 * 8 * 3]).collect();
//! write_apng(&dir.join("pulse.png"), 8, 8, &frames, &AnimOptions::with_fps(12.0))?;
//! # std::fs::remove_dir_all(&dir)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::fmt;
use std::fs::{self, File};
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// How often the animation plays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Loop {
    /// Forever.
    Infinite,
    /// This many times in all (at least 1).
    Times(u16),
}

/// How GIF frames are reduced to 256 colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantizer {
    /// NeuQuant, one palette per frame; `speed` in `1..=30` (1: best, 10: a good default).
    NeuQuant {
        /// Sampling factor: higher is faster and coarser.
        speed: u8,
    },
    /// The fixed 216-colour web-safe cube as one global palette.
    WebSafe,
}

/// Options shared by the writers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnimOptions {
    /// Frames per second, in `[0.1, 1000]`.
    pub fps: f32,
    /// Looping.
    pub looping: Loop,
    /// GIF colour reduction (ignored by the PNG writers).
    pub quantizer: Quantizer,
}

impl AnimOptions {
    /// `fps` frames per second, looping forever, NeuQuant at speed 10.
    #[must_use]
    pub fn with_fps(fps: f32) -> Self {
        AnimOptions {
            fps,
            looping: Loop::Infinite,
            quantizer: Quantizer::NeuQuant { speed: 10 },
        }
    }
}

impl Default for AnimOptions {
    /// 24 frames per second, looping forever, NeuQuant at speed 10.
    fn default() -> Self {
        Self::with_fps(24.0)
    }
}

/// Why an animation could not be written.
#[derive(Debug)]
pub enum AnimError {
    /// No frame was given.
    NoFrames,
    /// A zero or too large frame size (GIF: at most 65535 per side).
    Dimensions {
        /// Width asked for.
        width: u32,
        /// Height asked for.
        height: u32,
    },
    /// A frame whose buffer is not `width · height · 3` bytes.
    FrameSize {
        /// Index of the frame.
        index: usize,
        /// Expected length in bytes.
        expected: usize,
        /// Length found.
        found: usize,
    },
    /// A frame rate outside `[0.1, 1000]` or not finite.
    Fps(f32),
    /// A NeuQuant speed outside `1..=30`, or a loop count of zero.
    Option(&'static str),
    /// Reading or writing a file failed.
    Io(io::Error),
    /// The GIF encoder failed.
    Gif(gif::EncodingError),
    /// The PNG encoder failed.
    Png(png::EncodingError),
    /// A path with an extension that is no animation format (`x.webp`): an animation is a
    /// `.gif`, a `.png`/`.apng` or a folder of frames.
    Target(std::path::PathBuf),
    /// The producer of a streamed frame failed ([`write_animation_streamed`]).
    Frame {
        /// Index of the frame.
        index: usize,
        /// What went wrong.
        message: String,
    },
}

impl fmt::Display for AnimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AnimError::NoFrames => write!(f, "an animation needs at least one frame"),
            AnimError::Dimensions { width, height } => {
                write!(
                    f,
                    "frame size {width}×{height} is zero or too large for the format"
                )
            }
            AnimError::FrameSize {
                index,
                expected,
                found,
            } => write!(
                f,
                "frame {index} holds {found} bytes, expected {expected} (width · height · 3, RGB8)"
            ),
            AnimError::Fps(fps) => write!(f, "frame rate {fps} is outside [0.1, 1000] fps"),
            AnimError::Option(what) => write!(f, "invalid option: {what}"),
            AnimError::Io(e) => write!(f, "i/o error: {e}"),
            AnimError::Gif(e) => write!(f, "GIF encoding failed: {e}"),
            AnimError::Png(e) => write!(f, "PNG encoding failed: {e}"),
            AnimError::Target(path) => write!(
                f,
                "'{}': an animation is written as .gif, .png or .apng (APNG), or into a folder \
                 of frames (a path without an extension, or ending in /)",
                path.display()
            ),
            AnimError::Frame { index, message } => write!(f, "frame {index}: {message}"),
        }
    }
}

impl std::error::Error for AnimError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            AnimError::Io(e) => Some(e),
            AnimError::Gif(e) => Some(e),
            AnimError::Png(e) => Some(e),
            _ => None,
        }
    }
}

impl From<io::Error> for AnimError {
    fn from(e: io::Error) -> Self {
        AnimError::Io(e)
    }
}

impl From<gif::EncodingError> for AnimError {
    fn from(e: gif::EncodingError) -> Self {
        AnimError::Gif(e)
    }
}

impl From<png::EncodingError> for AnimError {
    fn from(e: png::EncodingError) -> Self {
        AnimError::Png(e)
    }
}

/// Checks the size, frame count and options of an animation of `count` frames, and
/// returns the length of one RGB8 frame.
fn validate_header(
    width: u32,
    height: u32,
    count: usize,
    opts: &AnimOptions,
    max_side: u32,
) -> Result<usize, AnimError> {
    if count == 0 {
        return Err(AnimError::NoFrames);
    }
    if width == 0 || height == 0 || width > max_side || height > max_side {
        return Err(AnimError::Dimensions { width, height });
    }
    let expected = (width as usize)
        .checked_mul(height as usize)
        .and_then(|n| n.checked_mul(3))
        .ok_or(AnimError::Dimensions { width, height })?;
    if !(opts.fps.is_finite() && (0.1..=1000.0).contains(&opts.fps)) {
        return Err(AnimError::Fps(opts.fps));
    }
    if let Loop::Times(0) = opts.looping {
        return Err(AnimError::Option("a loop count must be at least 1"));
    }
    if let Quantizer::NeuQuant { speed } = opts.quantizer {
        if !(1..=30).contains(&speed) {
            return Err(AnimError::Option("NeuQuant speed must be in 1..=30"));
        }
    }
    Ok(expected)
}

/// Checks one produced frame's length.
fn check_frame(index: usize, frame: &[u8], expected: usize) -> Result<(), AnimError> {
    if frame.len() != expected {
        return Err(AnimError::FrameSize {
            index,
            expected,
            found: frame.len(),
        });
    }
    Ok(())
}

fn validate<F: AsRef<[u8]>>(
    width: u32,
    height: u32,
    frames: &[F],
    opts: &AnimOptions,
    max_side: u32,
) -> Result<(), AnimError> {
    let expected = validate_header(width, height, frames.len(), opts, max_side)?;
    for (index, fr) in frames.iter().enumerate() {
        check_frame(index, fr.as_ref(), expected)?;
    }
    Ok(())
}

/// Produces frame `index` (RGB8, `width · height · 3` bytes) into the buffer, which holds
/// the previous frame's bytes (or nothing) and may be reused.
pub type Produce<'a> = dyn FnMut(usize, &mut Vec<u8>) -> Result<(), AnimError> + 'a;

/// A producer that copies frames from a slice.
fn from_slice<F: AsRef<[u8]>>(
    frames: &[F],
) -> impl FnMut(usize, &mut Vec<u8>) -> Result<(), AnimError> + '_ {
    move |i, buf| {
        buf.clear();
        buf.extend_from_slice(frames[i].as_ref());
        Ok(())
    }
}

/// GIF delay of frame `i` in centiseconds (cumulative rounding, at least 1).
#[must_use]
pub fn gif_delay_cs(i: usize, fps: f32) -> u16 {
    let at = |k: usize| (100.0 * k as f64 / f64::from(fps)).round();
    (at(i + 1) - at(i)).clamp(1.0, f64::from(u16::MAX)) as u16
}

/// APNG frame delay `(numerator, denominator)` in seconds for `fps`.
#[must_use]
pub fn apng_delay(fps: f32) -> (u16, u16) {
    if fps.fract() == 0.0 && (1.0..=f32::from(u16::MAX)).contains(&fps) {
        (1, fps as u16)
    } else {
        let num = (1000.0 / f64::from(fps))
            .round()
            .clamp(1.0, f64::from(u16::MAX));
        (num as u16, 1000)
    }
}

static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes a file through a temporary sibling and a rename: `body` fills the writer; on any
/// error the temporary file is removed and the target is untouched.
fn write_atomically(
    path: &Path,
    body: impl FnOnce(&mut BufWriter<File>) -> Result<(), AnimError>,
) -> Result<(), AnimError> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let name = path
        .file_name()
        .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidInput, "path has no file name"))?;
    let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!(
        ".{}.{}-{}.tmp",
        name.to_string_lossy(),
        std::process::id(),
        n
    ));
    let result = (|| {
        let file = File::create(&tmp)?;
        let mut w = BufWriter::new(file);
        body(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        drop(file);
        fs::rename(&tmp, path)?;
        Ok(())
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// The web-safe palette: index `36 r + 6 g + b` holds `(51 r, 51 g, 51 b)`.
fn websafe_palette() -> Vec<u8> {
    let mut p = Vec::with_capacity(216 * 3);
    for r in 0..6u8 {
        for g in 0..6u8 {
            for b in 0..6u8 {
                p.extend_from_slice(&[r * 51, g * 51, b * 51]);
            }
        }
    }
    p
}

fn websafe_indices(rgb: &[u8]) -> Vec<u8> {
    // Nearest level: round(c / 51) computed in integers.
    let level = |c: u8| (u16::from(c) + 25) / 51;
    rgb.chunks_exact(3)
        .map(|p| (level(p[0]) * 36 + level(p[1]) * 6 + level(p[2])) as u8)
        .collect()
}

/// Writes `frames` (RGB8, `width · height · 3` bytes each) as an animated GIF at `path`.
///
/// # Errors
/// Invalid input ([`AnimError::NoFrames`], [`AnimError::Dimensions`] — at most 65535 per
/// side —, [`AnimError::FrameSize`], [`AnimError::Fps`], [`AnimError::Option`]) before anything
/// is written; [`AnimError::Io`] or [`AnimError::Gif`] while writing, leaving no file.
pub fn write_gif<F: AsRef<[u8]>>(
    path: &Path,
    width: u32,
    height: u32,
    frames: &[F],
    opts: &AnimOptions,
) -> Result<(), AnimError> {
    validate(width, height, frames, opts, u32::from(u16::MAX))?;
    gif_stream(
        path,
        width,
        height,
        frames.len(),
        opts,
        &mut from_slice(frames),
    )
}

/// Writes `count` frames from `produce` as an animated GIF at `path`, one frame in memory
/// at a time. The options are checked before anything is written; a frame of the wrong
/// size or an error of `produce` stops the write and leaves no file.
fn gif_stream(
    path: &Path,
    width: u32,
    height: u32,
    count: usize,
    opts: &AnimOptions,
    produce: &mut Produce<'_>,
) -> Result<(), AnimError> {
    let expected = validate_header(width, height, count, opts, u32::from(u16::MAX))?;
    let (w, h) = (width as u16, height as u16);
    write_atomically(path, |out| {
        let global = match opts.quantizer {
            Quantizer::WebSafe => websafe_palette(),
            Quantizer::NeuQuant { .. } => Vec::new(),
        };
        let mut enc = gif::Encoder::new(out, w, h, &global)?;
        enc.set_repeat(match opts.looping {
            Loop::Infinite => gif::Repeat::Infinite,
            // The NETSCAPE loop count is the number of repeats after the first play.
            Loop::Times(n) => gif::Repeat::Finite(n - 1),
        })?;
        let mut rgb = Vec::new();
        for i in 0..count {
            produce(i, &mut rgb)?;
            check_frame(i, &rgb, expected)?;
            let mut frame = match opts.quantizer {
                Quantizer::NeuQuant { speed } => {
                    gif::Frame::from_rgb_speed(w, h, &rgb, i32::from(speed))
                }
                Quantizer::WebSafe => gif::Frame {
                    width: w,
                    height: h,
                    buffer: websafe_indices(&rgb).into(),
                    ..gif::Frame::default()
                },
            };
            frame.delay = gif_delay_cs(i, opts.fps);
            enc.write_frame(&frame)?;
        }
        enc.into_inner()?;
        Ok(())
    })
}

/// Encodes `count` frames from `produce` as a PNG (one frame, `opts` `None`) or an APNG.
fn png_frames(
    out: &mut BufWriter<File>,
    width: u32,
    height: u32,
    count: usize,
    opts: Option<&AnimOptions>,
    produce: &mut Produce<'_>,
) -> Result<(), AnimError> {
    let expected = (width as usize) * (height as usize) * 3;
    let mut enc = png::Encoder::new(out, width, height);
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    if let Some(opts) = opts {
        let n = u32::try_from(count).map_err(|_| AnimError::Option("too many frames"))?;
        let plays = match opts.looping {
            Loop::Infinite => 0,
            Loop::Times(t) => u32::from(t),
        };
        enc.set_animated(n, plays)?;
        let (num, den) = apng_delay(opts.fps);
        enc.set_frame_delay(num, den)?;
    }
    let mut writer = enc.write_header()?;
    let mut rgb = Vec::new();
    for i in 0..count {
        produce(i, &mut rgb)?;
        check_frame(i, &rgb, expected)?;
        writer.write_image_data(&rgb)?;
    }
    writer.finish()?;
    Ok(())
}

/// Writes `frames` (RGB8) as an animated PNG (APNG) at `path`: every frame is an animation
/// frame (the first is also the default image that non-animating viewers show).
///
/// # Errors
/// As [`write_gif`] (sides up to 2³¹ − 1), with [`AnimError::Png`] for the encoder.
pub fn write_apng<F: AsRef<[u8]>>(
    path: &Path,
    width: u32,
    height: u32,
    frames: &[F],
    opts: &AnimOptions,
) -> Result<(), AnimError> {
    validate(width, height, frames, opts, i32::MAX as u32)?;
    apng_stream(
        path,
        width,
        height,
        frames.len(),
        opts,
        &mut from_slice(frames),
    )
}

fn apng_stream(
    path: &Path,
    width: u32,
    height: u32,
    count: usize,
    opts: &AnimOptions,
    produce: &mut Produce<'_>,
) -> Result<(), AnimError> {
    validate_header(width, height, count, opts, i32::MAX as u32)?;
    write_atomically(path, |out| {
        png_frames(out, width, height, count, Some(opts), produce)
    })
}

/// Writes each frame as `dir/frame_0000.png`, `frame_0001.png`, … (more digits when there
/// are more than 10 000 frames), each file atomically; returns the paths in order. The folder
/// is created when missing. `opts.fps` is checked but not stored (PNG frames carry no time).
///
/// # Errors
/// As [`write_apng`]. When a later frame fails, the frames already written stay (each is
/// complete); the failing one leaves no file.
pub fn write_frame_sequence<F: AsRef<[u8]>>(
    dir: &Path,
    width: u32,
    height: u32,
    frames: &[F],
    opts: &AnimOptions,
) -> Result<Vec<PathBuf>, AnimError> {
    validate(width, height, frames, opts, i32::MAX as u32)?;
    sequence_stream(
        dir,
        width,
        height,
        frames.len(),
        opts,
        &mut from_slice(frames),
    )
}

fn sequence_stream(
    dir: &Path,
    width: u32,
    height: u32,
    count: usize,
    opts: &AnimOptions,
    produce: &mut Produce<'_>,
) -> Result<Vec<PathBuf>, AnimError> {
    validate_header(width, height, count, opts, i32::MAX as u32)?;
    fs::create_dir_all(dir)?;
    let digits = count.saturating_sub(1).max(1).to_string().len().max(4);
    let mut paths = Vec::with_capacity(count);
    let mut rgb = Vec::new();
    for i in 0..count {
        produce(i, &mut rgb)?;
        let path = dir.join(format!("frame_{i:0digits$}.png"));
        let frame = rgb.as_slice();
        write_atomically(&path, |out| {
            png_frames(out, width, height, 1, None, &mut |_, buf: &mut Vec<u8>| {
                buf.clear();
                buf.extend_from_slice(frame);
                Ok(())
            })
        })?;
        paths.push(path);
    }
    Ok(paths)
}

/// What [`write_animation`] writes for a path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AnimTarget {
    /// An animated GIF (`.gif`).
    Gif,
    /// An animated PNG (`.png`, `.apng`).
    Apng,
    /// A folder of `frame_NNNN.png` files (a path without an extension, one ending in `/`,
    /// or an existing folder).
    Frames,
}

impl AnimTarget {
    /// The target for `path`, by its extension.
    ///
    /// # Errors
    /// [`AnimError::Target`] for any other extension (`x.webp`), unless the path ends in `/`
    /// or is an existing folder.
    pub fn of(path: &Path) -> Result<AnimTarget, AnimError> {
        let folder = path.as_os_str().to_string_lossy().ends_with(['/', '\\']) || path.is_dir();
        match extension(path).as_deref() {
            _ if folder => Ok(AnimTarget::Frames),
            Some("gif") => Ok(AnimTarget::Gif),
            Some("png" | "apng") => Ok(AnimTarget::Apng),
            None => Ok(AnimTarget::Frames),
            Some(_) => Err(AnimError::Target(path.to_path_buf())),
        }
    }
}

/// Writes an animation, choosing the format from the path ([`AnimTarget::of`]): `.gif` →
/// [`write_gif`], `.png` or `.apng` → [`write_apng`], a folder → [`write_frame_sequence`].
///
/// # Errors
/// As the writer chosen.
pub fn write_animation<F: AsRef<[u8]>>(
    path: &Path,
    width: u32,
    height: u32,
    frames: &[F],
    opts: &AnimOptions,
) -> Result<(), AnimError> {
    validate(width, height, frames, opts, max_side(path))?;
    write_animation_streamed(
        path,
        width,
        height,
        frames.len(),
        opts,
        &mut from_slice(frames),
    )
}

/// The largest side the format chosen for `path` stores.
fn max_side(path: &Path) -> u32 {
    match AnimTarget::of(path) {
        Ok(AnimTarget::Gif) => u32::from(u16::MAX),
        _ => i32::MAX as u32,
    }
}

fn extension(path: &Path) -> Option<String> {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
}

/// As [`write_animation`], with `count` frames made one at a time by `produce` (frame `i`
/// into the buffer it is given) and encoded as they come, so memory holds one frame, not
/// the whole animation. The size and options are checked before `produce` is first called.
///
/// # Errors
/// As [`write_animation`]; an error returned by `produce` stops the write, leaving no file
/// (for a frame folder: the frames already written stay).
pub fn write_animation_streamed(
    path: &Path,
    width: u32,
    height: u32,
    count: usize,
    opts: &AnimOptions,
    produce: &mut Produce<'_>,
) -> Result<(), AnimError> {
    match AnimTarget::of(path)? {
        AnimTarget::Gif => gif_stream(path, width, height, count, opts, produce),
        AnimTarget::Apng => apng_stream(path, width, height, count, opts, produce),
        AnimTarget::Frames => {
            sequence_stream(path, width, height, count, opts, produce).map(|_| ())
        }
    }
}
