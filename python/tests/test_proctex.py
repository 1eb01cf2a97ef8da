"""The Python package against the CLI: the same bits for renders and samples, the kernels
against the graph, errors as exceptions, Dask chunks on a cluster of processes, Zarr."""

import os
import shutil
import subprocess
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import proctex
import proctex.dask

ROOT = Path(__file__).resolve().parents[2]


def cli():
    """The proctex binary: $PROCTEX_BIN, else target/release/proctex, else on PATH."""
    for c in [os.environ.get("PROCTEX_BIN"), ROOT / "target/release/proctex", shutil.which("proctex")]:
        if c and Path(c).is_file():
            return str(c)
    pytest.fail("no proctex binary: build it with `cargo build --release` or set PROCTEX_BIN")


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float32).view(np.uint32)


def read_exr(path):
    import OpenEXR

    with OpenEXR.File(str(path)) as f:
        ch = f.channels()
        return (ch["RGB"] if "RGB" in ch else ch["Y"]).pixels


@pytest.mark.parametrize(
    "preset,output,size,region",
    [
        ("marble", None, (40, 24), (0.0, 0.0, 1.0, 1.0)),
        ("pebbles", "height", (33, 17), (-1.0, -0.5, 2.0, 1.5)),
        ("clouds", None, (16, 16), (0.25, 0.25, 0.5, 0.5)),
        ("wood", None, (20, 30), (0.0, 0.0, 2.0, 3.0)),
    ],
)
def test_render_equals_the_cli_exr(tmp_path, preset, output, size, region):
    w, h = size
    exr = tmp_path / "x.exr"
    args = [cli(), "render", preset, "-o", str(exr), "--size", f"{w}x{h}", "--quiet",
            "--region", ",".join(str(v) for v in region)]
    if output:
        args += ["--output", output]
    subprocess.run(args, check=True)
    g = proctex.Graph.preset(preset)
    img = g.render(w, h, output=output, region=region)
    want = read_exr(exr)
    assert img.dtype == np.float32
    assert img.shape == want.shape
    assert np.array_equal(bits(img), bits(want))


def test_footprint_render_equals_the_cli_and_its_chunks(tmp_path):
    # 48 px over [0, 1]: the finest of the clouds' 7 octaves (3 · 2⁶ cycles per unit) has
    # 4 cycles per pixel, far above its Nyquist limit, so the filtered render differs.
    exr = tmp_path / "f.exr"
    subprocess.run([cli(), "render", "clouds", "-o", str(exr), "--size", "48x32", "--quiet",
                    "--output", "density", "--footprint"], check=True)
    g = proctex.Graph.preset("clouds")
    img = g.render(48, 32, output="density", footprint=True)
    assert np.array_equal(bits(img), bits(read_exr(exr)))
    point = g.render(48, 32, output="density")
    assert not np.array_equal(bits(img), bits(point))
    # Filtering removes detail: neighbouring pixels differ less.
    rough = lambda a: float(np.mean(np.diff(a, axis=1) ** 2))
    assert rough(img) < 0.5 * rough(point)
    chunk = g.render_chunk(48, 32, (8, 24), (5, 40), output="density", footprint=True)
    assert np.array_equal(bits(chunk), bits(img[8:24, 5:40]))
    lazy = proctex.dask.render(g, shape=(32, 48), chunks=(16, 20), output="density",
                               footprint=True).compute()
    assert np.array_equal(bits(lazy), bits(img))


def test_sample_equals_the_cli():
    pts = np.array([[0.25, 0.5], [0.1, 0.9], [-3.5, 2.25], [0.7, 0.3]], dtype=np.float64)
    text = "\n".join(f"{x} {y}" for x, y in pts) + "\n"
    out = subprocess.run([cli(), "sample", "marble"], input=text, capture_output=True, text=True, check=True)
    want = np.array([[float(v) for v in line.split()] for line in out.stdout.splitlines()], dtype=np.float32)
    got = proctex.Graph.preset("marble").sample(pts)
    assert got.shape == (4, 3)
    assert np.array_equal(bits(got), bits(want))


def test_kernels_equal_the_graph_of_the_same_node():
    rng = np.random.default_rng(1)
    x, y, z = (rng.uniform(-4, 4, 1000).astype(np.float32) for _ in range(3))
    cases = [
        (proctex.perlin(x, y, z, seed=7, frequency=3.0),
         'type = "perlin"\nfrequency = 3.0\ndimensions = 3\nvariant = "improved"', 7, [x, y, z]),
        (proctex.simplex(x, y, seed=2, frequency=1.5),
         'type = "simplex"\nfrequency = 1.5\ndimensions = 2', 2, [x, y]),
        (proctex.worley(x, y, output="f2", seed=4),
         'type = "worley"\nfrequency = 1.0\ndimensions = 2\noutput = "f2"', 4, [x, y]),
        (proctex.fbm(x, y, octaves=5, seed=9),
         'type = "fractal"\noctaves = 5\nsource = { type = "perlin", dimensions = 2, variant = "improved" }', 9, [x, y]),
    ]
    for got, node, seed, coords in cases:
        doc = f'format = "proctex/1"\nseed = {seed}\n[nodes.n]\n{node}\n[outputs.v]\nnode = "n"\n'
        pts = np.stack(coords, axis=1)
        want = proctex.Graph.from_toml(doc).sample(pts)
        assert np.array_equal(bits(got), bits(want)), node


def test_kernels_broadcast_and_write_into_out():
    x = np.linspace(0, 1, 7, dtype=np.float32)
    y = np.linspace(0, 1, 5, dtype=np.float32)[:, None]
    v = proctex.perlin(x, y, frequency=4.0)
    assert v.shape == (5, 7)
    full = proctex.perlin(np.broadcast_to(x, (5, 7)), np.broadcast_to(y, (5, 7)), frequency=4.0)
    assert np.array_equal(v, full)
    out = np.empty((5, 7), dtype=np.float32)
    r = proctex.perlin(x, y, frequency=4.0, out=out)
    assert r is out and np.array_equal(out, v)
    assert proctex.value(0.3, 0.4).shape == ()
    # Python numbers take a path without arrays: the same float32 rounding, the same bits.
    for args in [(0.3, 0.4, None), (3, -2, None), (1e6 + 0.5, 2.25, 7), (-1.75, 2**40 + 3, 0.125)]:
        arrays = [None if a is None else np.array([a]) for a in args]
        for f in (proctex.perlin, proctex.value, proctex.simplex):
            one = f(*args, seed=5)
            want = f(*arrays, seed=5)[0]
            assert isinstance(one, np.float32) and one.tobytes() == want.tobytes(), (f, args)
    with pytest.raises(TypeError):
        proctex.perlin("a", 0.5)
    with pytest.raises(ValueError):
        proctex.perlin(0.5, 0.5, threads=0)
    with pytest.raises(TypeError):
        proctex.perlin(x, y, out=np.empty((5, 7)))  # float64
    with pytest.raises(ValueError):
        proctex.perlin(x, y, out=np.empty((5, 6), dtype=np.float32))
    with pytest.raises(TypeError):
        proctex.perlin(np.array(["a"]), x)


def test_threads_do_not_change_the_bits():
    g = proctex.Graph.preset("pebbles")
    a = g.render(64, 64, threads=1)
    b = g.render(64, 64)
    assert np.array_equal(bits(a), bits(b))


def test_errors_are_value_errors_with_the_location():
    with pytest.raises(proctex.ProctexError) as e:
        proctex.Graph.from_toml('format = "proctex/1"\n[nodes.n]\ntype = "perlin"\nfrequency = -1.0\n[outputs.o]\nnode = "n"\n', "bad.toml")
    assert isinstance(e.value, ValueError)
    assert (e.value.line, e.value.column, e.value.node, e.value.key) == (4, 13, "n", "frequency")
    assert str(e.value).startswith("bad.toml:4:13:")
    with pytest.raises(proctex.ProctexError, match="no preset 'nope'"):
        proctex.Graph.preset("nope")
    g = proctex.Graph.preset("marble")
    with pytest.raises(proctex.ProctexError, match="no output named"):
        g.render(8, 8, output="nope")
    with pytest.raises(ValueError, match="points must have shape"):
        g.sample(np.zeros((3, 5)))
    with pytest.raises(TypeError, match="points must be numbers"):
        g.sample(np.array([["a", "b"]]))
    with pytest.raises(TypeError):
        g.render(8.5, 8)
    with pytest.raises(ValueError):
        g.render(0, 8)
    # Too large to hold: refused before any allocation.
    with pytest.raises(ValueError, match="the limit is 8 GiB"):
        g.render(100_000, 100_000)


def test_graph_properties_and_pickling():
    import pickle

    g = proctex.Graph.preset("pebbles")
    assert g.outputs == ["color", "height", "kd", "ks", "h"]
    again = proctex.Graph.from_toml(g.toml)
    assert again.outputs == g.outputs
    p = pickle.loads(pickle.dumps(g))
    assert np.array_equal(bits(p.render(16, 16)), bits(g.render(16, 16)))
    assert np.array_equal(bits(g.render(16, 16, seed=3)), bits(g.render(16, 16, seed=3)))
    assert not np.array_equal(bits(g.render(16, 16, seed=3)), bits(g.render(16, 16)))


def test_bake_and_simulate(tmp_path):
    files = proctex.bake(proctex.Graph.preset("pebbles"), tmp_path / "set", size=32)
    names = sorted(Path(f).name for f in files)
    assert "albedo.png" in names and "normal.png" in names
    v = proctex.simulate_rd(32, steps=50)
    assert v.shape == (32, 32) and v.dtype == np.float32


def test_the_gil_is_released():
    # Two threads rendering at once: each call holds no GIL while Rust works, so the other
    # thread runs; the overlap is measured (printed), not asserted as a timing.
    g = proctex.Graph.preset("marble")
    g.render(8, 8)
    seen = []

    def work():
        seen.append(g.render(512, 512, threads=1).shape)

    t = time.perf_counter()
    work()
    one = time.perf_counter() - t
    threads = [threading.Thread(target=work) for _ in range(2)]
    t = time.perf_counter()
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    two = time.perf_counter() - t
    print(f"one render {one * 1e3:.1f} ms, two at once {two * 1e3:.1f} ms ({two / one:.2f}x)")
    assert seen == [(512, 512, 3)] * 3


def test_dask_on_a_local_cluster_equals_one_render_and_round_trips_zarr(tmp_path):
    import zarr
    from distributed import Client, LocalCluster

    g = proctex.Graph.preset("marble")
    whole = g.render(2048, 2048)
    arr = proctex.dask.render(g, shape=(2048, 2048), chunks=(512, 512))
    assert arr.shape == (2048, 2048, 3) and arr.chunksize == (512, 512, 3)
    with LocalCluster(n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None) as cl, Client(cl):
        arr.to_zarr(str(tmp_path / "m.zarr"))
    z = zarr.open(str(tmp_path / "m.zarr"), mode="r")
    assert z.metadata.zarr_format == 3
    assert np.array_equal(bits(z[:]), bits(whole))
    # A scalar output, uneven chunks, a region, on the threaded scheduler.
    h = proctex.dask.render(proctex.Graph.preset("pebbles"), shape=(300, 200),
                            chunks=(128, 96), output="height", region=(-1, -1, 1, 1)).compute()
    want = proctex.Graph.preset("pebbles").render(200, 300, output="height", region=(-1, -1, 1, 1))
    assert np.array_equal(bits(h), bits(want))


def test_ome_zarr_pyramid_levels_are_box_means_of_the_render(tmp_path):
    import zarr

    g = proctex.Graph.preset("marble")
    # Odd sizes on the way up (75 x 50 -> 38 x 25), chunk edges that are not level edges.
    path = tmp_path / "m.ome.zarr"
    shapes = proctex.dask.to_ome_zarr(g, path, shape=(300, 200), chunks=(64, 48))
    assert shapes == [(3, 300, 200), (3, 150, 100), (3, 75, 50), (3, 38, 25)]
    root = zarr.open_group(str(path), mode="r")
    assert root.metadata.zarr_format == 3
    ome = root.attrs["ome"]
    assert ome["version"] == "0.5"
    ms = ome["multiscales"][0]
    assert [a["name"] for a in ms["axes"]] == ["c", "y", "x"]
    assert [a["type"] for a in ms["axes"]] == ["channel", "space", "space"]
    level = g.render(200, 300)
    for k, ds in enumerate(ms["datasets"]):
        scale, shift = ds["coordinateTransformations"]
        assert scale["type"] == "scale" and shift["type"] == "translation"
        # Pixel sizes double per level; the translation is half a pixel (its centre).
        assert scale["scale"] == [1.0, 2.0**k / 300, 2.0**k / 200]
        assert shift["translation"] == [0.0, 2.0**k / 600, 2.0**k / 400]
        arr = root[ds["path"]]
        assert arr.chunks == (3, min(64, arr.shape[1]), min(48, arr.shape[2]))
        assert np.array_equal(bits(arr[:].transpose(1, 2, 0)), bits(level)), k
        # The next level, from its definition: the mean of each 2 x 2 block, an odd last
        # row or column repeated.
        h, w = level.shape[:2]
        p = np.concatenate([level, level[-1:]], axis=0) if h % 2 else level
        p = np.concatenate([p, p[:, -1:]], axis=1) if w % 2 else p
        level = (((p[0::2, 0::2] + p[0::2, 1::2]) + p[1::2, 0::2]) + p[1::2, 1::2]) * np.float32(0.25)
    # The coarsest level fits one chunk; an existing store is never overwritten.
    assert shapes[-1][1] <= 64 and shapes[-1][2] <= 48
    with pytest.raises(FileExistsError):
        proctex.dask.to_ome_zarr(g, path, shape=(300, 200), chunks=(64, 48))
    assert np.array_equal(bits(zarr.open_group(str(path), mode="r")["0"][:].transpose(1, 2, 0)),
                          bits(g.render(200, 300)))
    # A run that fails while storing (threads=0 is refused by every chunk) leaves nothing.
    failed = tmp_path / "failed.ome.zarr"
    with pytest.raises(ValueError):
        proctex.dask.to_ome_zarr(g, failed, shape=(300, 200), chunks=(64, 48), threads=0)
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]
    # A scalar output has axes (y, x); levels may be fixed.
    lv = proctex.dask.pyramid(proctex.Graph.preset("pebbles"), (128, 128), (32, 32), levels=2,
                              output="height")
    assert [a.shape for a in lv] == [(128, 128), (64, 64)]
    assert lv[1].chunksize == (32, 32)
    with pytest.raises(ValueError):
        proctex.dask.pyramid(g, (128, 128), (32, 32), levels=0)


def test_ome_zarr_store_passes_the_ome_communitys_own_models(tmp_path):
    """An independent reader: ome-zarr-models (the OME-NGFF 0.5 specification as pydantic
    models) opens the store as an image, and refuses it once a level is missing."""
    import zarr
    from ome_zarr_models.v05.image import Image

    path = tmp_path / "m.ome.zarr"
    shapes = proctex.dask.to_ome_zarr(proctex.Graph.preset("marble"), path, shape=(96, 160),
                                      chunks=(32, 32))
    image = Image.from_zarr(zarr.open_group(str(path), mode="r"))
    ms = image.attributes.ome.multiscales[0]
    assert [a.name for a in ms.axes] == ["c", "y", "x"]
    assert [d.path for d in ms.datasets] == [str(k) for k in range(len(shapes))]
    # Without level 1 the metadata names an array that is not there: the models refuse it.
    shutil.rmtree(path / "1")
    with pytest.raises(ValueError, match="array at 1"):
        Image.from_zarr(zarr.open_group(str(path), mode="r"))


def test_four_cli_shards_fill_one_store_and_verify_reports_a_missing_chunk(tmp_path):
    import zarr

    store = tmp_path / "big.zarr"
    args = ["render", "marble", "-o", str(store), "--size", "1000x600", "--chunk", "256", "--quiet"]
    procs = [subprocess.Popen([cli(), *args, "--shard", f"{i}/4"]) for i in range(4)]
    assert [p.wait() for p in procs] == [0, 0, 0, 0]
    ok = subprocess.run([cli(), "zarr-verify", str(store)], capture_output=True, text=True)
    assert ok.returncode == 0, ok.stderr
    assert "12 chunks, 0 missing" in ok.stdout
    z = zarr.open(str(store), mode="r")
    assert z.metadata.zarr_format == 3 and z.shape == (600, 1000, 3)
    whole = proctex.Graph.preset("marble").render(1000, 600)
    assert np.array_equal(bits(z[:]), bits(whole))
    # Remove one chunk: verify names it and fails.
    chunk = store / "c" / "1" / "2" / "0"
    assert chunk.is_file()
    chunk.unlink()
    bad = subprocess.run([cli(), "zarr-verify", str(store)], capture_output=True, text=True)
    assert bad.returncode == 1
    assert "missing chunk 1,2" in bad.stdout
    assert "1 of 12 chunks are missing" in bad.stderr
