#!/usr/bin/env python3
"""Writes the text seed corpora of the proctex fuzz targets (run from the repository root).

graph_toml: the presets, the ```toml snippets of the proctex-fields module docs, the raw
documents of crates/proctex-graph/tests/roundtrip.rs and hand-made edge cases.
graph_json: JSON versions of the same documents (converted with Python's tomllib) and edge cases.
obj, scene, sample_line: hand-made files plus the examples of the crates' docs and tests.
The per-node-type documents and the binary image seeds come from `examples/seeds.rs`.
"""
import json
import pathlib
import re
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]
CORPUS = ROOT / "fuzz" / "corpus"


def put(target, name, data):
    d = CORPUS / target
    d.mkdir(parents=True, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    (d / name).write_bytes(data)


def snippets(text):
    out, cur = [], None
    for line in text.splitlines():
        s = line.lstrip()
        if not s.startswith("//!"):
            continue
        doc = s[3:]
        if doc.startswith(" "):
            doc = doc[1:]
        if cur is None and doc.strip() == "```toml":
            cur = []
        elif cur is not None and doc.strip() == "```":
            out.append("\n".join(cur) + "\n")
            cur = None
        elif cur is not None:
            cur.append(doc)
    return out


docs = {}
for p in sorted((ROOT / "crates/proctex/presets").glob("*.toml")):
    docs["preset_" + p.stem] = p.read_text()
for p in sorted((ROOT / "crates/proctex-fields/src").glob("*.rs")):
    for i, s in enumerate(snippets(p.read_text())):
        docs[f"snippet_{p.stem}_{i}"] = s
rt = (ROOT / "crates/proctex-graph/tests/roundtrip.rs").read_text()
for i, m in enumerate(re.finditer(r'r(#+)"(.*?)"\1', rt, re.S)):
    docs[f"roundtrip_{i}"] = m.group(2)
lib = (ROOT / "crates/proctex-graph/src/lib.rs").read_text()
m = re.search(r'parse\(r#"(.*?)"#', lib, re.S)
docs["lib_example"] = "\n".join(l.removeprefix("//! ").removeprefix("//!") for l in m.group(1).splitlines())

for name, text in docs.items():
    put("graph_toml", name + ".toml", text)
    try:
        put("graph_json", name + ".json", json.dumps(tomllib.loads(text), indent=1, ensure_ascii=False))
    except Exception as e:  # a snippet that is not a whole document
        print("no JSON for", name, e)

HEAD = 'format = "proctex/1"\nseed = 1\n'
deep = "source = " + "{ type = \"abs\", source = " * 60 + "{ type = \"perlin\" }" + " }" * 60
edge_toml = {
    "empty": "",
    "only_format": 'format = "proctex/1"\n',
    "unicode_keys": HEAD + '[nodes."ñodé ✓"]\ntype = "perlin"\n[outputs."cölor"]\nnode = "ñodé ✓"\n',
    "huge_numbers": HEAD + '[nodes.n]\ntype = "perlin"\nfrequency = 1e308\n[outputs.c]\nnode = "n"\n',
    "huge_seed": 'format = "proctex/1"\nseed = 18446744073709551615\n[nodes.n]\ntype = "perlin"\n[outputs.c]\nnode = "n"\n',
    "negative_seed": 'format = "proctex/1"\nseed = -9223372036854775808\n[nodes.n]\ntype = "perlin"\n[outputs.c]\nnode = "n"\n',
    "nan_inf": HEAD + '[nodes.n]\ntype = "scale_bias"\nsource = { type = "perlin" }\nscale = nan\nbias = inf\n[outputs.c]\nnode = "n"\nrange = [-inf, nan]\n',
    "deep_inline": HEAD + '[nodes.n]\ntype = "abs"\n' + deep + '\n[outputs.c]\nnode = "n"\n',
    "deep_refs": HEAD + "".join(f'[nodes.n{i}]\ntype = "abs"\nsource = {{ ref = "n{i+1}" }}\n' for i in range(40)) + '[nodes.n40]\ntype = "perlin"\n[outputs.c]\nnode = "n0"\n',
    "cycle": HEAD + '[nodes.a]\ntype = "abs"\nsource = { ref = "b" }\n[nodes.b]\ntype = "abs"\nsource = { ref = "a" }\n[outputs.c]\nnode = "a"\n',
    "self_ref": HEAD + '[nodes.a]\ntype = "abs"\nsource = { ref = "a" }\n[outputs.c]\nnode = "a"\n',
    "fractal_of_fractal": HEAD + '[nodes.n]\ntype = "fractal"\noctaves = 3\nsource = { type = "fractal", octaves = 3, source = { type = "perlin" } }\n[outputs.c]\nnode = "n"\n',
    "image_missing": HEAD + '[nodes.n]\ntype = "image"\npath = "/nonexistent/x.png"\n[outputs.c]\nnode = "n"\n',
    "dotted_keys": HEAD + 'nodes.n.type = "perlin"\noutputs.c.node = "n"\n',
    "array_tables": HEAD + '[[nodes]]\ntype = "perlin"\n',
    "crlf": HEAD.replace("\n", "\r\n") + '[nodes.n]\r\ntype = "perlin"\r\n[outputs.c]\r\nnode = "n"\r\n',
    "bom": "\ufeff" + HEAD + '[nodes.n]\ntype = "perlin"\n[outputs.c]\nnode = "n"\n',
    "multiline_strings": HEAD + '[nodes.n]\ntype = """perlin"""\n[outputs.c]\nnode = \'\'\'n\'\'\'\n',
    "truncated": HEAD + '[nodes.n]\ntype = "perl',
}
for name, text in edge_toml.items():
    put("graph_toml", "edge_" + name + ".toml", text)

edge_json = {
    "empty_object": "{}",
    "empty": "",
    "deep_arrays": "{" + '"a":' + "[" * 200 + "]" * 200 + "}",
    "deep_objects": '{"nodes":{"n":' + '{"type":"abs","source":' * 60 + '{"type":"perlin"}' + "}" * 60 + '},"outputs":{"c":{"node":"n"}},"format":"proctex/1"}',
    "huge_numbers": '{"format":"proctex/1","nodes":{"n":{"type":"perlin","frequency":1e400}},"outputs":{"c":{"node":"n"}}}',
    "big_int": '{"format":"proctex/1","seed":123456789012345678901234567890,"nodes":{"n":{"type":"perlin"}},"outputs":{"c":{"node":"n"}}}',
    "unicode": '{"format":"proctex/1","nodes":{"\\u00f1\\ud83d\\ude00":{"type":"perlin"}},"outputs":{"c":{"node":"\\u00f1\\ud83d\\ude00"}}}',
    "lone_surrogate": '{"format":"proctex/1","nodes":{"\\ud800":{"type":"perlin"}}}',
    "duplicate_keys": '{"format":"proctex/1","nodes":{"n":{"type":"perlin"},"n":{"type":"abs"}},"outputs":{"c":{"node":"n"}}}',
    "null_values": '{"format":null,"nodes":{"n":{"type":null}},"outputs":null}',
    "truncated": '{"format":"proctex/1","nodes":{"n":{"type":"perl',
}
for name, text in edge_json.items():
    put("graph_json", "edge_" + name + ".json", text)

obj = {
    "quad": "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n",
    "all_forms": "# a quad\nv -1 0 -1\nv 1 0 -1\nv 1 0 1\nv -1 0 1\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                 "vn 0 1 0\ng quad\nusemtl x\nf 1/1/1 2/2/1 3/3/1\nf -4/-4/-1 -2/-2/-1 -1/-1/-1\n",
    "vn_only": "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n",
    "vt_only": "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1\nf 1/1 2/2 3/1\n",
    "degenerate": "v 0 0 0\nv 0 0 0\nv 0 0 0\nf 1 2 3\n",
    "huge_coords": "v 1e308 1e308 1e308\nv -1e308 0 0\nv 0 1e-320 0\nf 1 2 3\n",
    "nan": "v nan 0 0\nv 0 0 0\nv 1 1 1\nf 1 2 3\n",
    "big_index": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4294967297\nf -9223372036854775808 1 2\n",
    "too_many_slashes": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1/1/1 2 3\n",
    "empty": "",
    "comments_only": "# nothing\n\n   # more\n",
    "crlf": "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\n",
    "zero_index": "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
    "cube": "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
            "f 1 2 3 4\nf 5 8 7 6\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 5 1 4 8\n",
}
for name, text in obj.items():
    put("obj", name + ".obj", text)

BASE = "[camera]\nposition = [0, 1, 4]\nlook_at = [0, 0, 0]\n"
scene = {
    "doc_example": 'background = [0.1, 0.1, 0.1]\n' + BASE + '[[object]]\nshape = "sphere"\nmaterial = "plastic"\n[[light]]\nkind = "directional"\ndirection = [1, 1, 1]\n',
    "full": BASE + "[render]\nwidth = 64\nheight = 32\nsamples = 2\n"
            '[[object]]\nshape = "box"\nmaterial = "matte"\nhalf_extents = [1, 2, 3]\n'
            "scale = 2\nrotate = [0, 90, 0]\ntranslate = [1, 0, 0]\n"
            '[[object]]\nshape = "torus"\nmaterial = "noise"\nscale = [1, 2, 1]\n'
            '[[object]]\nshape = "plane"\nmaterial = "checker"\n'
            '[[light]]\nkind = "point"\nposition = [0, 5, 0]\nintensity = 10\n'
            '[[light]]\nkind = "directional"\ndirection = [0, 2, 0]\ncolour = [1, 0.5, 0.5]\n',
    "mesh": BASE + '[[object]]\nshape = "mesh"\nmaterial = "matte"\npath = "x.obj"\n',
    "torus_tiny": BASE + '[[object]]\nshape = "torus"\nmaterial = "matte"\nmajor_radius = 1e-300\nminor_radius = 1e300\n',
    "scale_huge": BASE + '[[object]]\nshape = "sphere"\nmaterial = "matte"\nscale = 1e308\nrotate = [1e308, 0, 0]\n',
    "scale_zero": BASE + '[[object]]\nshape = "sphere"\nmaterial = "matte"\nscale = [0, 1, 1]\n',
    "camera_degenerate": "[camera]\nposition = [0, 0, 0]\nlook_at = [0, 1, 0]\nup = [0, 1, 0]\nfov = 179.9\n",
    "camera_nan": "[camera]\nposition = [nan, 0, 0]\nlook_at = [0, 0, 0]\n",
    "render_huge": BASE + "[render]\nwidth = 18446744073709551615\nheight = 1\nsamples = 4294967296\n",
    "empty": "",
}
for name, text in scene.items():
    put("scene", name + ".toml", text)

lines = {
    "points": "0.25 0.5\n0.5 0.5 0 0\n\n1 2 3\n",
    "bad": "0.1 zebra\n",
    "awkward": "0 0\n-0 -0 -0 -0\n1e30 -1e30 1e-30 1e-45\ninf -inf 0 0\nNaN nan 1 1\n3.4028235e38 -3.4028235e38\n",
    "too_many": "1 2 3 4 5\n",
    "one": "1\n",
    "whitespace": " \t 1\t2 \u00a0 3\u2003\n\u3000\n",
    "crlf": "1 2\r\n3 4\r\n",
    "signs": "+1 -2 .5 5.\n1_0 2\n0x10 1\n",
}
for name, text in lines.items():
    put("sample_line", name + ".txt", text)
print("text seeds written")
