//! The printer firmware's shaper fit, reproduced: resonance tests from an
//! independent generator written here (a toolhead of one or two modes on
//! its belts, base-excited by the firmware's kind of sweep: a bang-bang
//! acceleration of 60 mm/s² per Hz whose frequency rises at 5 Hz/s; each
//! mode's q̈ + 2ζωq̇ + ω²q = −a integrated by RK4, seeded noise, gravity
//! on z) written as the firmware's raw CSV, then fitted.
//!
//! The firmware's own numbers for these records come from Klipper's own
//! `klippy/extras/shaper_calibrate.py` (`find_best_shaper`, as
//! `scripts/calibrate_shaper.py` calls it), run on the CSVs this test
//! writes (`BEAMLAB_KEEP_RESONANCE=DIR` keeps them there): the v0.13.0
//! release (`FIRMWARE_*`) and its git master at
//! `firmware_defs::MASTER_COMMIT` (`MASTER_*`). Each family's frequency
//! must be within one 0.2 Hz step of the firmware's, its vibrations within
//! 0.5 points, its max_accel within 3 %, and the recommendation the same.

use std::f64::consts::TAU;
use std::fmt::Write as _;

use beamlab_core::ident::psd::resonance_spectra_of_csv;
use beamlab_core::shaping::firmware::{FitOptions, Tuned, tune, tune_records};
use beamlab_core::shaping::firmware_defs::Klipper;

/// A mode of the toolhead: f (Hz), ζ, and its share of the measured
/// acceleration.
struct Mode(f64, f64, f64);

/// Seeded uniform noise in [−1, 1].
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        2.0 * ((self.0 >> 11) as f64 / (1u64 << 53) as f64) - 1.0
    }
}

/// A resonance test along x: 5 → 120 Hz at 5 Hz/s, 3200 samples/s, the
/// firmware's raw CSV text (time, accel_x, accel_y, accel_z in mm/s²).
fn resonance_test(modes: &[Mode], noise_mm_s2: f64, seed: u64) -> String {
    let rate = 3200.0;
    let (f0, f1, hz_per_s) = (5.0, 120.0, 5.0);
    let duration = (f1 - f0) / hz_per_s;
    let n = (duration * rate) as usize;
    let dt = 1.0 / rate;
    let mut q: Vec<[f64; 2]> = vec![[0.0, 0.0]; modes.len()];
    let mut rng = Lcg(seed);
    let mut out = String::from("#time,accel_x,accel_y,accel_z\n");
    let command = |t: f64| {
        let f = f0 + hz_per_s * t;
        let phase = TAU * (f0 * t + 0.5 * hz_per_s * t * t);
        60.0 * f * phase.sin().signum()
    };
    for k in 0..n {
        let t = k as f64 * dt;
        // the input is held over the step (the motion is piecewise constant)
        let a = command(t);
        let mut ddq_sum = 0.0;
        for (m, s) in modes.iter().zip(q.iter_mut()) {
            let w = TAU * m.0;
            let deriv = |s: [f64; 2]| [s[1], -a - 2.0 * m.1 * w * s[1] - w * w * s[0]];
            let k1 = deriv(*s);
            let k2 = deriv([s[0] + 0.5 * dt * k1[0], s[1] + 0.5 * dt * k1[1]]);
            let k3 = deriv([s[0] + 0.5 * dt * k2[0], s[1] + 0.5 * dt * k2[1]]);
            let k4 = deriv([s[0] + dt * k3[0], s[1] + dt * k3[1]]);
            s[0] += dt / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]);
            s[1] += dt / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]);
            let ddq = -a - 2.0 * m.1 * w * s[1] - w * w * s[0];
            ddq_sum += m.2 * ddq;
        }
        let x = a + ddq_sum + noise_mm_s2 * rng.next();
        let y = 0.1 * ddq_sum + noise_mm_s2 * rng.next();
        let z = -9806.65 + noise_mm_s2 * rng.next();
        writeln!(out, "{:.6},{:.3},{:.3},{:.3}", 100.0 + t, x, y, z).unwrap();
    }
    out
}

/// The firmware's numbers: per family (name, Hz, vibrations %, smoothing,
/// max_accel mm/s²) and its recommendation.
type FirmwareResult = (&'static [(&'static str, f64, f64, f64, f64)], &'static str);

/// A record, and what Klipper v0.13.0's and master's scripts say of it.
type Case = (&'static str, String, FirmwareResult, FirmwareResult);

/// The records and what each version of the firmware says of each.
fn cases() -> Vec<Case> {
    vec![
        (
            "one-mode",
            resonance_test(&[Mode(42.0, 0.08, 1.0)], 150.0, 1),
            FIRMWARE_ONE,
            MASTER_ONE,
        ),
        (
            "two-mode",
            resonance_test(&[Mode(38.0, 0.07, 0.8), Mode(61.0, 0.1, 0.6)], 150.0, 2),
            FIRMWARE_TWO,
            MASTER_TWO,
        ),
        (
            "noisy",
            resonance_test(&[Mode(55.0, 0.12, 1.0)], 600.0, 3),
            FIRMWARE_NOISY,
            MASTER_NOISY,
        ),
        (
            "light",
            resonance_test(&[Mode(80.0, 0.04, 1.0)], 150.0, 5),
            FIRMWARE_LIGHT,
            MASTER_LIGHT,
        ),
        (
            "two-far",
            resonance_test(&[Mode(47.0, 0.03, 1.0), Mode(110.0, 0.05, 0.3)], 150.0, 7),
            FIRMWARE_TWO_FAR,
            MASTER_TWO_FAR,
        ),
    ]
}

/// The fit's options under one version of the firmware.
fn following(v: Klipper) -> FitOptions {
    FitOptions {
        firmware: v,
        ..FitOptions::default()
    }
}

// Klipper v0.13.0 (klippy/extras/shaper_calibrate.py's find_best_shaper,
// as scripts/calibrate_shaper.py calls it), on the CSVs of `cases()`:
// name, frequency (Hz), vibrations (%), smoothing, max_accel (mm/s²).
const FIRMWARE_ONE: FirmwareResult = (
    &[
        ("zv", 42.2, 1.7446, 0.09124, 6940.2),
        ("mzv", 42.4, 0.0000, 0.11329, 5296.1),
        ("ei", 51.0, 0.0000, 0.12385, 4844.7),
        ("2hump_ei", 63.8, 0.0000, 0.13257, 4525.8),
        ("3hump_ei", 76.6, 0.0000, 0.13967, 4295.8),
    ],
    "mzv",
);
const FIRMWARE_TWO: FirmwareResult = (
    &[
        ("zv", 61.8, 22.9341, 0.04699, 14884.1),
        ("mzv", 38.4, 0.0000, 0.13812, 4344.0),
        ("ei", 51.2, 2.1832, 0.12288, 4882.7),
        ("2hump_ei", 57.4, 0.0000, 0.16378, 3663.4),
        ("3hump_ei", 69.4, 0.0000, 0.17015, 3526.2),
    ],
    "mzv",
);
const FIRMWARE_NOISY: FirmwareResult = (
    &[
        ("zv", 55.8, 4.7891, 0.05597, 12134.3),
        ("mzv", 53.6, 0.0276, 0.07089, 8463.5),
        ("ei", 64.6, 0.0000, 0.07719, 7773.0),
        ("2hump_ei", 81.2, 0.0000, 0.08184, 7331.1),
        ("3hump_ei", 98.4, 0.0000, 0.08464, 7088.9),
    ],
    "mzv",
);

// Klipper's master at 84104bbbd (2026-08-07), the same script on the
// same CSVs.
const MASTER_ONE: FirmwareResult = (
    &[
        ("zv", 42.2, 1.7446, 0.09124, 6940.2),
        ("mzv", 42.6, 0.0043, 0.11223, 5346.2),
        ("ei", 52.4, 0.0128, 0.12000, 5000.0),
        ("2hump_ei", 67.6, 0.0355, 0.12391, 4842.1),
        ("3hump_ei", 85.0, 0.0406, 0.12514, 4794.6),
    ],
    "mzv",
);
const MASTER_TWO: FirmwareResult = (
    &[
        ("zv", 61.8, 22.9341, 0.04699, 14884.1),
        ("mzv", 38.6, 0.0053, 0.13670, 4389.3),
        ("ei", 51.0, 1.4350, 0.12668, 4736.4),
        ("2hump_ei", 61.2, 0.0433, 0.15119, 3968.6),
        ("3hump_ei", 76.8, 0.0394, 0.15329, 3914.1),
    ],
    "mzv",
);
const MASTER_NOISY: FirmwareResult = (
    &[
        ("zv", 55.8, 4.7891, 0.05597, 12134.3),
        ("mzv", 53.8, 0.0447, 0.07037, 8526.8),
        ("ei", 66.4, 0.0232, 0.07473, 8028.6),
        ("2hump_ei", 85.6, 0.0191, 0.07728, 7764.0),
        ("3hump_ei", 107.6, 0.0121, 0.07809, 7683.1),
    ],
    "mzv",
);

// Where v0.13.0 recommends zv, and master gives it up for mzv, which
// leaves 10 % less vibration.
const FIRMWARE_LIGHT: FirmwareResult = (
    &[
        ("zv", 80.2, 0.4882, 0.03038, 25066.5),
        ("mzv", 83.6, 0.0000, 0.03174, 20589.0),
        ("ei", 99.8, 0.0000, 0.03421, 18551.7),
        ("2hump_ei", 124.0, 0.0000, 0.03825, 17096.3),
        ("3hump_ei", 148.2, 0.0000, 0.04044, 16080.0),
    ],
    "zv",
);
const MASTER_LIGHT: FirmwareResult = (
    &[
        ("zv", 80.2, 0.4882, 0.03038, 25066.5),
        ("mzv", 83.8, 0.0182, 0.03161, 20687.6),
        ("ei", 102.6, 0.0000, 0.03329, 19169.0),
        ("2hump_ei", 131.8, 0.0000, 0.03556, 18406.5),
        ("3hump_ei", 149.8, 0.0000, 0.04252, 14891.5),
    ],
    "mzv",
);
const FIRMWARE_TWO_FAR: FirmwareResult = (
    &[
        ("zv", 46.4, 0.6586, 0.07716, 8390.4),
        ("mzv", 49.2, 0.0000, 0.08414, 7131.0),
        ("ei", 50.2, 0.0000, 0.12783, 4693.9),
        ("2hump_ei", 72.8, 0.0000, 0.10182, 5892.8),
        ("3hump_ei", 87.2, 0.0000, 0.10778, 5567.0),
    ],
    "zv",
);
const MASTER_TWO_FAR: FirmwareResult = (
    &[
        ("zv", 46.4, 0.6586, 0.07716, 8390.4),
        ("mzv", 49.2, 0.0000, 0.08414, 7131.0),
        ("ei", 50.6, 0.0382, 0.12869, 4662.4),
        ("2hump_ei", 77.6, 0.0072, 0.09403, 6380.6),
        ("3hump_ei", 97.2, 0.0000, 0.09570, 6269.7),
    ],
    "mzv",
);

/// Master's script on two records of one axis at once (one-mode.csv and
/// noisy.csv): each candidate's vibration the worst over the two.
const MASTER_BOTH: FirmwareResult = (
    &[
        ("zv", 48.8, 13.0170, 0.07063, 9280.8),
        ("mzv", 36.6, 2.5701, 0.15204, 3946.3),
        ("ei", 52.2, 0.0419, 0.12092, 4961.9),
        ("2hump_ei", 64.2, 0.0487, 0.13739, 4367.3),
        ("3hump_ei", 85.0, 0.0406, 0.12514, 4794.6),
    ],
    "ei",
);

/// v0.13.0's script on the same two: their spectra averaged.
const FIRMWARE_BOTH: FirmwareResult = (
    &[
        ("zv", 51.8, 12.5256, 0.06365, 10457.0),
        ("mzv", 43.2, 1.2530, 0.10913, 5497.8),
        ("ei", 51.0, 0.0000, 0.12385, 4844.7),
        ("2hump_ei", 63.8, 0.0000, 0.13257, 4525.8),
        ("3hump_ei", 76.8, 0.0000, 0.13894, 4318.3),
    ],
    "ei",
);

/// Master's script on two-mode.csv with `-v 1` (at most 1 % remaining
/// vibration).
const MASTER_TWO_CAPPED: FirmwareResult = (
    &[
        ("zv", 65.2, 24.9966, 0.04291, 16566.9),
        ("mzv", 38.6, 0.0053, 0.13670, 4389.3),
        ("ei", 51.4, 1.5945, 0.12472, 4810.9),
        ("2hump_ei", 61.2, 0.0433, 0.15119, 3968.6),
        ("3hump_ei", 76.8, 0.0394, 0.15329, 3914.1),
    ],
    "mzv",
);

/// Asserts that `tuned` gives the firmware's numbers `want` (`name` for
/// messages).
fn assert_firmware_numbers(name: &str, tuned: &Tuned, (families, recommended): FirmwareResult) {
    for f in &tuned.shapers {
        println!(
            "{name}: {} {:.1} Hz vibrations {:.1} % smoothing {:.3} max_accel {:.0}",
            f.name,
            f.freq_hz,
            100.0 * f.vibrations,
            f.smoothing,
            (f.max_accel / 100.0).round() * 100.0
        );
    }
    println!(
        "{name}: recommended {}",
        tuned.shapers[tuned.recommended].name
    );
    assert_eq!(tuned.shapers.len(), families.len(), "{name}");
    for (got, want) in tuned.shapers.iter().zip(families.iter()) {
        assert_eq!(got.name, want.0);
        assert!(
            (got.freq_hz - want.1).abs() <= 0.2 + 1e-9,
            "{name} {}: {} vs {}",
            want.0,
            got.freq_hz,
            want.1
        );
        assert!(
            (100.0 * got.vibrations - want.2).abs() <= 0.5,
            "{name} {}: {} vs {} %",
            want.0,
            100.0 * got.vibrations,
            want.2
        );
        assert!(
            (got.smoothing / want.3 - 1.0).abs() <= 0.01,
            "{name} {}: smoothing {}",
            want.0,
            got.smoothing
        );
        assert!(
            (got.max_accel / want.4 - 1.0).abs() <= 0.03,
            "{name} {}: {} mm/s²",
            want.0,
            got.max_accel
        );
    }
    assert_eq!(tuned.shapers[tuned.recommended].name, recommended, "{name}");
}

/// A case's spectrum as the fit reads it.
fn fitted(name: &str, text: &str) -> beamlab_core::ident::psd::Spectrum {
    resonance_spectra_of_csv(text.as_bytes(), name)
        .unwrap()
        .normalised_sum()
}

#[test]
fn the_firmware_fit_gives_the_firmware_numbers() {
    let cases = cases();
    if let Some(dir) = std::env::var_os("BEAMLAB_KEEP_RESONANCE") {
        for (name, text, ..) in &cases {
            std::fs::write(std::path::Path::new(&dir).join(format!("{name}.csv")), text).unwrap();
        }
    }
    for (name, text, release, master) in cases {
        let s = fitted(name, &text);
        // master is what the fit follows unless told
        let tuned = tune(&s, &FitOptions::default()).unwrap();
        assert_eq!(tuned.firmware, Klipper::Master);
        assert_firmware_numbers(&format!("{name} (master)"), &tuned, master);
        let tuned = tune(&s, &following(Klipper::V0_13)).unwrap();
        assert_firmware_numbers(&format!("{name} (v0.13.0)"), &tuned, release);
    }
}

#[test]
fn several_records_of_one_axis_are_fitted_as_each_version_combines_them() {
    let cases = cases();
    let both = [
        fitted("one-mode", &cases[0].1),
        fitted("noisy", &cases[2].1),
    ];
    let tuned = tune_records(&both, &FitOptions::default()).unwrap();
    assert_firmware_numbers("both (master)", &tuned, MASTER_BOTH);
    let tuned = tune_records(&both, &following(Klipper::V0_13)).unwrap();
    assert_firmware_numbers("both (v0.13.0)", &tuned, FIRMWARE_BOTH);
}

#[test]
fn a_cap_on_the_remaining_vibration_is_followed_as_master_follows_it() {
    let cases = cases();
    let o = FitOptions::default().following(None, Some(1.0)).unwrap();
    let tuned = tune(&fitted("two-mode", &cases[1].1), &o).unwrap();
    assert_firmware_numbers("two-mode capped at 1 %", &tuned, MASTER_TWO_CAPPED);
    // the release has no cap, and says so; a cap under 0.1 % is refused
    let e = FitOptions::default()
        .following(Some("klipper@0.13"), Some(1.0))
        .unwrap_err();
    assert!(e.to_string().contains("no cap"), "{e}");
    assert!(FitOptions::default().following(None, Some(0.05)).is_err());
    assert!(
        FitOptions::default()
            .following(Some("prusa"), None)
            .is_err()
    );
}

#[test]
fn a_sweep_that_meets_no_resonance_has_none_to_fit() {
    use beamlab_core::ident::psd::resonances;
    // the toolhead's mode far above the sweep and the 200 Hz the fit sees
    let text = resonance_test(&[Mode(420.0, 0.1, 1.0)], 150.0, 4);
    let s = resonance_spectra_of_csv(text.as_bytes(), "stiff").unwrap();
    assert!(resonances(&s.normalised_sum()).is_empty());
    // and the generator's resonant toolheads have theirs, near their modes
    for (name, text, ..) in cases() {
        let s = resonance_spectra_of_csv(text.as_bytes(), name).unwrap();
        let found = resonances(&s.normalised_sum());
        assert!(!found.is_empty(), "{name}");
    }
}

#[test]
fn the_model_fit_recovers_the_modes_and_leaves_no_more_than_the_firmware_pick() {
    use beamlab_core::shaping::ShaperKind;
    use beamlab_core::shaping::firmware::FAMILIES;
    use beamlab_core::shaping::model_tune::tune_model;
    use beamlab_core::shaping::residual_vibration;
    let truths: [&[(f64, f64)]; 3] = [
        &[(42.0, 0.08)],
        &[(38.0, 0.07), (61.0, 0.1)],
        &[(55.0, 0.12)],
    ];
    for ((name, text, ..), truth) in cases().into_iter().zip(truths) {
        let spectra = resonance_spectra_of_csv(text.as_bytes(), name).unwrap();
        let fw = tune(&spectra.normalised_sum(), &FitOptions::default()).unwrap();
        let (modes, ranked) = tune_model(&spectra, Some(&fw), 0.1);
        println!("{name}: modes {modes:?}");
        // each true mode within the uncertainty the identification states
        // (two modes' responses overlap, and shift each other's peaks)
        assert_eq!(modes.len(), truth.len(), "{name}: {modes:?}");
        for &(f, z) in truth {
            let m = modes
                .iter()
                .find(|m| (m.freq_hz / f - 1.0).abs() <= m.freq_uncertainty)
                .unwrap_or_else(|| panic!("{name}: no mode near {f} Hz in {modes:?}"));
            assert!(
                (m.damping_ratio / z - 1.0).abs() < 0.25,
                "{name}: ζ {} vs {z}",
                m.damping_ratio
            );
        }
        // the residual each leaves on the generator's true toolhead
        let on_truth = |imp: &[beamlab_core::shaping::Impulse]| {
            truth
                .iter()
                .map(|&(f, z)| residual_vibration(imp, f, z))
                .fold(0.0, f64::max)
        };
        let pick = &fw.shapers[fw.recommended];
        let kind = FAMILIES.iter().find(|f| f.0 == pick.name).unwrap().1;
        let fw_imp = ShaperKind::parse(kind, &Default::default())
            .unwrap()
            .design(pick.freq_hz, 0.1)
            .unwrap();
        let ours = &ranked[0];
        println!(
            "{name}: beamlab {} {:.2} % on the truth, the firmware's {} {:.2} %",
            ours.name,
            100.0 * on_truth(&ours.impulses),
            pick.name,
            100.0 * on_truth(&fw_imp)
        );
        assert!(
            on_truth(&ours.impulses) <= on_truth(&fw_imp) + 1e-3,
            "{name}"
        );
    }
}

/// The firmware's documentation's own worked numbers: each shaper's
/// smoothing and suggested max_accel as `docs/Measuring_Resonances.md`
/// (Klipper v0.13.0) prints them for a family at a frequency (designed at
/// damping 0.1, 5000 mm/s², square-corner velocity 5 mm/s), and the shaper
/// durations of `docs/Resonance_Compensation.md`'s table.
#[test]
fn the_formulas_give_the_numbers_of_the_firmware_documentation() {
    use beamlab_core::shaping::firmware::{FAMILIES, SCV_MM_S, SMOOTHING_ACCEL_MM_S2, max_accel};
    use beamlab_core::shaping::{ShaperKind, duration_s, smoothing};
    let design = |family: &str, f: f64, z: f64| {
        let kind = FAMILIES.iter().find(|x| x.0 == family).unwrap().1;
        ShaperKind::parse(kind, &Default::default())
            .unwrap()
            .design(f, z)
            .unwrap()
    };
    // (family, Hz, smoothing, max_accel as printed)
    let published: [(&str, f64, f64, f64); 10] = [
        ("zv", 34.4, 0.132, 4500.0),
        ("mzv", 34.6, 0.170, 3500.0),
        ("ei", 41.4, 0.188, 3200.0),
        ("2hump_ei", 51.8, 0.201, 3000.0),
        ("3hump_ei", 61.8, 0.215, 2800.0),
        ("zv", 57.8, 0.053, 13000.0),
        ("mzv", 34.8, 0.168, 3600.0),
        ("ei", 48.8, 0.135, 4400.0),
        ("2hump_ei", 45.2, 0.264, 2200.0),
        ("3hump_ei", 48.0, 0.356, 1500.0),
    ];
    for (family, f, s, a) in published {
        let imp = design(family, f, 0.1);
        let got = smoothing(&imp, SMOOTHING_ACCEL_MM_S2, SCV_MM_S);
        assert!(
            (got - s).abs() <= 0.0005,
            "{family} {f} Hz: smoothing {got:.4} vs {s}"
        );
        let acc = (max_accel(&imp, SCV_MM_S) / 100.0).round() * 100.0;
        assert_eq!(acc, a, "{family} {f} Hz: max_accel");
    }
    // shaper duration × f, undamped
    for (family, d) in [
        ("zv", 0.5),
        ("mzv", 0.75),
        ("zvd", 1.0),
        ("ei", 1.0),
        ("2hump_ei", 1.5),
        ("3hump_ei", 2.0),
    ] {
        let got = duration_s(&design(family, 40.0, 0.0)) * 40.0;
        assert!((got - d).abs() < 1e-12, "{family}: {got} / f");
    }
}

#[test]
fn a_reprapfirmware_capture_of_the_same_test_gives_the_same_fit() {
    let (name, text, ..) = cases().swap_remove(1);
    let m956 = beamlab_testkit::rrf::klipper_csv_as_m956(&text, 3200.0, None);
    let theirs = tune(&fitted("m956", &m956), &FitOptions::default()).unwrap();
    let ours = tune(&fitted(name, &text), &FitOptions::default()).unwrap();
    for (a, b) in theirs.shapers.iter().zip(&ours.shapers) {
        assert_eq!(a.name, b.name);
        assert!(
            (a.freq_hz - b.freq_hz).abs() <= 0.2 + 1e-9,
            "{}: {} vs {}",
            a.name,
            a.freq_hz,
            b.freq_hz
        );
        assert!((a.vibrations - b.vibrations).abs() <= 0.005, "{}", a.name);
    }
    assert_eq!(theirs.recommended, ours.recommended);
}

#[test]
fn a_shapers_response_on_a_spectrums_bins_is_its_definition() {
    use beamlab_core::shaping::firmware::response;
    // the firmware's _estimate_shaper, written here term by term
    let direct = |imp: &[beamlab_core::shaping::Impulse], dr: f64, f: f64| {
        let w = TAU * f;
        let end = imp.last().unwrap().t_s;
        let (mut s, mut c) = (0.0, 0.0);
        for i in imp {
            let weight = i.amplitude * (-dr * w * (end - i.t_s)).exp();
            s += weight * (w * (1.0 - dr * dr).sqrt() * i.t_s).sin();
            c += weight * (w * (1.0 - dr * dr).sqrt() * i.t_s).cos();
        }
        (s * s + c * c).sqrt() / imp.iter().map(|i| i.amplitude).sum::<f64>()
    };
    // a spectrum's bins (3200 Hz, 2048-point segments) to 200 Hz, and an
    // uneven list that takes the direct way
    let even: Vec<f64> = (0..=128).map(|k| k as f64 * 3200.0 / 2048.0).collect();
    let uneven: Vec<f64> = (0..60).map(|k| 0.5 + 3.3 * (k as f64).powf(1.1)).collect();
    for family in ["zv", "mzv", "ei", "2hump_ei", "3hump_ei"] {
        let imp = Klipper::Master.design(family, 47.3, 0.1).unwrap();
        for dr in [0.075, 0.1, 0.15] {
            for freqs in [&even, &uneven] {
                for (f, v) in freqs.iter().zip(response(&imp, dr, freqs)) {
                    assert!(
                        (v - direct(&imp, dr, *f)).abs() < 1e-12,
                        "{family} {dr} {f} Hz"
                    );
                }
            }
        }
    }
}
