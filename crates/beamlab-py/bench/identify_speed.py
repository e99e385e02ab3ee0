"""Speed: a 10-minute record at 1 kHz identified from numpy arrays, against
the beamlab program reading the same record from a file (whole process),
and against the package reading the file itself. Best of --repeat runs
each; prints one line a way and the ratio.

    python crates/beamlab-py/bench/identify_speed.py [--bin target/release/beamlab] [--repeat 5]

The hardware is whatever runs it: name it beside the figures you report.
"""

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

import numpy as np

import beamlab

REPO = Path(__file__).resolve().parents[3]


def record(seconds: float = 600.0, rate_hz: float = 1000.0) -> "tuple[np.ndarray, np.ndarray]":
    """Ten minutes of a lightly damped beam ringing down from one pluck
    (two modes) over a noise floor: a bench record left running."""
    t = np.arange(int(seconds * rate_hz)) / rate_hz
    y = np.zeros_like(t)
    for f, z, a in [(3.1, 0.0008, 5e-3), (19.4, 0.0004, 8e-4)]:
        w = 2 * np.pi * f
        y += a * np.exp(-z * w * t) * np.sin(w * np.sqrt(1 - z * z) * t)
    return t, y + np.random.default_rng(2).normal(0.0, 3e-6, t.size)


def best(f: Callable[[], object], repeat: int) -> float:
    """The shortest of `repeat` runs (s)."""
    out = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        out.append(time.perf_counter() - start)
    return min(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--bin", default=os.environ.get("BEAMLAB_BIN", str(REPO / "target" / "release" / "beamlab")))
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    t, y = record()
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "bench.csv"
        with open(path, "w") as f:
            f.write("t,tip_m\n")
            for ti, yi in zip(t.tolist(), y.tolist()):
                f.write(f"{ti!r},{yi!r}\n")
        arrays = best(lambda: beamlab.identify(t, y, units="m", output_kind="deflection"), a.repeat)
        file = best(
            lambda: beamlab.identify_file(path, output="tip_m", units="m", output_kind="deflection"),
            a.repeat,
        )
        cmd = [a.bin, "identify", str(path), "--output", "tip_m", "--units", "m", "--output-kind", "deflection", "--json"]
        program = best(lambda: subprocess.run(cmd, check=True, capture_output=True), a.repeat)
        modes = beamlab.identify(t, y, units="m", output_kind="deflection").modes
    print(f"record: {t.size} samples at 1 kHz ({t[-1] / 60:.1f} min); mode 1 at {modes[0].f_hz:.4f} Hz")
    print(f"beamlab.identify(arrays)      {arrays * 1e3:8.1f} ms")
    print(f"beamlab.identify_file(csv)    {file * 1e3:8.1f} ms")
    print(f"beamlab identify csv (program){program * 1e3:8.1f} ms")
    print(f"arrays against the program: {program / arrays:.2f} x faster")
    sys.exit(0 if arrays <= program else 1)


if __name__ == "__main__":
    main()
