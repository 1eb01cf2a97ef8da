#!/usr/bin/env python3
"""PNG seeds of the table_image target, written with zlib (no image library needed).
Every file starts with the target's option byte. JPEG and EXR seeds come from
`cargo run --example seeds`."""
import pathlib
import struct
import zlib

D = pathlib.Path(__file__).resolve().parents[1] / "corpus" / "table_image"
D.mkdir(parents=True, exist_ok=True)


def chunk(kind, data):
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data))


def png(w, h, colour, depth, rows, declare=None):
    dw, dh = declare or (w, h)
    ihdr = struct.pack(">IIBBBBB", dw, dh, depth, colour, 0, 0, 0)
    raw = b"".join(b"\0" + r for r in rows)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


def put(name, opt, data):
    (D / name).write_bytes(bytes([opt]) + data)


ramp = bytes(range(256))
put("png_rgb8.png", 0, png(4, 4, 2, 8, [ramp[i * 12:(i + 1) * 12] for i in range(4)]))
put("png_rgba8.png", 1, png(4, 4, 6, 8, [ramp[i * 16:(i + 1) * 16] for i in range(4)]))
put("png_grey8.png", 2, png(4, 4, 0, 8, [ramp[i * 4:(i + 1) * 4] for i in range(4)]))
put("png_greya8.png", 0, png(4, 2, 4, 8, [ramp[i * 8:(i + 1) * 8] for i in range(2)]))
put("png_grey16.png", 0, png(4, 4, 0, 16, [ramp[i * 8:(i + 1) * 8] for i in range(4)]))
put("png_rgb16.png", 1, png(2, 2, 2, 16, [ramp[i * 12:(i + 1) * 12] for i in range(2)]))
put("png_rgba16.png", 2, png(2, 2, 6, 16, [ramp[i * 16:(i + 1) * 16] for i in range(2)]))
put("png_grey1.png", 0, png(8, 2, 0, 1, [b"\xa5", b"\xf0"]))
put("png_palette.png", 0, b"")  # placeholder replaced below
pal = png(2, 2, 3, 8, [b"\0\1", b"\1\0"])
i = pal.index(b"IDAT") - 4
pal = pal[:i] + chunk(b"PLTE", b"\xff\0\0\0\xff\0") + pal[i:]
put("png_palette.png", 0, pal)
small = png(4, 4, 2, 8, [ramp[i * 12:(i + 1) * 12] for i in range(4)])
put("png_truncated.png", 0, small[:40])
put("png_header_only.png", 0, small[:33])
put("png_60000x60000.png", 0, png(4, 4, 2, 8, [ramp[:12]] * 4, declare=(60000, 60000)))
put("png_1x2000000000.png", 0, png(4, 4, 2, 8, [ramp[:12]] * 4, declare=(1, 2000000000)))
put("png_0x4.png", 0, png(4, 4, 2, 8, [ramp[:12]] * 4, declare=(0, 4)))
put("exr_magic_only.exr", 0, bytes([0x76, 0x2F, 0x31, 0x01, 2, 0, 0, 0]))
put("jpeg_soi_only.jpg", 0, bytes([0xFF, 0xD8, 0xFF, 0xE0]))
# A JPEG frame header (SOF0) declaring 60000x60000, without tables or scan.
put("jpeg_sof_60000x60000.jpg", 0, bytes([0xFF, 0xD8, 0xFF, 0xC0, 0, 11, 8]) + struct.pack(">HH", 60000, 60000) + bytes([1, 1, 0x11, 0, 0xFF, 0xD9]))
put("empty.bin", 0, b"")
print("png seeds written to", D)
