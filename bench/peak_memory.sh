#!/usr/bin/env bash
# Peak resident memory of the CLI's streamed writers, for the README's "Limits" figures.
#
#     bash bench/peak_memory.sh [path/to/proctex]
#
# Runs each command under GNU time (`/usr/bin/time -v`, Debian's `time` package) and prints
# its maximum resident set size beside the size of its image data. A dev tool, not part of
# CI (it takes about a minute on two cores).
set -euo pipefail
bin=${1:-target/release/proctex}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
peak() {
    local label=$1
    shift
    /usr/bin/time -v "$bin" "$@" --quiet 2>"$dir/time" >/dev/null
    local kb
    kb=$(awk -F': ' '/Maximum resident set size/ {print $2}' "$dir/time")
    awk -v l="$label" -v kb="$kb" 'BEGIN { printf "%-58s %8.1f MiB\n", l, kb / 1024 }'
}
peak "animate marble 512x512, 16 frames, GIF (12 MiB of RGB8)" \
    animate marble -o "$dir/a16.gif" --size 512 --frames 16
peak "animate marble 512x512, 64 frames, GIF (48 MiB of RGB8)" \
    animate marble -o "$dir/a64.gif" --size 512 --frames 64
peak "animate marble 512x512, 64 frames, APNG" \
    animate marble -o "$dir/a64.png" --size 512 --frames 64
peak "render marble 4096x4096 EXR (192 MiB of f32 RGB)" \
    render marble -o "$dir/m.exr" --size 4096x4096
peak "render marble 2048x2048 EXR (48 MiB of f32 RGB)" \
    render marble -o "$dir/m2.exr" --size 2048x2048
peak "render marble 4096x4096 PNG (192 MiB of f32 RGB)" \
    render marble -o "$dir/m.png" --size 4096x4096
peak "render marble 2048x2048 PNG (48 MiB of f32 RGB)" \
    render marble -o "$dir/m2.png" --size 2048x2048
