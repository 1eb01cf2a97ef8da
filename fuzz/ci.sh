#!/usr/bin/env bash
# Builds every fuzz target and runs each for a short while over its committed corpus.
# Fails on any crash, hang (> 10 s per input) or out-of-memory (> 2 GiB).
#
#   fuzz/ci.sh              # 20 s per target
#   FUZZ_SECONDS=60 fuzz/ci.sh
#
# Needs only a stable Rust toolchain: cargo-fuzz is installed if missing, and the nightly
# flags it passes are enabled with RUSTC_BOOTSTRAP=1. The committed corpus is never written:
# each target runs over a fresh temporary corpus directory seeded from it.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$here"
export RUSTC_BOOTSTRAP=1
seconds="${FUZZ_SECONDS:-20}"
work="$(mktemp -d "${TMPDIR:-/tmp}/proctex-fuzz-ci.XXXXXX")"
trap 'rm -rf "$work"' EXIT

t0=$(date +%s)
step_start=$t0
step() {
    local now
    now=$(date +%s)
    printf '== %s: %ds (total %ds)\n' "$1" "$((now - step_start))" "$((now - t0))"
    step_start=$now
}

if ! cargo fuzz --version >/dev/null 2>&1; then
    cargo install cargo-fuzz --locked
fi
step "cargo-fuzz $(cargo fuzz --version 2>/dev/null | awk '{print $2}')"

cargo fuzz build
step "build"

status=0
for target in $(cargo fuzz list); do
    corpus="$work/corpus/$target"
    mkdir -p "$corpus" "$work/artifacts/$target"
    if [ -d "corpus/$target" ]; then
        cp -R "corpus/$target/." "$corpus/"
    fi
    # One fuzzing process (libFuzzer's default; `-jobs`/`-workers` would fork a child that
    # logs to fuzz-0.log), one target at a time.
    flags=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1
           -artifact_prefix="$work/artifacts/$target/")
    case "$target" in
        graph_*) flags+=(-dict=graph.dict) ;;
    esac
    if ! cargo fuzz run "$target" "$corpus" -- "${flags[@]}" >"$work/$target.log" 2>&1; then
        status=1
        echo "!! $target failed; the log's last lines:"
        tail -n 60 "$work/$target.log"
        mkdir -p artifacts/"$target"
        cp -R "$work/artifacts/$target/." artifacts/"$target"/ 2>/dev/null || true
        echo "!! reproducers copied to fuzz/artifacts/$target/"
    fi
    grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb' "$work/$target.log" |
        sed "s/^/   $target /" || true
    step "$target"
done

if [ "$status" -ne 0 ]; then
    echo "FAILED: see the reproducers under fuzz/artifacts/"
fi
exit "$status"
