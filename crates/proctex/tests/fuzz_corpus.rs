//! Replays the committed fuzz corpus (`fuzz/corpus/TARGET/*`) through the bodies of the fuzz
//! targets: every input the fuzzers have kept must still run without a panic. The bodies are
//! `fuzz/src/lib.rs`, compiled here as a module, so this is the code libFuzzer runs (without
//! its instrumentation, AddressSanitizer or debug assertions: `fuzz/ci.sh` fuzzes with those).

// The fuzz crate's public items are private here.
#[allow(unreachable_pub)]
#[path = "../../../fuzz/src/lib.rs"]
mod proctex_fuzz;

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

#[test]
fn every_committed_fuzz_input_runs_without_a_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus");
    let mut failures = Vec::new();
    for (target, body) in proctex_fuzz::TARGETS {
        let dir = root.join(target);
        let mut inputs: Vec<_> = std::fs::read_dir(&dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|entry| entry.expect("a corpus entry").path())
            .collect();
        inputs.sort();
        assert!(!inputs.is_empty(), "{target} has no committed corpus");
        for input in inputs {
            let data = std::fs::read(&input).expect("a corpus file");
            if catch_unwind(AssertUnwindSafe(|| body(&data))).is_err() {
                failures.push(format!("{target}: {}", input.display()));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "inputs that panic:\n{}",
        failures.join("\n")
    );
}
