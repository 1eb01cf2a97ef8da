//! `proctex sample`: values at points read from stdin.

use std::io::{BufRead, BufWriter, Write};

use super::{input, GraphArgs};
use super::{CliError, CliResult};

pub(crate) fn run(args: &GraphArgs) -> CliResult<()> {
    let (graph, name) = input::compile(args)?;
    let program = &graph.output(Some(&name))?.program;
    let mut scratch = program.scratch();
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let mut values = vec![0.0f32; program.channels()];
    for (n, line) in std::io::stdin().lock().lines().enumerate() {
        let line = line.map_err(|e| CliError::io(format!("cannot read stdin: {e}")))?;
        let Some(q) = proctex::sample::parse_point_line(&line)
            .map_err(|e| CliError::input(format!("stdin line {}: {e}", n + 1)))?
        else {
            continue;
        };
        program.eval_block(
            proctex::Points::new(&[q[0]], &[q[1]], &[q[2]], &[q[3]]),
            &mut scratch,
            &mut values,
        );
        // `{}` prints the shortest decimal that parses back to the same f32.
        let text: Vec<String> = values.iter().map(|v| format!("{v}")).collect();
        writeln!(out, "{}", text.join(" "))
            .map_err(|e| CliError::io(format!("cannot write: {e}")))?;
    }
    out.flush()
        .map_err(|e| CliError::io(format!("cannot write: {e}")))
}
