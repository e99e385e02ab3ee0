"""identify and identify_file: held to the beamlab program's report on the
same file, to closed-form modes, and to the core's refusals."""

from pathlib import Path

import numpy as np
import pytest

import beamlab
from conftest import cli, cli_fails, cli_json, two_mode_decay, write_csv


def test_identify_file_gives_the_programs_report_to_the_last_digit(tmp_path: Path) -> None:
    t, y = two_mode_decay(jitter_s=1e-4)
    path = write_csv(tmp_path / "decay.csv", "time (s),tip (mm)", [t, y * 1e3])
    ours = beamlab.identify_file(path)
    theirs = cli_json("identify", str(path), "--json")
    assert ours.report == theirs
    # and the modes the closed form holds, within what noise and jitter allow
    assert [round(m.f_hz, 2) for m in ours.modes] == [2.70, 17.30]
    assert abs(ours.modes[0].zeta - 0.012) < 5e-4
    assert ours.modes[0].found_by == theirs["modes"][0]["methods"]


def test_keywords_are_the_flags(tmp_path: Path) -> None:
    t, y = two_mode_decay()
    path = write_csv(tmp_path / "counted.csv", "n,a,b", [np.arange(len(t)), y, -y])
    ours = beamlab.identify_file(
        path, time="n", rate_hz=200.0, output="b", units="m", output_kind="deflection", modes=1
    )
    theirs = cli_json(
        "identify", str(path), "--time", "n", "--rate", "200", "--output", "b",
        "--units", "m", "--output-kind", "deflection", "--modes", "1", "--json",
    )
    assert ours.report == theirs
    assert len(ours.modes) == 1 and len(ours.more_modes) == 1


def test_arrays_identify_the_closed_form_modes() -> None:
    t, y = two_mode_decay(jitter_s=2e-4)
    r = beamlab.identify(t, y, units="m", output_kind="deflection")
    assert r.rate_hz == pytest.approx(200.0, rel=1e-3)
    assert [m.mode for m in r.modes] == [1, 2]
    for m, f, z in zip(r.modes, [2.7, 17.3], [0.012, 0.02]):
        assert m.f_hz == pytest.approx(f, rel=2e-3)
        assert m.zeta == pytest.approx(z, abs=1e-3)
        assert m.snr_db > 20
    read = r.report["read"]
    assert read["format"] == "arrays"
    assert read["time"] == "the array t (s)" and read["channel"] == "the array y"
    assert "--" not in str(read), "the arrays' report names no flag"


def test_arrays_and_the_same_values_in_a_file_agree(tmp_path: Path) -> None:
    t, y = two_mode_decay()
    path = write_csv(tmp_path / "same.csv", "t,signal", [t, y])
    a = beamlab.identify(t, y, units="m", output_kind="deflection")
    f = beamlab.identify_file(path, output="signal", units="m", output_kind="deflection")
    assert [(m.f_hz, m.zeta) for m in a.modes] == [(m.f_hz, m.zeta) for m in f.modes]


def test_missed_reads_are_repaired_as_a_files_are() -> None:
    t, y = two_mode_decay()
    y[500:503] = np.nan
    r = beamlab.identify(t, y, units="m", output_kind="deflection")
    assert any("missed" in w or "gap" in w for w in r.report["warnings"]), r.report["warnings"]
    assert r.modes[0].f_hz == pytest.approx(2.7, rel=2e-3)


def test_lists_and_integers_are_arrays_too() -> None:
    t, y = two_mode_decay(seconds=6.0)
    r = beamlab.identify(list(t), [float(v) for v in y], units="m", output_kind="deflection")
    assert r.modes[0].f_hz == pytest.approx(2.7, rel=3e-3)


def test_a_hub_that_moves_is_a_frequency_response() -> None:
    rate, n = 500.0, 5000
    t = np.arange(n) / rate
    rng = np.random.default_rng(5)
    hub = np.cumsum(rng.normal(0, 1e-5, n))  # a random walk of the clamp (m)
    # the tip's deflection of one mode driven by the hub's acceleration,
    # integrated here by the exact discrete response of a second-order system
    f, z = 6.0, 0.03
    w = 2 * np.pi * f
    acc = np.gradient(np.gradient(hub, t), t)
    x = np.zeros(n)
    v = 0.0
    dt = 1 / rate
    for k in range(1, n):
        a = -acc[k - 1] - 2 * z * w * v - w * w * x[k - 1]
        v += a * dt
        x[k] = x[k - 1] + v * dt
    r = beamlab.identify(t, x, hub, units="m", output_kind="deflection", modes=1)
    assert r.modes[0].f_hz == pytest.approx(f, rel=0.01)
    assert r.report["read"]["hub"] == "the array hub"


def test_refusals_are_the_cores_words_naming_the_keyword(tmp_path: Path) -> None:
    t, y = two_mode_decay(seconds=4.0)
    with pytest.raises(beamlab.BeamlabError, match="t has 800 samples, y 799"):
        beamlab.identify(t, y[:-1])
    with pytest.raises(beamlab.BeamlabError, match=r"^modes 0: expected 1 to 6$"):
        beamlab.identify(t, y, modes=0)
    with pytest.raises(beamlab.BeamlabError, match=r"^units furlong: expected m, mm"):
        beamlab.identify(t, y, units="furlong")
    with pytest.raises(beamlab.BeamlabError, match=r"^hub_kind speed: expected position or acceleration$"):
        beamlab.identify(t, y, hub_kind="speed")
    with pytest.raises(beamlab.BeamlabError, match="no such file|cannot read|No such file"):
        beamlab.identify_file(tmp_path / "missing.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("t,y\n0,1\n0.01,oops\n0.02,3\n")
    said = cli_fails("identify", str(bad))
    with pytest.raises(beamlab.BeamlabError) as e:
        beamlab.identify_file(bad)
    # the same words, the fix's setting named as each names it
    problem, fix = str(e.value).rsplit(": ", 1)
    assert problem in said and fix == "output=COL", (str(e.value), said)
    assert said.strip().endswith(": --output COL"), said
    assert isinstance(e.value, ValueError)


def test_a_refusal_that_asks_for_a_setting_names_the_keyword_where_the_program_names_its_flag(
    tmp_path: Path,
) -> None:
    # a logger's file with no time column: two bare numeric columns
    t, y = two_mode_decay(seconds=2.0)
    path = write_csv(tmp_path / "untimed.csv", "a,b", [y, 2 * y])
    with pytest.raises(beamlab.BeamlabError) as e:
        beamlab.identify_file(path)
    ours = str(e.value)
    assert ours.endswith("; name the time column: time=COL"), ours
    assert "--" not in ours
    theirs = cli_fails("identify", str(path))
    assert theirs.strip().endswith("; name the time column: --time COL"), theirs
    # the same problem, word for word, before each front end's name for the fix
    assert ours.split("; name the")[0] in theirs


def test_an_archives_runs_are_named(tmp_path: Path) -> None:
    out = tmp_path / "class"
    cli("challenge", "new", "--mode", "exam", "--count", "1", "--seed", "4", "--out", str(out))
    exam = out / "students" / "exam-01.toml"
    with pytest.raises(beamlab.BeamlabError, match=r"3 runs \(tap, chirp, step\).*run="):
        beamlab.identify_file(exam)
    ours = beamlab.identify_file(exam, run="chirp")
    assert ours.report == cli_json("identify", str(exam), "--run", "chirp", "--json")
