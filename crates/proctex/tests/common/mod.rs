//! Helpers shared by the integration tests: running the binary as a user does, reading its
//! output back, and checking that a failure is clean.
#![allow(dead_code, unreachable_pub, missing_docs)]

use std::path::Path;
use std::process::{Command, Output};

/// Runs the `proctex` binary with `args`.
pub fn proctex(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_proctex"))
        .args(args)
        .output()
        .expect("run proctex")
}

/// Runs the `proctex` binary with `args` in the folder `dir` (`None`: the test's own), with
/// `input` on its stdin.
pub fn proctex_with_stdin(args: &[&str], input: &[u8], dir: Option<&Path>) -> Output {
    use std::io::Write;
    use std::process::Stdio;
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_proctex"));
    cmd.args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    if let Some(d) = dir {
        cmd.current_dir(d);
    }
    let mut child = cmd.spawn().expect("run proctex");
    // A command that fails before reading stdin closes the pipe; that is not a test error.
    let _ = child.stdin.take().unwrap().write_all(input);
    child.wait_with_output().unwrap()
}

/// The command's stdout as text.
pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The command's stderr as text.
pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A decoded PNG.
pub struct Png {
    pub width: u32,
    pub height: u32,
    pub depth: png::BitDepth,
    pub color: png::ColorType,
    pub bytes: Vec<u8>,
}

/// Decodes the PNG at `path` (its first frame).
pub fn decode(path: &Path) -> Png {
    let file = std::fs::File::open(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let dec = png::Decoder::new(std::io::BufReader::new(file));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    buf.truncate(info.buffer_size());
    Png {
        width: info.width,
        height: info.height,
        depth: info.bit_depth,
        color: info.color_type,
        bytes: buf,
    }
}

/// The names of the files in `dir`, sorted.
pub fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A one-line `error: …` on stderr containing `needle`, a non-zero exit, no panic or
/// backtrace.
pub fn assert_clean_failure(o: &Output, needle: &str) {
    assert!(!o.status.success(), "expected failure");
    let e = stderr(o);
    assert_eq!(e.trim_end().lines().count(), 1, "not one line: {e}");
    assert!(e.starts_with("error: "), "{e}");
    assert!(e.contains(needle), "'{needle}' not in: {e}");
    assert!(!e.contains("panicked") && !e.contains("backtrace"), "{e}");
}
