//! Animation: an output rendered at successive times and written as GIF, APNG or a
//! numbered PNG frame sequence.
//!
//! Frame `k` (from 0) renders the output at time `t = k / fps` (the `t` coordinate of every
//! point; x and y cover the domain square as in a still render, z = `z`). With
//! [`AnimateOptions::loop_period`] the graph is compiled with
//! [`CompileOptions::loop_time`](proctex_graph::CompileOptions::loop_time): every lattice
//! noise becomes periodic in time with that period, so the frame after the last, at
//! `t = frames / fps`, equals the first when the period is `frames / fps` — a seamless loop
//! that moves through a periodic time axis, with no cross-fade.

use std::path::Path;

use proctex_graph::render::to_display;
use proctex_graph::{Budget, CompileOptions, CompiledOutput, Document, Graph};
use proctex_tables::anim::{write_animation_streamed, AnimError, AnimOptions, AnimTarget};
use proctex_tables::color_space::linear_to_srgb;
use proctex_tables::write::{Depth, WriteError};

use crate::output::{check_size, render_output, Error, RenderOptions};

/// How to animate.
#[derive(Clone, Debug, PartialEq)]
pub struct AnimateOptions {
    /// Frame width in pixels.
    pub width: usize,
    /// Frame height in pixels.
    pub height: usize,
    /// Number of frames (at least 1).
    pub frames: usize,
    /// Frames per second: frame `k` is at `t = k / fps`.
    pub fps: f32,
    /// Period of a seamless loop in time units (`None`: no loop).
    pub loop_period: Option<f32>,
    /// The named output (`None`: the first).
    pub output: Option<String>,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// The z of the slice through a 3D field.
    pub z: f32,
    /// The work limits of the compile ([`proctex_graph::limits`]).
    pub budget: Budget,
    /// Filter every pixel over its footprint ([`RenderOptions::footprint`]).
    pub footprint: bool,
}

impl Default for AnimateOptions {
    fn default() -> Self {
        AnimateOptions {
            width: 256,
            height: 256,
            frames: 24,
            fps: 12.0,
            loop_period: None,
            output: None,
            threads: None,
            z: 0.0,
            budget: Budget::DEFAULT,
            footprint: false,
        }
    }
}

/// The time of frame `k` at `fps` frames per second: `k / fps`.
#[must_use]
pub fn frame_time(k: usize, fps: f32) -> f32 {
    (k as f64 / f64::from(fps)) as f32
}

/// Compiles `doc` for an animation: with `loop_period`, every lattice noise periodic in
/// time with that period (default work limits).
pub fn compile(doc: &Document, loop_period: Option<f32>) -> Result<Graph, Error> {
    compile_within(doc, loop_period, Budget::DEFAULT)
}

/// As [`compile`], within `budget` ([`proctex_graph::limits`]).
pub fn compile_within(
    doc: &Document,
    loop_period: Option<f32>,
    budget: Budget,
) -> Result<Graph, Error> {
    Ok(Graph::compile_with(
        doc,
        &CompileOptions {
            loop_time: loop_period,
            budget,
            ..Default::default()
        },
    )?)
}

/// Checks the options and the frame size, then compiles `doc` for them.
fn checked_compile(doc: &Document, opts: &AnimateOptions) -> Result<Graph, Error> {
    check(opts)?;
    check_size(opts.width, opts.height, 3, Depth::Eight)?;
    compile_within(doc, opts.loop_period, opts.budget)
}

fn check(opts: &AnimateOptions) -> Result<(), Error> {
    if opts.frames == 0 {
        return Err(Error::Size("an animation needs at least one frame".into()));
    }
    if !(opts.fps.is_finite() && (0.1..=1000.0).contains(&opts.fps)) {
        return Err(Error::Size(format!(
            "fps {} is outside [0.1, 1000]",
            opts.fps
        )));
    }
    if let Some(p) = opts.loop_period {
        if !(p.is_finite() && p > 0.0) {
            return Err(Error::Size(format!("loop period {p} must be positive")));
        }
    }
    Ok(())
}

/// Renders frame `k` of `output` as RGB8 into `rgb` (sRGB for colours, linear grey for
/// scalars mapped through the output's range).
fn render_frame(
    output: &CompiledOutput,
    opts: &AnimateOptions,
    k: usize,
    rgb: &mut Vec<u8>,
) -> Result<(), Error> {
    let ro = RenderOptions {
        width: opts.width,
        height: opts.height,
        threads: opts.threads,
        tile: 64,
        z: opts.z,
        t: frame_time(k, opts.fps),
        depth: Depth::Eight,
        footprint: opts.footprint,
        ..RenderOptions::default()
    };
    let raster = to_display(output, render_output(output, &ro, &|_, _| {})?);
    let colour = raster.channels == 3;
    rgb.clear();
    rgb.reserve(raster.width * raster.height * 3);
    for px in raster.data.chunks_exact(raster.channels) {
        for c in 0..3 {
            let v = px[if colour { c } else { 0 }];
            let v = if colour { linear_to_srgb(v) } else { v };
            rgb.push((v.clamp(0.0, 1.0) * 255.0).round() as u8);
        }
    }
    Ok(())
}

/// Renders the frames as RGB8 (sRGB for colours, linear grey for scalars mapped through the
/// output's range); `progress(done, total)` after each frame. Holds every frame in memory:
/// [`animate`] streams them to the file instead.
pub fn render_frames(
    doc: &Document,
    opts: &AnimateOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<Vec<u8>>, Error> {
    let graph = checked_compile(doc, opts)?;
    let output = graph.output(opts.output.as_deref())?;
    let mut frames = Vec::with_capacity(opts.frames);
    for k in 0..opts.frames {
        let mut rgb = Vec::new();
        render_frame(output, opts, k, &mut rgb)?;
        frames.push(rgb);
        progress(k + 1, opts.frames);
    }
    Ok(frames)
}

/// Renders and writes an animation to `path`: `.gif`, `.png`/`.apng` (APNG), or a folder
/// of `frame_NNNN.png` files for a path without an extension (or ending in `/`); another
/// extension is an error before any work. Frames are rendered
/// one at a time and encoded as they come, so memory holds one frame (its float render and
/// its RGB8 bytes) whatever the frame count; a failed frame leaves no file.
pub fn animate(
    doc: &Document,
    path: &Path,
    opts: &AnimateOptions,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<(), Error> {
    AnimTarget::of(path).map_err(|e| Error::Size(e.to_string()))?;
    let graph = checked_compile(doc, opts)?;
    let output = graph.output(opts.output.as_deref())?;
    let anim = AnimOptions::with_fps(opts.fps);
    let mut failed = None;
    let written = write_animation_streamed(
        path,
        opts.width as u32,
        opts.height as u32,
        opts.frames,
        &anim,
        &mut |k, rgb| {
            render_frame(output, opts, k, rgb).map_err(|e| {
                let message = e.to_string();
                failed = Some(e);
                AnimError::Frame { index: k, message }
            })?;
            progress(k + 1, opts.frames);
            Ok(())
        },
    );
    match (written, failed) {
        (Ok(()), _) => Ok(()),
        (Err(_), Some(e)) => Err(e),
        (Err(AnimError::Io(source)), None) => Err(Error::Write(WriteError::Io {
            path: path.to_path_buf(),
            source,
        })),
        (Err(e), None) => Err(Error::Size(format!(
            "cannot write '{}': {e}",
            path.display()
        ))),
    }
}
