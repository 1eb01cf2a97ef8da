//! `proctex animate`.

use std::path::PathBuf;

use proctex::animate::{animate, AnimateOptions};

use super::{input, parse_size, progress};
use super::{CliError, CliResult};

/// Arguments of `proctex animate`. Frame k renders the output at time t = k / fps.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// An embedded preset, a .toml/.json file, or - for stdin.
    graph: String,
    /// Override the document seed.
    #[arg(long, value_parser = super::parse_seed)]
    seed: Option<u64>,
    /// The named output to use (default: the first).
    #[arg(long)]
    output: Option<String>,
    /// out.gif, out.png (APNG), or DIR/ for numbered PNG frames.
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    /// Number of frames.
    #[arg(long, default_value_t = 24, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    frames: u32,
    /// Frames per second (frame k is at t = k / fps).
    #[arg(long, default_value_t = 12.0)]
    fps: f32,
    /// Frame size, WxH (or N for a square).
    #[arg(long, default_value = "256x256", value_parser = parse_size)]
    size: (usize, usize),
    /// Make a seamless loop: every lattice noise periodic in time, so the frame after the
    /// last equals the first.
    #[arg(long = "loop")]
    looping: bool,
    /// The loop period in time units (default: frames / fps). Implies --loop.
    #[arg(long)]
    period: Option<f32>,
    /// The z coordinate of the slice through a 3D field.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    z: f32,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// Filter every pixel over its footprint, as `render --footprint` (default: point
    /// sampling).
    #[arg(long)]
    footprint: bool,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

pub(crate) fn run(args: &Args) -> CliResult<()> {
    let doc = input::load(&args.graph, args.seed)?;
    let loop_period = if args.looping || args.period.is_some() {
        Some(
            args.period
                .unwrap_or((f64::from(args.frames) / f64::from(args.fps)) as f32),
        )
    } else {
        None
    };
    let opts = AnimateOptions {
        width: args.size.0,
        height: args.size.1,
        frames: args.frames as usize,
        fps: args.fps,
        loop_period,
        output: args.output.clone(),
        threads: args.threads.map(|t| t as usize),
        z: args.z,
        budget: super::budget(),
        footprint: args.footprint,
    };
    let bar = progress::bar(args.quiet, "frames");
    let r = animate(&doc, &args.out, &opts, &|done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    });
    bar.finish_and_clear();
    r.map_err(CliError::from)
}
