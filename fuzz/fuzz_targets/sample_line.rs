//! A `proctex sample` stdin line → `parse_point_line` → a preset's compiled program.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::sync::OnceLock;

fn program() -> &'static proctex_graph::program::Program {
    static GRAPH: OnceLock<proctex_graph::Graph> = OnceLock::new();
    let graph = GRAPH.get_or_init(|| {
        let marble = proctex::presets::PRESETS
            .iter()
            .find(|p| p.name == "marble")
            .expect("the marble preset");
        let doc = proctex_graph::load(marble.text, Some("marble")).expect("marble loads");
        proctex_graph::Graph::compile(&doc).expect("marble compiles")
    });
    &graph.output(None).expect("an output").program
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // The CLI reads with `BufRead::lines`: feed it line by line the same way.
    for line in text.lines() {
        match proctex::sample::parse_point_line(line) {
            Ok(Some(p)) => {
                let v = program().eval_point(p);
                assert_eq!(v.len(), program().channels());
            }
            Ok(None) => assert!(line.trim().is_empty()),
            Err(e) => assert!(e.starts_with("expected 2 to 4 numbers"), "{e}"),
        }
    }
});
