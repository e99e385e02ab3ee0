//! A shaper in a printer firmware's own words, for the three firmwares
//! that shape their input and for other programs:
//!
//! - **Klipper** (its git master, and v0.13.0): an `[input_shaper]` block
//!   (`shaper_type_x`, `shaper_freq_x`, `damping_ratio_x`, the same for y)
//!   and the run-time `SET_INPUT_SHAPER` command. Its families: zv, mzv,
//!   zvd, ei, 2hump_ei, 3hump_ei, as each version defines them
//!   (`firmware_defs`; master's EI family differs from v0.13.0's, and caps
//!   the damping ratio: ei 0.4, 2hump_ei 0.3, 3hump_ei 0.2); nothing
//!   custom.
//! - **RepRapFirmware** (3.5.3, `src/Movement/AxisShaper.cpp`): `M593
//!   P"name" F… S…` for its families zvd, zvdd, zvddd, mzv, ei2, ei3 (the
//!   curve-fitted EI), and `M593 P"custom" H… T…` for any sequence of up to
//!   five impulses: H the running sums of the amplitudes before the last,
//!   T the times between successive impulses (s), `:`-separated.
//! - **Marlin** (2.1): `M593 X F… D…`, its integrated ZV; and where its
//!   fixed-time motion names the family, `M493 S1 X C… A… I…` (C: 1 ZV,
//!   2 ZVD, 3 ZVDD, 4 ZVDDD, 5 EI, 6 2HEI, 7 3HEI, 8 MZV; Q the EI family's
//!   tolerance).
//! - **JSON**: the impulses, for any program.
//!
//! A family is named only where the firmware's family, designed at the
//! same f and ζ, is the very shaper asked for (impulses equal to 1e-9);
//! a shaper the firmware cannot express is refused with the nearest one it
//! can and what that costs in residual vibration.

use thiserror::Error;

use super::analysis::residual_vibration;
use super::design::{ShaperKind, ShaperOptions};
use super::impulse::Impulse;
use super::ops::duration_s;

/// Where a shaper goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    /// Klipper's config block and command.
    Klipper,
    /// RepRapFirmware's M593.
    Rrf,
    /// Marlin's M593 and M493.
    Marlin,
    /// The impulses as JSON.
    Json,
}

impl Target {
    /// The names `--export` takes.
    pub const NAMES: &'static str = "klipper, rrf, marlin or json";

    /// Parses a name.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "klipper" => Self::Klipper,
            "rrf" | "reprapfirmware" => Self::Rrf,
            "marlin" => Self::Marlin,
            "json" => Self::Json,
            _ => return None,
        })
    }
}

/// The most impulses RepRapFirmware's custom shaper takes (4 extra).
pub const RRF_MAX_IMPULSES: usize = 5;

/// RepRapFirmware's M593 F range (Hz): from its step clock over 2 × 65535
/// (half the shaping period is a 16-bit count of step clocks) up to 1000
/// Hz. The step clock is 750 kHz on a Duet 3 and 937.5 kHz on a Duet 2 or
/// Maestro, so the lowest frequency is 5.72 Hz on one and 7.15 Hz on the
/// other.
pub const RRF_FREQ_HZ: (f64, f64, f64) = (750e3 / 131070.0, 937.5e3 / 131070.0, 1000.0);

/// RepRapFirmware's M593 S (damping ratio) range.
pub const RRF_MAX_DAMPING: f64 = 0.99;

/// Each firmware's families: its name, the beamlab kind that is the same
/// shaper (with its options), and Marlin's M493 C code where it has one.
/// Klipper's: its master's (`firmware_defs::MASTER_KINDS`; a v0.13.0
/// family is named too, `klipper_family`).
const KLIPPER: [(&str, &str); 6] = super::firmware_defs::MASTER_KINDS;
const RRF: [(&str, &str); 6] = [
    ("zvd", "zvd"),
    ("zvdd", "zvdd"),
    ("zvddd", "zvdn:3"),
    ("mzv", "mzv"),
    ("ei2", "ei2-fit"),
    ("ei3", "ei3-fit"),
];
const MARLIN: [(&str, &str); 8] = [
    ("C1", "zv"),
    ("C2", "zvd"),
    ("C3", "zvdd"),
    ("C4", "zvdn:3"),
    ("C5", "ei"),
    ("C6", "ei2"),
    ("C7", "ei3"),
    ("C8", "mzv"),
];

/// Why a shaper cannot be exported.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ExportError {
    /// The target cannot express it; the nearest it can, and the cost.
    #[error("{0}")]
    Inexpressible(String),
}

/// A shaper to export: the impulses, and the f and ζ it was designed at.
#[derive(Debug, Clone, PartialEq)]
pub struct Shaper<'a> {
    /// beamlab's name of its kind (for the JSON and messages).
    pub kind: &'a str,
    /// Design frequency (Hz).
    pub freq_hz: f64,
    /// Design damping ratio.
    pub damping_ratio: f64,
    /// The impulses.
    pub impulses: &'a [Impulse],
}

/// A kind named in a family table ("zvdn:3" is ZVDⁿ of order 3).
fn kind_of(name: &str) -> Option<ShaperKind> {
    let (base, order) = match name.split_once(':') {
        Some((b, n)) => (b, n.parse().ok()?),
        None => (name, 2),
    };
    ShaperKind::parse(
        base,
        &ShaperOptions {
            order,
            ..ShaperOptions::default()
        },
    )
}

/// Whether two impulse sequences are the same shaper (to 1e-9).
fn same(a: &[Impulse], b: &[Impulse]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .all(|(a, b)| (a.t_s - b.t_s).abs() < 1e-9 && (a.amplitude - b.amplitude).abs() < 1e-9)
}

/// The family of `table` that is the very shaper `s` (same impulses at
/// the same f and ζ, to 1e-9).
fn family_of(table: &[(&'static str, &'static str)], s: &Shaper) -> Option<&'static str> {
    table.iter().find_map(|(name, kind)| {
        let imp = kind_of(kind)?.design(s.freq_hz, s.damping_ratio).ok()?;
        same(&imp, s.impulses).then_some(*name)
    })
}

/// Klipper's family that is the very shaper `s`, and whether it is so only
/// in v0.13.0 (master's family of that name being another shaper).
fn klipper_family(s: &Shaper) -> Option<(&'static str, bool)> {
    use super::firmware_defs::Klipper;
    let is = |v: Klipper, name: &str| {
        v.design(name, s.freq_hz, s.damping_ratio)
            .is_some_and(|imp| same(&imp, s.impulses))
    };
    KLIPPER.iter().find_map(|(name, _)| {
        if is(Klipper::Master, name) {
            Some((*name, false))
        } else if is(Klipper::V0_13, name) {
            Some((*name, true))
        } else {
            None
        }
    })
}

/// The worst residual vibration over ±20 % of f at ζ (%).
fn worst_v_pct(imp: &[Impulse], f: f64, z: f64) -> f64 {
    (0..=40)
        .map(|k| residual_vibration(imp, f * (0.8 + 0.01 * k as f64), z))
        .fold(0.0, f64::max)
        * 100.0
}

/// The refusal: `target` cannot express `s`; the family of `table` nearest
/// in worst residual over ±20 % of f, and what it costs.
fn nearest(
    target: &str,
    table: &[(&'static str, &'static str)],
    s: &Shaper,
    why: &str,
) -> ExportError {
    let want = worst_v_pct(s.impulses, s.freq_hz, s.damping_ratio);
    let best = table
        .iter()
        .filter_map(|(name, kind)| {
            let imp = kind_of(kind)?.design(s.freq_hz, s.damping_ratio).ok()?;
            Some((
                *name,
                *kind,
                worst_v_pct(&imp, s.freq_hz, s.damping_ratio),
                duration_s(&imp),
            ))
        })
        .min_by(|a, b| (a.2 - want).abs().total_cmp(&(b.2 - want).abs()));
    let offer = match best {
        Some((name, kind, v, d)) => {
            let dd = 1e3 * (d - duration_s(s.impulses));
            format!(
                "; the nearest it can is {name} (beamlab's {}) at {:.2} Hz, ζ {:.3}: worst residual over ±20 % of f {v:.2} % against {want:.2} % ({:+.2} points), {:.1} ms {}",
                kind.replace(":3", " of order 3"),
                s.freq_hz,
                s.damping_ratio,
                v - want,
                dd.abs(),
                if dd < 0.0 { "shorter" } else { "longer" }
            )
        }
        None => String::new(),
    };
    ExportError::Inexpressible(format!(
        "{target} cannot express the {} shaper ({why}){offer}",
        s.kind
    ))
}

/// A number as a configuration file holds it: ten decimals, trailing
/// zeros dropped (38.4, not 38.400000000000006; an impulse's time to
/// 1e-10 s).
fn num(v: f64) -> String {
    let s = format!("{v:.10}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// The shaper as RepRapFirmware's M593 takes it: its family by name
/// (within its F and S ranges), else its impulses as the custom shaper
/// (H the running sums of the amplitudes before the last, T the times
/// between impulses), with F and S where they are in range (the custom
/// shaper's timing is its T; F and S only fill in what T leaves out).
fn rrf(s: &Shaper) -> Result<String, ExportError> {
    let (f, z) = (num(s.freq_hz), num(s.damping_ratio));
    let (lowest, duet2, highest) = RRF_FREQ_HZ;
    let f_ok = (lowest..=highest).contains(&s.freq_hz);
    let z_ok = (0.0..=RRF_MAX_DAMPING).contains(&s.damping_ratio);
    let mut said = String::new();
    if f_ok && s.freq_hz < duet2 {
        said +=
            &format!("; below {duet2:.2} Hz: a Duet 3 takes it, a Duet 2 or Maestro does not\n");
    }
    if f_ok
        && z_ok
        && let Some(family) = family_of(&RRF, s)
    {
        return Ok(format!("{said}M593 P\"{family}\" F{f} S{z}\n"));
    }
    let n = s.impulses.len();
    if !(2..=RRF_MAX_IMPULSES).contains(&n) {
        return Err(nearest(
            "RepRapFirmware",
            &RRF,
            s,
            &format!("{n} impulses; its custom shaper takes 2 to {RRF_MAX_IMPULSES}"),
        ));
    }
    let mut fs = String::new();
    if f_ok && z_ok {
        fs = format!(" F{f} S{z}");
    } else {
        said += &format!(
            "; no F or S: RepRapFirmware takes F from {lowest:.2} Hz (a Duet 3; {duet2:.2} Hz on a Duet 2) to {highest:.0} Hz and S up to {RRF_MAX_DAMPING}, not {} Hz and {}; the custom shaper's H and T alone give it, at any frequency\n",
            s.freq_hz, s.damping_ratio
        );
    }
    let mut sum = 0.0;
    let h: Vec<String> = s.impulses[..n - 1]
        .iter()
        .map(|i| {
            sum += i.amplitude;
            num(sum)
        })
        .collect();
    let t: Vec<String> = s
        .impulses
        .windows(2)
        .map(|w| num(w[1].t_s - w[0].t_s))
        .collect();
    Ok(format!(
        "{said}M593 P\"custom\" H{} T{}{fs}\n",
        h.join(":"),
        t.join(":")
    ))
}

/// The shaper in `target`'s words, for the printer axes `axes` ("x", "y"
/// or "xy").
pub fn export(target: Target, s: &Shaper, axes: &str) -> Result<String, ExportError> {
    let (f, z) = (num(s.freq_hz), num(s.damping_ratio));
    let letters: Vec<char> = axes.chars().filter(|c| matches!(c, 'x' | 'y')).collect();
    match target {
        Target::Json => {
            let v = serde_json::json!({
                "kind": s.kind,
                "freq_hz": s.freq_hz,
                "damping_ratio": s.damping_ratio,
                "impulses": s.impulses.iter().map(|i| serde_json::json!({"t_s": i.t_s, "amplitude": i.amplitude})).collect::<Vec<_>>(),
            });
            Ok(serde_json::to_string_pretty(&v).unwrap_or_default() + "\n")
        }
        Target::Klipper => {
            let (family, release_only) = klipper_family(s)
                .ok_or_else(|| nearest("Klipper", &KLIPPER, s, "it has no custom shaper"))?;
            let cap = super::firmware_defs::Klipper::Master.max_damping_ratio(family);
            // the section goes into printer.cfg; the console command only
            // as a comment, since a bare command line in printer.cfg is an
            // option Klipper refuses
            let mut out = String::from(
                "# printer.cfg: this section, in place of any [input_shaper] there; then RESTART\n",
            );
            if release_only {
                out += &format!(
                    "# this is Klipper v0.13.0's {family}; Klipper's git master (a printer installed from git) defines {family} anew and runs a shaper of its own at these settings\n"
                );
            }
            if s.damping_ratio > cap {
                out += &format!(
                    "# Klipper's git master refuses damping_ratio above {cap} for {family} (v0.13.0 takes it)\n"
                );
            }
            out += "[input_shaper]\n";
            let mut cmd = String::from("SET_INPUT_SHAPER");
            for a in &letters {
                out += &format!(
                    "shaper_type_{a}: {family}\nshaper_freq_{a}: {f}\ndamping_ratio_{a}: {z}\n"
                );
                let up = a.to_ascii_uppercase();
                cmd += &format!(
                    " SHAPER_TYPE_{up}={family} SHAPER_FREQ_{up}={f} DAMPING_RATIO_{up}={z}"
                );
            }
            Ok(format!(
                "{out}\n# or, to try it until the next restart, at the console:\n#   {cmd}\n"
            ))
        }
        Target::Rrf => rrf(s),
        Target::Marlin => {
            let code = family_of(&MARLIN, s)
                .ok_or_else(|| nearest("Marlin", &MARLIN, s, "it has no custom shaper"))?;
            let flags: String = letters.iter().map(|c| c.to_ascii_uppercase()).collect();
            let mut out = String::new();
            // the two are different builds of the firmware: say which is
            // which, so the owner sends the one theirs has
            if code == "C1" {
                out += "; Marlin 2.1 built with INPUT_SHAPING (its ZV shaper):\n";
                out += &format!("M593 {flags} F{f} D{z}\n");
                out += "; or, Marlin built with FT_MOTION (fixed-time motion) instead:\n";
            } else {
                out += "; Marlin built with FT_MOTION (fixed-time motion); its INPUT_SHAPING has only ZV:\n";
            }
            let q = if ["C5", "C6", "C7"].contains(&code) {
                format!(" Q{}", num(super::design::EI_VTOL))
            } else {
                String::new()
            };
            out += &format!("M493 S1 {flags} {code} A{f} I{z}{q}\n");
            Ok(out)
        }
    }
}
