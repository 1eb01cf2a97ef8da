//! Rendering a document to an image file: size limits, threads, display mapping, writing.

use std::fmt;
use std::path::Path;

use proctex_graph::program::Footprint;
use proctex_graph::render::{
    pixel_footprint, render_rows_with, render_with, to_display, to_display_slice, Raster,
};
use proctex_graph::{CompiledOutput, GraphError};
use proctex_tables::color_space::ColorSpace;
use proctex_tables::write::{
    encode_exr, encode_png, write_image, write_png_bands, Depth, Format, RasterRef, WriteError,
    WriteOptions,
};
use proctex_textures::render::RenderSpec;

/// The most memory a render may use: 8 GiB, counted for the whole image (the float buffer
/// plus the encoded pixels) even when a large PNG is streamed band by band.
pub const MAX_RENDER_BYTES: u128 = 8 << 30;

/// Why a render failed.
#[derive(Debug)]
pub enum Error {
    /// The graph is invalid.
    Graph(GraphError),
    /// The file could not be written.
    Write(WriteError),
    /// The requested size or another option is invalid.
    Size(String),
    /// The render would need more memory than [`MAX_RENDER_BYTES`].
    Limit(String),
    /// The thread pool could not be built.
    Threads(String),
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Graph(e) => e.fmt(f),
            Error::Write(e) => e.fmt(f),
            Error::Size(m) | Error::Limit(m) | Error::Threads(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Error {}

impl From<GraphError> for Error {
    fn from(e: GraphError) -> Self {
        Error::Graph(e)
    }
}

impl From<WriteError> for Error {
    fn from(e: WriteError) -> Self {
        Error::Write(e)
    }
}

/// How to render.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Tile side in pixels.
    pub tile: usize,
    /// The z of the slice of a 3D field.
    pub z: f32,
    /// The time coordinate.
    pub t: f32,
    /// Bits per channel for PNG.
    pub depth: Depth,
    /// The domain window `[x0, y0, x1, y1]` the image covers (x to the right, y up; row 0
    /// at `y1`): the unit square by default.
    pub window: [f32; 4],
    /// Filter each pixel over its footprint (the pixel step): fractal sums fade the
    /// octaves above its Nyquist limit and the antialiased patterns widen their box.
    /// Off by default: point sampling.
    pub footprint: bool,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width: 512,
            height: 512,
            threads: None,
            tile: 64,
            z: 0.0,
            t: 0.0,
            depth: Depth::Eight,
            window: [0.0, 0.0, 1.0, 1.0],
            footprint: false,
        }
    }
}

fn human(bytes: u128) -> String {
    let gib = bytes as f64 / (1u64 << 30) as f64;
    if gib >= 1.0 {
        format!("{gib:.1} GiB")
    } else {
        format!("{:.1} MiB", bytes as f64 / (1u64 << 20) as f64)
    }
}

/// Memory a render of `width × height × channels` needs: the float buffer plus the encoded
/// pixels (1 or 2 bytes per channel).
#[must_use]
pub fn render_bytes(width: usize, height: usize, channels: usize, depth: Depth) -> u128 {
    let px = width as u128 * height as u128 * channels as u128;
    px * 4 + px * depth.bytes() as u128
}

/// Floats per band of a streamed render: about 8 MiB of floats.
const BAND_FLOATS: usize = 2 << 20;

/// Rows per band of a streamed render of `width × channels` (a multiple of `tile` when a
/// band holds at least one tile row, so no tile is cut).
#[must_use]
pub fn band_rows(width: usize, channels: usize, tile: usize) -> usize {
    let rows = (BAND_FLOATS / (width * channels).max(1)).max(1);
    let tile = tile.max(1);
    if rows >= tile {
        rows / tile * tile
    } else {
        rows
    }
}

/// Memory a streamed PNG render needs beyond the encoder's own buffers: the band of floats
/// being encoded, the next one being rendered, and the band's quantised pixels.
#[must_use]
pub fn streaming_bytes(
    width: usize,
    height: usize,
    channels: usize,
    depth: Depth,
    tile: usize,
) -> u128 {
    let rows = band_rows(width, channels, tile).min(height.max(1));
    let px = width as u128 * rows as u128 * channels as u128;
    px * 8 + px * depth.bytes() as u128
}

/// Like [`check_size`], for a render written to `format`.
///
/// Every render is first held to the whole-image limit of [`check_size`]: the limit is the
/// guard against a size asked for by mistake (`100000x100000` would need 139.7 GiB as one
/// image and a 30 GB file), so streaming does not lift it. A PNG, streamed, then really needs
/// only two bands ([`streaming_bytes`]), which must also fit.
pub fn check_size_for(
    format: Format,
    width: usize,
    height: usize,
    channels: usize,
    depth: Depth,
) -> Result<(), Error> {
    check_size(width, height, channels, depth)?;
    if format == Format::Png {
        let need = streaming_bytes(width, height, channels, depth, 64);
        if need > MAX_RENDER_BYTES {
            return Err(Error::Limit(format!(
                "a streamed {width}x{height} PNG with {channels} channel(s) would need {} of memory per band; the limit is {}",
                human(need),
                human(MAX_RENDER_BYTES)
            )));
        }
    }
    Ok(())
}

/// Refuses zero sizes and sizes whose memory would exceed [`MAX_RENDER_BYTES`].
pub fn check_size(width: usize, height: usize, channels: usize, depth: Depth) -> Result<(), Error> {
    if width == 0 || height == 0 {
        return Err(Error::Size(format!(
            "size {width}x{height} has a zero side"
        )));
    }
    let need = render_bytes(width, height, channels, depth);
    if need > MAX_RENDER_BYTES {
        return Err(Error::Limit(format!(
            "a {width}x{height} render with {channels} channel(s) would need {} of memory; the limit is {}",
            human(need),
            human(MAX_RENDER_BYTES)
        )));
    }
    Ok(())
}

/// Parses a domain window `X0,Y0,X1,Y1` (four finite numbers, `X0 ≠ X1`, `Y0 ≠ Y1`; a
/// reversed pair mirrors the image).
///
/// ```
/// assert_eq!(proctex::output::parse_region("0,0,2,1"), Ok([0.0, 0.0, 2.0, 1.0]));
/// assert!(proctex::output::parse_region("0,0,0,1").is_err());
/// ```
///
/// # Errors
/// A message naming the text and what is expected.
pub fn parse_region(s: &str) -> Result<[f32; 4], String> {
    let bad = |why: &str| {
        format!("invalid region '{s}': {why} (expected X0,Y0,X1,Y1, for example 0,0,1,1)")
    };
    let v: Vec<f32> = s
        .split(',')
        .map(|p| p.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad("not four numbers"))?;
    let [x0, y0, x1, y1] = v[..] else {
        return Err(bad("not four numbers"));
    };
    if !v.iter().all(|c| c.is_finite()) {
        return Err(bad("a coordinate is not finite"));
    }
    if x0 == x1 || y0 == y1 {
        return Err(bad("the region is empty"));
    }
    Ok([x0, y0, x1, y1])
}

/// Renders `output` with `opts` (raw values, no display mapping).
pub fn render_output(
    output: &CompiledOutput,
    opts: &RenderOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Raster, Error> {
    check_size(
        opts.width,
        opts.height,
        output.program.channels(),
        opts.depth,
    )?;
    let spec = RenderSpec {
        tile: opts.tile.max(1),
        z: opts.z,
        t: opts.t,
        window: opts.window,
        ..RenderSpec::new(opts.width, opts.height, output.program.channels())
    };
    with_threads(opts.threads, || {
        render_with(output, &spec, opts.footprint, progress)
    })
}

/// Checks, before any work, that `path` can be written: a supported extension and an
/// existing folder.
pub fn check_target(path: &Path) -> Result<(), Error> {
    Format::from_path(path)?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    if !dir.is_dir() {
        return Err(Error::Write(WriteError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(
                std::io::ErrorKind::NotFound,
                format!("folder '{}' does not exist", dir.display()),
            ),
        }));
    }
    Ok(())
}

/// The raster and encoding a rendered output is written with in `format`: for PNG,
/// scalars mapped through the output's range and written linearly (grey), colours as sRGB;
/// for EXR the raw values (linear).
fn for_format(
    output: &CompiledOutput,
    raster: Raster,
    format: Format,
    depth: Depth,
) -> (Raster, WriteOptions) {
    let raster = if format == Format::Exr {
        raster
    } else {
        to_display(output, raster)
    };
    let space = if raster.channels == 1 {
        ColorSpace::Linear
    } else {
        ColorSpace::Srgb
    };
    (raster, WriteOptions { depth, space })
}

/// Writes a rendered output to `path`: scalars mapped through the output's range and
/// written linearly (grey), colours written as sRGB (PNG) or linear (EXR). EXR files get
/// the raw values, not the display mapping.
pub fn write_output(
    path: &Path,
    output: &CompiledOutput,
    raster: Raster,
    depth: Depth,
) -> Result<(), Error> {
    write_output_with(path, output, raster, depth, None)
}

/// [`write_output`] on `threads` threads (`None`: all cores), as [`RenderOptions::threads`]
/// does for the render: the same bytes for any count.
///
/// # Errors
/// As [`write_output`]; [`Error::Threads`] when the threads cannot be started.
pub fn write_output_with(
    path: &Path,
    output: &CompiledOutput,
    raster: Raster,
    depth: Depth,
    threads: Option<usize>,
) -> Result<(), Error> {
    with_threads(threads, || write_output_now(path, output, raster, depth))?
}

fn write_output_now(
    path: &Path,
    output: &CompiledOutput,
    raster: Raster,
    depth: Depth,
) -> Result<(), Error> {
    let (raster, opts) = for_format(output, raster, Format::from_path(path)?, depth);
    let r = RasterRef {
        width: raster.width,
        height: raster.height,
        channels: raster.channels,
        data: &raster.data,
    };
    write_image(path, r, opts)?;
    Ok(())
}

/// The bytes of the file [`write_output`] writes for `format`, in memory.
///
/// # Errors
/// [`Error::Write`] when the encoder fails.
pub fn encode_output(
    output: &CompiledOutput,
    raster: Raster,
    format: Format,
    depth: Depth,
) -> Result<Vec<u8>, Error> {
    let (raster, opts) = for_format(output, raster, format, depth);
    let r = RasterRef {
        width: raster.width,
        height: raster.height,
        channels: raster.channels,
        data: &raster.data,
    };
    let mut bytes = std::io::Cursor::new(Vec::new());
    let encoded = match format {
        Format::Png => encode_png(&mut bytes, r, opts.depth, opts.space),
        Format::Exr => encode_exr(&mut bytes, r),
    };
    encoded.map_err(|message| {
        Error::Write(WriteError::Encode {
            path: "<memory>".into(),
            message,
        })
    })?;
    Ok(bytes.into_inner())
}

/// Renders the pixel rectangle `[c0, c1) × [r0, r1)` (columns, rows; row 0 at the top) of
/// the `opts.width × opts.height` image [`render_output`] would make, each pixel with the
/// same bits: a chunk of a texture too large for one image (Dask chunks, Zarr shards).
///
/// # Errors
/// [`Error::Size`] for an empty or out-of-image rectangle or one over the size limit.
pub fn render_rect(
    output: &CompiledOutput,
    opts: &RenderOptions,
    rect: [usize; 4],
) -> Result<Raster, Error> {
    use rayon::prelude::*;
    let [c0, r0, c1, r1] = rect;
    if c0 >= c1 || r0 >= r1 || c1 > opts.width || r1 > opts.height {
        return Err(Error::Size(format!(
            "pixel rectangle columns {c0}..{c1}, rows {r0}..{r1} is empty or outside the {}x{} image",
            opts.width, opts.height
        )));
    }
    let channels = output.program.channels();
    let (w, h) = (c1 - c0, r1 - r0);
    check_size(w, h, channels, opts.depth)?;
    let spec = RenderSpec {
        z: opts.z,
        t: opts.t,
        window: opts.window,
        ..RenderSpec::new(opts.width, opts.height, channels)
    };
    let fp = if opts.footprint {
        Footprint::Uniform(pixel_footprint(&spec))
    } else {
        Footprint::Zero
    };
    let mut data = vec![0.0f32; w * h * channels];
    let work = || {
        data.par_chunks_mut(w * channels).enumerate().for_each_init(
            || {
                (
                    output.program.scratch(),
                    [vec![0.0f32; w], vec![0.0; w], vec![0.0; w], vec![0.0; w]],
                )
            },
            |(scratch, pts), (k, row)| {
                for (n, i) in (c0..c1).enumerate() {
                    let q = spec.pixel_point(i, r0 + k);
                    for a in 0..4 {
                        pts[a][n] = q[a];
                    }
                }
                let p = proctex_fields::Points::new(&pts[0], &pts[1], &pts[2], &pts[3]);
                output.program.eval_block_with(p, fp, scratch, row);
            },
        );
    };
    with_threads(opts.threads, work)?;
    Ok(Raster {
        width: w,
        height: h,
        channels,
        data,
    })
}

/// Why [`render_output_until`] stopped early.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The caller no longer wants the result (superseded or disconnected).
    Cancelled,
    /// The time allowed ran out.
    Deadline,
}

/// [`render_output`] band by band on the current thread pool, asking `stop()` before each
/// band of [`band_rows`] rows: a render that is no longer wanted stops within one band's
/// work. The pixels are those of [`render_output`] (same bits).
///
/// # Errors
/// `Ok(Err(stop))` when `stop()` said so; `Err` for a bad size.
pub fn render_output_until(
    output: &CompiledOutput,
    opts: &RenderOptions,
    stop: &dyn Fn() -> Option<Stop>,
) -> Result<Result<Raster, Stop>, Error> {
    let channels = output.program.channels();
    check_size(opts.width, opts.height, channels, opts.depth)?;
    let spec = RenderSpec {
        tile: opts.tile.max(1),
        z: opts.z,
        t: opts.t,
        window: opts.window,
        ..RenderSpec::new(opts.width, opts.height, channels)
    };
    let row = opts.width * channels;
    // Bands of a few tiles' height keep cancellation prompt and every core busy.
    let rows = (opts.tile.max(1) * 2).min(opts.height.max(1));
    let mut data = vec![0.0f32; row * opts.height];
    for (k, band) in data.chunks_mut(rows * row).enumerate() {
        if let Some(s) = stop() {
            return Ok(Err(s));
        }
        render_rows_with(output, &spec, opts.footprint, k * rows, band, &|_, _| {});
    }
    Ok(Ok(Raster {
        width: opts.width,
        height: opts.height,
        channels,
        data,
    }))
}

fn with_threads<T: Send>(threads: Option<usize>, f: impl FnOnce() -> T + Send) -> Result<T, Error> {
    match threads {
        None => Ok(f()),
        Some(n) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(n.max(1))
                .build()
                .map_err(|e| Error::Threads(format!("cannot start {n} threads: {e}")))?;
            Ok(pool.install(f))
        }
    }
}

/// Renders `output` with `opts` straight into a PNG file at `path`, band of rows by band of
/// rows ([`band_rows`]): each band is rendered in parallel tiles, mapped for display like
/// [`write_output`], then quantised and encoded while the next band renders, so memory stays
/// at two bands ([`streaming_bytes`]) plus the encoder's segments in flight whatever the
/// image size. The file has the same bytes as [`render_output`] followed by
/// [`write_output`] (tested). `progress(done_rows, height)` is called after each band.
pub fn render_to_png_streaming(
    path: &Path,
    output: &CompiledOutput,
    opts: &RenderOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(), Error> {
    let rows = band_rows(opts.width, output.program.channels(), opts.tile);
    render_to_png_bands(path, output, opts, rows, progress)
}

/// [`render_to_png_streaming`] with an explicit number of rows per band (any `≥ 1`; the
/// pixels do not depend on it).
pub fn render_to_png_bands(
    path: &Path,
    output: &CompiledOutput,
    opts: &RenderOptions,
    rows: usize,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(), Error> {
    let channels = output.program.channels();
    check_size_for(Format::Png, opts.width, opts.height, channels, opts.depth)?;
    let spec = RenderSpec {
        tile: opts.tile.max(1),
        z: opts.z,
        t: opts.t,
        window: opts.window,
        ..RenderSpec::new(opts.width, opts.height, channels)
    };
    let space = if channels == 1 {
        ColorSpace::Linear
    } else {
        ColorSpace::Srgb
    };
    let rows = rows.max(1);
    let height = opts.height;
    with_threads(opts.threads, || {
        write_png_bands(
            path,
            opts.width,
            height,
            channels,
            opts.depth,
            space,
            rows,
            |y, band| {
                render_rows_with(output, &spec, opts.footprint, y, band, &|_, _| {});
                to_display_slice(output, channels, band);
                progress(
                    (y + band.len() / (opts.width * channels)).min(height),
                    height,
                );
            },
        )
    })?
    .map_err(Error::Write)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streaming_does_not_lift_the_whole_image_limit() {
        // 100000² RGB at 8 bits: 10¹⁰ px × 3 × (4 + 1) bytes = 1.5·10¹¹ B = 139.7 GiB.
        let e = check_size_for(Format::Png, 100_000, 100_000, 3, Depth::Eight).unwrap_err();
        assert!(e.to_string().contains("would need 139.7 GiB"), "{e}");
        // 16384² RGB at 16 bits: 2²⁸ × 3 × 6 B = 4.5 GiB, under the limit, and streamed in
        // bands of 42 rows (8 MiB of floats each; two in flight, and the band's 16-bit samples).
        assert!(check_size_for(Format::Png, 16384, 16384, 3, Depth::Sixteen).is_ok());
        assert_eq!(band_rows(16384, 3, 64), 42);
        assert_eq!(
            streaming_bytes(16384, 16384, 3, Depth::Sixteen, 64),
            16384 * 42 * 3 * 10
        );
        assert!(check_size_for(Format::Png, 0, 16, 1, Depth::Eight).is_err());
    }
}
