"""Giant renders on Dask: a lazy array whose every chunk is one region render.

>>> import proctex, proctex.dask
>>> g = proctex.Graph.preset("marble")
>>> arr = proctex.dask.render(g, shape=(65536, 65536), chunks=(4096, 4096))
>>> arr.to_zarr("marble.zarr")          # or arr.compute() for a numpy array

The graph travels to the workers as its document text; each chunk is rendered with
``Graph.render_chunk``, so the assembled array equals ``graph.render`` bit for bit, on any
scheduler (threads, a ``distributed.LocalCluster`` of processes, dask-jobqueue, Kubernetes).
A worker holds one chunk at a time: memory follows the chunk size, not the texture size.

``pyramid`` adds the coarser levels of a tile pyramid (each a 2 x 2 box mean of the one
below) and ``to_ome_zarr`` writes them as one OME-Zarr 0.5 image (Zarr v3 group, arrays
``0``, ``1``, ... and ``multiscales`` metadata) that napari or a web viewer zooms:

>>> proctex.dask.to_ome_zarr(g, "marble.ome.zarr", shape=(100000, 100000), chunks=(1024, 1024))
"""

from __future__ import annotations

from functools import lru_cache
from typing import Optional, Tuple

import numpy as np

from . import Graph

__all__ = ["render", "pyramid", "to_ome_zarr"]


@lru_cache(maxsize=8)
def _graph(text: str) -> Graph:
    return Graph.from_toml(text, "<dask>")


def _chunk(
    text, width, height, rows, cols, output, region, t, z, seed, tileable, threads, footprint
):
    return _graph(text).render_chunk(
        width, height, rows, cols, output=output, region=region, t=t, z=z,
        seed=seed, tileable=tileable, threads=threads, footprint=footprint,
    )


def _splits(n: int, c: int):
    return tuple(min(c, n - k) for k in range(0, n, c))


def render(
    graph: Graph,
    shape: Tuple[int, int],
    chunks: Tuple[int, int] = (4096, 4096),
    *,
    output: Optional[str] = None,
    region=(0.0, 0.0, 1.0, 1.0),
    t: float = 0.0,
    z: float = 0.0,
    seed: Optional[int] = None,
    tileable: bool = False,
    threads: Optional[int] = None,
    footprint: bool = False,
):
    """A lazy ``dask.array.Array`` of ``graph.render(shape[1], shape[0], ...)`` in chunks
    of ``chunks`` = (rows, columns); colour outputs get a third axis of 3 in one chunk.
    ``footprint`` filters each pixel over its footprint, as ``Graph.render``."""
    import dask.array as da
    from dask.highlevelgraph import HighLevelGraph

    height, width = (int(v) for v in shape)
    ch, cw = (int(v) for v in chunks)
    if height < 1 or width < 1 or ch < 1 or cw < 1:
        raise ValueError(f"shape {shape} and chunks {chunks} must be positive")
    c = graph.channels(output)
    text = graph.toml
    region = tuple(float(v) for v in region)
    rows, cols = _splits(height, ch), _splits(width, cw)
    name = "proctex-render-" + _token(
        text, shape, chunks, output, region, t, z, seed, tileable, bool(footprint)
    )
    dsk = {}
    r0 = 0
    for i, h in enumerate(rows):
        c0 = 0
        for j, w in enumerate(cols):
            key = (name, i, j) if c == 1 else (name, i, j, 0)
            dsk[key] = (
                _chunk, text, width, height, (r0, r0 + h), (c0, c0 + w),
                output, region, float(t), float(z), seed, bool(tileable), threads,
                bool(footprint),
            )
            c0 += w
        r0 += h
    chunks_spec = (rows, cols) if c == 1 else (rows, cols, (c,))
    hlg = HighLevelGraph.from_collections(name, dsk, dependencies=[])
    return da.Array(hlg, name, chunks_spec, dtype=np.float32)


def _token(*parts) -> str:
    from dask.base import tokenize

    return tokenize(*parts)


def _halve(block: np.ndarray) -> np.ndarray:
    """The 2 x 2 box mean over the first two axes; an odd last row or column is averaged
    with itself (edge padding), so a level has ``ceil(n / 2)`` pixels per side."""
    h, w = block.shape[:2]
    if h % 2 or w % 2:
        pad = [(0, h % 2), (0, w % 2)] + [(0, 0)] * (block.ndim - 2)
        block = np.pad(block, pad, mode="edge")
    a, b = block[0::2, 0::2], block[0::2, 1::2]
    c, d = block[1::2, 0::2], block[1::2, 1::2]
    return (((a + b) + c) + d) * np.float32(0.25)


def pyramid(
    graph: Graph,
    shape: Tuple[int, int],
    chunks: Tuple[int, int] = (4096, 4096),
    levels: Optional[int] = None,
    **render_args,
) -> list:
    """The levels of a tile pyramid of ``render(graph, shape, chunks, **render_args)``: level
    0 is the render, level k + 1 the 2 x 2 box mean of level k (``ceil`` of half the size per
    side; the same float32 operations on every scheduler, so the same bits), every level in
    chunks of ``chunks``. ``levels`` defaults to as many as it takes for the coarsest level
    to fit in one chunk. Lazy ``dask.array.Array`` objects; computing them together renders
    each level-0 chunk once."""
    ch, cw = (int(v) for v in chunks)
    height, width = (int(v) for v in shape)
    if levels is None:
        levels = 1
        h, w = height, width
        while h > ch or w > cw:
            h, w = (h + 1) // 2, (w + 1) // 2
            levels += 1
    levels = int(levels)
    if levels < 1:
        raise ValueError(f"levels must be at least 1, not {levels}")
    out = [render(graph, shape, chunks, **render_args)]
    for _ in range(levels - 1):
        prev = out[-1]
        h, w = prev.shape[:2]
        # Blocks of twice the chunk size, aligned with even pixel indices: each becomes one
        # chunk of the level above.
        two = (2 * ch, 2 * cw) + prev.chunksize[2:]
        src = prev.rechunk(two)
        rows = _splits((h + 1) // 2, ch)
        cols = _splits((w + 1) // 2, cw)
        spec = (rows, cols) + tuple((n,) for n in prev.shape[2:])
        out.append(src.map_blocks(_halve, chunks=spec, dtype=np.float32))
    return out


def to_ome_zarr(
    graph: Graph,
    path,
    shape: Tuple[int, int],
    chunks: Tuple[int, int] = (1024, 1024),
    levels: Optional[int] = None,
    *,
    output: Optional[str] = None,
    region=(0.0, 0.0, 1.0, 1.0),
    **render_args,
) -> list:
    """Renders the pyramid of ``graph`` (see ``pyramid``) into a new OME-Zarr 0.5 image at
    ``path``: a Zarr v3 group holding the arrays ``0`` (full size) to ``levels - 1``, axes
    (y, x) for a scalar output and (c, y, x) for a colour (OME-Zarr puts channels before
    space), and ``multiscales`` metadata whose scale and translation place every level's
    pixel centres in texture units from the region's top-left corner (x to the right, y
    down the rows, as the arrays store them), so the levels line up in a viewer. The
    document, output and region are in the group's ``proctex`` attributes. Runs on the
    current Dask scheduler; returns the level shapes.

    A local ``path`` is written as a hidden sibling and renamed into place when every level
    is stored, so a failed run leaves nothing behind and an existing ``path`` is never
    touched (``FileExistsError``). A URL (``scheme://...``) is written in place."""
    import os
    import shutil
    import uuid

    import dask.array as da
    import zarr

    levels_ = pyramid(graph, shape, chunks, levels, output=output, region=region, **render_args)
    x0, y0, x1, y1 = (float(v) for v in region)
    height, width = (int(v) for v in shape)
    px, py = (x1 - x0) / width, (y1 - y0) / height
    colour = levels_[0].ndim == 3
    axes = [{"name": "y", "type": "space"}, {"name": "x", "type": "space"}]
    if colour:
        axes.insert(0, {"name": "c", "type": "channel"})
    datasets = []
    for k in range(len(levels_)):
        f = float(2**k)
        # Level-k pixel (i, j) averages the level-0 pixels 2^k i .. 2^k (i + 1) - 1 of each
        # axis: its centre lies 2^k (i + 1/2) level-0 pixels from the edge.
        scale = [abs(py) * f, abs(px) * f]
        translate = [abs(py) * f / 2, abs(px) * f / 2]
        if colour:
            scale, translate = [1.0] + scale, [0.0] + translate
        datasets.append({
            "path": str(k),
            "coordinateTransformations": [
                {"type": "scale", "scale": scale},
                {"type": "translation", "translation": translate},
            ],
        })
    name = output or graph.outputs[0]
    target_path = str(path)
    local = "://" not in target_path
    if local and os.path.lexists(target_path):
        raise FileExistsError(f"{target_path} exists; to_ome_zarr writes a new store")
    staging = target_path
    if local:
        parent, base = os.path.split(os.path.abspath(target_path))
        staging = os.path.join(parent, f".{base}.partial-{uuid.uuid4().hex[:12]}")
    try:
        _write_ome(graph, staging, levels_, chunks, colour, axes, datasets, name,
                   [x0, y0, x1, y1], render_args)
        if local:
            os.rename(staging, target_path)
    except BaseException:
        if local:
            shutil.rmtree(staging, ignore_errors=True)
        raise
    return [(lv.shape[2],) + tuple(lv.shape[:2]) if colour else tuple(lv.shape) for lv in levels_]


def _write_ome(graph, path, levels_, chunks, colour, axes, datasets, name, region, render_args):
    """Creates the OME-Zarr group at ``path`` and stores every level into it."""
    import dask.array as da
    import zarr

    root = zarr.open_group(str(path), mode="w-", zarr_format=3)
    root.attrs["ome"] = {
        "version": "0.5",
        "multiscales": [{"name": name, "axes": axes, "datasets": datasets}],
    }
    root.attrs["proctex"] = {
        "document": graph.toml,
        "output": name,
        "region": region,
        "footprint": bool(render_args.get("footprint", False)),
    }
    sources, targets = [], []
    for k, lv in enumerate(levels_):
        arr = lv.transpose(2, 0, 1) if colour else lv
        cs = (arr.shape[0],) + tuple(int(v) for v in chunks) if colour else tuple(int(v) for v in chunks)
        cs = tuple(min(c, n) for c, n in zip(cs, arr.shape))
        target = root.create_array(str(k), shape=arr.shape, chunks=cs, dtype="float32",
                                   fill_value=float("nan"), dimension_names=[a["name"] for a in axes])
        sources.append(arr.rechunk(cs))
        targets.append(target)
    da.store(sources, targets, lock=False)
