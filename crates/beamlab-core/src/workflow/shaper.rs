//! A shaper designed as a caller asks for it, and its settings in a
//! firmware's words: the kind by name with its options, each checked; an
//! SI over one band or two; the impulse times rounded to a controller's
//! period; the report of docs/formats.md. `beamlab shaper`, `--export`
//! everywhere and the Python package's `shaper` and `export` design and
//! write through here.

use super::BadSetting;
use crate::shaping::design::{SI_RANGE, ShaperOptions};
use crate::shaping::export::{Shaper, Target, export};
use crate::shaping::si::{Band, design_si_within, worst_v};
use crate::shaping::{
    EI_VTOL, Impulse, SNA_NEGATIVE, ShaperError, ShaperKind, ZVDN_ORDER, custom, duration_s,
    round_to_period,
};

/// What a caller asks a shaper to be.
#[derive(Debug, Clone, PartialEq)]
pub struct Request {
    /// The kind's name (`ShaperKind::names`, or `custom`).
    pub kind: String,
    /// The design frequency (Hz); not used by custom.
    pub freq_hz: f64,
    /// The design damping ratio.
    pub damping: f64,
    /// ZVDⁿ's order n.
    pub order: u32,
    /// The tolerable vibration of the EI family and of the insensitivity
    /// band (a fraction).
    pub tolerance: f64,
    /// SNA's negative impulse's magnitude.
    pub negative: f64,
    /// SI's range, as multiples of the design frequency.
    pub si_range: Vec<f64>,
    /// SI's second mode (Hz), covered by the same design.
    pub freq2_hz: Option<f64>,
    /// A custom shaper's impulse times (s).
    pub times_s: Vec<f64>,
    /// A custom shaper's amplitudes, summing to 1.
    pub amplitudes: Vec<f64>,
    /// The controller period the impulse times are rounded to (s).
    pub rounding_s: Option<f64>,
    /// The most impulses an SI design may have (a firmware's limit);
    /// None for no limit.
    pub max_impulses: Option<usize>,
}

impl Request {
    /// A shaper of `kind` at `freq_hz` and `damping`, every option at its
    /// default.
    pub fn new(kind: &str, freq_hz: f64, damping: f64) -> Self {
        Self {
            kind: kind.into(),
            freq_hz,
            damping,
            order: ZVDN_ORDER,
            tolerance: EI_VTOL,
            negative: SNA_NEGATIVE,
            si_range: SI_RANGE.to_vec(),
            freq2_hz: None,
            times_s: Vec::new(),
            amplitudes: Vec::new(),
            rounding_s: None,
            max_impulses: None,
        }
    }
}

/// Why a shaper was not designed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DesignError {
    /// A setting that is not allowed.
    #[error(transparent)]
    Setting(#[from] BadSetting),
    /// The design itself refused (a damping ratio out of its range, …).
    #[error(transparent)]
    Design(#[from] ShaperError),
}

/// A designed shaper: its kind, the request it answers, its impulses, and
/// for an SI each band it covers with its worst V there.
#[derive(Debug, Clone, PartialEq)]
pub struct Designed {
    /// The kind's name.
    pub name: String,
    /// The kind.
    pub kind: ShaperKind,
    /// The design frequency (Hz).
    pub freq_hz: f64,
    /// The design damping ratio.
    pub damping: f64,
    /// The tolerance of the insensitivity band (a fraction).
    pub tolerance: f64,
    /// The impulses, in time order.
    pub impulses: Vec<Impulse>,
    /// An SI's bands: from (Hz), to (Hz), worst V over it.
    pub si_bands: Vec<(f64, f64, f64)>,
}

/// The SI band of `range` (multiples of `freq_hz`) around `freq_hz`.
fn si_band(range: [f64; 2], freq_hz: f64, zeta: f64) -> Band {
    Band {
        lo_hz: range[0] * freq_hz,
        hi_hz: range[1] * freq_hz,
        zeta,
    }
}

/// The options a request gives, each checked.
fn options(r: &Request) -> Result<ShaperOptions, BadSetting> {
    let si_range = match r.si_range.as_slice() {
        [lo, hi] if *lo > 0.0 && lo < hi && hi.is_finite() => [*lo, *hi],
        other => {
            return Err(BadSetting::said(
                "range",
                format!("{other:?}: expected LO,HI, multiples of the frequency with 0 < LO < HI"),
            ));
        }
    };
    if !(r.tolerance.is_finite() && r.tolerance > 0.0 && r.tolerance < 1.0) {
        return Err(BadSetting::new(
            "tolerance",
            r.tolerance,
            "expected a tolerable vibration in (0, 1)",
        ));
    }
    Ok(ShaperOptions {
        order: r.order,
        vtol: r.tolerance,
        negative: r.negative,
        si_range,
    })
}

/// The kind a request names (`custom`: from its times and amplitudes,
/// which go with it only).
fn kind_of(r: &Request, opts: &ShaperOptions) -> Result<ShaperKind, DesignError> {
    if r.kind == "custom" {
        return Ok(ShaperKind::Custom(custom(&r.times_s, &r.amplitudes)?));
    }
    if !r.times_s.is_empty() || !r.amplitudes.is_empty() {
        return Err(
            BadSetting::said("times", " and amplitudes go with the custom shaper only").into(),
        );
    }
    ShaperKind::parse(&r.kind, opts).ok_or_else(|| {
        BadSetting::new(
            "kind",
            &r.kind,
            &format!("expected one of {}", ShaperKind::names()),
        )
        .into()
    })
}

/// The shaper `r` asks for, designed.
pub fn design(r: &Request) -> Result<Designed, DesignError> {
    let opts = options(r)?;
    let kind = kind_of(r, &opts)?;
    let (freq, damping) = (r.freq_hz, r.damping);
    // the bands an SI design covers: the frequency's, and freq2's if given
    let mut bands = vec![si_band(opts.si_range, freq, damping)];
    match (r.freq2_hz, &kind) {
        (None, _) => {}
        (Some(f2), ShaperKind::Si { .. }) if f2.is_finite() && f2 > 0.0 => {
            bands.push(si_band(opts.si_range, f2, damping));
        }
        (Some(f2), ShaperKind::Si { .. }) => {
            return Err(BadSetting::new("freq2", f2, "expected a frequency > 0 Hz").into());
        }
        (Some(_), _) => {
            return Err(BadSetting::said("freq2", " goes with the si shaper only").into());
        }
    }
    let si = matches!(kind, ShaperKind::Si { .. });
    let mut impulses = if bands.len() > 1 || (si && r.max_impulses.is_some()) {
        design_si_within(&bands, r.tolerance, r.max_impulses.unwrap_or(usize::MAX))?
    } else {
        kind.design(freq, damping)?
    };
    if let Some(p) = r.rounding_s {
        impulses = round_to_period(&impulses, p)?;
    }
    let si_bands = if matches!(kind, ShaperKind::Si { .. }) {
        bands
            .iter()
            .map(|b| {
                (
                    b.lo_hz,
                    b.hi_hz,
                    worst_v(&impulses, b.lo_hz, b.hi_hz, b.zeta),
                )
            })
            .collect()
    } else {
        Vec::new()
    };
    Ok(Designed {
        name: kind.name(),
        kind,
        freq_hz: freq,
        damping,
        tolerance: r.tolerance,
        impulses,
        si_bands,
    })
}

/// The shaper of `kind` for an identified mode at `freq_hz` and
/// `damping_ratio`, every option at its default: designed at the mode's
/// damping, or at ζ = 0 for the kinds designed undamped only
/// (`ShaperKind::design_zeta`).
pub fn design_for_mode(
    kind: &str,
    freq_hz: f64,
    damping_ratio: f64,
) -> Result<Designed, DesignError> {
    design(&mode_request(kind, freq_hz, damping_ratio)?)
}

/// The request `design_for_mode` designs: every option at its default,
/// the damping the kind is designed at for the mode's (for
/// `design_within` a firmware's limits).
pub fn mode_request(kind: &str, freq_hz: f64, damping_ratio: f64) -> Result<Request, DesignError> {
    let mut r = Request::new(kind, freq_hz, damping_ratio);
    let k = kind_of(&r, &options(&r)?)?;
    r.damping = k.design_zeta(damping_ratio);
    Ok(r)
}

impl Designed {
    /// The report `beamlab shaper --json` prints (docs/formats.md): the
    /// shaper's JSON, and an SI's range and worst V, and its bands where
    /// it covers two.
    pub fn json(&self) -> serde_json::Value {
        let mut out = crate::shaping::report::shaper_json(
            &self.name,
            &self.impulses,
            self.freq_hz,
            self.damping,
            self.tolerance,
        );
        if let Some(&(lo, hi, _)) = self.si_bands.first() {
            out["range_hz"] = serde_json::json!([lo, hi]);
            let worst = self.si_bands.iter().map(|b| b.2).fold(0.0, f64::max);
            out["worst_v_in_range"] = serde_json::json!(worst);
        }
        if self.si_bands.len() > 1 {
            out["bands"] = self
                .si_bands
                .iter()
                .map(|&(lo, hi, w)| serde_json::json!({"range_hz": [lo, hi], "worst_v": w}))
                .collect();
        }
        out
    }
}

/// A shaper designed within what a firmware runs, and what the limit
/// cost against the design without it, in words.
#[derive(Debug, Clone, PartialEq)]
pub struct WithinFirmware {
    /// The design the firmware can run.
    pub designed: Designed,
    /// What the firmware's limit cost, where it bound: the impulses, the
    /// worst residual over the band in points, and the delay in ms.
    pub limit: Option<String>,
}

/// The shaper `r` asks for, designed within what the firmware `target`
/// runs (`Target::NAMES`): an SI with more impulses than RepRapFirmware's
/// custom shaper takes is designed again with at most that many, and the
/// cost against the unlimited design said. Other kinds are designed as
/// asked (a named family, or refused with the nearest one, on export).
pub fn design_within(r: &Request, target: &str) -> Result<WithinFirmware, DesignError> {
    use crate::shaping::export::RRF_MAX_IMPULSES;
    let free = design(r)?;
    let bound = Target::parse(target) == Some(Target::Rrf)
        && matches!(free.kind, ShaperKind::Si { .. })
        && free.impulses.len() > RRF_MAX_IMPULSES;
    if !bound {
        return Ok(WithinFirmware {
            designed: free,
            limit: None,
        });
    }
    let limited = design(&Request {
        max_impulses: Some(RRF_MAX_IMPULSES),
        ..r.clone()
    })?;
    let worst = |d: &Designed| 100.0 * d.si_bands.iter().map(|b| b.2).fold(0.0, f64::max);
    let (lo, hi) = (
        free.si_bands.first().map_or(0.0, |b| b.0),
        free.si_bands.last().map_or(0.0, |b| b.1),
    );
    let dt_ms = 1e3 * (duration_s(&limited.impulses) - duration_s(&free.impulses));
    // the cost in points, no "−0.00" where the two are equal to the digit
    let points = match worst(&limited) - worst(&free) {
        d if d.abs() < 0.005 => 0.0,
        d => d,
    };
    let limit = format!(
        "RepRapFirmware runs at most {RRF_MAX_IMPULSES} impulses: this SI has {} where beamlab's own has {}; worst residual over {lo:.2}–{hi:.2} Hz {:.2} % against {:.2} % ({:+.2} points), {:.1} ms {}",
        limited.impulses.len(),
        free.impulses.len(),
        worst(&limited),
        worst(&free),
        points,
        dt_ms.abs(),
        if dt_ms < 0.0 { "shorter" } else { "longer" }
    );
    Ok(WithinFirmware {
        designed: limited,
        limit: Some(limit),
    })
}

/// The printer axes an export is for: `x`, `y` or `xy`.
pub const EXPORT_AXES: [&str; 3] = ["x", "y", "xy"];

/// The printer axis an export is for without one given.
pub const DEFAULT_EXPORT_AXIS: &str = "x";

/// The text a firmware (`target`: `Target::NAMES`) takes for these
/// impulses of a `kind` designed at `freq_hz` and `damping_ratio`, for
/// the printer axes `for_axis`.
pub fn export_text(
    target: &str,
    kind: &str,
    freq_hz: f64,
    damping_ratio: f64,
    impulses: &[Impulse],
    for_axis: &str,
) -> Result<String, BadSetting> {
    let t = Target::parse(target)
        .ok_or_else(|| BadSetting::new("export", target, &format!("expected {}", Target::NAMES)))?;
    if !EXPORT_AXES.contains(&for_axis) {
        return Err(BadSetting::new("for_axis", for_axis, "expected x, y or xy"));
    }
    let s = Shaper {
        kind,
        freq_hz,
        damping_ratio,
        impulses,
    };
    export(t, &s, for_axis).map_err(|e| BadSetting::new("export", target, &e.to_string()))
}
