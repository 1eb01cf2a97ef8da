//! Tiled, parallel rendering of a 2D image from a block evaluator.
//!
//! The image is cut into square tiles; rayon evaluates the tiles in parallel, each thread
//! with its own scratch state, and each tile evaluates its pixels row by row in blocks of
//! points. A pixel's value depends only on its own point, so the bytes written are the same
//! for any thread count and any tile size (tested in the graph layer).
//!
//! # Pixel to domain
//! Pixel `(i, j)` (column `i` from the left, row `j` from the top) samples its centre:
//! `x = x0 + (i + ½)/W · (x1 − x0)`, `y = y1 − (j + ½)/H · (y1 − y0)`, so x grows to the right
//! and y grows upwards; `z` and `t` are constants of the render. By default the window is the
//! domain square `[0, 1]²`.

use std::sync::atomic::{AtomicUsize, Ordering};

use proctex_fields::Points;
use rayon::prelude::*;

/// What to render: size, channels, window and the constant coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderSpec {
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// Output channels per pixel.
    pub channels: usize,
    /// Domain window `[x0, y0, x1, y1]`.
    pub window: [f32; 4],
    /// The z coordinate of the slice.
    pub z: f32,
    /// The time coordinate.
    pub t: f32,
    /// Tile side in pixels (≥ 1).
    pub tile: usize,
}

impl RenderSpec {
    /// A `width × height` render of `channels` channels over `[0, 1]²` at z = t = 0 with
    /// 64-pixel tiles.
    #[must_use]
    pub fn new(width: usize, height: usize, channels: usize) -> Self {
        RenderSpec {
            width,
            height,
            channels,
            window: [0.0, 0.0, 1.0, 1.0],
            z: 0.0,
            t: 0.0,
            tile: 64,
        }
    }

    /// The domain point sampled by pixel `(i, j)`.
    #[must_use]
    pub fn pixel_point(&self, i: usize, j: usize) -> [f32; 4] {
        let [x0, y0, x1, y1] = self.window;
        let x = x0 + (i as f32 + 0.5) / self.width as f32 * (x1 - x0);
        let y = y1 - (j as f32 + 0.5) / self.height as f32 * (y1 - y0);
        [x, y, self.z, self.t]
    }

    /// Bytes of the float buffer the render needs.
    #[must_use]
    pub fn buffer_bytes(&self) -> u128 {
        self.width as u128 * self.height as u128 * self.channels as u128 * 4
    }
}

/// One tile: its pixel rectangle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Tile {
    x0: usize,
    y0: usize,
    x1: usize,
    y1: usize,
}

/// Renders `spec` into a row-major, top-row-first buffer of `width·height·channels` floats.
///
/// `init` makes one scratch state per worker; `eval(scratch, points, out)` writes the
/// interleaved channels of every point of a block (`out.len() == points.len() · channels`).
/// `progress(done, total)` is called after each tile.
pub fn render<S, I, E>(
    spec: &RenderSpec,
    init: I,
    eval: E,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Vec<f32>
where
    I: Fn() -> S + Sync,
    E: Fn(&mut S, Points<'_>, &mut [f32]) + Sync,
{
    let mut image = vec![0.0f32; spec.width * spec.height * spec.channels];
    render_rows(spec, 0, &mut image, init, eval, progress);
    image
}

/// Renders the rows `first_row ..` of `spec` into `out` (a whole number of rows,
/// `width·channels` floats each, top row first), tiles in parallel. A pixel gets the same
/// bits as in [`render`]: its point does not depend on the band. This is the building block
/// of streamed output (render a band, encode it, render the next).
///
/// # Panics
/// When `out` is not a whole number of rows or reaches below the last row.
pub fn render_rows<S, I, E>(
    spec: &RenderSpec,
    first_row: usize,
    out: &mut [f32],
    init: I,
    eval: E,
    progress: &(dyn Fn(usize, usize) + Sync),
) where
    I: Fn() -> S + Sync,
    E: Fn(&mut S, Points<'_>, &mut [f32]) + Sync,
{
    let row_len = spec.width * spec.channels;
    assert!(
        row_len > 0 && out.len().is_multiple_of(row_len),
        "band is not a whole number of rows"
    );
    let end_row = first_row + out.len() / row_len;
    assert!(end_row <= spec.height, "band reaches below the image");
    let tile = spec.tile.max(1);
    let c = spec.channels;
    // Each tile writes its rows straight into `out`: the rows of a band of `tile` rows are
    // cut into `tile`-pixel segments, and tile (band, column) owns the column's segment of
    // every row of its band — disjoint slices, so no tile buffers and no copy.
    let mut tiles: Vec<(Tile, Vec<&mut [f32]>)> = Vec::new();
    for (b, band) in out.chunks_mut(row_len * tile).enumerate() {
        let y0 = first_row + b * tile;
        let first = tiles.len();
        for x0 in (0..spec.width).step_by(tile) {
            let t = Tile {
                x0,
                y0,
                x1: (x0 + tile).min(spec.width),
                y1: (y0 + tile).min(end_row),
            };
            tiles.push((t, Vec::with_capacity(t.y1 - t.y0)));
        }
        for row in band.chunks_mut(row_len) {
            for (k, segment) in row.chunks_mut(tile * c).enumerate() {
                tiles[first + k].1.push(segment);
            }
        }
    }
    let done = AtomicUsize::new(0);
    let total = tiles.len();
    // One tile per job: rayon's adaptive split would otherwise leave each thread a run of
    // about 1/(2·threads) of the tiles that no idle thread can take over, and a thread
    // slowed down near the end finishes it alone.
    tiles.into_par_iter().with_max_len(1).for_each_init(
        || (init(), [vec![], vec![], vec![], vec![]]),
        |(scratch, pts), (t, rows)| {
            let w = t.x1 - t.x0;
            for p in pts.iter_mut() {
                p.resize(w, 0.0);
            }
            // A pixel's x depends on its column alone and its y on its row alone (z and t
            // are constant), so each is computed once per tile or row — by
            // `pixel_point`, the same bits.
            let [xs, ys, zs, ts] = pts;
            for (x, i) in xs.iter_mut().zip(t.x0..t.x1) {
                *x = spec.pixel_point(i, t.y0)[0];
            }
            zs.fill(spec.z);
            ts.fill(spec.t);
            for (j, row) in (t.y0..t.y1).zip(rows) {
                ys.fill(spec.pixel_point(t.x0, j)[1]);
                let points = Points::new(xs, ys, zs, ts);
                eval(scratch, points, row);
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1, total);
        },
    );
}
