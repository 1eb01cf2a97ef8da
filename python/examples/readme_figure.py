"""The picture of the README's Python section: three 192² panels made from arrays.

    python python/examples/readme_figure.py docs/img/python_arrays.png

Left, `proctex.fbm` over a broadcast grid; middle, numpy arithmetic on it (rings pushed
around by the fBm); right, the `marble` preset rendered to an array. Linear values are
mapped to 8-bit sRGB here and written with the standard library's zlib (no imaging
package needed).
"""

import struct
import sys
import zlib

import numpy as np

import proctex

N = 192


def srgb8(linear):
    c = np.clip(linear, 0.0, 1.0)
    s = np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1 / 2.4) - 0.055)
    return np.round(s * 255.0).astype(np.uint8)


def write_png(path, rgb):
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[r].tobytes() for r in range(h))

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def main(path):
    x = np.linspace(0.0, 4.0, N, dtype=np.float32)
    X, Y = x[None, :], x[:, None]
    warp = proctex.fbm(X, Y, octaves=5, seed=1)  # (N, N) by broadcasting
    rings = 0.5 + 0.5 * np.sin(14.0 * (np.hypot(X - 2.0, Y - 2.0) + 0.6 * warp))
    marble = proctex.Graph.preset("marble").render(N, N)
    grey = lambda v: np.repeat(v[..., None], 3, axis=2)
    shown = (warp - warp.min()) / (warp.max() - warp.min())  # stretched for display
    panels = [grey(shown ** 2.2), grey(rings ** 2.2), marble]
    gap = np.full((N, 4, 3), 1.0, dtype=np.float32)
    img = np.concatenate([panels[0], gap, panels[1], gap, panels[2]], axis=1)
    write_png(path, srgb8(img))


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "python_arrays.png")
