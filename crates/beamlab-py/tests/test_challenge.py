"""beamlab.challenge.grade, the teacher's side: the class the program
made, submissions the program wrote, graded here as the program grades
them (its CSV to the last digit), a bad submission refused in its words."""

import json
from pathlib import Path

import pytest

import beamlab
from beamlab import challenge
from conftest import cli


def test_a_class_is_graded_as_the_program_grades_it(tmp_path: Path) -> None:
    out = tmp_path / "class"
    cli("challenge", "new", "--mode", "exam", "--count", "2", "--seed", "11", "--out", str(out))
    subs = []
    for k in (1, 2):
        exam = out / "students" / f"exam-{k:02d}.toml"
        m = beamlab.identify_file(exam, run="tap").modes[0]
        sub = tmp_path / f"student-{k}.json"
        cli(
            "challenge", "submit", str(exam), "--student", f"Student {k}", "--shaper", "zvd",
            "--freq", repr(m.f_hz), "--damping", repr(m.zeta), "--out", str(sub),
        )
        subs.append(sub)
    forged = tmp_path / "forged.json"
    v = json.loads(subs[0].read_text())
    v["challenge"] = v["challenge"].replace("-01", "-09")
    forged.write_text(json.dumps(v))
    csv = tmp_path / "grade.csv"
    args = ["challenge", "grade", *map(str, subs), "--teacher", str(out / "teacher"), "--csv", str(csv)]
    said = cli(*args)
    g = challenge.grade([*subs, forged], out / "teacher")
    assert g.class_name and g.mode == "exam" and g.level == "easy"
    assert len(g.rows) == 2 and len(g.refused) == 1
    assert "forged.json" in g.refused[0]
    assert g.csv() == csv.read_text()
    assert g.markdown() in said
    assert [r["student"] for r in g.rows] == ["Student 1", "Student 2"]
    assert all(r["score"]["residual_pct"] < 10 for r in g.rows)


def test_a_folder_that_is_no_teachers_is_refused(tmp_path: Path) -> None:
    with pytest.raises(beamlab.BeamlabError, match="class.toml"):
        challenge.grade([], tmp_path)
