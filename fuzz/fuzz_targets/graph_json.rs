//! JSON document text → parse → validate → compile → evaluate.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        proctex_fuzz::graph(text, proctex_fuzz::Format::Json);
        // The sniffing entry point must agree that this is JSON and not panic either.
        let _ = proctex_graph::load(text, None);
    }
});
