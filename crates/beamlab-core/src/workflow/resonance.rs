//! A printer's resonance test, as one use case: the file read (the
//! firmware's own spectrum CSV, or a raw accelerometer record, told apart
//! here), its spectra, and the shaper fit the firmware's script makes of
//! them (`shaping::firmware`), with the JSON `beamlab psd` and `beamlab
//! tune` print. The command line, the sandbox's resonance view and the
//! Python package's `psd` and `tune` all read and fit through here.

use std::io::Read as _;
use std::path::Path;

use super::identify::Measured;
use crate::ident::IdentError;
use crate::ident::analysis::OutputKind;
use crate::ident::psd::{
    AxesSpectra, Spectrum, normalise_to_frequency, resonance_spectra_at, resonances,
};
use crate::ident::spectrum_csv::read_spectrum_csv;
use crate::shaping::firmware::{FitOptions, Tuned, tune_records};
use crate::shaping::model_tune::SpectrumMode;

/// A resonance test read: its spectra, and the one the firmware fits (the
/// sum over the axes, normalised to the frequency).
#[derive(Debug, Clone)]
pub struct ResonanceTest {
    /// Every axis's power spectral density ((mm/s²)²/Hz), and their sum.
    pub spectra: AxesSpectra,
    /// The spectrum the firmware fits.
    pub fitted: Spectrum,
    /// What the file was: "a raw accelerometer record" or "the firmware's
    /// spectrum CSV".
    pub source: &'static str,
}

/// Why a resonance test cannot be fitted.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum TuneError {
    /// No peak in the spectrum to fit.
    #[error(
        "{0}: no resonance to fit: the spectrum has no peak that falls to half within ±25 % of its frequency (a sweep that never reached a resonance, or only noise); nothing is recommended"
    )]
    NoResonance(String),
    /// Nothing above the spectrum's floor.
    #[error(
        "{0}: no shaper can be fitted: the spectrum holds no vibration above its own floor (a sweep that never reached a resonance, or only noise); nothing is recommended"
    )]
    NoVibration(String),
}

/// Reads the resonance test at `path`: the firmware's spectrum CSV, known
/// by its header, or a raw record (timed at `rate_hz` where its file
/// states no rate for its sample counter).
pub fn read_resonance_test(path: &Path, rate_hz: Option<f64>) -> Result<ResonanceTest, IdentError> {
    let shown = path.display().to_string();
    let cannot = |e: std::io::Error| IdentError::Record(format!("{shown}: cannot read: {e}"));
    crate::ident::open::check_file(path)?;
    let mut head = Vec::with_capacity(4096);
    std::fs::File::open(path)
        .map_err(cannot)?
        .take(4096)
        .read_to_end(&mut head)
        .map_err(cannot)?;
    if super::input::kind_of_head(false, &head) == super::input::InputKind::Spectrum {
        let text = std::fs::read_to_string(path).map_err(cannot)?;
        let file = read_spectrum_csv(&text, &shown)?;
        let mut fitted = Spectrum {
            freq_hz: file.spectra.freq_hz.clone(),
            psd: file.sum.clone(),
        };
        if !file.normalised {
            normalise_to_frequency(&mut fitted);
        }
        return Ok(ResonanceTest {
            spectra: file.spectra,
            fitted,
            source: "the firmware's spectrum CSV",
        });
    }
    let reader = std::io::BufReader::new(std::fs::File::open(path).map_err(cannot)?);
    let spectra = resonance_spectra_at(reader, &shown, rate_hz)?;
    Ok(ResonanceTest {
        fitted: spectra.normalised_sum(),
        spectra,
        source: "a raw accelerometer record",
    })
}

/// The band (Hz) a record sweeps, if it is a resonance test: an
/// accelerometer's record with no hub column whose dominant frequency
/// rises through a wide band (`ident::sweep::swept_band`). (With a hub
/// column, a sweep is identified from its frequency response instead.)
pub fn swept_band(m: &Measured) -> Option<(f64, f64)> {
    if m.input.is_some() || m.output_kind != OutputKind::Acceleration {
        return None;
    }
    crate::ident::sweep::swept_band(&m.output, m.rate_hz)
}

/// What a resonance test is, in words: its source, the band a raw
/// record's shaking sweeps, and that it is no free decay ("a resonance
/// test (a raw accelerometer record, its shaking sweeping 8–97 Hz), not
/// a free decay"), as `beamlab identify` and Python's `identify_file` say
/// it.
pub fn what_test(t: &ResonanceTest, band_hz: Option<(f64, f64)>) -> String {
    let swept = band_hz.map_or(String::new(), |(lo, hi)| {
        format!(", its shaking sweeping {lo:.0}–{hi:.0} Hz")
    });
    format!("a resonance test ({}{swept}), not a free decay", t.source)
}

/// A resonance test's modes as `beamlab tune` finds them: each peak of
/// the response over the drive, ζ from its half-power width.
pub fn test_modes(t: &ResonanceTest) -> Vec<SpectrumMode> {
    crate::shaping::model_tune::test_modes(&t.spectra)
}

/// The JSON `beamlab identify --json` prints for a resonance test
/// (docs/formats.md): what it is, the band it sweeps (a raw record's), and
/// its modes.
pub fn test_json(t: &ResonanceTest, band_hz: Option<(f64, f64)>) -> serde_json::Value {
    serde_json::json!({
        "resonance_test": {
            "source": t.source,
            "swept_hz": band_hz.map(|(lo, hi)| [lo, hi]),
            "modes": test_modes(t),
        }
    })
}

/// The firmware's fit of every family `o` asks for on a test's `fitted`
/// spectrum (`ResonanceTest::fitted`) read from the file shown as
/// `shown`, and the one it recommends.
pub fn fit(fitted: &Spectrum, o: &FitOptions, shown: &str) -> Result<Tuned, TuneError> {
    fit_tests(std::slice::from_ref(fitted), o, &[shown.to_string()])
}

/// The firmware's fit on several resonance tests of one axis, combined as
/// the version followed combines them (`shaping::firmware::tune_records`);
/// `shown` names each test's file.
pub fn fit_tests(
    fitted: &[Spectrum],
    o: &FitOptions,
    shown: &[String],
) -> Result<Tuned, TuneError> {
    let all = shown.join(", ");
    for (s, name) in fitted.iter().zip(shown) {
        if resonances(s).is_empty() {
            return Err(TuneError::NoResonance(name.clone()));
        }
    }
    tune_records(fitted, o).ok_or(TuneError::NoVibration(all))
}

/// The JSON `beamlab tune --json` prints (docs/formats.md): the method,
/// the release followed, the recommendation and every family's fit.
pub fn tune_json(t: &Tuned) -> serde_json::Value {
    let picked = &t.shapers[t.recommended];
    serde_json::json!({
        "method": "firmware",
        "follows": t.firmware.follows(),
        "recommended": { "name": picked.name, "freq_hz": picked.freq_hz },
        "shapers": t.shapers,
    })
}

/// An axis's name in tables, legends and JSON: `psd_x`, `psd_y`, `psd_z`,
/// and `psd_xyz` for the sum (`'a'`).
pub fn axis_name(axis: char) -> &'static str {
    match axis {
        'x' => "psd_x",
        'y' => "psd_y",
        'z' => "psd_z",
        _ => "psd_xyz",
    }
}

/// The JSON `beamlab psd --json` prints for the axes `shown`: each one's
/// resonances (Hz), bins (Hz) and density ((mm/s²)²/Hz).
pub fn psd_json(shown: &[(char, Spectrum)]) -> serde_json::Value {
    shown
        .iter()
        .map(|(c, s)| {
            (
                axis_name(*c).to_string(),
                serde_json::json!({
                    "resonances_hz": resonances(s).iter().map(|p| p.0).collect::<Vec<_>>(),
                    "freq_hz": s.freq_hz,
                    "psd": s.psd,
                }),
            )
        })
        .collect::<serde_json::Map<_, _>>()
        .into()
}
