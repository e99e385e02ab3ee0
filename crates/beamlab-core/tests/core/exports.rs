//! Shapers in firmwares' words, read back by parsers written here from the
//! firmwares' documented syntax (Klipper's `[input_shaper]` keys and
//! `SET_INPUT_SHAPER`; RepRapFirmware 3.5's `M593 P F S H T`, whose custom
//! H is the running sum of the amplitudes before the last and T the gaps
//! between impulses; Marlin's `M593 F D` and `M493 C A I`). A custom list
//! must give back the very impulses to 1e-9; a named family must be the
//! same family, f and ζ (its design equal to the shaper's to 1e-9). What a
//! firmware cannot express is refused with the nearest it can.

use std::collections::BTreeMap;

use beamlab_core::shaping::Impulse;
use beamlab_core::shaping::design::{ShaperKind, ShaperOptions};
use beamlab_core::shaping::export::{Shaper, Target, export};

/// `KEY` `VALUE` words of a G-code line (`M593 P"zvd" F40`) after its code.
fn gcode_words(line: &str) -> BTreeMap<char, String> {
    line.split_whitespace()
        .skip(1)
        .filter_map(|w| {
            let mut c = w.chars();
            let k = c.next()?;
            Some((k, c.as_str().trim_matches('"').to_string()))
        })
        .collect()
}

/// A shaper designed by beamlab.
fn designed(kind: &str, order: u32, f: f64, z: f64) -> Vec<Impulse> {
    let o = ShaperOptions {
        order,
        ..ShaperOptions::default()
    };
    ShaperKind::parse(kind, &o).unwrap().design(f, z).unwrap()
}

/// Two impulse lists equal to 1e-9.
fn same(a: &[Impulse], b: &[Impulse]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(x, y)| (x.t_s - y.t_s).abs() < 1e-9 && (x.amplitude - y.amplitude).abs() < 1e-9)
}

/// RepRapFirmware's M593 read back: a named family's (name, f, ζ), or a
/// custom list's impulses.
fn rrf_read(text: &str) -> (String, f64, f64, Option<Vec<Impulse>>) {
    let line = text.lines().find(|l| l.starts_with("M593")).unwrap();
    let w = gcode_words(line);
    // a custom shaper may leave F and S out (its T gives the timing)
    let num = |k: char| w.get(&k).map_or(f64::NAN, |v| v.parse::<f64>().unwrap());
    let name = w[&'P'].clone();
    if name != "custom" {
        return (name, num('F'), num('S'), None);
    }
    let list = |k: char| -> Vec<f64> { w[&k].split(':').map(|v| v.parse().unwrap()).collect() };
    let (h, t) = (list('H'), list('T'));
    assert_eq!(h.len(), t.len(), "{line}");
    let mut cum = vec![0.0];
    cum.extend(&h);
    cum.push(1.0);
    let mut time = 0.0;
    let mut imp = Vec::new();
    for k in 0..cum.len() - 1 {
        imp.push(Impulse {
            t_s: time,
            amplitude: cum[k + 1] - cum[k],
        });
        if k < t.len() {
            time += t[k];
        }
    }
    (name, num('F'), num('S'), Some(imp))
}

/// Klipper's block and command read back: each axis's (type, f, ζ), and
/// the command's, which must agree.
fn klipper_read(text: &str) -> Vec<(char, String, f64, f64)> {
    // every line Klipper's config reader sees is the section or an option
    // (a bare command line there would be an option it refuses)
    for l in text
        .lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
    {
        assert!(
            l == "[input_shaper]" || (l.contains(": ") && !l.contains('=')),
            "not a printer.cfg line: {l}"
        );
    }
    let mut block: BTreeMap<String, String> = BTreeMap::new();
    // Klipper's config reader skips `#` comments; the console command is
    // the one a comment gives, as the owner copies it
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') || l.contains("SET_INPUT"));
    assert_eq!(lines.next(), Some("[input_shaper]"));
    for l in lines.by_ref() {
        if l.trim().is_empty() {
            break;
        }
        let (k, v) = l.split_once(':').unwrap();
        block.insert(k.trim().into(), v.trim().into());
    }
    let cmd = lines
        .map(|l| l.trim_start_matches(['#', ' ']))
        .find(|l| l.starts_with("SET_INPUT_SHAPER"))
        .unwrap();
    let args: BTreeMap<String, String> = cmd
        .split_whitespace()
        .skip(1)
        .map(|a| {
            let (k, v) = a.split_once('=').unwrap();
            (k.to_lowercase(), v.to_string())
        })
        .collect();
    ['x', 'y']
        .into_iter()
        .filter(|a| block.contains_key(&format!("shaper_type_{a}")))
        .map(|a| {
            let get = |k: &str| block[&format!("{k}_{a}")].clone();
            for k in ["shaper_type", "shaper_freq", "damping_ratio"] {
                assert_eq!(args[&format!("{k}_{a}")], get(k), "{cmd}");
            }
            (
                a,
                get("shaper_type"),
                get("shaper_freq").parse().unwrap(),
                get("damping_ratio").parse().unwrap(),
            )
        })
        .collect()
}

/// A beamlab kind, its ZVDⁿ order, and its name in Klipper, RRF and
/// Marlin (None where the firmware has no such family).
type Case = (
    &'static str,
    u32,
    Option<&'static str>,
    Option<&'static str>,
    Option<&'static str>,
);

#[test]
fn every_export_reads_back_as_the_shaper() {
    let (f, z) = (41.3, 0.07);
    // beamlab's kind (and ZVDⁿ order) → each firmware's family name, if it has one
    let cases: [Case; 11] = [
        ("zv", 2, Some("zv"), None, Some("C1")),
        ("zvd", 2, Some("zvd"), Some("zvd"), Some("C2")),
        ("zvdd", 2, None, Some("zvdd"), Some("C3")),
        ("zvdn", 3, None, Some("zvddd"), Some("C4")),
        ("mzv", 2, Some("mzv"), Some("mzv"), Some("C8")),
        ("ei", 2, Some("ei"), None, Some("C5")),
        ("ei2", 2, Some("2hump_ei"), None, Some("C6")),
        ("ei3", 2, Some("3hump_ei"), None, Some("C7")),
        // Klipper's master runs the curve fits under the EI names
        ("ei-fit", 2, Some("ei"), None, None),
        ("ei2-fit", 2, Some("2hump_ei"), Some("ei2"), None),
        ("ei3-fit", 2, Some("3hump_ei"), Some("ei3"), None),
    ];
    for (kind, order, klipper, rrf, marlin) in cases {
        let imp = designed(kind, order, f, z);
        let s = Shaper {
            kind,
            freq_hz: f,
            damping_ratio: z,
            impulses: &imp,
        };
        // Klipper: its family, or a refusal naming the nearest
        match (klipper, export(Target::Klipper, &s, "xy")) {
            (Some(name), Ok(text)) => {
                let axes = klipper_read(&text);
                assert_eq!(axes.len(), 2);
                for (_, t, ff, zz) in axes {
                    assert_eq!((t.as_str(), ff, zz), (name, f, z), "{kind}");
                }
            }
            (None, Err(e)) => assert!(e.to_string().contains("the nearest it can is")),
            (want, got) => panic!("{kind}: Klipper {want:?} but {got:?}"),
        }
        // RepRapFirmware: its family, else the custom list, always
        let text = export(Target::Rrf, &s, "x").unwrap();
        let (name, ff, zz, custom) = rrf_read(&text);
        assert_eq!((ff, zz), (f, z), "{text}");
        match (rrf, custom) {
            (Some(family), None) => assert_eq!(name, family),
            (None, Some(back)) => assert!(same(&back, &imp), "{kind}: {text}"),
            (want, got) => panic!("{kind}: RRF {want:?} but {name} {got:?}"),
        }
        // Marlin: M493's family code (and M593 for ZV)
        match (marlin, export(Target::Marlin, &s, "y")) {
            (Some(code), Ok(text)) => {
                let m493 = text.lines().find(|l| l.starts_with("M493")).unwrap();
                let w = gcode_words(m493);
                assert!(w.contains_key(&'Y') && w.contains_key(&'C'));
                assert_eq!(format!("C{}", w[&'C']), code);
                assert_eq!(w[&'A'].parse::<f64>().unwrap(), f);
                assert_eq!(w[&'I'].parse::<f64>().unwrap(), z);
                if code == "C1" {
                    let m593 = gcode_words(text.lines().find(|l| l.starts_with("M593")).unwrap());
                    assert_eq!(m593[&'F'].parse::<f64>().unwrap(), f);
                    assert_eq!(m593[&'D'].parse::<f64>().unwrap(), z);
                }
            }
            (None, Err(_)) => {}
            (want, got) => panic!("{kind}: Marlin {want:?} but {got:?}"),
        }
    }
}

#[test]
fn a_shaper_no_family_names_is_a_custom_list_or_a_refusal_with_the_nearest() {
    // an SI shaper over ±20 %, and a two-mode convolution
    let si = designed("si", 2, 40.0, 0.05);
    let two = beamlab_core::shaping::convolve(
        &designed("zv", 2, 30.0, 0.05),
        &designed("zv", 2, 75.0, 0.05),
    );
    for (kind, imp) in [("si", &si), ("zv*zv", &two)] {
        let s = Shaper {
            kind,
            freq_hz: 40.0,
            damping_ratio: 0.05,
            impulses: imp,
        };
        let (_, _, _, back) = rrf_read(&export(Target::Rrf, &s, "x").unwrap());
        assert!(same(&back.expect("custom"), imp), "{kind}");
        for target in [Target::Klipper, Target::Marlin] {
            let e = export(target, &s, "x").unwrap_err().to_string();
            assert!(
                e.contains("cannot express")
                    && e.contains("the nearest it can is")
                    && e.contains("points"),
                "{e}"
            );
        }
        // JSON: the impulses as they are
        let v: serde_json::Value =
            serde_json::from_str(&export(Target::Json, &s, "x").unwrap()).unwrap();
        let back: Vec<Impulse> = v["impulses"]
            .as_array()
            .unwrap()
            .iter()
            .map(|i| Impulse {
                t_s: i["t_s"].as_f64().unwrap(),
                amplitude: i["amplitude"].as_f64().unwrap(),
            })
            .collect();
        assert!(same(&back, imp));
    }
    // more than five impulses: RepRapFirmware refuses too
    let three = beamlab_core::shaping::convolve(&two, &designed("zvd", 2, 120.0, 0.05));
    let s = Shaper {
        kind: "zv*zv*zvd",
        freq_hz: 30.0,
        damping_ratio: 0.05,
        impulses: &three,
    };
    let e = export(Target::Rrf, &s, "x").unwrap_err().to_string();
    assert!(e.contains("12 impulses") && e.contains("2 to 5"), "{e}");
}

/// A shaper's residual vibration at `f` (Hz) for damping `z`, written
/// here from its definition: the impulses' vectors, each decayed from its
/// time to the last, summed, over their amplitudes' sum.
fn residual(imp: &[Impulse], f: f64, z: f64) -> f64 {
    let w = std::f64::consts::TAU * f;
    let wd = w * (1.0 - z * z).sqrt();
    let end = imp.last().unwrap().t_s;
    let (mut c, mut s) = (0.0, 0.0);
    for i in imp {
        let a = i.amplitude * (-z * w * (end - i.t_s)).exp();
        c += a * (wd * i.t_s).cos();
        s += a * (wd * i.t_s).sin();
    }
    (c * c + s * s).sqrt() / imp.iter().map(|i| i.amplitude).sum::<f64>()
}

#[test]
fn an_si_for_reprapfirmware_is_designed_within_its_five_impulses_and_says_the_cost() {
    use beamlab_core::workflow::shaper::{Request, design, design_within};
    // a wide band: beamlab's own SI takes seven impulses
    let r = Request {
        si_range: vec![0.6, 1.6],
        ..Request::new("si", 10.0, 0.02)
    };
    let free = design(&r).unwrap();
    assert!(free.impulses.len() > 5, "{}", free.impulses.len());
    let within = design_within(&r, "rrf").unwrap();
    let limit = within.limit.expect("the limit binds");
    assert!(
        limit.contains(&format!(
            "has {} where beamlab's own has {}",
            within.designed.impulses.len(),
            free.impulses.len()
        )) && limit.contains("points")
            && limit.contains(" ms "),
        "{limit}"
    );
    let d = &within.designed;
    let text = export(
        Target::Rrf,
        &Shaper {
            kind: &d.name,
            freq_hz: d.freq_hz,
            damping_ratio: d.damping,
            impulses: &d.impulses,
        },
        "x",
    )
    .unwrap();
    // read back by the firmware's syntax: at most five impulses, the very
    // shaper, and over the band its residual (by the definition above)
    // stays within the 5 % tolerance
    let (name, _, _, back) = rrf_read(&text);
    let back = back.unwrap();
    assert_eq!(name, "custom");
    assert!(back.len() <= 5 && same(&back, &d.impulses));
    for k in 0..=200 {
        let f = 6.0 + 10.0 * k as f64 / 200.0;
        assert!(residual(&back, f, 0.02) <= 0.05 + 1e-3, "{f} Hz");
    }
    // a firmware with no custom shaper, or an SI that fits, is left alone
    assert!(design_within(&r, "klipper").unwrap().limit.is_none());
    let narrow = Request::new("si", 10.0, 0.02);
    assert!(design_within(&narrow, "rrf").unwrap().limit.is_none());
}

#[test]
fn klipper_master_and_the_release_differ_in_ei_and_the_export_says_which() {
    use beamlab_core::shaping::firmware_defs::Klipper;
    // master's ei is its own shaper: exported under its name, no remark
    let master = Klipper::Master.design("ei", 45.0, 0.1).unwrap();
    let release = Klipper::V0_13.design("ei", 45.0, 0.1).unwrap();
    assert!(!same(&master, &release));
    let text = |imp: &[Impulse], z: f64| {
        export(
            Target::Klipper,
            &Shaper {
                kind: "ei",
                freq_hz: 45.0,
                damping_ratio: z,
                impulses: imp,
            },
            "x",
        )
        .unwrap()
    };
    let m = text(&master, 0.1);
    assert_eq!(klipper_read(&m)[0].1, "ei");
    assert!(!m.contains("v0.13.0"), "{m}");
    // beamlab's ei is v0.13.0's, which master no longer runs: said
    let r = text(&release, 0.1);
    assert_eq!(klipper_read(&r)[0].1, "ei");
    assert!(r.contains("Klipper v0.13.0's ei"), "{r}");
    // master caps the damping ratio (ei's at 0.4, as beamlab's own EI
    // design does; zv's at 0.99, where beamlab designs up to 1)
    assert!(Klipper::Master.design("ei", 45.0, 0.45).is_none());
    let high = Klipper::Master.design("zv", 45.0, 0.995).unwrap();
    let said = export(
        Target::Klipper,
        &Shaper {
            kind: "zv",
            freq_hz: 45.0,
            damping_ratio: 0.995,
            impulses: &high,
        },
        "x",
    )
    .unwrap();
    assert!(
        said.contains("refuses damping_ratio above 0.99 for zv"),
        "{said}"
    );
    // each family's master impulses: positive, summing to 1, and the
    // residual at the design point within the firmware's 5 % tolerance
    for family in ["zv", "mzv", "zvd", "ei", "2hump_ei", "3hump_ei"] {
        let imp = Klipper::Master.design(family, 50.0, 0.1).unwrap();
        let sum: f64 = imp.iter().map(|i| i.amplitude).sum();
        assert!((sum - 1.0).abs() < 1e-12 && imp.iter().all(|i| i.amplitude > 0.0));
        assert!(
            residual(&imp, 50.0, 0.1) <= 0.05 + 1e-3,
            "{family}: {}",
            residual(&imp, 50.0, 0.1)
        );
    }
}

#[test]
fn outside_reprapfirmwares_frequency_and_damping_ranges_a_shaper_goes_as_its_impulses() {
    let at = |f: f64, z: f64| {
        let imp = designed("zvd", 2, f, z);
        export(
            Target::Rrf,
            &Shaper {
                kind: "zvd",
                freq_hz: f,
                damping_ratio: z,
                impulses: &imp,
            },
            "x",
        )
    };
    // its 16-bit half period of step clocks: 750 kHz / 131070 on a Duet 3;
    // below, the family cannot be named, and the impulses go as the
    // custom shaper, its timing all in T, with no F or S
    let text = at(4.0, 0.05).unwrap();
    assert!(
        text.contains("takes F from 5.72 Hz (a Duet 3; 7.15 Hz on a Duet 2) to 1000 Hz"),
        "{text}"
    );
    let (name, f, z, back) = rrf_read(&text);
    assert!(name == "custom" && f.is_nan() && z.is_nan(), "{text}");
    assert!(same(&back.unwrap(), &designed("zvd", 2, 4.0, 0.05)));
    assert!(rrf_read(&at(1200.0, 0.05).unwrap()).1.is_nan());
    // between the two boards' limits: said, and still M593
    let text = at(6.5, 0.05).unwrap();
    assert!(
        text.starts_with("; below 7.15 Hz: a Duet 3 takes it"),
        "{text}"
    );
    assert_eq!(rrf_read(&text).0, "zvd");
    assert!(!at(40.0, 0.05).unwrap().contains("Duet"));
    // S up to 0.99; above it, the custom shaper again
    let text = at(40.0, 0.995).unwrap();
    assert!(
        text.contains("S up to 0.99") && rrf_read(&text).0 == "custom",
        "{text}"
    );
}
