#!/usr/bin/env python3
"""Draws assets/icon.png, beamlab's window icon (64x64): a cantilever bent
in its first mode on its hub, the tip marked. Plain Python, no libraries:
python3 assets/make_icon.py"""
import math
import os
import struct
import zlib

N = 64
BG = (32, 36, 46, 255)
HUB = (232, 160, 70, 255)
BEAM = (100, 150, 220, 255)
TIP = (250, 215, 80, 255)
px = [[BG for _ in range(N)] for _ in range(N)]


def disc(cx, cy, r, c):
    for y in range(N):
        for x in range(N):
            if (x + 0.5 - cx) ** 2 + (y + 0.5 - cy) ** 2 <= r * r:
                px[y][x] = c


# rounded background corners: transparent outside a radius-10 rounded square
for y in range(N):
    for x in range(N):
        dx = max(10 - x - 0.5, x + 0.5 - (N - 10), 0)
        dy = max(10 - y - 0.5, y + 0.5 - (N - 10), 0)
        if dx * dx + dy * dy > 100:
            px[y][x] = (0, 0, 0, 0)
# the beam: the first clamped-free mode shape, root at the hub (bottom)
root_x, root_y, length = 26.0, 50.0, 38.0
for k in range(400):
    s = k / 399
    # first-mode shape, normalised to 1 at the tip
    b = 1.8751
    sig = (math.cosh(b) + math.cos(b)) / (math.sinh(b) + math.sin(b))
    phi = lambda u: math.cosh(b * u) - math.cos(b * u) - sig * (math.sinh(b * u) - math.sin(b * u))
    x = root_x + 16.0 * phi(s) / phi(1.0)
    y = root_y - length * s
    disc(x, y, 2.4, BEAM)
# the hub carriage and the tip
for y in range(50, 58):
    for x in range(17, 36):
        px[y][x] = HUB
disc(root_x + 16.0, root_y - length, 3.5, TIP)


def chunk(tag, data):
    c = struct.pack(">I", len(data)) + tag + data
    return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)


raw = b"".join(b"\x00" + bytes(v for p in row for v in p) for row in px)
png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", N, N, 8, 6, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
with open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "icon.png"), "wb") as f:
    f.write(png)
