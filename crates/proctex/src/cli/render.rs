//! `proctex render`.

use std::path::PathBuf;

use proctex::output::{
    check_target, render_output, render_to_png_streaming, write_output_with, RenderOptions,
};
use proctex::tables::write::{Depth, Format};

use super::{input, parse_depth, parse_size, progress, GraphArgs};
use super::{CliError, CliResult};

/// Arguments of `proctex render`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    graph: GraphArgs,
    /// The image file to write.
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    /// Image size, WxH (or N for a square).
    #[arg(long, default_value = "512x512", value_parser = parse_size)]
    size: (usize, usize),
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
    /// PNG bits per channel: 8 or 16.
    #[arg(long, default_value_t = 8, value_parser = parse_depth)]
    depth: u8,
    /// The z coordinate of the slice through a 3D field.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    z: f32,
    /// The time coordinate.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    time: f32,
    /// The domain window the image covers: X0,Y0,X1,Y1 (x to the right, y up).
    #[arg(long, default_value = "0,0,1,1", value_parser = proctex::output::parse_region, allow_hyphen_values = true)]
    region: [f32; 4],
    /// Filter each pixel over its footprint (the pixel step): fractal sums fade the octaves
    /// above the pixel's Nyquist limit, antialiased patterns widen their box. Default: point
    /// sampling.
    #[arg(long)]
    footprint: bool,
    /// For a .zarr store: the chunk side in pixels.
    #[arg(long, default_value_t = 4096, value_parser = clap::value_parser!(u64).range(1..=65536))]
    chunk: u64,
    /// For a .zarr store: render only shard I of N (chunks k with k mod N = I), e.g. 3/8.
    #[arg(long, default_value = "0/1", value_parser = parse_shard)]
    shard: (u64, u64),
    /// Tile side in pixels (the output does not depend on it).
    #[arg(long, default_value_t = 64, hide = true, value_parser = clap::value_parser!(u32).range(1..=65536))]
    tile: u32,
    /// No progress bar.
    #[arg(short, long)]
    quiet: bool,
}

/// Parses `I/N` with `I < N`.
fn parse_shard(s: &str) -> Result<(u64, u64), String> {
    let bad = || format!("invalid shard '{s}': expected I/N with 0 <= I < N, for example 3/8");
    let (i, n) = s.split_once('/').ok_or_else(bad)?;
    let (i, n): (u64, u64) = (
        i.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || i >= n {
        return Err(bad());
    }
    Ok((i, n))
}

#[cfg(feature = "zarr")]
fn run_zarr(args: &Args) -> CliResult<()> {
    use proctex::zarr::{render_shard, ZarrJob};
    let (graph, name, doc) = input::compile_with_doc(&args.graph)?;
    let output = graph.output(Some(&name))?;
    let document = doc.to_toml();
    let job = ZarrJob {
        width: args.size.0 as u64,
        height: args.size.1 as u64,
        chunk: args.chunk,
        shard: args.shard,
        window: args.region,
        t: args.time,
        z: args.z,
        threads: args.threads.map(|t| t as usize),
        footprint: args.footprint,
    };
    let bar = progress::bar(args.quiet, "chunks");
    let n = render_shard(output, &job, &document, &args.out, &|done, total| {
        bar.set_length(total);
        bar.set_position(done);
    })?;
    bar.finish_and_clear();
    if !args.quiet {
        println!(
            "wrote {n} chunks of shard {}/{} into {}",
            job.shard.0,
            job.shard.1,
            args.out.display()
        );
    }
    Ok(())
}

pub(crate) fn run(args: &Args) -> CliResult<()> {
    if args.out.extension().is_some_and(|e| e == "zarr") {
        #[cfg(feature = "zarr")]
        return run_zarr(args);
        #[cfg(not(feature = "zarr"))]
        return Err("this build has no Zarr support (feature zarr)".into());
    }
    let opts = RenderOptions {
        width: args.size.0,
        height: args.size.1,
        threads: args.threads.map(|t| t as usize),
        tile: args.tile as usize,
        z: args.z,
        t: args.time,
        depth: if args.depth == 16 {
            Depth::Sixteen
        } else {
            Depth::Eight
        },
        window: args.region,
        footprint: args.footprint,
    };
    check_target(&args.out)?;
    let (graph, name) = input::compile(&args.graph)?;
    let output = graph.output(Some(&name))?;
    let channels = output.program.channels();
    let format = Format::from_path(&args.out)?;
    proctex::output::check_size_for(format, opts.width, opts.height, channels, opts.depth)?;
    if format == Format::Png {
        // PNGs are rendered and encoded band by band, each band encoded while the next is
        // rendered: memory stays at two bands whatever the size.
        let bar = progress::bar(args.quiet, "rows");
        render_to_png_streaming(&args.out, output, &opts, &|done, total| {
            bar.set_length(total as u64);
            bar.set_position(done as u64);
        })?;
        bar.finish_and_clear();
        return Ok(());
    }
    let bar = progress::bar(args.quiet, "tiles");
    let raster = render_output(output, &opts, &|done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    })?;
    bar.finish_and_clear();
    write_output_with(&args.out, output, raster, opts.depth, opts.threads).map_err(CliError::from)
}
