"""proctex against the Python noise packages a user would otherwise pick, in one run.

Workloads over a 1024 x 1024 grid: 2D Perlin, 3D Perlin (z = 0.5), 2D simplex, 6-octave
fBm of 2D Perlin. Each library is timed on one thread and, where it can, on all threads;
the ratios printed are peer time / proctex time (> 1: proctex is faster), each from runs of
the two taken in turn so that the machine's drift falls on both. A peer that does
not install is skipped and says so. Also: the binding's overhead per call (one point).

    pip install pyfastnoiselite noise vnoise pyfastnoisesimd   # what installs
    python python/bench/bench.py [--size 1024] [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

import proctex


def best(f, repeat):
    f()
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        ts.append(time.perf_counter() - t)
    return min(ts)


def paired(f, g, repeat):
    """The best times of `f` and `g`, run in turn `repeat` times each."""
    f()
    g()
    tf, tg = [], []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        tf.append(time.perf_counter() - t)
        t = time.perf_counter()
        g()
        tg.append(time.perf_counter() - t)
    return min(tf), min(tg)


def cpu_model():
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def peers(n, freq):
    """name -> {workload: callable(threads) or None} for what imports."""
    out = {}
    xs = np.arange(n, dtype=np.float32) / n * freq
    try:
        import noise  # Casey Duncan's C extension: scalar calls

        def pn(f):
            return lambda threads: [[f(x, y) for x in xs[:256]] for y in xs[:256]]

        out["noise (256² sampled, scaled ×16)"] = {
            "perlin2d": pn(noise.pnoise2),
            "perlin3d": pn(lambda x, y: noise.pnoise3(x, y, 0.5)),
            "simplex2d": pn(noise.snoise2),
            "fbm2d": pn(lambda x, y: noise.pnoise2(x, y, octaves=6)),
        }
    except ImportError:
        print("skipped: noise (not installed)")
    try:
        import vnoise

        v = vnoise.Noise()
        out["vnoise"] = {
            "perlin2d": lambda threads: v.noise2(xs, xs, grid_mode=True),
            "perlin3d": lambda threads: v.noise3(xs, xs, np.array([0.5], np.float32), grid_mode=True),
            "fbm2d": lambda threads: v.noise2(xs, xs, octaves=6, grid_mode=True),
        }
    except ImportError:
        print("skipped: vnoise (not installed)")
    try:
        import pyfastnoiselite.pyfastnoiselite as fnl

        def fn(kind, octaves=None, dims=2):
            g = fnl.FastNoiseLite(0)
            g.noise_type = kind
            g.frequency = 1.0
            if octaves:
                g.fractal_type = fnl.FractalType.FractalType_FBm
                g.fractal_octaves = octaves
            X, Y = np.meshgrid(xs, xs)
            coords = np.stack([X.ravel(), Y.ravel()] + ([np.full(X.size, 0.5, np.float32)] if dims == 3 else []))
            coords = coords.astype(np.float32)
            return lambda threads: g.gen_from_coords(coords)  # single-threaded

        out["pyfastnoiselite"] = {
            "perlin2d": fn(fnl.NoiseType.NoiseType_Perlin),
            "perlin3d": fn(fnl.NoiseType.NoiseType_Perlin, dims=3),
            "simplex2d": fn(fnl.NoiseType.NoiseType_OpenSimplex2),
            "fbm2d": fn(fnl.NoiseType.NoiseType_Perlin, octaves=6),
        }
    except ImportError:
        print("skipped: pyfastnoiselite (not installed)")
    try:
        import pyfastnoisesimd as fns

        def fs(kind, octaves=None):
            g = fns.Noise(seed=0, numWorkers=1)
            g.noiseType = kind
            g.frequency = freq / n
            if octaves:
                g.fractal.octaves = octaves
                g.fractal.fractalType = fns.FractalType.FBM
            shape = [1, n, n]

            def run(threads):
                g.numWorkers = threads or os.cpu_count()
                return g.genAsGrid(shape)

            return run

        out["pyfastnoisesimd"] = {
            "perlin2d": fs(fns.NoiseType.Perlin),
            "simplex2d": fs(fns.NoiseType.Simplex),
            "fbm2d": fs(fns.NoiseType.PerlinFractal, octaves=6),
        }
    except ImportError:
        print("skipped: pyfastnoisesimd (not installed)")
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=1024)
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    n, freq = args.size, 16.0
    x = (np.arange(n, dtype=np.float32) / n * freq)[None, :]
    y = (np.arange(n, dtype=np.float32) / n * freq)[:, None]
    X, Y = np.broadcast_arrays(x, y)
    X, Y = np.ascontiguousarray(X), np.ascontiguousarray(Y)
    Z = np.full_like(X, 0.5)
    ours = {
        "perlin2d": lambda threads: proctex.perlin(X, Y, threads=threads),
        "perlin3d": lambda threads: proctex.perlin(X, Y, Z, threads=threads),
        "simplex2d": lambda threads: proctex.simplex(X, Y, threads=threads),
        "fbm2d": lambda threads: proctex.fbm(X, Y, octaves=6, threads=threads),
    }
    print(f"CPU: {cpu_model()}, {os.cpu_count()} threads; grid {n}²; best of {args.repeat}")
    base = {}
    for w, f in ours.items():
        base[w] = (best(lambda: f(1), args.repeat), best(lambda: f(None), args.repeat))
        print(f"proctex {w:<10} 1 thread {base[w][0] * 1e3:8.2f} ms   all {base[w][1] * 1e3:8.2f} ms")
    # Each ratio comes from runs taken in turn (peer, proctex, peer, ...), so a drift in the
    # machine's speed falls on both sides of it.
    for name, work in peers(n, freq).items():
        scale = 16.0 if name.startswith("noise ") else 1.0
        for w, f in work.items():
            t1, o1 = paired(lambda: f(1), lambda: ours[w](1), args.repeat)
            ta, oa = paired(lambda: f(None), lambda: ours[w](None), args.repeat)
            t1, ta = t1 * scale, ta * scale
            print(
                f"{name:<34} {w:<10} 1 thread {t1 * 1e3:9.2f} ms ({t1 / o1:6.1f}x, proctex "
                f"{o1 * 1e3:.2f})   all {ta * 1e3:9.2f} ms ({ta / oa:6.1f}x, proctex {oa * 1e3:.2f})"
            )
    t = time.perf_counter()
    k = 20000
    for _ in range(k):
        proctex.perlin(0.5, 0.5)
    print(f"binding overhead: {(time.perf_counter() - t) / k * 1e6:.1f} µs per call (one point)")


if __name__ == "__main__":
    main()
