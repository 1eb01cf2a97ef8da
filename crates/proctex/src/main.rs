//! The `proctex` command-line tool: a thin layer over the library that parses arguments,
//! calls the library and reports errors (one line, non-zero exit, no panic). The exit
//! statuses: 0 success, 1 bad input, 2 usage, 3 I/O, 4 a resource limit.

mod cli;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.status())
        }
    }
}
