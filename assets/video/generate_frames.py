#!/usr/bin/env python3
"""SYNTHETIC frames of a steel ruler filmed in slow motion, for beamlab's
docs and tests: plain Python (zlib for the PNGs, no beamlab code), so the
frames are independent of the tracker that reads them.

A ruler clamped at the left of the frame, seen from above, rings after a
pluck with two modes; a red sticker near its tip moves with it, a red
sticker on the clamp does not. 240 frames per real second for 2 s, each
PNG named with its time (frame_00012_50.000ms.png). Drawn by 4 x 4
supersampling. The truth is in manifest.json.

Run from the repository root: python3 assets/video/generate_frames.py
"""
import json
import math
import os
import struct
import zlib

OUT = os.path.join(os.path.dirname(__file__), "ruler-frames")
W, H, FPS, FRAMES = 160, 120, 240.0, 480
MM_PER_PX = 0.5  # the ruler's 10 mm marks are 20 px apart
# (f Hz, zeta, amplitude px, phase) of the tip's motion across the frame
MODES = [(4.1, 0.012, 14.0, 0.0), (25.7, 0.006, 1.5, 0.7)]
WALL = (206, 200, 190)
RED = (212, 36, 40)
DARK = (52, 50, 48)
TIP = (128.0, 60.0)  # the tip sticker's rest (px)
CLAMP = (18.0, 60.0)  # the clamp sticker's (px)
R = 4.0  # sticker radius (px)


def tip(t):
    s = 0.0
    for f, z, a, p in MODES:
        w = 2 * math.pi * f
        s += a * math.exp(-z * w * t) * math.cos(w * math.sqrt(1 - z * z) * t + p)
    return s


def png(path, rows):
    raw = b"".join(b"\x00" + bytes(r) for r in rows)

    def chunk(kind, data):
        c = struct.pack(">I", len(data)) + kind + data
        return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 2, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def frame(t):
    d = tip(t)
    rows = [bytearray(WALL * W) for _ in range(H)]
    # the ruler: a dark band from the clamp, bent as a cantilever (no
    # supersampling: it is scenery, the stickers are what is tracked)
    for x in range(8, int(TIP[0]) + 8):
        xi = min(1.0, (x - 8) / (TIP[0] - 8))
        yc = TIP[1] + d * 0.5 * xi * xi * (3 - xi)
        for y in range(int(yc - 3), int(yc + 3) + 1):
            rows[y][3 * x:3 * x + 3] = bytes(DARK)
    for cx, cy in [(TIP[0] + 0.3, TIP[1] + d), CLAMP]:
        # the sticker moves across the ruler's rows (y); cx a fixed column
        for y in range(int(cy - R - 2), int(cy + R + 3)):
            for x in range(int(cx - R - 2), int(cx + R + 3)):
                inside = sum(
                    (x + (i + 0.5) / 4 - cx) ** 2 + (y + (j + 0.5) / 4 - cy) ** 2 <= R * R
                    for i in range(4)
                    for j in range(4)
                )
                if inside:
                    a = inside / 16
                    old = rows[y][3 * x:3 * x + 3]
                    rows[y][3 * x:3 * x + 3] = bytes(
                        round((1 - a) * old[c] + a * RED[c]) for c in range(3)
                    )
    return rows


def main():
    os.makedirs(OUT, exist_ok=True)
    for k in range(FRAMES):
        t = k / FPS
        png(os.path.join(OUT, f"frame_{k:05d}_{1e3 * t:.3f}ms.png"), frame(t))
    manifest = {
        "note": "SYNTHETIC: frames drawn by generate_frames.py, not filmed",
        "fps": FPS,
        "frames": FRAMES,
        "mm_per_px": MM_PER_PX,
        "modes": [{"freq_hz": f, "damping_ratio": z, "amplitude_px": a} for f, z, a, _ in MODES],
        "tip_rest_px": TIP,
        "clamp_px": CLAMP,
    }
    with open(os.path.join(os.path.dirname(__file__), "manifest.json"), "w") as f:
        json.dump(manifest, f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
