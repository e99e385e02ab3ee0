//! What a file is, told in one place (`workflow::input`): each kind beamlab
//! opens, written here by hand as its maker writes it (a logger's CSV, the
//! printer firmware's spectrum, a phone's clip by its name, a folder of
//! frames, the shipped scene and lesson, a challenge and an exam by their
//! first lines), and the files that look like one kind but are another.

use std::path::{Path, PathBuf};

use beamlab_core::workflow::input::{InputKind, kind_by_name, kind_of};

/// A fresh folder for this test's files.
fn folder() -> PathBuf {
    let d = std::env::temp_dir().join(format!("beamlab-input-kind-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The file `name` in `dir`, holding `text`.
fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn each_file_is_the_kind_its_maker_wrote() {
    let dir = folder();
    let repo = Path::new(beamlab_core::REPO_DIR);
    let cases = [
        (
            write(&dir, "logger.csv", "time,accel_x\n0,0.1\n0.01,0.2\n"),
            InputKind::Record,
        ),
        // the firmware's spectrum, behind a comment line, as a .csv
        (
            write(
                &dir,
                "calibration_data_x.csv",
                "# a note\nfreq,psd_x,psd_y,psd_z,psd_xyz\n5.0,1e-3,1e-4,1e-4,1.2e-3\n",
            ),
            InputKind::Spectrum,
        ),
        // a phone's clip by its name alone, in capitals, not there at all
        (dir.join("VID_0001.MP4"), InputKind::Video),
        (dir.clone(), InputKind::Frames),
        (repo.join("scenes/seed-1d-beam.toml"), InputKind::Scene),
        (
            repo.join("scenes/lessons/1-why-a-fast-move-rings.toml"),
            InputKind::Lesson,
        ),
        (
            write(
                &dir,
                "c.toml",
                "[challenge]\nformat = \"beamlab challenge 2\"\n",
            ),
            InputKind::Challenge,
        ),
        // an exam file holds records and says so on its first line, in
        // whatever file name the teacher gave it
        (
            write(&dir, "exam-01.toml", "# A beamlab exam file\n[exam]\n"),
            InputKind::Exam,
        ),
        (
            write(&dir, "exam.txt", "# A beamlab exam file\n[exam]\n"),
            InputKind::Exam,
        ),
        // a .txt file whose first line is the spectrum's header is one
        (
            write(&dir, "psd.txt", "freq,psd_x,psd_y,psd_z,psd_xyz\n"),
            InputKind::Spectrum,
        ),
        // a file that is not there is a record, whose reader says why
        (dir.join("missing.csv"), InputKind::Record),
    ];
    for (path, kind) in &cases {
        assert_eq!(kind_of(path), *kind, "{}", path.display());
    }
    // by name alone, for a chooser listing a folder without reading it
    assert_eq!(kind_by_name(Path::new("a.mkv")), Some(InputKind::Video));
    assert_eq!(kind_by_name(Path::new("a.stdata")), Some(InputKind::Record));
    assert_eq!(kind_by_name(Path::new("a.toml")), Some(InputKind::Scene));
    assert_eq!(kind_by_name(Path::new("a.png")), None);
    assert_eq!(kind_by_name(Path::new("README")), None);
    std::fs::remove_dir_all(&dir).unwrap();
}
