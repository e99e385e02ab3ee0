"""simulate, robustness and recommend: held to the program's CSV and JSON
on the same scene, a scene given as a path, as TOML text or as a dict
alike, and energy kept as the physics says."""

import sys
from pathlib import Path

import numpy as np
import pytest

import beamlab
from conftest import REPO, cli, cli_json

SCENE = REPO / "scenes" / "seed-zv-shaped.toml"


def read_csv(path: Path) -> "dict[str, np.ndarray]":
    """A CSV's columns by header, parsed here."""
    lines = path.read_text().splitlines()
    names = lines[0].split(",")
    rows = np.array([[float(v) for v in line.split(",")] for line in lines[1:]])
    return {n: rows[:, i] for i, n in enumerate(names)}


def test_simulate_is_the_programs_csv_to_the_last_digit(tmp_path: Path) -> None:
    csv = tmp_path / "run.csv"
    cli("simulate", str(SCENE), "--csv", str(csv))
    theirs = read_csv(csv)
    ours = beamlab.simulate(SCENE)
    assert list(ours) == list(theirs)
    for name in theirs:
        np.testing.assert_array_equal(ours[name], theirs[name], err_msg=name)


def test_a_scene_as_text_or_a_dict_is_the_same_scene() -> None:
    text = SCENE.read_text()
    a = beamlab.simulate(SCENE)
    b = beamlab.simulate(text)
    np.testing.assert_array_equal(a["defl_x"], b["defl_x"])
    if sys.version_info >= (3, 11):
        import tomllib

        c = beamlab.simulate(tomllib.loads(text))
        np.testing.assert_array_equal(a["defl_x"], c["defl_x"])


def test_set_edits_as_the_command_lines() -> None:
    ours = beamlab.simulate(SCENE, set=["shaper.kind=none"])
    unshaped = beamlab.simulate(REPO / "scenes" / "seed-1d-beam.toml")
    shaped = beamlab.simulate(SCENE)
    after = ours["t"] > 1.0
    # the unshaped move rings on; ZV, designed for the beam, leaves almost nothing
    assert np.abs(ours["defl_x"][after]).max() > 20 * np.abs(shaped["defl_x"][after]).max()
    assert np.abs(unshaped["defl_x"][after]).max() > 0


def test_the_unshaped_beam_rings_at_its_first_mode() -> None:
    s = beamlab.simulate(REPO / "scenes" / "seed-1d-beam.toml")
    after = s["t"] > 0.5
    t, w = s["t"][after], s["defl_x"][after]
    # upward zero crossings, interpolated: the period of the ringing
    up = np.where((w[:-1] < 0) & (w[1:] >= 0))[0]
    times = t[up] - w[up] * (t[up + 1] - t[up]) / (w[up + 1] - w[up])
    f_hz = (len(times) - 1) / (times[-1] - times[0])
    # docs/physics.md: the seed beam's first mode, 3.5642 Hz (lightly damped)
    assert f_hz == pytest.approx(3.5642, rel=2e-3)


def test_robustness_is_the_programs_map() -> None:
    ours = beamlab.robustness(SCENE, ["zv", "ei"], x="freq_error:-20%..20%", grid=(7, 4))
    theirs = cli_json(
        "robustness", str(SCENE), "--shapers", "zv,ei", "--x", "freq_error:-20%..20%",
        "--grid", "7x4", "--json",
    )
    assert ours.report == theirs
    assert ours.maps["zv"].shape == (4, 7)
    np.testing.assert_array_equal(ours.x, theirs["x"])
    np.testing.assert_array_equal(ours.maps["ei"], np.array(theirs["maps"][1]["residual_pct"]))
    # ZV leaves least where the beam is the one it was designed for
    i = int(np.argmin(np.abs(ours.x)))
    assert all(int(np.argmin(row)) == i for row in ours.maps["zv"])


def test_robustness_defaults_are_the_command_lines() -> None:
    ours = beamlab.robustness(SCENE)
    theirs = cli_json("robustness", str(SCENE), "--json")
    assert ours.report == theirs


def test_recommend_is_the_programs() -> None:
    ours = beamlab.recommend(SCENE, points=9)
    theirs = cli_json("recommend", str(SCENE), "--points", "9", "--json")
    assert ours.ranking == theirs["ranking"]
    assert (ours.fastest, ours.most_robust) == (theirs["fastest"], theirs["most_robust"])
    assert ours.tolerance_pct == theirs["tolerance_pct"]
    # the ranking's worst case is the map's worst, kind by kind
    box = ours.map
    assert box is not None and box.maps["zv"].shape == (1, 9)
    for row in ours.ranking:
        assert box.maps[row["shaper"]].max() == row["worst_pct"], row["shaper"]


def test_scene_refusals() -> None:
    with pytest.raises(beamlab.BeamlabError, match="beam.length"):
        beamlab.simulate(SCENE, set=["beam.length=-1"])
    with pytest.raises(beamlab.BeamlabError, match="unknown|not a key|key"):
        beamlab.simulate({"beam": {"lenght": 0.4}})
    with pytest.raises(beamlab.BeamlabError, match=r"^beam\.length: .* is not a value a scene holds"):
        beamlab.simulate({"beam": {"length": None}})
    with pytest.raises(beamlab.BeamlabError, match=r"^grid 1x5: expected at least 2x2"):
        beamlab.robustness(SCENE, grid=(1, 5))
    with pytest.raises(beamlab.BeamlabError, match=r"^shapers: unknown shaper zz"):
        beamlab.robustness(SCENE, ["zz"])
    with pytest.raises(beamlab.BeamlabError, match=r"^points 1: expected 2 to 1001$"):
        beamlab.recommend(SCENE, points=1)


def test_robustness_and_recommend_tell_their_progress() -> None:
    told: "list[tuple[int, int | None]]" = []
    beamlab.robustness(SCENE, ["zv"], grid=(5, 3), progress=lambda d, t: told.append((d, t)))
    # a linear beam's map is computed per mode at once: told when done
    assert told == [(15, 15)]
    told.clear()
    force = REPO / "scenes" / "feedback-pd.toml"
    beamlab.robustness(force, ["zv"], grid=(4, 3), set=["sim.duration=1.5"], progress=lambda d, t: told.append((d, t)))
    # a force-driven hub's is simulated point by point: told as they finish
    assert [t for _, t in told] == [12] * 12
    assert sorted(d for d, _ in told) == list(range(1, 13))
    told.clear()
    beamlab.recommend(SCENE, points=5, progress=lambda d, t: told.append((d, t)))
    assert told[-1] == (5, 5)
