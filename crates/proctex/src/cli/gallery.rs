//! `proctex gallery`.

use super::{CliError, CliResult};
use std::path::PathBuf;

/// Arguments of `proctex gallery`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// The folder to write the sheets into (created if missing).
    #[arg(short = 'o', long = "out")]
    out: PathBuf,
    /// Side of each panel in pixels: N or NxN (square).
    #[arg(long, default_value = "128", value_parser = super::parse_square::<8, 2048>)]
    size: u32,
}

pub(crate) fn run(args: &Args) -> CliResult<()> {
    std::fs::create_dir_all(&args.out).map_err(|e| {
        CliError::input(format!(
            "cannot create folder '{}': {e}",
            args.out.display()
        ))
    })?;
    let written = proctex::gallery::write_gallery(&args.out, args.size as usize)?;
    for p in written {
        println!("{}", p.display());
    }
    Ok(())
}
