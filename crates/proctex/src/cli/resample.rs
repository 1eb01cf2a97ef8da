//! `proctex resample`.

use std::path::PathBuf;

use proctex::output::check_target;
use proctex::resample::resample;
use proctex::tables::color_space::ColorSpace;
use proctex::tables::load::{load_table, LoadOptions};
use proctex::tables::write::{write_image, Depth, WriteOptions};
use proctex::tables::{Interpolation, Wrap, WrapMode};

use super::{parse_depth, parse_size};
use super::{CliError, CliResult};

/// The interpolation kernel, as spelled on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum Filter {
    /// Nearest texel: blocks.
    Nearest,
    /// Bilinear, C0.
    Bilinear,
    /// Bicubic Catmull-Rom, interpolating, C1.
    CatmullRom,
    /// Cubic B-spline, prefiltered so that it interpolates, C2.
    Bspline,
}

/// The wrap mode, as spelled on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum WrapArg {
    /// Tile.
    Repeat,
    /// Extend the edge texels.
    Clamp,
    /// Reflect at the edges.
    Mirror,
}

/// Arguments of `proctex resample`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// The image to resample (PNG, JPEG or EXR).
    input: PathBuf,
    /// The image file to write (.png or .exr).
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    /// The new size, WxH (or N for a square).
    #[arg(long, value_parser = parse_size)]
    size: (usize, usize),
    /// The interpolation kernel.
    #[arg(long, value_enum, default_value = "bilinear")]
    filter: Filter,
    /// How the kernel reads past the edges.
    #[arg(long, value_enum, default_value = "clamp")]
    wrap: WrapArg,
    /// PNG bits per channel: 8 or 16.
    #[arg(long, default_value_t = 8, value_parser = parse_depth)]
    depth: u8,
}

pub(crate) fn run(args: &Args) -> CliResult<()> {
    check_target(&args.out)?;
    let table = load_table(&args.input, LoadOptions::default())?;
    let interpolation = match args.filter {
        Filter::Nearest => Interpolation::Nearest,
        Filter::Bilinear => Interpolation::Bilinear,
        Filter::CatmullRom => Interpolation::CatmullRom,
        Filter::Bspline => Interpolation::BSpline,
    };
    let wrap = WrapMode::both(match args.wrap {
        WrapArg::Repeat => Wrap::Repeat,
        WrapArg::Clamp => Wrap::Clamp,
        WrapArg::Mirror => Wrap::Mirror,
    });
    let out = resample(&table, args.size.0, args.size.1, interpolation, wrap)?;
    // Colour images were decoded from sRGB (docs/tables.md, Loading): encode them back.
    let space = if out.channels() >= 3 {
        ColorSpace::Srgb
    } else {
        ColorSpace::Linear
    };
    let depth = if args.depth == 16 {
        Depth::Sixteen
    } else {
        Depth::Eight
    };
    write_image(&args.out, out.as_raster(), WriteOptions { depth, space }).map_err(CliError::from)
}
