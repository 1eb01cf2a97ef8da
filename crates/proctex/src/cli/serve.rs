//! `proctex serve`.

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::path::PathBuf;

use super::{CliError, CliResult};
use proctex::serve::{run as serve, Config, Limits};

/// Arguments of `proctex serve`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// The port to listen on (0: any free port).
    #[arg(long, default_value_t = 8080)]
    port: u16,
    /// The address to bind: loopback unless you say otherwise.
    #[arg(long, default_value_t = IpAddr::V4(Ipv4Addr::LOCALHOST))]
    bind: IpAddr,
    /// The folder `image` nodes of posted documents may read below (default: no file
    /// access at all).
    #[arg(long)]
    assets: Option<PathBuf>,
    /// Open the page in the default browser.
    #[arg(long)]
    open: bool,
}

pub(crate) fn run(args: &Args) -> CliResult<()> {
    if let Some(dir) = &args.assets {
        if !dir.is_dir() {
            return Err(CliError::input(format!(
                "--assets '{}' is not a folder",
                dir.display()
            )));
        }
    }
    let config = Config {
        assets: args.assets.clone(),
        limits: Limits::default(),
    };
    let addr = SocketAddr::new(args.bind, args.port);
    let open = args.open;
    serve(addr, config, |bound| {
        let url = format!("http://{bound}/");
        println!("proctex playground at {url} (Ctrl-C to stop)");
        if open {
            let _ = std::process::Command::new("xdg-open").arg(&url).spawn();
        }
    })
    .map_err(|e| CliError::io(format!("cannot serve on {addr}: {e}")))
}
