//! The binary as a user meets it: scene errors with exit code 2 and
//! file:line:column, every scene in scenes/ loading and simulating, the
//! seed experiment's residuals, and the window smoke test under Xvfb.

use std::process::Command;

fn beamlab() -> Command {
    Command::new(env!("CARGO_BIN_EXE_beamlab"))
}

fn write(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("beamlab-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn unknown_key_is_exit_2_with_location() {
    let p = write("typo.toml", "name = \"t\"\n[beam]\nlenght = 0.4\n");
    let out = beamlab().args(["simulate"]).arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("typo.toml:3:1"), "{err}");
    assert!(err.contains("lenght") && err.contains("length"), "{err}");
}

#[test]
fn malformed_value_is_exit_2_with_location() {
    let p = write("bad.toml", "[beam]\nlength = \"long\"\n");
    let out = beamlab().args(["modes"]).arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml:2:10"), "{err}");
    let p = write("neg.toml", "[beam]\nlength = 0.45\nmodes = 31\n");
    let out = beamlab().args(["modes"]).arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("neg.toml:3:9") && err.contains("1..=30"),
        "{err}"
    );
}

#[test]
fn buckled_upright_beam_is_refused() {
    let p = write(
        "buckle.toml",
        "[beam]\ntip_mass = 0.5\n[model]\ngravity = \"upright\"\n",
    );
    let out = beamlab().args(["simulate"]).arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("buckles") && err.contains("critical"), "{err}");
    // placed at the gravity setting that makes it upright
    assert!(err.contains("buckle.toml:4:11"), "{err}");
}

/// Values a unit slip makes (the mutation test's finds) are refused with the
/// physical range, at their line; legal but surprising ones get a warning.
#[test]
fn physically_absurd_values_are_refused_and_surprises_warned() {
    let p = write("tiny.toml", "[beam]\nlength = 1e-30\n");
    let out = beamlab().args(["simulate"]).arg(&p).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("tiny.toml:2:10: beam.length = 1e-30 is not allowed: expected a number from 0.001 to 10 m"),
        "{err}"
    );
    let out = beamlab()
        .args([
            "simulate",
            "scenes/seed-zv-shaped.toml",
            "--set",
            "beam.linear_density=1.2e19",
        ])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--set: beam.linear_density = 1.2e19 is not allowed"),
        "{err}"
    );
    // heavy but possible: the ZV shaper then outlasts the 3 s run
    let out = beamlab()
        .args([
            "simulate",
            "scenes/seed-zv-shaped.toml",
            "--set",
            "beam.linear_density=1e3",
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("warning:") && err.contains("longer than the run"),
        "{err}"
    );
    // the shipped scenes load without a warning
    for e in std::fs::read_dir("scenes").unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_some_and(|x| x == "toml") {
            let out = beamlab().arg("modes").arg(&path).output().unwrap();
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(!err.contains("warning"), "{}: {err}", path.display());
        }
    }
}

#[test]
fn every_scene_loads_and_simulates() {
    let mut n = 0;
    for entry in std::fs::read_dir("scenes").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            let out = beamlab()
                .args(["simulate", "--json"])
                .arg(&path)
                .output()
                .unwrap();
            assert!(
                out.status.success(),
                "{}: {}",
                path.display(),
                String::from_utf8_lossy(&out.stderr)
            );
            let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            let r = v["residual_m"].as_f64().unwrap();
            assert!(r.is_finite() && r >= 0.0);
            n += 1;
        }
    }
    assert!(n >= 4, "only {n} scenes");
}

#[test]
fn seed_experiment_unshaped_and_zv() {
    let run = |path: &str| -> serde_json::Value {
        let out = beamlab()
            .args(["simulate", "--json", path])
            .output()
            .unwrap();
        assert!(out.status.success());
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let plain = run("scenes/seed-1d-beam.toml");
    let r = plain["residual_m"].as_f64().unwrap();
    // docs/shaping.md §7: about 69 mm unshaped, ZV about 2.0 %
    assert!((r - 0.069).abs() < 0.05 * 0.069, "unshaped residual {r}");
    let zv = run("scenes/seed-zv-shaped.toml");
    let pct = zv["residual_pct"].as_f64().unwrap();
    assert!((pct - 2.0).abs() < 0.05 * 2.0, "ZV residual {pct} %");
}

#[test]
fn csv_has_the_documented_columns_and_no_nan() {
    let csv = std::env::temp_dir().join(format!("beamlab-{}.csv", std::process::id()));
    let out = beamlab()
        .args(["simulate", "scenes/3d-round-rod.toml", "--csv"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    assert!(
        lines
            .next()
            .unwrap()
            .starts_with("t,cmd_x,cmd_y,ref_x,ref_y,hub_x,hub_y,defl_x,defl_y,defl_z")
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 3001);
    assert!(!text.contains("NaN") && !text.contains("inf"));
    // foreshortening is never positive in the inextensional model
    for r in rows {
        let z: f64 = r.split(',').nth(9).unwrap().parse().unwrap();
        assert!(z <= 0.0);
    }
}

#[test]
fn render_writes_a_png_and_refuses_bad_sizes() {
    let dir = std::env::temp_dir().join(format!("beamlab-render-{}", std::process::id()));
    let out = beamlab()
        .args([
            "render",
            "scenes/seed-1d-beam.toml",
            "--size",
            "160x120",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(dir.join("frame_0000.png")).unwrap();
    assert_eq!((img.width(), img.height()), (160, 120));
    let out = beamlab()
        .args([
            "render",
            "scenes/seed-1d-beam.toml",
            "--size",
            "0x120",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn window_smoke_under_xvfb() {
    let have_display = std::env::var_os("DISPLAY").is_some();
    let xvfb = Command::new("xvfb-run").arg("--help").output().is_ok();
    if !have_display && !xvfb {
        // in CI a window test that cannot open a window fails; elsewhere it
        // is skipped, and says so past the test harness's capture (which
        // swallows what a passing test prints)
        assert!(
            std::env::var_os("CI").is_none(),
            "CI must provide Xvfb for the window test (.ci/run installs it)"
        );
        use std::io::Write as _;
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED window_smoke_under_xvfb: no DISPLAY and no xvfb-run (install xvfb, or run under CI=true to make this a failure)"
        );
        return;
    }
    let shot = std::env::temp_dir().join(format!("beamlab-window-{}.png", std::process::id()));
    // the binary in a window: on the display there is, or under a fresh Xvfb
    let windowed = || {
        if have_display {
            beamlab()
        } else {
            let mut c = Command::new("xvfb-run");
            c.args([
                "-a",
                "-s",
                "-screen 0 1280x800x24",
                env!("CARGO_BIN_EXE_beamlab"),
            ]);
            c
        }
    };
    let out = windowed()
        .args([
            "--exit-after-frames",
            "10",
            "--size",
            "640x400",
            "--screenshot",
        ])
        .arg(&shot)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "window run failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("window: 10 frames"));
    let img = image::open(&shot).unwrap().to_rgba8();
    assert_eq!((img.width(), img.height()), (640, 400));
    // the egui panel (left) and the beam scene (right) are both drawn: not one flat colour
    let distinct: std::collections::BTreeSet<[u8; 4]> = img.pixels().map(|p| p.0).collect();
    assert!(distinct.len() > 50, "window screenshot looks blank");
    // --record (what Record GIF does): the window's frames, panels and
    // picture, as a GIF of the window's size, each frame shown as long as it
    // was on screen
    let gif = shot.with_extension("gif");
    let out = windowed()
        .args(["--exit-after-frames", "30", "--size", "640x400", "--record"])
        .arg(&gif)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "recording failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    {
        use image::AnimationDecoder as _;
        let dec = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(
            std::fs::File::open(&gif).unwrap(),
        ))
        .unwrap();
        let frames = dec.into_frames().collect_frames().unwrap();
        assert!(frames.len() >= 2, "{} frames recorded", frames.len());
        let first = frames[0].buffer();
        assert_eq!(first.dimensions(), (640, 400));
        let colours: std::collections::BTreeSet<[u8; 4]> = first.pixels().map(|p| p.0).collect();
        assert!(colours.len() > 20, "a recorded frame looks blank");
        for f in &frames {
            let (n, d) = f.delay().numer_denom_ms();
            assert!(n / d.max(1) >= 10, "a GIF frame shows at least 10 ms");
        }
    }
    let _ = std::fs::remove_file(&gif);
    // every scene in scenes/ opens in the window and runs a few frames
    for entry in std::fs::read_dir("scenes").unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "toml") {
            continue;
        }
        let out = windowed()
            .arg(&path)
            .args(["--exit-after-frames", "3", "--size", "320x200"])
            .output()
            .unwrap();
        assert!(
            out.status.success()
                && String::from_utf8_lossy(&out.stdout).contains("window: 3 frames"),
            "{}: {}",
            path.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn render_ui_takes_a_lesson_with_no_scene_and_a_lesson_given_as_the_scene() {
    let dir = std::env::temp_dir().join(format!("beamlab-lesson-render-{}", std::process::id()));
    // lesson 8's step 5 runs 8 s on a 4 s base scene: --time 6 is checked
    // against the step's own run, not the base scene's
    let lesson = "scenes/lessons/8-feedforward-against-feedback.toml";
    let step = ["--step", "5", "--time", "6", "--size", "320x200", "--out"];
    let mut frames = Vec::new();
    for (name, args) in [
        ("no-scene", vec!["render", "--ui", "--lesson", lesson]),
        ("as-scene", vec!["render", lesson, "--ui"]),
    ] {
        let out_dir = dir.join(name);
        let out = beamlab()
            .args(&args)
            .args(step)
            .arg(&out_dir)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        frames.push(std::fs::read(out_dir.join("frame_0000.png")).unwrap());
    }
    // the same lesson step either way, and the headless frames are deterministic
    assert!(frames[0] == frames[1], "the two ways draw the same picture");
    // a lesson is not a scene to render without the sandbox, --step needs a
    // lesson, and nothing at all is refused
    for args in [
        vec!["render", lesson],
        vec!["render", "scenes/seed-1d-beam.toml", "--ui", "--step", "2"],
        vec!["render"],
    ] {
        let out = beamlab()
            .args(&args)
            .arg("--out")
            .arg(dir.join("refused"))
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let e = String::from_utf8_lossy(&out.stderr);
        assert!(
            e.contains("--ui") || e.contains("--lesson"),
            "{args:?}: {e}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn shipped_scenes_and_lessons_open_from_any_folder() {
    // a folder with no scenes/ of its own: what a user who installed the
    // binary has
    let away = std::env::temp_dir().join(format!("beamlab-away-{}", std::process::id()));
    std::fs::create_dir_all(&away).unwrap();
    let repo = env!("CARGO_MANIFEST_DIR");
    let lesson = "scenes/lessons/2-zv-two-impulses-cancel.toml";
    let run = |cwd: &str, out: &str| {
        let o = beamlab()
            .current_dir(cwd)
            .args(["render", "--ui", "--lesson", lesson, "--step", "2"])
            .args(["--size", "320x200", "--out"])
            .arg(away.join(out))
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "from {cwd}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        std::fs::read(away.join(out).join("frame_0000.png")).unwrap()
    };
    let here = run(repo, "from-repo");
    let there = run(away.to_str().unwrap(), "from-away");
    assert!(
        here == there,
        "the lesson step draws the same from anywhere"
    );
    // the commands read the shipped presets too
    let modes = |cwd: &std::path::Path| {
        let o = beamlab()
            .current_dir(cwd)
            .args(["modes", "scenes/seed-1d-beam.toml"])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        o.stdout
    };
    assert_eq!(modes(&away), modes(std::path::Path::new(repo)));
    // a file of the user's own under that name wins over the shipped one
    std::fs::create_dir_all(away.join("scenes")).unwrap();
    let own = std::fs::read_to_string(format!("{repo}/scenes/seed-1d-beam.toml"))
        .unwrap()
        .replace("modes = 6", "modes = 2");
    std::fs::write(away.join("scenes/seed-1d-beam.toml"), own).unwrap();
    let mine = String::from_utf8(modes(&away)).unwrap();
    assert!(!mine.contains("f3"), "two modes asked for: {mine}");
    // and a name neither has is the disk's error
    let o = beamlab()
        .current_dir(&away)
        .args(["modes", "scenes/no-such.toml"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("scenes/no-such.toml"));
    std::fs::remove_dir_all(&away).ok();
}
