//! The figures of `psd` and `tune`: a resonance test's spectra per axis
//! as the firmware's users know them (linear density against frequency to
//! 200 Hz, each peak's frequency marked), and for `tune` each fitted
//! shaper's response over the fitted spectrum, the recommended one in
//! black. `--max-psd` fixes the density axis, so that a before and an
//! after share one scale.

use beamlab::ident::psd::{AxesSpectra, Spectrum};
use beamlab::plot::{Figure, Marker, Panel, SIDE_PANEL_PX, Series};
use beamlab::shaping::firmware::{MAX_FREQ_HZ, Tuned};

use beamlab::ident::psd::resonances;

/// Each axis's colour, and the sum's.
fn colour(axis: char) -> [u8; 3] {
    match axis {
        'x' => [200, 60, 40],
        'y' => [40, 150, 60],
        'z' => [40, 90, 200],
        _ => [120, 60, 160],
    }
}

/// A spectrum's points up to 200 Hz, each at most `max` (the fixed scale's
/// top) where one is given.
fn points(s: &Spectrum, max: Option<f64>) -> Vec<(f64, f64)> {
    s.freq_hz
        .iter()
        .zip(&s.psd)
        .take_while(|(f, _)| **f <= MAX_FREQ_HZ)
        .map(|(f, p)| (*f, max.map_or(*p, |m| p.min(m))))
        .collect()
}

/// The density panel: the spectra, the peaks of the last one marked.
fn density_panel(shown: &[(char, Spectrum)], max_psd: Option<f64>, y_label: &str) -> Panel {
    let series = shown
        .iter()
        .map(|(c, s)| Series {
            name: match c {
                'x' | 'y' | 'z' => format!("{c}"),
                _ => "x + y + z".into(),
            },
            points: points(s, max_psd),
            color: colour(*c),
            dots: false,
        })
        .collect();
    let mut p = Panel::new("f (Hz)", y_label, series);
    if let Some((_, s)) = shown.last() {
        p.markers = resonances(s)
            .iter()
            .map(|(f, _)| Marker {
                x: *f,
                label: format!("{f:.1} Hz"),
            })
            .collect();
    }
    p.y_fixed = max_psd.map(|m| (0.0, m));
    p
}

/// `psd --png/--svg`: the spectra asked for.
pub(crate) fn psd_figure(shown: &[(char, Spectrum)], file: &str, max_psd: Option<f64>) -> Figure {
    Figure {
        title: format!("power spectral density of {file}; Welch, Kaiser β = 6, 0.5 s segments"),
        panels: vec![density_panel(shown, max_psd, "PSD ((mm/s²)²/Hz)")],
    }
}

/// `tune --png/--svg`: the spectra, then the fitted spectrum with every
/// family's response (the recommended one in black).
pub(crate) fn tune_figure(
    spectra: &AxesSpectra,
    fitted: &Spectrum,
    t: &Tuned,
    file: &str,
    max_psd: Option<f64>,
) -> Figure {
    let shown: Vec<(char, Spectrum)> = ['x', 'y', 'z', 'a']
        .into_iter()
        .filter_map(|c| spectra.axis(c).map(|s| (c, s)))
        .collect();
    let picked = &t.shapers[t.recommended];
    const LIGHT: [[u8; 3]; 5] = [
        [230, 140, 60],
        [60, 170, 200],
        [170, 120, 200],
        [120, 180, 90],
        [200, 120, 150],
    ];
    let responses: Vec<Series> = t
        .shapers
        .iter()
        .enumerate()
        .map(|(k, s)| Series {
            name: format!(
                "{} {:.1} Hz: vibrations {:.1} %, max_accel {:.0} mm/s²{}",
                s.name,
                s.freq_hz,
                100.0 * s.vibrations,
                s.suggested_max_accel(),
                if k == t.recommended {
                    " (recommended)"
                } else {
                    ""
                }
            ),
            points: fitted
                .freq_hz
                .iter()
                .zip(&s.response)
                .map(|(f, v)| (*f, *v))
                .collect(),
            color: if k == t.recommended {
                [20, 20, 20]
            } else {
                LIGHT[k % LIGHT.len()]
            },
            dots: false,
        })
        .collect();
    let mut response = Panel::new(
        "f (Hz)",
        "shaper response, worst over ζ 0.075–0.15 (1)",
        responses,
    );
    response.height_px = SIDE_PANEL_PX + 80.0;
    response.y_fixed = Some((0.0, 1.0));
    Figure {
        title: format!(
            "{file}; the firmware's fit ({}): {} at {:.1} Hz",
            t.firmware.follows(),
            picked.name,
            picked.freq_hz
        ),
        panels: vec![
            density_panel(&shown, max_psd, "PSD ((mm/s²)²/Hz)"),
            response,
        ],
    }
}
