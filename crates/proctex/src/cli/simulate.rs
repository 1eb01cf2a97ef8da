//! `proctex simulate rd`: a Gray-Scott reaction-diffusion run written as an image.
//!
//! PNG holds v as linear grey, normalised to [0, 1] by the grid's own range:
//! grey = (v − min v) / (max v − min v) (0 for a constant grid). EXR holds the raw v.
//! Image rows are top row first: the simulation's last row is at the top.

use std::path::PathBuf;

use proctex::output::check_target;
use proctex::tables::color_space::ColorSpace;
use proctex::tables::write::{write_image, Depth, Format, RasterRef, WriteOptions};
use proctex::textures::reaction_diffusion::{GrayScott, GrayScottPreset, Seeding, Simulation};

use super::progress;
use super::{CliError, CliResult};

/// Arguments of `proctex simulate`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// The simulation: `rd` (Gray-Scott reaction-diffusion).
    model: Model,
    /// Gray-Scott preset: spots, stripes, labyrinth, holes or mitosis.
    #[arg(long, default_value = "spots")]
    preset: String,
    /// Feed rate F (overrides the preset's).
    #[arg(long)]
    feed: Option<f32>,
    /// Kill rate k (overrides the preset's).
    #[arg(long)]
    kill: Option<f32>,
    /// Diffusion rate of u.
    #[arg(long)]
    du: Option<f32>,
    /// Diffusion rate of v.
    #[arg(long)]
    dv: Option<f32>,
    /// Time step (must respect the explicit-Euler stability bound).
    #[arg(long)]
    dt: Option<f32>,
    /// Grid size in cells, WxH (or N for a square).
    #[arg(long, default_value = "256", value_parser = super::parse_size)]
    size: (usize, usize),
    /// Steps to run.
    #[arg(long, default_value_t = 5000)]
    steps: usize,
    /// Seed of the initial state.
    #[arg(long, default_value = "1", value_parser = super::parse_seed)]
    seed: u64,
    /// The image to write: .png (v normalised, grey) or .exr (raw v).
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

/// The simulations `simulate` runs.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum Model {
    /// Gray-Scott reaction-diffusion.
    Rd,
}

pub(crate) fn run(args: &Args) -> CliResult<()> {
    check_target(&args.out)?;
    let Model::Rd = args.model;
    let preset = GrayScottPreset::from_name(&args.preset).ok_or_else(|| {
        CliError::input(format!(
            "unknown preset '{}' (valid: spots, stripes, labyrinth, holes, mitosis)",
            args.preset
        ))
    })?;
    let mut model = GrayScott::preset(preset);
    if let Some(f) = args.feed {
        model.feed = f;
    }
    if let Some(k) = args.kill {
        model.kill = k;
    }
    if let Some(d) = args.du {
        model.du = d;
    }
    if let Some(d) = args.dv {
        model.dv = d;
    }
    if let Some(dt) = args.dt {
        model.dt = dt;
    }
    let mut sim = Simulation::gray_scott(
        args.size.0,
        args.size.1,
        model,
        &Seeding::default(),
        args.seed,
    )?;
    let bar = progress::bar(args.quiet, "steps");
    let mut go = || {
        sim.run(args.steps, &|done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        });
    };
    match args.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n as usize)
            .build()
            .map_err(|e| CliError::Limit(format!("cannot start {n} threads: {e}")))?
            .install(go),
        None => go(),
    }
    bar.finish_and_clear();
    let table = sim.table();
    let (w, h) = (table.width, table.height);
    let exr = Format::from_path(&args.out)? == Format::Exr;
    let (lo, hi) = table
        .v
        .iter()
        .fold((f32::INFINITY, f32::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    let mut data = Vec::with_capacity(w * h);
    for row in (0..h).rev() {
        for &v in &table.v[row * w..(row + 1) * w] {
            data.push(if exr {
                v
            } else if hi > lo {
                (v - lo) / (hi - lo)
            } else {
                0.0
            });
        }
    }
    let r = RasterRef {
        width: w,
        height: h,
        channels: 1,
        data: &data,
    };
    write_image(
        &args.out,
        r,
        WriteOptions {
            depth: Depth::Eight,
            space: ColorSpace::Linear,
        },
    )
    .map_err(CliError::from)
}
