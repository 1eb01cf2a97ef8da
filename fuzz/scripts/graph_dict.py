#!/usr/bin/env python3
"""Writes fuzz/graph.dict from the node registry's source (crates/proctex-graph/src/nodes):
the `name:` of every NodeSpec and ParamSpec (struct literals and the `ParamSpec::number(…)`
style constructors) and every `Choice(&[…])` word, plus the format's structure.

The same dictionary, read from the compiled registry (`proctex_graph::registry::all()`)
instead of its source, is written by `cargo run --example seeds`; this script exists so the
dictionary can be regenerated without a build.
"""
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]
NODES = ROOT / "crates/proctex-graph/src/nodes"

STRUCTURE = [
    "format", "seed", "description", "nodes", "outputs", "type", "ref", "node", "range",
    "proctex/1", "=", "\"", "'", "{", "}", "[", "]", ",", ":", ".", "\n", "true", "false",
    "nan", "inf", "-inf", "1e30", "-1e30", "1e-30", "0x7fffffff", "18446744073709551615",
    "#", "\"\"\"", "'''", "[[", "]]", "{ ref = \"", "\" }", "format = \"proctex/1\"\n",
    "seed = ", "[nodes.", "[outputs.", "type = \"", "node = \"", "range = [", "\"type\":",
    "\"nodes\":", "\"outputs\":", "\"ref\":", "\"node\":", "\"format\": \"proctex/1\"",
    "{\"", "\":", "null", "#rrggbb", "#102030", "at", "color", "{ at = ", ", color = ",
]

types, params, choices = set(), set(), set()
for f in sorted(NODES.glob("*.rs")):
    text = f.read_text()
    for m in re.finditer(r"NodeSpec\s*\{\s*name:\s*\"([a-z0-9_]+)\"", text):
        types.add(m.group(1))
    # The math module's `binary_node!(ADD, "add", …)` macro.
    for m in re.finditer(r"_node!\(\s*[A-Z_]+,\s*\"([a-z0-9_]+)\"", text):
        types.add(m.group(1))
    for m in re.finditer(r"ParamSpec\s*\{\s*name:\s*\"([a-z0-9_]+)\"", text):
        params.add(m.group(1))
    for m in re.finditer(r"ParamSpec::[a-z_]+\(\s*\"([a-z0-9_]+)\"", text):
        params.add(m.group(1))
    for m in re.finditer(r"Choice\(&\[([^\]]*)\]", text):
        choices.update(re.findall(r"\"([^\"]+)\"", m.group(1)))

words = set(STRUCTURE)
for t in types:
    words.update([t, f"\"{t}\"", f"type = \"{t}\""])
for p in params:
    words.update([p, f"{p} = ", f"\"{p}\":"])
for c in choices:
    words.add(f"\"{c}\"")


def entry(v):
    out = []
    for b in v.encode():
        if b in (0x22, 0x5C) or not 0x20 <= b <= 0x7E:
            out.append(f"\\x{b:02X}")
        else:
            out.append(chr(b))
    return '"' + "".join(out) + '"'


lines = [
    "# libFuzzer dictionary of the proctex graph format, generated from the node registry",
    "# (fuzz/scripts/graph_dict.py, or `cargo run --example seeds`). Do not edit by hand.",
    f"# {len(types)} node types, {len(params)} parameter names, {len(choices)} choice words.",
]
lines += [f"w{i}={entry(w)}" for i, w in enumerate(sorted(words))]
(ROOT / "fuzz/graph.dict").write_text("\n".join(lines) + "\n")
print(f"graph.dict: {len(words)} entries ({len(types)} types, {len(params)} params, {len(choices)} choices)")
