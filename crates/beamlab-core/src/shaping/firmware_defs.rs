//! The printer firmware Klipper's shaper families, as each version that
//! `shaping::firmware` follows defines them, and the version itself.
//!
//! Klipper's git master (the version a printer installed from git runs)
//! changed three families after the v0.13.0 release
//! (`klippy/extras/shaper_defs.py`): EI, two- and three-hump EI are the
//! damped curve fits at V_tol = 5 % (beamlab's `ei-fit`, `ei2-fit`,
//! `ei3-fit`: the middle impulses move off the half periods, and the
//! humps' times are on the undamped period), where v0.13.0 has the closed
//! forms (beamlab's `ei`, `ei2`, `ei3`). Master also caps the damping
//! ratio each family may be configured with (EI 0.4, two-hump 0.3,
//! three-hump 0.2). ZV, MZV (its default n = 3, t = 0.75 is the old MZV)
//! and ZVD are unchanged. Every family is one of beamlab's own designs
//! (`shaping::design`).

use super::design::{ShaperKind, ShaperOptions};
use super::impulse::Impulse;
use crate::setting::BadSetting;

/// The commit of Klipper's master that `Klipper::Master` follows, and its
/// date: read from the firmware's repository.
pub const MASTER_COMMIT: &str = "84104bbbd7625d28b4eaaad83f4562972460ecd9";

/// The date of `MASTER_COMMIT`.
pub const MASTER_DATE: &str = "2026-08-07";

/// Which version of the firmware's rules a fit and an export follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Klipper {
    /// Its git master at `MASTER_COMMIT`: what a printer installed from
    /// git runs.
    #[default]
    Master,
    /// The v0.13.0 release (April 2025).
    V0_13,
}

/// The words `Klipper::parse` takes, for errors and help.
pub const FIRMWARE_NAMES: &str = "klipper (its git master), klipper@master or klipper@0.13";

impl Klipper {
    /// Reads a version as the command line and the Python package name
    /// it: `klipper` or `klipper@master` (master), `klipper@0.13` or
    /// `klipper@v0.13.0` (the release).
    pub fn parse(text: &str) -> Result<Self, BadSetting> {
        match text.trim().to_lowercase().as_str() {
            "klipper" | "klipper@master" => Ok(Self::Master),
            "klipper@0.13" | "klipper@v0.13" | "klipper@0.13.0" | "klipper@v0.13.0" => {
                Ok(Self::V0_13)
            }
            _ => Err(BadSetting::new(
                "firmware",
                text,
                &format!("expected {FIRMWARE_NAMES}"),
            )),
        }
    }

    /// The version in reports' words: "Klipper master 84104bbbd
    /// (2026-08-07)" or "Klipper v0.13.0".
    pub fn follows(self) -> String {
        match self {
            Self::Master => format!("Klipper master {} ({MASTER_DATE})", &MASTER_COMMIT[..9]),
            Self::V0_13 => "Klipper v0.13.0".into(),
        }
    }

    /// The highest damping ratio the firmware accepts for `family` (its
    /// `max_damping_ratio`; v0.13.0 took up to 1 for every family).
    pub fn max_damping_ratio(self, family: &str) -> f64 {
        match (self, family) {
            (Self::V0_13, _) => 1.0,
            (Self::Master, "ei") => 0.4,
            (Self::Master, "2hump_ei") => 0.3,
            (Self::Master, "3hump_ei") => 0.2,
            (Self::Master, _) => 0.99,
        }
    }

    /// beamlab's kind that is the firmware's `family` in this version;
    /// None for a name the firmware lacks.
    pub fn kind(self, family: &str) -> Option<&'static str> {
        match self {
            Self::V0_13 => kind_of_family(family),
            Self::Master => MASTER_KINDS.iter().find(|k| k.0 == family).map(|k| k.1),
        }
    }

    /// The firmware's `family` at `freq_hz` for a damping ratio
    /// `damping_ratio`, as this version defines it; None for a name the
    /// firmware lacks or a frequency beamlab cannot design at.
    pub fn design(self, family: &str, freq_hz: f64, damping_ratio: f64) -> Option<Vec<Impulse>> {
        ShaperKind::parse(self.kind(family)?, &ShaperOptions::default())?
            .design(freq_hz, damping_ratio)
            .ok()
    }
}

/// The firmware's families: its name, beamlab's kind in v0.13.0 (master's
/// are `MASTER_KINDS`), and the lowest candidate frequency
/// (Hz).
pub const FAMILIES: [(&str, &str, f64); 6] = [
    ("zv", "zv", 21.0),
    ("mzv", "mzv", 23.0),
    ("zvd", "zvd", 29.0),
    ("ei", "ei", 29.0),
    ("2hump_ei", "ei2", 39.0),
    ("3hump_ei", "ei3", 48.0),
];

/// beamlab's kind for a firmware family's name in v0.13.0 (`2hump_ei` is
/// beamlab's `ei2`; `Klipper::kind` for either version); None for a name
/// the firmware lacks.
pub fn kind_of_family(family: &str) -> Option<&'static str> {
    FAMILIES.iter().find(|f| f.0 == family).map(|f| f.1)
}

/// Master's families as beamlab's kinds: its EI family is the damped
/// curve fit at V_tol = 5 % (`ei-fit`, `ei2-fit`, `ei3-fit`, the same
/// published coefficients); v0.13.0's is the closed form
/// (`FAMILIES`).
pub const MASTER_KINDS: [(&str, &str); 6] = [
    ("zv", "zv"),
    ("mzv", "mzv"),
    ("zvd", "zvd"),
    ("ei", "ei-fit"),
    ("2hump_ei", "ei2-fit"),
    ("3hump_ei", "ei3-fit"),
];
