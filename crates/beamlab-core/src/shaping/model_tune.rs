//! beamlab's own shaper choice on a resonance test (`tune --method
//! model`), beside the firmware's: the modes identified from the spectrum,
//! then every shaper beamlab can make for them ranked by what it leaves.
//!
//! - **Modes**: the spectrum again, as one periodogram of the whole
//!   record (`AxesSpectra::whole_sum`), over the drive's own density (f²:
//!   the test's acceleration grows with f), its
//!   resonances (`ident::psd::resonances`), each mode's f at the peak
//!   (refined by a parabola through the three bins) and ζ from the
//!   half-power width, ζ = (f₊ − f₋) / 2f; the natural frequency is the
//!   peak's over where a transmissibility peaks,
//!   r = √(√(1 + 8ζ²) − 1) / 2ζ. Each f is uncertain by a bin's width, or
//!   5 %, whichever is larger.
//! - **Candidates**: every kind beamlab has (ZV to ZVDⁿ, MZV, the EI
//!   family closed-form and fitted, UMZV, SNA) designed at mode 1 (the
//!   strongest); SI
//!   over mode 1's uncertainty; with two modes, the convolution of a
//!   shaper per mode and an SI design covering both bands; and the
//!   firmware's own fits, each family at its fitted frequency.
//! - **Measures**: the firmware's remaining vibration on the measured
//!   spectrum; the worst residual over the modes' uncertainty box (each
//!   mode's f ± its uncertainty, ζ × [0.5, 1.5]); the firmware's smoothing
//!   and max_accel; the duration.
//! - **Choice**: among those whose box residual stays under 5 %, the least
//!   smoothing; if none does, the least box residual.

use super::analysis::{residual_vibration, smoothing};
use super::design::{ShaperKind, ShaperOptions};
use super::firmware::{
    SCV_MM_S, SMOOTHING_ACCEL_MM_S2, TEST_DAMPING_RATIOS, Tuned, design as firmware_design,
    max_accel, vibrations,
};
use super::impulse::Impulse;
use super::ops::{convolve, duration_s};
use super::si::{Band, design_si_bands};
use crate::ident::psd::{AxesSpectra, Spectrum, resonances};

/// A shaper's worst residual over the uncertainty box must stay under this.
pub const BOX_VTOL: f64 = 0.05;

/// The smallest relative uncertainty of an identified frequency.
pub const MIN_FREQ_UNCERTAINTY: f64 = 0.05;

/// A mode identified from the spectrum.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SpectrumMode {
    /// Natural frequency (Hz).
    pub freq_hz: f64,
    /// Damping ratio, from the half-power width.
    pub damping_ratio: f64,
    /// Relative uncertainty of the frequency.
    pub freq_uncertainty: f64,
}

impl SpectrumMode {
    /// The mode as reports list it, numbered `number` (from 1): its
    /// frequency, that frequency's uncertainty and its damping, with
    /// where they come from.
    pub fn describe(&self, number: usize) -> String {
        format!(
            "mode {number}  {:.2} Hz ± {:.0} %   ζ = {:.3}   (the spectrum's peak, its half-power width)",
            self.freq_hz,
            100.0 * self.freq_uncertainty,
            self.damping_ratio
        )
    }
}

/// One candidate, measured.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Candidate {
    /// What it is ("mzv", "si", "mzv ⊗ zv", "si (2 bands)").
    pub name: String,
    /// Its design frequency (Hz) (mode 1's; a convolution's first).
    pub freq_hz: f64,
    /// Its design damping ratio.
    pub damping_ratio: f64,
    /// The firmware's remaining vibration on the measured spectrum.
    pub vibrations: f64,
    /// The worst residual over the modes' uncertainty box.
    pub box_residual: f64,
    /// The firmware's smoothing (mm).
    pub smoothing: f64,
    /// The firmware's max_accel (mm/s²).
    pub max_accel: f64,
    /// Duration (s).
    pub duration_s: f64,
    /// The impulses.
    #[serde(skip)]
    pub impulses: Vec<Impulse>,
}

/// The modes of a normalised spectrum: its resonances, each f refined by
/// a parabola, ζ from the half-power width.
pub fn modes_of(s: &Spectrum) -> Vec<SpectrumMode> {
    let df = match s.freq_hz.as_slice() {
        [a, b, ..] => b - a,
        _ => 1.0,
    };
    resonances(s)
        .into_iter()
        .filter_map(|(f, p)| {
            let k = s.freq_hz.iter().position(|x| *x == f)?;
            let (a, b, c) = (s.psd[k - 1], s.psd[k], s.psd[k + 1]);
            let shift = 0.5 * (a - c) / (a - 2.0 * b + c);
            let f0 = f + shift.clamp(-0.5, 0.5) * df;
            // where the density crosses half the peak, either side
            let cross = |dir: isize| -> Option<f64> {
                let mut j = k as isize;
                loop {
                    let next = j + dir;
                    if next < 0 || next as usize >= s.psd.len() {
                        return None;
                    }
                    let (pj, pn) = (s.psd[j as usize], s.psd[next as usize]);
                    if pn <= 0.5 * p {
                        let u = (pj - 0.5 * p) / (pj - pn);
                        return Some(s.freq_hz[j as usize] + dir as f64 * u * df);
                    }
                    j = next;
                }
            };
            let (lo, hi) = (cross(-1)?, cross(1)?);
            let z = ((hi - lo) / (2.0 * f0)).clamp(0.005, 0.5);
            // a transmissibility peaks a little under the natural frequency
            let r_peak = ((1.0 + 8.0 * z * z).sqrt() - 1.0).sqrt() / (2.0 * z);
            Some(SpectrumMode {
                freq_hz: f0 / r_peak,
                damping_ratio: z,
                freq_uncertainty: (df / f0).max(MIN_FREQ_UNCERTAINTY),
            })
        })
        .collect()
}

/// The worst residual of `imp` over the modes' box.
pub fn box_residual(imp: &[Impulse], modes: &[SpectrumMode]) -> f64 {
    let mut worst = 0.0f64;
    for m in modes {
        for i in 0..=20 {
            let f = m.freq_hz * (1.0 + m.freq_uncertainty * (i as f64 / 10.0 - 1.0));
            for z in [0.5, 1.0, 1.5] {
                worst = worst.max(residual_vibration(imp, f, m.damping_ratio * z));
            }
        }
    }
    worst
}

/// A candidate measured on the spectrum and the box.
fn measured(
    name: String,
    f: f64,
    z: f64,
    imp: Vec<Impulse>,
    s: &Spectrum,
    modes: &[SpectrumMode],
) -> Candidate {
    Candidate {
        name,
        freq_hz: f,
        damping_ratio: z,
        vibrations: vibrations(&imp, s, &TEST_DAMPING_RATIOS),
        box_residual: box_residual(&imp, modes),
        smoothing: smoothing(&imp, SMOOTHING_ACCEL_MM_S2, SCV_MM_S),
        max_accel: max_accel(&imp, SCV_MM_S),
        duration_s: duration_s(&imp),
        impulses: imp,
    }
}

/// Whether a kind of beamlab's is tried on its own at mode 1: every kind
/// but none, custom and SI (which gets the identification's band).
fn tried(kind: &str) -> bool {
    !matches!(kind, "none" | "custom" | "si")
}

/// Every candidate beamlab makes for `modes` (strongest first) on the
/// normalised spectrum `s`, ranked: the choice first.
pub fn candidates(s: &Spectrum, modes: &[SpectrumMode]) -> Vec<Candidate> {
    let Some(m1) = modes.first() else {
        return Vec::new();
    };
    let opts = ShaperOptions::default();
    let design = |kind: &str, m: &SpectrumMode| {
        let k = ShaperKind::parse(kind, &opts)?;
        k.design(m.freq_hz, k.design_zeta(m.damping_ratio)).ok()
    };
    let band = |m: &SpectrumMode| Band {
        lo_hz: m.freq_hz * (1.0 - m.freq_uncertainty),
        hi_hz: m.freq_hz * (1.0 + m.freq_uncertainty),
        zeta: m.damping_ratio,
    };
    let mut out = Vec::new();
    for kind in super::design::SHAPER_KINDS
        .iter()
        .copied()
        .filter(|k| tried(k))
    {
        if let Some(imp) = design(kind, m1) {
            out.push(measured(
                kind.into(),
                m1.freq_hz,
                m1.damping_ratio,
                imp,
                s,
                modes,
            ));
        }
    }
    if let Ok(imp) = design_si_bands(&[band(m1)], BOX_VTOL) {
        out.push(measured(
            "si".into(),
            m1.freq_hz,
            m1.damping_ratio,
            imp,
            s,
            modes,
        ));
    }
    if let Some(m2) = modes.get(1) {
        for a in ["zv", "mzv", "ei"] {
            for b in ["zv", "mzv"] {
                if let (Some(x), Some(y)) = (design(a, m1), design(b, m2)) {
                    let name = format!("{a} ⊗ {b} ({:.1} and {:.1} Hz)", m1.freq_hz, m2.freq_hz);
                    out.push(measured(
                        name,
                        m1.freq_hz,
                        m1.damping_ratio,
                        convolve(&x, &y),
                        s,
                        modes,
                    ));
                }
            }
        }
        if let Ok(imp) = design_si_bands(&[band(m1), band(m2)], BOX_VTOL) {
            let name = format!(
                "si over both bands ({:.1} and {:.1} Hz)",
                m1.freq_hz, m2.freq_hz
            );
            out.push(measured(name, m1.freq_hz, m1.damping_ratio, imp, s, modes));
        }
    }
    rank(&mut out);
    out
}

/// Ranks candidates: those whose box residual stays under [`BOX_VTOL`] by
/// smoothing, then the rest by box residual.
fn rank(out: &mut [Candidate]) {
    out.sort_by(|a, b| {
        let (ra, rb) = (a.box_residual <= BOX_VTOL, b.box_residual <= BOX_VTOL);
        rb.cmp(&ra).then_with(|| {
            if ra {
                a.smoothing.total_cmp(&b.smoothing)
            } else {
                a.box_residual.total_cmp(&b.box_residual)
            }
        })
    });
}

/// The toolhead's response over the drive's, from a raw density: the
/// firmware's test drives an acceleration proportional to the frequency
/// (`accel_per_hz`), so the drive's density grows as f², and the raw
/// density over f² is the transmissibility |T(f)|² up to a constant (bins
/// below 5 Hz, under the test's sweep, left out).
fn over_drive(s: &Spectrum, undo_normalisation: bool) -> Spectrum {
    let mut out = Spectrum {
        freq_hz: Vec::new(),
        psd: Vec::new(),
    };
    for (f, p) in s.freq_hz.iter().zip(&s.psd) {
        if *f >= 5.0 {
            let raw = if undo_normalisation {
                p * (f + 0.1)
            } else {
                *p
            };
            out.freq_hz.push(*f);
            out.psd.push(raw / (f * f));
        }
    }
    out
}

/// The modes of a resonance test's spectra: from the response over the
/// drive (`over_drive`), on the finer spectrum where the record gave one.
pub fn test_modes(spectra: &AxesSpectra) -> Vec<SpectrumMode> {
    let response = match spectra.whole_sum() {
        Some(whole) => over_drive(&whole, false),
        None => over_drive(&spectra.normalised_sum(), true),
    };
    modes_of(&response)
}

/// The modes and ranked candidates of a resonance test's spectra: the
/// modes as `test_modes` finds them.
pub fn tune_model(
    spectra: &AxesSpectra,
    firmware: Option<&Tuned>,
    damping_ratio: f64,
) -> (Vec<SpectrumMode>, Vec<Candidate>) {
    let s = spectra.normalised_sum();
    let modes = test_modes(spectra);
    let mut c = candidates(&s, &modes);
    // the firmware's own fits, each family at its fitted frequency: the
    // choice is never worse than the firmware's on beamlab's measures
    let version = firmware.map(|t| t.firmware).unwrap_or_default();
    for f in firmware.map_or(&[][..], |t| &t.shapers[..]) {
        let Some((_, imp)) = firmware_design(version, &f.name, f.freq_hz, damping_ratio) else {
            continue;
        };
        let name = format!("{} at the firmware's {:.1} Hz", f.name, f.freq_hz);
        c.push(measured(name, f.freq_hz, damping_ratio, imp, &s, &modes));
    }
    rank(&mut c);
    (modes, c)
}
