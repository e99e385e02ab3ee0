"""shaper and export: impulses held to their closed forms written here,
the residual vibration to its own formula, the report and the firmware's
words to the program's."""

import math
from typing import Any

import numpy as np
import pytest

import beamlab
from conftest import cli, cli_json


def zv_closed_form(f_hz: float, zeta: float) -> "tuple[list[float], list[float]]":
    """ZV (Singer and Seering): two impulses half a damped period apart,
    amplitudes 1/(1+K) and K/(1+K), K = exp(-ζπ/√(1-ζ²))."""
    k = math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    half = 1 / (2 * f_hz * math.sqrt(1 - zeta**2))
    return [0.0, half], [1 / (1 + k), k / (1 + k)]


def zvd_closed_form(f_hz: float, zeta: float) -> "tuple[list[float], list[float]]":
    """ZVD: three impulses, amplitudes 1, 2K, K² over (1+K)²."""
    k = math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
    half = 1 / (2 * f_hz * math.sqrt(1 - zeta**2))
    s = (1 + k) ** 2
    return [0.0, half, 2 * half], [1 / s, 2 * k / s, k * k / s]


def residual(times: "list[float]", amps: "list[float]", f_hz: float, zeta: float) -> float:
    """V: the vibration left by the impulses on a mode, as a fraction of
    a single impulse's (the shaping literature's formula)."""
    w = 2 * math.pi * f_hz
    wd = w * math.sqrt(1 - zeta**2)
    tn = times[-1]
    c = sum(a * math.exp(zeta * w * t) * math.cos(wd * t) for t, a in zip(times, amps))
    s = sum(a * math.exp(zeta * w * t) * math.sin(wd * t) for t, a in zip(times, amps))
    return math.exp(-zeta * w * tn) * math.hypot(c, s)


@pytest.mark.parametrize("f_hz,zeta", [(2.0, 0.0), (3.5642, 0.05), (47.4, 0.1)])
def test_zv_and_zvd_are_their_closed_forms(f_hz: float, zeta: float) -> None:
    for kind, form in [("zv", zv_closed_form), ("zvd", zvd_closed_form)]:
        s = beamlab.shaper(kind, f_hz, zeta)
        times, amps = form(f_hz, zeta)
        np.testing.assert_allclose(s.times, times, rtol=0, atol=1e-12)
        np.testing.assert_allclose(s.amplitudes, amps, rtol=0, atol=1e-12)
        assert s.amplitudes.sum() == pytest.approx(1.0, abs=1e-15)
        assert s.duration_s == pytest.approx(times[-1], abs=1e-12)


def test_sensitivity_is_the_residual_formula() -> None:
    s = beamlab.shaper("ei", 5.0, 0.02)
    ratios = np.linspace(0.5, 1.5, 41)
    ours = s.sensitivity(ratios)
    assert isinstance(ours, np.ndarray) and ours.shape == (41,)
    theirs = [residual(list(s.times), list(s.amplitudes), r * 5.0, 0.02) for r in ratios]
    np.testing.assert_allclose(ours, theirs, rtol=1e-9, atol=1e-12)
    # EI leaves at most its tolerance, 5 %, at the design frequency, and
    # less at its two zeros on either side
    assert 0.03 < s.sensitivity(1.0) <= 0.05
    fine = s.sensitivity(np.linspace(0.7, 1.3, 6001))
    assert fine[:3000].min() < 0.005 and fine[3001:].min() < 0.005
    assert isinstance(s.sensitivity(1.0), float)


def test_report_is_the_programs() -> None:
    # a two-band SI whose bands lie close enough for 10 impulses: the
    # same path as any other, a fifth of the time of one needing 11
    cases: "list[tuple[list[str], tuple[str, float, float, dict[str, Any]]]]" = [
        (["zv", "--freq", "3.5642", "--damping", "0.0074608"], ("zv", 3.5642, 0.0074608, {})),
        (["si", "--freq", "10", "--damping", "0.01", "--freq2", "25"], ("si", 10.0, 0.01, {"freq2_hz": 25.0})),
        (["zvdn", "--freq", "4", "--order", "3", "--rounding", "0.001"], ("zvdn", 4.0, 0.0, {"order": 3, "rounding_s": 0.001})),
    ]
    for args, py in cases:
        kind, f, z, kw = py
        assert beamlab.shaper(kind, f, z, **kw).report == cli_json("shaper", *args, "--json")


def test_custom_and_export_are_the_programs() -> None:
    s = beamlab.shaper("custom", 1.0, times=[0.0, 0.1], amplitudes=[0.5, 0.5])
    np.testing.assert_array_equal(s.times, [0.0, 0.1])
    zv = beamlab.shaper("zv", 47.4, 0.1)
    for target in ["klipper", "rrf", "marlin", "json"]:
        for axis in ["x", "xy"]:
            assert beamlab.export(zv, target) == cli(
                "shaper", "zv", "--freq", "47.4", "--damping", "0.1", "--export", target
            ), "the default axis is the command line's"
            assert beamlab.export(zv, target, axis) == cli(
                "shaper", "zv", "--freq", "47.4", "--damping", "0.1",
                "--export", target, "--for-axis", axis,
            )


def test_refusals_name_the_keyword() -> None:
    with pytest.raises(beamlab.BeamlabError, match=r"^kind zz: expected one of zv, zvd"):
        beamlab.shaper("zz", 1.0)
    with pytest.raises(beamlab.BeamlabError, match=r"^tolerance 2: expected a tolerable vibration in \(0, 1\)$"):
        beamlab.shaper("ei", 1.0, tolerance=2.0)
    with pytest.raises(beamlab.BeamlabError, match="damping"):
        beamlab.shaper("ei", 1.0, 0.9)
    with pytest.raises(beamlab.BeamlabError, match=r"^for_axis z: expected x, y or xy$"):
        beamlab.export(beamlab.shaper("zv", 1.0), "klipper", "z")
    with pytest.raises(beamlab.BeamlabError, match=r"^firmware prusa: expected"):
        beamlab.export(beamlab.shaper("zv", 1.0), "prusa")
