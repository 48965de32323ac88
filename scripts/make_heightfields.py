#!/usr/bin/env python3
"""Writes the heightfields the repository holds: the shipped scene's ground
(scenes/hills.png), the corpus's heightfield files (tests/corpus/data/heightfield_*.png,
good and bad, and heightfield_mesh.gltf, a ground of glTF meshes) and the heightfield fuzz
target's seeds (tests/fuzz/corpus/heightfield). Run from the repository root; the files are
committed, so this only runs when they change. Python's zlib, struct, base64 and json are all
it needs. (heightfield_empty_idat.png is not written here: fuzz_heightfield found it.)"""
import math
import struct
import zlib


def chunk(kind, data):
    body = kind + data
    return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)


def png(width, height, depth, color_type, rows):
    """rows: a list of bytes objects, one per image row, already in PNG sample order."""
    raw = b"".join(b"\x00" + row for row in rows)  # filter 0 (none) on every row
    return (b"\x89PNG\r\n\x1a\n"
            + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, depth, color_type, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b""))


def gray16(width, height, value):
    return png(width, height, 16, 0, [b"".join(struct.pack(">H", value(x, z)) for x in range(width))
                                      for z in range(height)])


def hills(x, z):
    """The shipped scene's ground, 20 m x 8 m at 5 cm: flat for 2 m, then rolling hills along
    the walk (+x) with a cross slope, grades up to about 25 %; 1.5 m at white. scenes/hills.json
    lays it out twice as large (10 cm a sample, 3 m at white: 40 m x 16 m, the same grades), room
    for its 1,000 walkers at shoulder width."""
    xm, zm = x * 0.05, z * 0.05
    ramp = min(max((xm - 2.0) / 4.0, 0.0), 1.0)
    h = ramp * (0.3 + 0.2 * math.sin(xm * 0.6) + 0.06 * math.sin(xm * 1.5 + 1.3)
                + 0.04 * math.sin(zm * 1.4) * math.cos(xm * 0.7))
    return max(0, min(65535, round(h / 1.5 * 65535)))


def write(path, data):
    with open(path, "wb") as f:
        f.write(data)


write("scenes/hills.png", gray16(401, 161, hills))
data = "tests/corpus/data/"
# Good: 3 x 2 samples, 0, 1/3, 2/3 of white on the first row, white, black, half on the second.
write(data + "heightfield_3x2.png", gray16(3, 2, lambda x, z: [[0, 21845, 43690], [65535, 0, 32768]][z][x]))
write(data + "heightfield_gray8.png", png(4, 4, 8, 0, [bytes([x * 60 for x in range(4)])] * 4))
write(data + "heightfield_rgb16.png", png(2, 2, 16, 2, [b"\x00\x01" * 6] * 2))
write(data + "heightfield_gray_alpha16.png", png(2, 2, 16, 4, [b"\x10\x00\xff\xff" * 2] * 2))
write(data + "heightfield_1x5.png", gray16(1, 5, lambda x, z: 100 * z))
write(data + "heightfield_truncated.png", gray16(64, 64, lambda x, z: x * 1000)[:200])
write(data + "heightfield_not_png.png", b"GIF89a this is not a PNG file\n")
# A 2 x 2 image whose pixel data inflates to 128 MiB of zeros from 128 KiB: a decoder that grows
# its buffer as it inflates must stop.
bomb = (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", 2, 2, 16, 0, 0, 0, 0))
        + chunk(b"IDAT", zlib.compress(bytes(128 << 20), 9)) + chunk(b"IEND", b""))
write(data + "heightfield_zlib_bomb.png", bomb)
seeds = "tests/fuzz/corpus/heightfield/"
write(seeds + "3x2.png", gray16(3, 2, lambda x, z: [[0, 21845, 43690], [65535, 0, 32768]][z][x]))
write(seeds + "gradient_16x9.png", gray16(16, 9, lambda x, z: x * 4000 + z * 500))
write(seeds + "gray8_4x4.png", png(4, 4, 8, 0, [bytes([x * 60 for x in range(4)])] * 4))


def mesh_gltf():
    """A ground as glTF meshes (tests/corpus/data/heightfield_mesh.gltf): a 4 m x 2 m quad at
    y = 0, and a box's top, a 0.5 m square at y = 0.25 with one wall, under a node that moves it
    by (1, 0, 0.5) and scales it by 2: its top covers x 1-2, z 0.5-1.5 at y = 0.5."""
    import base64
    import json
    ground = [(0, 0, 0), (4, 0, 0), (4, 0, 2), (0, 0, 2)]
    box = [(0, 0.25, 0), (0.5, 0.25, 0), (0.5, 0.25, 0.5), (0, 0.25, 0.5), (0, 0, 0), (0.5, 0, 0)]
    quad = [0, 2, 1, 0, 3, 2]
    box_index = quad + [4, 0, 1, 4, 1, 5]  # the top, then the wall at z = 0 (seen edge-on)
    data = b""
    views, accessors = [], []
    for points, index in ((ground, quad), (box, box_index)):
        for kind, blob, count, extra in (
                ("VEC3", b"".join(struct.pack("<3f", *p) for p in points), len(points),
                 {"min": [min(p[k] for p in points) for k in range(3)],
                  "max": [max(p[k] for p in points) for k in range(3)]}),
                ("SCALAR", b"".join(struct.pack("<H", i) for i in index), len(index), {})):
            while len(data) % 4:
                data += b"\0"
            views.append({"buffer": 0, "byteOffset": len(data), "byteLength": len(blob),
                          "target": 34962 if kind == "VEC3" else 34963})
            accessors.append(dict({"bufferView": len(views) - 1, "count": count, "type": kind,
                                   "componentType": 5126 if kind == "VEC3" else 5123}, **extra))
            data += blob
    doc = {
        "asset": {"version": "2.0", "generator": "scripts/make_heightfields.py"},
        "scene": 0, "scenes": [{"nodes": [0, 1]}],
        "nodes": [{"name": "ground", "mesh": 0},
                  {"name": "box", "mesh": 1, "translation": [1, 0, 0.5], "scale": [2, 2, 2]}],
        "meshes": [{"name": "ground", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]},
                   {"name": "box", "primitives": [{"attributes": {"POSITION": 2}, "indices": 3}]}],
        "accessors": accessors, "bufferViews": views,
        "buffers": [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}],
    }
    return (json.dumps(doc, indent=1) + "\n").encode()


write(data + "heightfield_mesh.gltf", mesh_gltf())
