"""psd and tune: a resonance test generated here (a swept toolhead whose
frame rings at modes written here), held to the program's spectra and fit
on the same file, and the fit's shaper exported as the program exports it."""

import math
from pathlib import Path

import numpy as np
import pytest

import beamlab
from conftest import cli, cli_fails, cli_json


def resonance_test(path: Path, modes: "list[tuple[float, float, float]]", seed: int = 8) -> Path:
    """A printer firmware's raw accelerometer file (#time,accel_x,accel_y,
    accel_z in mm/s², 3200 samples/s) of a sine sweep 10 → 100 Hz at
    6 Hz/s: the commanded acceleration plus each mode's (f Hz, ζ, share)
    response, integrated here by RK4 with the command held over a step."""
    rate, f0, f1, sweep = 3200.0, 10.0, 100.0, 6.0
    n = int((f1 - f0) / sweep * rate)
    dt = 1 / rate
    t = np.arange(n) * dt
    phase = 2 * math.pi * (f0 * t + 0.5 * sweep * t * t)
    command = 40.0 * (f0 + sweep * t) * np.sin(phase)
    total = command.copy()
    for f, z, share in modes:
        w = 2 * math.pi * f
        q, v = 0.0, 0.0
        acc = np.empty(n)
        for k in range(n):
            a = command[k]

            def d(q: float, v: float) -> "tuple[float, float]":
                return v, -a - 2 * z * w * v - w * w * q

            k1 = d(q, v)
            k2 = d(q + 0.5 * dt * k1[0], v + 0.5 * dt * k1[1])
            k3 = d(q + 0.5 * dt * k2[0], v + 0.5 * dt * k2[1])
            k4 = d(q + dt * k3[0], v + dt * k3[1])
            q += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            v += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1])
            acc[k] = -a - 2 * z * w * v - w * w * q
        total += share * acc
    rng = np.random.default_rng(seed)
    x = total + rng.normal(0, 30.0, n)
    y = 0.05 * total + rng.normal(0, 30.0, n)
    zc = -9806.65 + rng.normal(0, 30.0, n)
    with open(path, "w") as out:
        out.write("#time,accel_x,accel_y,accel_z\n")
        for row in zip(250.0 + t, x, y, zc):
            out.write("%.6f,%.3f,%.3f,%.3f\n" % row)
    return path


@pytest.fixture(scope="module")
def test_file(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return resonance_test(
        tmp_path_factory.mktemp("printer") / "raw_data_x.csv", [(52.0, 0.07, 1.0), (78.0, 0.05, 0.3)]
    )


def test_tune_is_the_programs_fit(test_file: Path) -> None:
    ours = beamlab.tune(test_file)
    theirs = cli_json("tune", str(test_file), "--method", "firmware", "--json")
    assert ours.report == theirs
    assert ours.recommended == theirs["recommended"]["name"]
    assert ours.follows == theirs["follows"]
    # the recommendation sits near the strong mode generated here
    assert 40.0 < ours.freq_hz < 65.0, ours.freq_hz


def test_tune_options_are_the_flags(test_file: Path) -> None:
    ours = beamlab.tune(test_file, shapers=["zv", "mzv", "ei"], damping_ratio=0.07, scv_mm_s=8.0)
    theirs = cli_json(
        "tune", str(test_file), "--method", "firmware", "--shapers", "zv,mzv,ei", "--damping-ratio", "0.07", "--scv", "8", "--json"
    )
    assert ours.shapers == theirs["shapers"]


def test_the_fits_shaper_exports_as_the_program_does(test_file: Path) -> None:
    ours = beamlab.tune(test_file)
    said = cli("tune", str(test_file), "--method", "firmware", "--export", "klipper", "--for-axis", "x")
    text = beamlab.export(ours.shaper(), "klipper", "x")
    assert said.endswith(text)
    mzv = ours.shaper("mzv")
    assert mzv.kind == "mzv" and mzv.zeta == 0.1


def test_psd_is_the_programs(test_file: Path) -> None:
    ours = beamlab.psd(test_file)
    theirs = cli_json("psd", str(test_file), "--axis", "all", "--json")
    assert ours.report == theirs
    assert set(ours.psd) == {"psd_x", "psd_y", "psd_z", "psd_xyz"}
    assert ours.psd["psd_x"].shape == ours.freq_hz.shape
    peak = ours.freq_hz[np.argmax(np.where(ours.freq_hz > 20, ours.psd["psd_x"], 0))]
    assert abs(peak - 52.0) < 4.0, peak
    assert ours.source == "a raw accelerometer record"


def test_printer_refusals(tmp_path: Path, test_file: Path) -> None:
    with pytest.raises(beamlab.BeamlabError, match=r"^max_smoothing 0.01: must be at least 0.05"):
        beamlab.tune(test_file, max_smoothing=0.01)
    with pytest.raises(beamlab.BeamlabError, match=r"^shapers 4hump_ei: expected some of"):
        beamlab.tune(test_file, shapers=["4hump_ei"])
    with pytest.raises(beamlab.BeamlabError, match=r"^firmware marlin: expected klipper \(its git master\), klipper@master or klipper@0.13$"):
        beamlab.tune(test_file, "marlin")
    with pytest.raises(beamlab.BeamlabError, match=r"^max_vibrations 2: Klipper v0.13.0 has no cap"):
        beamlab.tune(test_file, "klipper@0.13", max_vibrations=2.0)
    with pytest.raises(beamlab.BeamlabError, match=r"^name 4hump_ei: expected one of the families fitted"):
        beamlab.tune(test_file).shaper("4hump_ei")
    quiet = tmp_path / "quiet.csv"
    rng = np.random.default_rng(1)
    with open(quiet, "w") as out:
        out.write("#time,accel_x,accel_y,accel_z\n")
        for k in range(20000):
            out.write("%.6f,%.3f,%.3f,%.3f\n" % (k / 3200, *rng.normal(0, 5.0, 3)))
    said = cli_fails("tune", str(quiet), "--method", "firmware")
    with pytest.raises(beamlab.BeamlabError) as e:
        beamlab.tune(quiet)
    assert str(e.value) in said


def test_identify_file_calls_a_resonance_test_one_and_points_at_tune(test_file: Path) -> None:
    """A sweep is no free decay: identify_file says what it is, gives its
    modes as the program's `identify` gives them, and names tune."""
    with pytest.raises(beamlab.BeamlabError, match=r"is a resonance test \(a raw accelerometer record, its shaking sweeping") as e:
        beamlab.identify_file(test_file)
    said = str(e.value)
    assert "beamlab.tune" in said and "not a free decay" in said
    theirs = [m["freq_hz"] for m in cli_json("identify", str(test_file), "--json")["resonance_test"]["modes"]]
    assert theirs and f"mode 1  {theirs[0]:.2f} Hz" in said, said
    # the strong mode generated here is among them
    assert any(abs(f - 52.0) < 0.05 * 52.0 for f in theirs), theirs
