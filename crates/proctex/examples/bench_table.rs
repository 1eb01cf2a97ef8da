//! Runs the benchmark workloads for a few seconds each and prints a markdown table of
//! ns/sample per crate and the ratio peer/proctex, or with `--json` a JSON array of
//! `{"workload", "crate", "ns_per_sample", "ratio", "cpu", "detected", "level"}` objects
//! (`ratio` = peer time / proctex time, `null` for proctex's own row). The table's heading
//! and every JSON row name the CPU model, the best level it supports and the level proctex
//! ran at, so a figure always says where it came from.
//!
//! `cargo run --release -p proctex --example bench_table [-- --json] [--seconds S] [--quick]
//! [--only WORKLOAD[/CRATE]]` (`--quick` uses grids 8 times smaller per side; `--only` runs
//! the matching cases only and prints the number of samples evaluated, for instruction
//! counts under `valgrind --tool=callgrind` or `perf stat`). `PROCTEX_LEVEL=avx2` (or
//! `portable`) lowers proctex's instruction-set level.

use std::time::Instant;

#[path = "../benches/common/workloads.rs"]
mod workloads;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let json = args.iter().any(|a| a == "--json");
    let quick = args.iter().any(|a| a == "--quick");
    let seconds: f64 = args
        .iter()
        .position(|a| a == "--seconds")
        .and_then(|i| args.get(i + 1))
        .and_then(|s| s.parse().ok())
        .unwrap_or(2.0);
    let only: Option<String> = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|i| args.get(i + 1))
        .cloned();
    let mut cases = workloads::cases(if quick { 8 } else { 1 });
    if let Some(o) = &only {
        let (w, k) = o.split_once('/').unwrap_or((o.as_str(), ""));
        cases.retain(|c| c.workload == w && (k.is_empty() || c.krate == k));
    }
    let mut evaluated = 0u64;
    let mut results: Vec<(&str, &str, f64)> = Vec::new();
    for case in &mut cases {
        let mut out = vec![0.0f32; case.samples];
        (case.run)(&mut out); // warm up
        let start = Instant::now();
        let mut runs = 0u64;
        while runs == 0 || start.elapsed().as_secs_f64() < seconds {
            (case.run)(&mut out);
            runs += 1;
        }
        let ns = start.elapsed().as_nanos() as f64 / (runs as f64 * case.samples as f64);
        evaluated += (runs + 1) * case.samples as u64;
        results.push((case.workload, case.krate, ns));
        if !json {
            eprintln!(
                "{:<12} {:<15} {ns:8.2} ns/sample",
                case.workload, case.krate
            );
        }
    }
    if only.is_some() {
        eprintln!("samples evaluated: {evaluated}");
    }
    let cpu = cpu_model();
    let detected = level_name(proctex::fields::dispatch::detected());
    let level = level_name(proctex::fields::dispatch::preferred());
    let proctex_ns = |w: &str| {
        results
            .iter()
            .find(|r| r.0 == w && r.1 == "proctex")
            .map(|r| r.2)
    };
    if json {
        let items: Vec<String> = results
            .iter()
            .map(|(w, k, ns)| {
                let ratio = match proctex_ns(w) {
                    Some(b) if *k != "proctex" => format!("{:.3}", ns / b),
                    _ => "null".into(),
                };
                format!(
                    "{{\"workload\": \"{w}\", \"crate\": \"{k}\", \"ns_per_sample\": {ns:.4}, \
                     \"ratio\": {ratio}, \"cpu\": {}, \"detected\": \"{detected}\", \
                     \"level\": \"{level}\"}}",
                    json_string(&cpu)
                )
            })
            .collect();
        println!("[\n  {}\n]", items.join(",\n  "));
        return;
    }
    println!("CPU: {cpu}; detected level: {detected}; proctex ran at: {level}\n");
    let crates = ["proctex", "noise", "fastnoise-lite", "simdnoise"];
    println!("| workload | {} |", crates.join(" | "));
    println!("|---|{}", "---|".repeat(crates.len()));
    let mut names: Vec<&str> = results.iter().map(|r| r.0).collect();
    names.dedup();
    for w in names {
        let get = |k: &str| results.iter().find(|r| r.0 == w && r.1 == k).map(|r| r.2);
        let base = get("proctex");
        let cells: Vec<String> = crates
            .iter()
            .map(|k| match (get(k), base) {
                (None, _) => "—".into(),
                (Some(ns), Some(b)) if *k != "proctex" => format!("{ns:.2} ({:.1}×)", ns / b),
                (Some(ns), _) => format!("{ns:.2}"),
            })
            .collect();
        println!("| {w} | {} |", cells.join(" | "));
    }
    println!("\nns/sample, one thread; (N×) = peer time / proctex time.");
}

/// The CPU's model name (`/proc/cpuinfo`), or "unknown".
fn cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split_once(':'))
                .map(|(_, v)| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown".into())
}

fn level_name(l: proctex::fields::dispatch::Level) -> &'static str {
    use proctex::fields::dispatch::Level;
    match l {
        Level::Portable => "portable",
        Level::Avx2 => "avx2",
        Level::Avx512 => "avx512",
    }
}

/// `s` as a JSON string literal.
fn json_string(s: &str) -> String {
    serde_json::Value::String(s.to_string()).to_string()
}
