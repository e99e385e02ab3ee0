//! The resonance test's work: a record's spectra, each axis's and their
//! sum's, and the printer firmware's fit on them (`workflow::resonance`,
//! the same as `beamlab tune`), made ready for its panel to draw
//! (`ui::resonance_view`): the firmware's names beside beamlab's, the
//! recommended family first.

use std::path::Path;

use crate::ui::resonance_view::ResonanceView;

/// A text record's spectra and the firmware's fit, for the resonance
/// test's panel (None where the record has none to show); `printer`: a
/// printer firmware's record, whose section opens by itself.
pub fn resonance_view(path: &Path, printer: bool) -> Option<ResonanceView> {
    use crate::ident::psd::resonances;
    use crate::shaping::firmware::{FitOptions, MAX_FREQ_HZ};
    use crate::workflow::resonance::{ResonanceTest, fit, read_resonance_test};
    let ResonanceTest {
        spectra, fitted, ..
    } = read_resonance_test(path, None).ok()?;
    let names = [('x', "x"), ('y', "y"), ('z', "z"), ('a', "x + y + z")];
    let axes = names
        .iter()
        .filter_map(|(c, name)| {
            let s = spectra.axis(*c)?;
            let pts = s
                .freq_hz
                .iter()
                .zip(&s.psd)
                .take_while(|(f, _)| **f <= MAX_FREQ_HZ)
                .map(|(f, p)| [*f, *p])
                .collect();
            Some((name.to_string(), pts))
        })
        .collect();
    let sum = spectra.axis('a')?;
    let mut fits = Vec::new();
    let mut responses = Vec::new();
    let mut recommended = None;
    let mut follows = String::new();
    let options = FitOptions::default();
    if let Ok(t) = fit(&fitted, &options, &path.display().to_string()) {
        follows = t.firmware.follows();
        let mut order: Vec<usize> = (0..t.shapers.len()).collect();
        order.sort_by_key(|&k| k != t.recommended);
        for k in order {
            let s = &t.shapers[k];
            let pts = fitted
                .freq_hz
                .iter()
                .zip(&s.response)
                .map(|(f, v)| [*f, *v])
                .collect();
            // the firmware's name, and beamlab's where it differs (the
            // kind menu says ei2-fit where Klipper's master says 2hump_ei)
            let kind = t.firmware.kind(&s.name).unwrap_or("");
            let name = if kind.is_empty() || kind == s.name {
                s.name.clone()
            } else {
                format!("{} (beamlab's {kind})", s.name)
            };
            if k == t.recommended && !kind.is_empty() {
                recommended = Some((kind.to_string(), s.freq_hz, options.damping_ratio));
            }
            responses.push((format!("{} {:.1} Hz", s.name, s.freq_hz), pts));
            fits.push(format!(
                "{}{name} at {:.1} Hz: vibrations {:.1} %, max_accel {:.0} mm/s²",
                if k == t.recommended {
                    "recommended: "
                } else {
                    ""
                },
                s.freq_hz,
                100.0 * s.vibrations,
                s.suggested_max_accel()
            ));
        }
    } else {
        fits.push("no resonance to fit: the firmware's fit recommends nothing".into());
    }
    Some(ResonanceView {
        axes,
        resonances_hz: resonances(&sum).iter().map(|r| r.0).collect(),
        fits,
        follows,
        responses,
        recommended,
        printer,
    })
}
