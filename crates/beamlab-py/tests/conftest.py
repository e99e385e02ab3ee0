"""Shared helpers of the Python package's tests: the beamlab program the
results are held to (the debug build `cargo test` makes, or $BEAMLAB_BIN),
and independent generators of records: closed forms written here, not
beamlab's own output."""

import json
import os
import subprocess
from pathlib import Path
from typing import Any, List

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[3]
BIN = Path(os.environ.get("BEAMLAB_BIN", REPO / "target" / "debug" / "beamlab"))


def cli(*args: str) -> str:
    """Runs the beamlab program from the repository's root; its stdout.
    A failure fails the test with what it said."""
    if not BIN.exists():
        pytest.fail(f"{BIN}: no beamlab program; build it with `cargo build` or set BEAMLAB_BIN")
    done = subprocess.run(
        [str(BIN), *args], cwd=REPO, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, f"beamlab {' '.join(args)}: {done.stderr}"
    return done.stdout


def cli_json(*args: str) -> Any:
    """The JSON the beamlab program prints."""
    return json.loads(cli(*args))


def cli_fails(*args: str) -> str:
    """Runs the program where it must refuse: its stderr."""
    done = subprocess.run(
        [str(BIN), *args], cwd=REPO, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 2, f"beamlab {' '.join(args)} did not refuse: {done.stdout}"
    return done.stderr


def two_mode_decay(
    rate_hz: float = 200.0,
    seconds: float = 12.0,
    f_hz: List[float] = [2.7, 17.3],
    zeta: List[float] = [0.012, 0.02],
    amp_m: List[float] = [4e-3, 6e-4],
    noise_m: float = 2e-6,
    jitter_s: float = 0.0,
    seed: int = 3,
) -> "tuple[np.ndarray, np.ndarray]":
    """A free decay of two damped modes, in closed form: the tip's
    deflection (m) at a clock that may jitter, with white noise."""
    rng = np.random.default_rng(seed)
    n = int(rate_hz * seconds)
    t = np.arange(n) / rate_hz + rng.uniform(-jitter_s, jitter_s, n)
    t[0] = 0.0
    y = np.zeros(n)
    for f, z, a in zip(f_hz, zeta, amp_m):
        w = 2 * np.pi * f
        y += a * np.exp(-z * w * t) * np.cos(w * np.sqrt(1 - z * z) * t)
    return t, y + rng.normal(0.0, noise_m, n)


def write_csv(path: Path, header: str, columns: List[np.ndarray]) -> Path:
    """A CSV of these columns, every value written to round-trip."""
    rows = np.column_stack(columns)
    with open(path, "w") as f:
        f.write(header + "\n")
        for r in rows:
            f.write(",".join(repr(float(v)) for v in r) + "\n")
    return path
