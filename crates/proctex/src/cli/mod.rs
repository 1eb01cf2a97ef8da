//! Argument parsing and dispatch.

mod analyze;
mod animate;
mod bake;
mod caustics;
mod error;
mod gallery;
mod info;
mod input;
mod preview;
mod progress;
mod render;
mod resample;
mod sample;
#[cfg(feature = "serve")]
mod serve;
mod simulate;

use clap::{Parser, Subcommand};

pub(crate) use error::{CliError, CliResult};

/// proctex: procedural textures from texture graphs.
#[derive(Debug, Parser)]
#[command(name = "proctex", version, about, propagate_version = true)]
pub(crate) struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Multiply every work limit by this factor: the per-sample cost of a graph, the work of
    /// its simulations while compiling, and the camera samples of a preview (see the
    /// README's "Limits"; 4 allows four times the default).
    #[arg(long, global = true, default_value_t = 1.0, value_parser = parse_budget)]
    budget: f64,
}

/// The `--budget` factor, set once by [`run`].
static BUDGET: std::sync::OnceLock<f64> = std::sync::OnceLock::new();

/// The work limits of this run ([`proctex::graph::limits`], scaled by `--budget`).
pub(crate) fn budget() -> proctex::graph::Budget {
    proctex::graph::Budget::scaled(BUDGET.get().copied().unwrap_or(1.0))
}

/// The camera-sample limit of a preview, scaled by `--budget`.
pub(crate) fn preview_samples() -> u64 {
    let f = BUDGET.get().copied().unwrap_or(1.0);
    (proctex::preview::MAX_PREVIEW_SAMPLES as f64 * f).min(u64::MAX as f64) as u64
}

/// Parses the `--budget` factor: a positive finite number.
fn parse_budget(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(f) if f.is_finite() && f > 0.0 => Ok(f),
        _ => Err(format!(
            "invalid budget '{s}': expected a positive number (1 = the default limits)"
        )),
    }
}

/// Where a graph comes from: an embedded preset name, a file, or `-` for stdin.
#[derive(Debug, Clone, clap::Args)]
pub(crate) struct GraphArgs {
    /// An embedded preset (see `proctex presets`), a .toml/.json file, or - for stdin.
    pub(crate) graph: String,
    /// Override the document seed.
    #[arg(long, value_parser = parse_seed)]
    pub(crate) seed: Option<u64>,
    /// The named output to use (default: the first).
    #[arg(long)]
    pub(crate) output: Option<String>,
    /// Make the output tile over the unit square (periodic lattice noise; nodes that
    /// cannot tile are reported).
    #[arg(long)]
    pub(crate) tileable: bool,
}

/// The subcommands. Each lives in its own file with its own `Args`; add a command by adding
/// a file, a variant here and an arm in [`run`].
#[derive(Debug, Subcommand)]
enum Command {
    /// Render a graph to an image (.png or .exr, by extension).
    Render(render::Args),
    /// Bake a material set (albedo, height, normal, kd, ks, h, roughness) into a folder.
    Bake(bake::Args),
    /// Resample an image to a new size with a chosen interpolation kernel.
    Resample(resample::Args),
    /// Preview a graph as the material of an object (ray traced), or render a scene file.
    Preview(preview::Args),
    /// Caustics: sunlight through animated water onto a pool floor, with its light map.
    Caustics(caustics::Args),
    /// List the embedded presets.
    Presets,
    /// Print a preset's TOML, to start a graph of your own from it.
    Show {
        /// The preset's name.
        preset: String,
    },
    /// Check a graph file and report the first error.
    Validate {
        /// A .toml/.json file, a preset, or - for stdin.
        graph: String,
    },
    /// List the node types, or describe one with its parameters.
    Nodes(info::NodesArgs),
    /// Render an animation (GIF, APNG or a frame folder); frame k is at t = k / fps.
    Animate(animate::Args),
    /// Run a simulation (reaction-diffusion) and write its result.
    Simulate(simulate::Args),
    /// Evaluate a graph at points read from stdin (x y [z [t]] per line).
    Sample {
        #[command(flatten)]
        graph: GraphArgs,
    },
    /// Measure an image or a graph output: statistics, histogram, power spectrum and its
    /// log-log slope, lag-1 autocorrelation (optionally a plot PNG).
    Analyze(analyze::Args),
    /// Write the noise comparison sheets (labelled PNGs) into a folder.
    Gallery(gallery::Args),
    /// Report the chunks missing from a Zarr store that `render -o X.zarr --shard I/N` fills.
    #[cfg(feature = "zarr")]
    ZarrVerify {
        /// The .zarr store.
        store: std::path::PathBuf,
    },
    /// Serve the playground: a live texture editor in the browser and its HTTP API.
    #[cfg(feature = "serve")]
    Serve(serve::Args),
    /// Print the JSON Schema of the graph format (for editors: VS Code with Taplo, …).
    Schema,
    /// Print a shell completion script (bash, zsh, fish, elvish, powershell) to stdout.
    Completions {
        /// The shell.
        shell: clap_complete::Shell,
    },
    /// Print the manual page (roff) to stdout: `proctex man > proctex.1`.
    Man,
}

/// Writes the completion script of `shell` to stdout.
fn completions(shell: clap_complete::Shell) -> CliResult {
    use clap::CommandFactory;
    let mut cmd = Cli::command();
    clap_complete::generate(shell, &mut cmd, "proctex", &mut std::io::stdout());
    Ok(())
}

/// Writes the manual page to stdout.
fn man() -> CliResult {
    use clap::CommandFactory;
    clap_mangen::Man::new(Cli::command())
        .render(&mut std::io::stdout())
        .map_err(|e| CliError::io(format!("cannot write: {e}")))
}

#[cfg(feature = "zarr")]
fn zarr_verify(store: &std::path::Path) -> CliResult<()> {
    let v = proctex::zarr::verify(store)?;
    let shape: Vec<String> = v.shape.iter().map(u64::to_string).collect();
    println!(
        "{}: array {}, {} chunks, {} missing",
        store.display(),
        shape.join(" x "),
        v.chunks,
        v.missing.len()
    );
    for [r, c] in v.missing.iter().take(20) {
        println!("missing chunk {r},{c}");
    }
    if v.missing.len() > 20 {
        println!("… and {} more", v.missing.len() - 20);
    }
    if v.missing.is_empty() {
        Ok(())
    } else {
        Err(CliError::input(format!(
            "{} of {} chunks are missing from '{}'",
            v.missing.len(),
            v.chunks,
            store.display()
        )))
    }
}

/// Parses a PNG bit depth.
pub(crate) fn parse_depth(s: &str) -> Result<u8, String> {
    match s {
        "8" => Ok(8),
        "16" => Ok(16),
        _ => Err(format!("invalid depth '{s}' (valid: 8, 16)")),
    }
}

/// Parses `WxH` or `N`.
pub(crate) fn parse_size(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("invalid size '{s}': expected WxH (for example 512x512) or N");
    let (w, h) = match s.split_once(['x', 'X']) {
        Some((w, h)) => (w, h),
        None => (s, s),
    };
    let w: usize = w.trim().parse().map_err(|_| bad())?;
    let h: usize = h.trim().parse().map_err(|_| bad())?;
    Ok((w, h))
}

/// Parses a `--seed`: the one seed type of every command, an integer `0 ≤ s < 2⁶³` (a
/// document's `seed`, a TOML integer, has the same range).
pub(crate) fn parse_seed(s: &str) -> Result<u64, String> {
    match s.trim().parse::<u64>() {
        Ok(v) if v <= i64::MAX as u64 => Ok(v),
        _ => Err(format!(
            "invalid seed '{s}': expected an integer from 0 to {}",
            i64::MAX
        )),
    }
}

/// Parses the `--size` of a command that makes square images: `N` or `NxN`, with
/// `LO ≤ N ≤ HI`.
pub(crate) fn parse_square<const LO: u32, const HI: u32>(s: &str) -> Result<u32, String> {
    let (w, h) = parse_size(s)?;
    if w != h {
        return Err(format!(
            "invalid size '{s}': this command makes square images (N or NxN)"
        ));
    }
    match u32::try_from(w) {
        Ok(n) if (LO..=HI).contains(&n) => Ok(n),
        _ => Err(format!("invalid size '{s}': the side must be {LO} to {HI}")),
    }
}

/// Runs a parsed command.
pub(crate) fn run(cli: Cli) -> CliResult {
    let _ = BUDGET.set(cli.budget);
    dispatch(cli.command)
}

fn dispatch(command: Command) -> CliResult<()> {
    match command {
        Command::Render(args) => render::run(&args),
        Command::Bake(args) => bake::run(&args),
        Command::Resample(args) => resample::run(&args),
        Command::Preview(args) => preview::run(&args),
        Command::Caustics(args) => caustics::run(&args),
        Command::Presets => {
            info::presets();
            Ok(())
        }
        Command::Show { preset } => info::show(&preset),
        Command::Validate { graph } => info::validate(&graph),
        Command::Nodes(args) => info::nodes(&args),
        Command::Sample { graph } => sample::run(&graph),
        Command::Animate(args) => animate::run(&args),
        Command::Simulate(args) => simulate::run(&args),
        Command::Analyze(args) => analyze::run(&args),
        Command::Gallery(args) => gallery::run(&args),
        #[cfg(feature = "serve")]
        Command::Serve(args) => serve::run(&args),
        #[cfg(feature = "zarr")]
        Command::ZarrVerify { store } => zarr_verify(&store),
        Command::Completions { shell } => completions(shell),
        Command::Man => man(),
        Command::Schema => {
            let text = serde_json::to_string_pretty(&proctex::graph::schema::schema())
                .map_err(|e| CliError::io(format!("cannot write: {e}")))?;
            println!("{text}");
            Ok(())
        }
    }
}
