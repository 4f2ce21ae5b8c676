#!/usr/bin/env python3
"""Inputs of tools/behaviour-snapshot, made without the project's code so that they are the
same before and after a change: a scan-like map (smallworld with ragged walls, holes, clutter
specks, grey levels, an unknown border and an offset origin) and an open-loop script.
Pure Python (zlib) so that it needs no numpy or OpenCV."""
import os
import random
import struct
import sys
import zlib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def read_grey_png(path):
    """8-bit greyscale, non-interlaced PNG (what tools/mapgen writes) -> rows of ints."""
    data = open(path, "rb").read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", path
    pos, idat, width, height = 8, b"", 0, 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and colour == 0 and interlace == 0, "expected 8-bit grey"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    rows, previous, stride = [], [0] * width, width + 1
    for r in range(height):
        kind, line = raw[r * stride], list(raw[r * stride + 1:(r + 1) * stride])
        for c in range(width):
            left = line[c - 1] if c else 0
            up, up_left = previous[c], previous[c - 1] if c else 0
            if kind == 1:
                line[c] = (line[c] + left) & 255
            elif kind == 2:
                line[c] = (line[c] + up) & 255
            elif kind == 3:
                line[c] = (line[c] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - up_left
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - up_left)
                pred = left if pa <= pb and pa <= pc else up if pb <= pc else up_left
                line[c] = (line[c] + pred) & 255
        rows.append(line)
        previous = line
    return rows


def write_grey_png(path, rows):
    height, width = len(rows), len(rows[0])
    raw = b"".join(b"\x00" + bytes(row) for row in rows)

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(
            ">I", zlib.crc32(kind + body) & 0xFFFFFFFF)

    with open(path, "wb") as out:
        out.write(b"\x89PNG\r\n\x1a\n")
        out.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)))
        out.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        out.write(chunk(b"IEND", b""))


def scan_like(clean, seed):
    rng = random.Random(seed)
    h, w = len(clean), len(clean[0])
    wall = [[v < 128 for v in row] for row in clean]
    out = [[0] * w for _ in range(h)]
    for r in range(h):
        for c in range(w):
            is_wall = wall[r][c]
            near = any(wall[rr][cc] for rr in range(max(0, r - 1), min(h, r + 2))
                       for cc in range(max(0, c - 1), min(w, c + 2)))
            if not is_wall and near and rng.random() < 0.35:
                is_wall = True  # ragged
            if is_wall and rng.random() < 0.01:
                is_wall = False  # holes
            out[r][c] = (0 if rng.random() < 0.8 else 100) if is_wall else 254 - rng.randrange(20)
    for _ in range(h * w // 4000):  # clutter specks of 1 or 3 x 3 cells
        r, c, size = rng.randrange(h), rng.randrange(w), rng.randrange(2)
        for rr in range(r - size, r + size + 1):
            for cc in range(c - size, c + size + 1):
                if 0 <= rr < h and 0 <= cc < w:
                    out[rr][cc] = 0
    top, side = 40, 60  # unknown (grey 205) border
    grey = [205] * (w + 2 * side)
    return [grey] * top + [[205] * side + row + [205] * side for row in out] + [grey] * top


def main():
    folder = sys.argv[1]
    os.makedirs(folder, exist_ok=True)
    clean = read_grey_png(os.path.join(ROOT, "maps", "smallworld.png"))
    write_grey_png(os.path.join(folder, "scanlike.png"), scan_like(clean, 11))
    with open(os.path.join(folder, "scanlike.yaml"), "w") as f:
        f.write("image: scanlike.png\nresolution: 0.05\norigin: [-12.3, -7.8, 0.0]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
    with open(os.path.join(folder, "openloop.yaml"), "w") as f:
        f.write("commands:\n"
                "  - {turn_deg: 80, duration_s: 4, start_s: 1}\n"
                "  - {move_m: 5, duration_s: 6, start_s: 6}\n"
                "  - {change_direction: [-80, 4, 13]}\n"
                "  - {move_m: 2, duration_s: 3, start_s: 18}\n")


if __name__ == "__main__":
    main()
