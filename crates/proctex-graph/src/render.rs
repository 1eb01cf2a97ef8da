//! Rendering a compiled output into an image raster.

use proctex_fields::Points;
use proctex_textures::render::{
    render as render_tiles, render_rows as render_tile_rows, RenderSpec,
};

use crate::compile::CompiledOutput;
use crate::program::Footprint;

/// The footprint of one pixel of `spec`: the larger of its steps in x and y (domain units).
#[must_use]
pub fn pixel_footprint(spec: &RenderSpec) -> f32 {
    let [x0, y0, x1, y1] = spec.window;
    let dx = (x1 - x0).abs() / spec.width.max(1) as f32;
    let dy = (y1 - y0).abs() / spec.height.max(1) as f32;
    dx.max(dy)
}

fn footprint_of(spec: &RenderSpec, filtered: bool) -> Footprint<'static> {
    if filtered {
        Footprint::Uniform(pixel_footprint(spec))
    } else {
        Footprint::Zero
    }
}

/// A rendered image: `width × height` pixels of `channels` linear floats, top row first.
#[derive(Clone, Debug, PartialEq)]
pub struct Raster {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Channels per pixel (1 or 3).
    pub channels: usize,
    /// The values.
    pub data: Vec<f32>,
}

/// Renders `output` over `spec`'s window (the spec's `channels` is taken from the output),
/// point-sampled. Raw values: no display mapping.
pub fn render(
    output: &CompiledOutput,
    spec: &RenderSpec,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Raster {
    render_with(output, spec, false, progress)
}

/// [`render`], each pixel filtered over its footprint ([`pixel_footprint`]) when `filtered`.
pub fn render_with(
    output: &CompiledOutput,
    spec: &RenderSpec,
    filtered: bool,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Raster {
    let p = &output.program;
    let fp = footprint_of(spec, filtered);
    let spec = RenderSpec {
        channels: p.channels(),
        ..*spec
    };
    let data = render_tiles(
        &spec,
        || p.scratch(),
        |scratch, pts: Points<'_>, out: &mut [f32]| p.eval_block_with(pts, fp, scratch, out),
        progress,
    );
    Raster {
        width: spec.width,
        height: spec.height,
        channels: spec.channels,
        data,
    }
}

/// Renders the rows `first_row ..` of `output` over `spec`'s window into `out` (a whole
/// number of rows of `width · channels` floats; the spec's `channels` is taken from the
/// output). Each pixel gets the same bits as in [`render`]. Raw values: no display mapping.
pub fn render_rows(
    output: &CompiledOutput,
    spec: &RenderSpec,
    first_row: usize,
    out: &mut [f32],
    progress: &(dyn Fn(usize, usize) + Sync),
) {
    render_rows_with(output, spec, false, first_row, out, progress);
}

/// [`render_rows`], each pixel filtered over its footprint when `filtered` (the pixels of
/// [`render_with`]).
pub fn render_rows_with(
    output: &CompiledOutput,
    spec: &RenderSpec,
    filtered: bool,
    first_row: usize,
    out: &mut [f32],
    progress: &(dyn Fn(usize, usize) + Sync),
) {
    let p = &output.program;
    let fp = footprint_of(spec, filtered);
    let spec = RenderSpec {
        channels: p.channels(),
        ..*spec
    };
    render_tile_rows(
        &spec,
        first_row,
        out,
        || p.scratch(),
        |scratch, pts: Points<'_>, out: &mut [f32]| p.eval_block_with(pts, fp, scratch, out),
        progress,
    );
}

/// Applies [`to_display`]'s mapping in place to interleaved values with `channels` channels.
pub fn to_display_slice(output: &CompiledOutput, channels: usize, data: &mut [f32]) {
    if let (1, Some([lo, hi])) = (channels, output.range) {
        let (lo, hi) = (lo as f32, hi as f32);
        let inv = 1.0 / (hi - lo);
        for v in data {
            *v = (*v - lo) * inv;
        }
    }
}

/// Maps a scalar raster's values from the output's range to `[0, 1]` for display
/// (`v' = (v − lo)/(hi − lo)`); colour rasters are returned unchanged.
#[must_use]
pub fn to_display(output: &CompiledOutput, mut raster: Raster) -> Raster {
    to_display_slice(output, raster.channels, &mut raster.data);
    raster
}
