//! `[shaper]` resolved: the scene's shaper choice (kind, design frequency
//! and damping or `auto`, modes, axes, rounding, an SI range or payload).

use super::context::Ctx;
use super::error::SceneError;
use super::file::{SceneFile, ShaperFile};
use super::schema::{int_or_default, word_or_default};
use crate::shaping::{ShaperKind, ShaperOptions};

/// Frequency or damping of a shaper: the model's own, or given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AutoOr {
    /// Taken from the model (mode 1 for the scene's drive, per axis).
    Auto,
    /// Given.
    Value(f64),
}

/// Per-axis or common shaping.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ShaperAxes {
    /// One shaper per axis from that axis' frequency.
    #[default]
    PerAxis,
    /// One shaper for both axes (from the X axis' frequency).
    Common,
}

/// The scene's shaper.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaperChoice {
    /// None means unshaped.
    pub kind: Option<ShaperKind>,
    /// Design frequency.
    pub freq: AutoOr,
    /// Design damping.
    pub damping: AutoOr,
    /// Modes to shape (convolved).
    pub modes: usize,
    /// Per axis or common.
    pub axes: ShaperAxes,
    /// Controller period the impulse times are rounded to (s), if any.
    pub rounding_s: Option<f64>,
    /// SI for an uncertain payload: the tip masses [low, high] (kg) the beam
    /// may carry; the shaper covers the frequencies they produce.
    pub tip_mass_range_kg: Option<[f64; 2]>,
    /// The design options the scene gives (or the schema's defaults): what
    /// another kind of the same scene (a compare variant, the shaper panel's
    /// choice) is parsed with.
    pub options: ShaperOptions,
}

impl ShaperChoice {
    /// The shaper's name ("none" for an unshaped command).
    pub fn name(&self) -> String {
        self.kind
            .as_ref()
            .map(|k| k.name())
            .unwrap_or_else(|| "none".into())
    }
}

fn auto_or(
    cx: &Ctx,
    key: &str,
    v: &Option<toml::Value>,
    lo: f64,
    hi: f64,
) -> Result<AutoOr, SceneError> {
    match v {
        None => Ok(AutoOr::Auto),
        Some(toml::Value::String(s)) if s == "auto" => Ok(AutoOr::Auto),
        Some(toml::Value::Float(x)) if x.is_finite() && *x >= lo && *x < hi => {
            Ok(AutoOr::Value(*x))
        }
        Some(toml::Value::Integer(i)) if (*i as f64) >= lo && (*i as f64) < hi => {
            Ok(AutoOr::Value(*i as f64))
        }
        Some(other) => Err(cx.invalid(key, other, format!("\"auto\" or a number in [{lo}, {hi})"))),
    }
}

pub(crate) fn resolve_shaper(cx: &Ctx, f: &SceneFile) -> Result<ShaperChoice, SceneError> {
    let s = &f.shaper;
    let opts = shaper_options(cx, s)?;
    let kind = shaper_kind(cx, s, &opts)?;
    if kind
        .as_ref()
        .is_some_and(|k| !matches!(k, ShaperKind::Custom(_)))
        && (s.times.is_some() || s.amplitudes.is_some())
    {
        return Err(cx.invalid(
            "shaper.times",
            "given",
            "impulse lists only with kind = \"custom\"",
        ));
    }
    let freq = auto_or(cx, "shaper.freq", &s.freq, 1e-6, 1e6)?;
    let damping = auto_or(cx, "shaper.damping", &s.damping, 0.0, 1.0)?;
    let modes = int_or_default("shaper.modes", s.modes);
    if !(1..=int_or_default("beam.modes", f.beam.modes).max(1)).contains(&modes) {
        return Err(cx.invalid("shaper.modes", modes, "an integer from 1 to beam.modes"));
    }
    let axes = match word_or_default("shaper.axes", s.axes.as_deref()) {
        "per-axis" => ShaperAxes::PerAxis,
        "common" => ShaperAxes::Common,
        other => return Err(cx.invalid("shaper.axes", other, "\"per-axis\" or \"common\"")),
    };
    let rounding_s = match s.rounding {
        None => None,
        given => Some(cx.number("shaper.rounding", given)?),
    };
    let tip_mass_range_kg = match s.tip_mass_range.as_deref() {
        None => None,
        Some(_) if !matches!(kind, Some(ShaperKind::Si { .. })) => {
            return Err(cx.invalid(
                "shaper.tip_mass_range",
                "given",
                "a payload range only with kind = \"si\"",
            ));
        }
        Some(_) if s.range.is_some() => {
            return Err(cx.invalid(
                "shaper.tip_mass_range",
                "given with shaper.range",
                "one of the two: the payload range sets the frequency range",
            ));
        }
        Some(_) if freq != AutoOr::Auto => {
            return Err(cx.invalid(
                "shaper.tip_mass_range",
                "given with shaper.freq",
                "shaper.freq = \"auto\": the payload range sets the frequencies",
            ));
        }
        Some([lo, hi]) if lo.is_finite() && hi.is_finite() && *lo >= 0.0 && lo < hi => {
            Some([*lo, *hi])
        }
        Some(other) => {
            return Err(cx.invalid(
                "shaper.tip_mass_range",
                format!("{other:?}"),
                "[low, high] tip masses in kg with 0 ≤ low < high",
            ));
        }
    };
    Ok(ShaperChoice {
        kind,
        freq,
        damping,
        modes: modes as usize,
        axes,
        rounding_s,
        tip_mass_range_kg,
        options: opts,
    })
}

/// The design options: ZVDⁿ's order, EI's and SI's tolerance, SNA's
/// negative impulse (their ranges the schema's) and SI's frequency band.
fn shaper_options(cx: &Ctx, s: &ShaperFile) -> Result<ShaperOptions, SceneError> {
    let order = cx.number("shaper.order", s.order.map(|o| o as f64))?;
    let vtol = cx.number("shaper.tolerance", s.tolerance)?;
    let negative = cx.number("shaper.negative", s.negative)?;
    let si_range = match s.range.as_deref() {
        None => ShaperOptions::default().si_range,
        Some([lo, hi])
            if lo.is_finite() && hi.is_finite() && *lo > 0.0 && lo < hi && *hi <= 10.0 =>
        {
            [*lo, *hi]
        }
        Some(other) => {
            return Err(cx.invalid(
                "shaper.range",
                format!("{other:?}"),
                "[low, high], multiples of the design frequency with 0 < low < high ≤ 10",
            ));
        }
    };
    Ok(ShaperOptions {
        order: order as u32,
        vtol,
        negative,
        si_range,
    })
}

/// The shaper `shaper.kind` names, None for "none"; a custom one from its
/// impulse lists.
fn shaper_kind(
    cx: &Ctx,
    s: &ShaperFile,
    opts: &ShaperOptions,
) -> Result<Option<ShaperKind>, SceneError> {
    let name = word_or_default("shaper.kind", s.kind.as_deref());
    Ok(match name {
        "none" => None,
        "custom" => {
            let times = s.times.clone().ok_or_else(|| {
                cx.invalid(
                    "shaper.times",
                    "missing",
                    "impulse times [0, ...] (s) for a custom shaper",
                )
            })?;
            let amps = s.amplitudes.clone().ok_or_else(|| {
                cx.invalid(
                    "shaper.amplitudes",
                    "missing",
                    "impulse amplitudes summing to 1 for a custom shaper",
                )
            })?;
            let list = crate::shaping::custom(&times, &amps).map_err(|e| match e {
                crate::shaping::ShaperError::Parameter {
                    name,
                    value,
                    allowed,
                } => cx.invalid(&format!("shaper.{name}"), value, allowed),
                other => cx.invalid("shaper.times", "given", other.to_string()),
            })?;
            Some(ShaperKind::Custom(list))
        }
        _ => Some(ShaperKind::parse(name, opts).ok_or_else(|| {
            cx.invalid(
                "shaper.kind",
                name,
                format!("none, {}", ShaperKind::names()),
            )
        })?),
    })
}
