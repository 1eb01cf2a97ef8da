//! `proctex analyze`.

use std::path::{Path, PathBuf};

use proctex::analyze::{analyze, load_image, render_grid, write_plot, Options};

use super::input;
use super::{CliError, CliResult};

/// Arguments of `proctex analyze`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// An image file (.png, .jpg, .exr), a graph file (.toml/.json), a preset, or - for a
    /// graph on stdin.
    input: String,
    /// Also write a plot (histogram + log-log spectrum) to this PNG.
    #[arg(short = 'o', long = "out")]
    out: Option<PathBuf>,
    /// Render size for a graph: N or NxN (square).
    #[arg(long, default_value = "256", value_parser = super::parse_square::<2, 8192>)]
    size: u32,
    /// The graph output to analyse (default: the first); colours are reduced to luminance.
    #[arg(long)]
    output: Option<String>,
    /// Override the document seed of a graph.
    #[arg(long, value_parser = super::parse_seed)]
    seed: Option<u64>,
    /// Histogram bins.
    #[arg(long, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=1000))]
    bins: u32,
    /// Rings of the log-log slope fit, LO:HI in cycles per image (default 2:N/4).
    #[arg(long, value_parser = parse_fit)]
    fit: Option<(usize, usize)>,
}

fn parse_fit(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("invalid fit range '{s}': expected LO:HI with 1 <= LO < HI");
    let (a, b) = s.split_once(':').ok_or_else(bad)?;
    let (a, b): (usize, usize) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if a == 0 || a >= b {
        return Err(bad());
    }
    Ok((a, b))
}

fn is_image(path: &str) -> bool {
    let ext = Path::new(path)
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    matches!(ext.as_deref(), Some("png" | "jpg" | "jpeg" | "exr")) && Path::new(path).is_file()
}

pub(crate) fn run(args: &Args) -> CliResult<()> {
    if let Some(out) = &args.out {
        if out
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            != Some("png".into())
        {
            return Err(CliError::input(format!(
                "plot '{}' must be a .png file",
                out.display()
            )));
        }
        proctex::output::check_target(out)?;
    }
    let grid = if is_image(&args.input) {
        load_image(Path::new(&args.input))?
    } else {
        let graph_args = super::GraphArgs {
            graph: args.input.clone(),
            seed: args.seed,
            output: args.output.clone(),
            tileable: false,
        };
        let (graph, name) = input::compile(&graph_args)?;
        let output = graph.output(Some(&name))?;
        render_grid(output, args.size as usize)?
    };
    let opts = Options {
        bins: args.bins as usize,
        fit: args.fit,
    };
    let report = analyze(&grid, &opts)?;
    if let Some(out) = &args.out {
        write_plot(&report, out)?;
    }
    print!("{}", report.to_text());
    Ok(())
}
