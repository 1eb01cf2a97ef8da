//! `proctex caustics`: sunlight refracted by animated water onto a pool floor.

use std::path::PathBuf;

use proctex::output::{check_size, check_target};
use proctex::preview::{render_caustics, samples_per_axis, write_light_map, write_rgb};
use proctex::tables::write::Depth;
use proctex_render::caustics::{CausticsParams, CausticsView};

use super::{parse_size, progress};
use super::{CliError, CliResult};

/// Arguments of `proctex caustics`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// The image file to write (.png: sRGB; .exr: linear float).
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    /// Light rays, rounded up to a square M² (default: the reference's 11.8 million).
    #[arg(long, default_value_t = 11_799_225, value_parser = clap::value_parser!(u64).range(1..=1 << 30))]
    rays: u64,
    /// Light map resolution R (R×R texels over the pool tile).
    #[arg(long, default_value_t = 512, value_parser = clap::value_parser!(u32).range(1..=8192))]
    map_size: u32,
    /// Time (seconds) of the animated water surface.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    time: f32,
    /// Also write the light map (relative irradiance, 1 = flat water) to this .exr (or .png).
    #[arg(long)]
    lightmap: Option<PathBuf>,
    /// Image size, WxH (or N for a square).
    #[arg(long, default_value = "512x512", value_parser = parse_size)]
    size: (usize, usize),
    /// Samples per pixel of the final view, a square (1, 4, 9, …).
    #[arg(long, default_value_t = 4)]
    spp: usize,
    /// Worker threads (default: all cores; the output does not depend on it).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// Seed of the water noise and the ray jitter.
    #[arg(long, default_value = "7", value_parser = super::parse_seed)]
    seed: u64,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

pub(crate) fn run(args: &Args) -> CliResult<()> {
    check_target(&args.out)?;
    if let Some(l) = &args.lightmap {
        check_target(l)?;
    }
    check_size(args.size.0, args.size.1, 3, Depth::Eight)?;
    let n = samples_per_axis(args.spp)?;
    let side = (args.rays as f64).sqrt().ceil() as usize;
    let params = CausticsParams {
        map_size: args.map_size as usize,
        rays_per_side: side.max(1),
        time: args.time,
        seed: fold_seed(args.seed),
        threads: args.threads.map_or(0, |t| t as usize),
        ..CausticsParams::default()
    };
    params.validate()?;
    let view = CausticsView {
        width: args.size.0,
        height: args.size.1,
        samples_per_axis: n,
        ..CausticsView::default()
    };
    let bar = progress::bar(args.quiet, "ray rows");
    let report = |done: usize, total: usize| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    };
    let (map, image) = render_caustics(&params, &view, Some(&report))?;
    bar.finish_and_clear();
    if let Some(l) = &args.lightmap {
        write_light_map(l, &map)?;
    }
    write_rgb(&args.out, &image, Depth::Eight).map_err(CliError::from)
}

/// The caustics' 32-bit noise seed from the command line's 64-bit one: `s ⊕ (s >> 32)`,
/// which is `s` itself for every seed below 2³².
fn fold_seed(s: u64) -> u32 {
    (s ^ (s >> 32)) as u32
}
