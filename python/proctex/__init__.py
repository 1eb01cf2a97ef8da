"""proctex: procedural textures and noise as numpy arrays.

The engine is the Rust proctex library: the same graph, region and size give the same
bits as ``proctex render ... -o x.exr``. Evaluation releases the GIL and uses every core
(``threads=1`` for one).

>>> import proctex
>>> g = proctex.Graph.preset("marble")
>>> img = g.render(256, 256)            # (256, 256, 3) float32, linear RGB
>>> n = proctex.perlin([0.1, 0.2], [0.3, 0.4], seed=3, frequency=4.0)
"""

from __future__ import annotations

from functools import lru_cache
from math import prod
from typing import Optional, Sequence, Tuple

import numpy as np

from ._proctex import Graph as _Graph
from ._proctex import ProctexError
from ._proctex import bake as _bake

__all__ = [
    "Graph",
    "ProctexError",
    "bake",
    "perlin",
    "simplex",
    "value",
    "worley",
    "fbm",
    "simulate_rd",
]

Region = Tuple[float, float, float, float]


class Graph:
    """A texture graph (a validated ``proctex/1`` document), ready to render."""

    __slots__ = ("_g",)

    def __init__(self, _inner: _Graph):
        self._g = _inner

    @staticmethod
    def preset(name: str) -> "Graph":
        """The embedded preset ``name`` (``proctex presets`` lists them)."""
        return Graph(_Graph.preset(name))

    @staticmethod
    def from_toml(text: str, file: Optional[str] = None) -> "Graph":
        """A graph from TOML (or JSON) text; ``file`` names it in error messages."""
        return Graph(_Graph.from_toml(text, file))

    @staticmethod
    def load(path) -> "Graph":
        """The graph in the file at ``path``."""
        return Graph(_Graph.load(str(path)))

    @property
    def outputs(self) -> list:
        """The output names, in document order."""
        return self._g.outputs

    @property
    def toml(self) -> str:
        """The document as TOML."""
        return self._g.toml

    @property
    def seed(self) -> int:
        """The document seed."""
        return self._g.seed

    def channels(self, output: Optional[str] = None) -> int:
        """1 for a scalar output, 3 for a colour."""
        return self._g.channels(output)

    def render(
        self,
        width: int,
        height: int,
        *,
        output: Optional[str] = None,
        region: Region = (0.0, 0.0, 1.0, 1.0),
        t: float = 0.0,
        z: float = 0.0,
        seed: Optional[int] = None,
        tileable: bool = False,
        threads: Optional[int] = None,
        footprint: bool = False,
    ) -> np.ndarray:
        """Renders ``output`` (default: the first) over ``region`` = (x0, y0, x1, y1).

        Returns float32 of shape (height, width) for scalars or (height, width, 3) for
        colours: raw linear values, row 0 at the top (y = y1), like every image array.
        With ``footprint=True`` each pixel is filtered over its footprint (the pixel step),
        as ``proctex render --footprint``: fractal sums fade the octaves above the pixel's
        Nyquist limit and antialiased patterns widen their box; by default, point samples.
        """
        return self._render(
            width, height, None, output, region, t, z, seed, tileable, threads, footprint
        )

    def render_chunk(
        self,
        width: int,
        height: int,
        rows: Tuple[int, int],
        cols: Tuple[int, int],
        *,
        output: Optional[str] = None,
        region: Region = (0.0, 0.0, 1.0, 1.0),
        t: float = 0.0,
        z: float = 0.0,
        seed: Optional[int] = None,
        tileable: bool = False,
        threads: Optional[int] = None,
        footprint: bool = False,
    ) -> np.ndarray:
        """The rows ``rows[0]:rows[1]`` and columns ``cols[0]:cols[1]`` of
        ``render(width, height, ...)``, with the same bits, without rendering the rest."""
        (r0, r1), (c0, c1) = rows, cols
        rect = (int(c0), int(r0), int(c1), int(r1))
        return self._render(
            width, height, rect, output, region, t, z, seed, tileable, threads, footprint
        )

    def _render(
        self, width, height, rect, output, region, t, z, seed, tileable, threads, footprint=False
    ):
        """The checked call into the core: the whole image, or the pixel rectangle `rect`
        = (c0, r0, c1, r1) of it, shaped (h, w) or (h, w, channels)."""
        _check_count(width, "width")
        _check_count(height, "height")
        flat, c = self._g._render(
            int(width),
            int(height),
            output,
            tuple(float(v) for v in region),
            float(t),
            float(z),
            None if seed is None else int(seed),
            bool(tileable),
            _threads(threads),
            rect,
            bool(footprint),
        )
        h, w = (height, width) if rect is None else (rect[3] - rect[1], rect[2] - rect[0])
        return flat.reshape((h, w) if c == 1 else (h, w, c))

    def sample(self, points, *, output: Optional[str] = None, threads: Optional[int] = None) -> np.ndarray:
        """The values of ``output`` at ``points``, an (N, 2), (N, 3) or (N, 4) array of
        (x, y[, z[, t]]): shape (N,) for scalars, (N, 3) for colours."""
        pts = np.asarray(points)
        if pts.dtype.kind not in "fiu":
            raise TypeError(f"points must be numbers, not {pts.dtype}")
        if pts.ndim != 2 or not 2 <= pts.shape[1] <= 4:
            raise ValueError(f"points must have shape (N, 2..4), not {pts.shape}")
        n = pts.shape[0]
        cols = [np.ascontiguousarray(pts[:, k], dtype=np.float32) for k in range(pts.shape[1])]
        cols += [None] * (4 - len(cols))
        c = self.channels(output)
        out = np.empty(n * c, dtype=np.float32)
        self._g._eval(cols[0], cols[1], cols[2], cols[3], out, output, _threads(threads))
        return out if c == 1 else out.reshape(n, c)

    def __repr__(self) -> str:
        return f"proctex.Graph(outputs={self.outputs!r})"

    def __reduce__(self):
        # A graph travels (to Dask workers, through pickle) as its document text.
        return (Graph.from_toml, (self.toml,))


def _check_count(v, name):
    if not isinstance(v, (int, np.integer)) or isinstance(v, bool):
        raise TypeError(f"{name} must be an integer, not {type(v).__name__}")
    if v < 1:
        raise ValueError(f"{name} must be at least 1, not {v}")


def _threads(threads):
    if threads is None:
        return None
    if not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ValueError(f"threads must be a positive integer, not {threads!r}")
    return int(threads)


def bake(
    graph: Graph,
    folder,
    size: int = 512,
    tileable: bool = True,
    threads: Optional[int] = None,
    footprint: bool = False,
) -> list:
    """Bakes the material set of ``graph`` into ``folder``, as ``proctex bake``; returns
    the paths written. ``footprint=True`` filters every texel over its footprint, as
    ``proctex bake --footprint``."""
    return _bake(
        graph._g, str(folder), int(size), bool(tileable), _threads(threads), bool(footprint)
    )


# ---------------------------------------------------------------------------------------
# The noise kernels as array functions: each is a one-node graph, compiled once per set of
# parameters (the cache is keyed by the parameters themselves, so a repeated call costs a
# dictionary lookup), so `perlin(...)` equals `Graph.sample` of the same node bit for bit.


def _graph_of(node: str, seed: int) -> _Graph:
    doc = f'format = "proctex/1"\nseed = {seed}\n\n[nodes.n]\n{node}\n\n[outputs.v]\nnode = "n"\n'
    return _Graph.from_toml(doc, "<kernel>")


_F32 = np.dtype(np.float32)
_SCALARS = (float, int)


def _evaluate(kernel: _Graph, coords: Sequence, out, threads) -> np.ndarray:
    """Evaluates the one-node graph `kernel` at the broadcast coordinates (None: 0)."""
    threads = _threads(threads)
    if out is None and all(c is None or type(c) in _SCALARS for c in coords):
        # Python numbers: one point, no arrays (a float32 scalar, as numpy would give).
        return _F32.type(kernel._eval_point(*coords))
    arrays = []
    for c in coords:
        if c is None:
            arrays.append(None)
            continue
        a = c if type(c) is np.ndarray else np.asarray(c)
        if a.dtype.kind not in "fiu":
            raise TypeError(f"coordinates must be numbers, not {a.dtype}")
        arrays.append(a)
    given = [a for a in arrays if a is not None]
    shape = given[0].shape
    if any(a.shape != shape for a in given):
        given = np.broadcast_arrays(*given)
        shape = given[0].shape
        it = iter(given)
        arrays = [None if a is None else next(it) for a in arrays]
    n = prod(shape)
    flat = [
        None if a is None
        else (a if a.dtype == _F32 and a.flags.c_contiguous else np.ascontiguousarray(a, dtype=np.float32)).reshape(n)
        for a in arrays
    ]
    flat += [None] * (4 - len(flat))
    if out is None:
        result = np.empty(shape, dtype=np.float32)
    else:
        if not isinstance(out, np.ndarray) or out.dtype != np.float32:
            raise TypeError("out must be a float32 numpy array")
        if out.shape != shape:
            raise ValueError(f"out has shape {out.shape}; the coordinates broadcast to {shape}")
        if not out.flags.c_contiguous:
            raise ValueError("out must be C-contiguous")
        result = out
    kernel._eval(flat[0], flat[1], flat[2], flat[3], result.reshape(n), None, threads)
    return result


def _dims(z, t=None):
    return 2 if z is None else (3 if t is None else 4)


def _num(v, name):
    v = float(v)
    if not np.isfinite(v):
        raise ValueError(f"{name} must be finite")
    return repr(v) if "." in repr(v) or "e" in repr(v) else repr(v) + ".0"


@lru_cache(maxsize=256)
def _perlin(seed, frequency, dims, variant):
    node = f'type = "perlin"\nfrequency = {_num(frequency, "frequency")}\ndimensions = {dims}\nvariant = "{variant}"'
    return _graph_of(node, int(seed))


@lru_cache(maxsize=256)
def _simplex(seed, frequency, dims):
    node = f'type = "simplex"\nfrequency = {_num(frequency, "frequency")}\ndimensions = {dims}'
    return _graph_of(node, int(seed))


@lru_cache(maxsize=256)
def _value(seed, frequency, dims):
    node = f'type = "value"\nfrequency = {_num(frequency, "frequency")}\ndimensions = {dims}'
    return _graph_of(node, int(seed))


@lru_cache(maxsize=256)
def _worley(seed, frequency, dims, output, metric):
    node = (
        f'type = "worley"\nfrequency = {_num(frequency, "frequency")}\ndimensions = {dims}\n'
        f'output = "{output}"\nmetric = "{metric}"'
    )
    return _graph_of(node, int(seed))


@lru_cache(maxsize=256)
def _fbm(seed, frequency, dims, octaves, lacunarity, gain, source, kind):
    src = f'{{ type = "{source}", dimensions = {dims}'
    src += ', variant = "improved" }' if source == "perlin" else " }"
    node = (
        f'type = "fractal"\nkind = "{kind}"\noctaves = {int(octaves)}\n'
        f'lacunarity = {_num(lacunarity, "lacunarity")}\ngain = {_num(gain, "gain")}\n'
        f'frequency = {_num(frequency, "frequency")}\nsource = {src}'
    )
    return _graph_of(node, int(seed))


def perlin(x, y, z=None, *, seed: int = 0, frequency: float = 1.0, variant: str = "improved", out=None, threads=None):
    """Perlin gradient noise at (x, y[, z]) — ``variant`` "improved" (Perlin 2002) or
    "seed" (1985). Arrays broadcast like numpy ufuncs; float32 result (written into
    ``out`` when given)."""
    k = _perlin(seed, frequency, 2 if z is None else 3, variant)
    return _evaluate(k, (x, y, z), out, threads)


def simplex(x, y, z=None, t=None, *, seed: int = 0, frequency: float = 1.0, out=None, threads=None):
    """Simplex noise at (x, y[, z[, t]]) (2D to 4D)."""
    return _evaluate(_simplex(seed, frequency, _dims(z, t)), (x, y, z, t), out, threads)


def value(x, y, z=None, *, seed: int = 0, frequency: float = 1.0, out=None, threads=None):
    """Value noise at (x, y[, z])."""
    return _evaluate(_value(seed, frequency, _dims(z)), (x, y, z), out, threads)


def worley(x, y, z=None, *, seed: int = 0, frequency: float = 1.0, output: str = "f1", metric: str = "euclidean", out=None, threads=None):
    """Worley cellular noise at (x, y[, z]): ``output`` "f1", "f2", "f2_minus_f1" or
    "cell" (Worley 1996)."""
    return _evaluate(_worley(seed, frequency, _dims(z), output, metric), (x, y, z), out, threads)


def fbm(
    x,
    y,
    z=None,
    *,
    seed: int = 0,
    frequency: float = 1.0,
    octaves: int = 6,
    lacunarity: float = 2.0,
    gain: float = 0.5,
    source: str = "perlin",
    kind: str = "fbm",
    out=None,
    threads=None,
):
    """A fractal sum (``kind`` "fbm" or "turbulence") of ``octaves`` octaves of a
    ``source`` noise ("perlin", "simplex" or "value")."""
    k = _fbm(seed, frequency, _dims(z), octaves, lacunarity, gain, source, kind)
    return _evaluate(k, (x, y, z), out, threads)


def simulate_rd(size: int = 256, *, model: str = "gray_scott", preset: Optional[str] = None, steps: int = 5000, seed: int = 0, threads=None) -> np.ndarray:
    """Runs a reaction-diffusion simulation on a ``size``² periodic grid and returns its
    v field (float32, (size, size)), as the ``reaction_diffusion`` node samples it at the
    texel centres."""
    extra = f'\npreset = "{preset}"' if preset else ""
    node = f'type = "reaction_diffusion"\nmodel = "{model}"\nsize = {int(size)}\nsteps = {int(steps)}{extra}'
    g = Graph(_graph_of(node, int(seed)))
    return g.render(int(size), int(size), threads=threads)
