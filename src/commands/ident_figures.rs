//! The figures of `identify --plot`: the frequency response (magnitude as a
//! ratio or in dB, phase, and coherence where the record has Welch
//! averages) with its modal fit, or the free decay (with its fit, the
//! decrement's peaks and envelope) over its spectrum with the spectral
//! peaks; the identified modes marked with f and ζ on every frequency axis.
//! And, for `--validate`, the measured deflection against the simulated one.

use beamlab::ident::analysis::{Identification, OutputKind};
use beamlab::plot::{Figure, Marker, Panel, SIDE_PANEL_PX, Series, significant};
use rustfft::num_complex::Complex64;

/// How the frequency-domain panels are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct FigureStyle {
    /// Logarithmic frequency axis.
    pub log_freq: bool,
    /// Magnitude in dB (20 log₁₀) instead of a ratio on a log axis.
    pub db: bool,
}

const MEASURED: [u8; 3] = [40, 90, 200];
const FITTED: [u8; 3] = [200, 60, 40];
const PEAKS: [u8; 3] = [30, 30, 30];
const ENVELOPE: [u8; 3] = [30, 150, 60];

fn series(name: &str, points: Vec<(f64, f64)>, color: [u8; 3], dots: bool) -> Series {
    Series {
        name: name.into(),
        points,
        color,
        dots,
    }
}

/// A marker per identified mode: "f1 2.630 Hz, ζ 0.0080".
fn mode_markers(id: &Identification) -> Vec<Marker> {
    id.modes
        .iter()
        .chain(&id.more_modes)
        .map(|m| Marker {
            x: m.freq_hz,
            label: format!(
                "f{} {} Hz, ζ {}",
                m.mode,
                significant(m.freq_hz, 4),
                significant(m.damping_ratio, 2)
            ),
        })
        .collect()
}

/// The modes in a title: "f1 2.630 Hz ζ 0.0080, f2 …".
fn modes_line(id: &Identification) -> String {
    id.modes
        .iter()
        .map(|m| {
            format!(
                "f{} {} Hz ζ {}",
                m.mode,
                significant(m.freq_hz, 4),
                significant(m.damping_ratio, 2)
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The fit's phase (°) in (−180, 180], the line broken (a NaN) where it
/// wraps, so no vertical stroke joins +180 to −180.
fn wrapped_phase(points: &[(f64, Complex64, Complex64, f64)]) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::with_capacity(points.len());
    for p in points {
        let deg = p.2.arg().to_degrees();
        if let Some(&(_, last)) = out.last()
            && (deg - last).abs() > 180.0
        {
            out.push((p.0, f64::NAN));
        }
        out.push((p.0, deg));
    }
    out
}

/// What the response is per hub acceleration, by the output's kind.
fn response_name(kind: OutputKind) -> (&'static str, &'static str) {
    match kind {
        OutputKind::Strain => ("strain / hub acceleration", "s²/m"),
        _ => ("deflection / hub acceleration", "s²"),
    }
}

/// The figure of the method mode 1's values come from.
pub(crate) fn identification_figure(
    id: &Identification,
    label: &str,
    output_kind: OutputKind,
    style: FigureStyle,
) -> Figure {
    let from_frf = id.modes.first().is_some_and(|m| m.method == "modal-fit");
    match (&id.frf, &id.decay) {
        (Some(_), _) if from_frf || id.decay.is_none() => frf_figure(id, label, output_kind, style),
        _ => decay_figure(id, label, output_kind, style),
    }
}

/// Magnitude, phase and (with Welch averages) coherence of the response.
fn frf_figure(id: &Identification, label: &str, kind: OutputKind, style: FigureStyle) -> Figure {
    let frf = id.frf.as_ref().expect("the caller checked");
    let points = frf.points();
    let (what, unit) = response_name(kind);
    let measured = if frf.frf.input_accel.is_empty() {
        "measured"
    } else {
        "measured, less the cut-off ringing"
    };
    let mag = |h: Complex64| {
        if style.db {
            20.0 * h.norm().max(1e-300).log10()
        } else {
            h.norm()
        }
    };
    // the modes marked on every panel, labelled on the first
    let axis = |p: &mut Panel, labelled: bool| {
        p.log_x = style.log_freq;
        p.markers = mode_markers(id);
        if !labelled {
            p.markers.iter_mut().for_each(|m| m.label.clear());
        }
    };
    let mut magnitude = Panel::new(
        "frequency (Hz)",
        &if style.db {
            format!("|{what}| (dB re 1 {unit})")
        } else {
            format!("|{what}| ({unit})")
        },
        vec![
            series(
                measured,
                points.iter().map(|p| (p.0, mag(p.1))).collect(),
                MEASURED,
                false,
            ),
            series(
                "modal fit",
                points.iter().map(|p| (p.0, mag(p.2))).collect(),
                FITTED,
                false,
            ),
        ],
    );
    magnitude.log_y = !style.db;
    axis(&mut magnitude, true);
    let mut phase = Panel::new(
        "frequency (Hz)",
        "phase (°)",
        vec![
            series(
                measured,
                points
                    .iter()
                    .map(|p| (p.0, p.1.arg().to_degrees()))
                    .collect(),
                MEASURED,
                true,
            ),
            series("modal fit", wrapped_phase(&points), FITTED, false),
        ],
    );
    phase.height_px = SIDE_PANEL_PX;
    axis(&mut phase, false);
    phase.y_step = Some(90.0);
    let mut panels = vec![magnitude, phase];
    if frf.averaged {
        let mut coherence = Panel::new(
            "frequency (Hz)",
            "coherence γ² (Welch, 8 segments)",
            vec![series(
                "",
                points.iter().map(|p| (p.0, p.3)).collect(),
                MEASURED,
                false,
            )],
        );
        coherence.height_px = SIDE_PANEL_PX;
        axis(&mut coherence, false);
        panels.push(coherence);
    }
    Figure {
        title: format!("frequency response: {}; {label}", modes_line(id)),
        panels,
    }
}

/// The free decay with its fit, peaks and envelope, over its spectrum.
fn decay_figure(id: &Identification, label: &str, kind: OutputKind, style: FigureStyle) -> Figure {
    let y_label = match kind {
        OutputKind::Deflection => "deflection (m)",
        OutputKind::Absolute => "deflection, hub subtracted (m)",
        OutputKind::Acceleration => "absolute acceleration (m/s²)",
        OutputKind::Strain => "strain (units of the record)",
    };
    let Some(d) = &id.decay else {
        return Figure {
            title: format!("no free decay and no response to draw; {label}"),
            panels: Vec::new(),
        };
    };
    let mut time = vec![
        series("measured", d.timed(&d.samples), MEASURED, false),
        series("damped-sinusoid fit", d.timed(&d.fit.fitted), FITTED, false),
    ];
    if let Some(dec) = &d.decrement {
        time.push(series("peaks", dec.peaks.clone(), PEAKS, true));
        let (amp, sigma, _) = dec.envelope;
        let envelope = d
            .timed(&d.samples)
            .into_iter()
            .step_by(4)
            .map(|(t, _)| (t, amp * (-sigma * t).exp()))
            .collect();
        time.push(series("decrement envelope", envelope, ENVELOPE, false));
    }
    // the spectrum the modes were detected in (half-Hann, ×2 padded), with
    // its value at each identified mode marked as a peak
    let (freqs, raw) = beamlab::ident::spectrum::decay_spectrum(&d.samples, d.rate_hz, 2);
    // scaled so a steady sine of amplitude A would peak at A (the half-Hann
    // window sums to n/2; one side carries half of it)
    let scale = 4.0 / d.samples.len().max(1) as f64;
    let mags: Vec<f64> = raw.iter().map(|m| m * scale).collect();
    let at = |f: f64| {
        let df = freqs[1] - freqs[0];
        mags[((f / df).round() as usize).min(mags.len() - 1)]
    };
    let spectrum_pts: Vec<(f64, f64)> = freqs
        .iter()
        .copied()
        .zip(mags.iter().copied())
        .skip(1)
        .collect();
    let peaks = id
        .modes
        .iter()
        .chain(&id.more_modes)
        .map(|m| (m.freq_hz, at(m.freq_hz)))
        .collect();
    let unit = y_label
        .rsplit_once('(')
        .map_or("", |(_, u)| u.trim_end_matches(')'));
    let mut spectrum = Panel::new(
        "frequency (Hz)",
        &format!("amplitude spectrum of the decay ({unit})"),
        vec![
            series("spectrum", spectrum_pts, MEASURED, false),
            series("spectral peaks", peaks, PEAKS, true),
        ],
    );
    spectrum.log_y = true;
    spectrum.log_x = style.log_freq;
    spectrum.markers = mode_markers(id);
    spectrum.height_px = 1.4 * SIDE_PANEL_PX;
    Figure {
        title: format!("free decay: {}; {label}", modes_line(id)),
        panels: vec![Panel::new("time (s)", y_label, time), spectrum],
    }
}

/// Measured against simulated deflection, for `--validate --plot`.
pub(crate) fn validation_figure(t: &[f64], measured: &[f64], sim: &[f64], fit_pct: f64) -> Figure {
    let pair = |v: &[f64]| t.iter().copied().zip(v.iter().copied()).collect();
    Figure {
        title: format!("model validation: fit {fit_pct:.1} %"),
        panels: vec![Panel::new(
            "time (s)",
            "deflection (m)",
            vec![
                series("measured", pair(measured), MEASURED, false),
                series("simulated", pair(sim), FITTED, false),
            ],
        )],
    }
}
