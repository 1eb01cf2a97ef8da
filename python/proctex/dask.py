"""Giant renders on Dask: a lazy array whose every chunk is one region render.

>>> import proctex, proctex.dask
>>> g = proctex.Graph.preset("marble")
>>> arr = proctex.dask.render(g, shape=(65536, 65536), chunks=(4096, 4096))
>>> arr.to_zarr("marble.zarr")          # or arr.compute() for a numpy array

The graph travels to the workers as its document text; each chunk is rendered with
``Graph.render_chunk``, so the assembled array equals ``graph.render`` bit for bit, on any
scheduler (threads, a ``distributed.LocalCluster`` of processes, dask-jobqueue, Kubernetes).
A worker holds one chunk at a time: memory follows the chunk size, not the texture size.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Optional, Tuple

import numpy as np

from . import Graph

__all__ = ["render"]


@lru_cache(maxsize=8)
def _graph(text: str) -> Graph:
    return Graph.from_toml(text, "<dask>")


def _chunk(text, width, height, rows, cols, output, region, t, z, seed, tileable, threads):
    return _graph(text).render_chunk(
        width, height, rows, cols, output=output, region=region, t=t, z=z,
        seed=seed, tileable=tileable, threads=threads,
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
):
    """A lazy ``dask.array.Array`` of ``graph.render(shape[1], shape[0], ...)`` in chunks
    of ``chunks`` = (rows, columns); colour outputs get a third axis of 3 in one chunk."""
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
    name = "proctex-render-" + _token(text, shape, chunks, output, region, t, z, seed, tileable)
    dsk = {}
    r0 = 0
    for i, h in enumerate(rows):
        c0 = 0
        for j, w in enumerate(cols):
            key = (name, i, j) if c == 1 else (name, i, j, 0)
            dsk[key] = (
                _chunk, text, width, height, (r0, r0 + h), (c0, c0 + w),
                output, region, float(t), float(z), seed, bool(tileable), threads,
            )
            c0 += w
        r0 += h
    chunks_spec = (rows, cols) if c == 1 else (rows, cols, (c,))
    hlg = HighLevelGraph.from_collections(name, dsk, dependencies=[])
    return da.Array(hlg, name, chunks_spec, dtype=np.float32)


def _token(*parts) -> str:
    from dask.base import tokenize

    return tokenize(*parts)
