//! The serde mirror of a scene file: every key that may appear, nothing more.
//!
//! Enumerations stay strings here so that `resolve` can say which words are
//! allowed; numbers are typed, so a string where a number belongs is a parse
//! error with its line and column.

use serde::Deserialize;

use super::error::SceneError;
use super::locate::line_column;

/// A whole scene file.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Display name.
    pub name: Option<String>,
    /// What the scene shows.
    pub description: Option<String>,
    /// `[beam]`
    #[serde(default)]
    pub beam: BeamFile,
    /// `[hub]`
    #[serde(default)]
    pub hub: HubFile,
    /// `[model]`
    #[serde(default)]
    pub model: ModelFile,
    /// `[motion]`
    #[serde(default)]
    pub motion: MotionFile,
    /// `[shaper]`
    #[serde(default)]
    pub shaper: ShaperFile,
    /// `[sim]`
    #[serde(default)]
    pub sim: SimFile,
    /// `[view]`
    #[serde(default)]
    pub view: ViewFile,
    /// `[disturbance]`
    pub disturbance: Option<DisturbanceFile>,
}

/// `[beam]`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct BeamFile {
    /// m
    pub length: Option<f64>,
    /// Galerkin modes per direction.
    pub modes: Option<i64>,
    /// kg
    pub tip_mass: Option<f64>,
    /// The true beam's frequencies over those the shaper is designed for,
    /// minus 1 (a mistuned shaper): the physics runs with EI × (1 + e)².
    pub freq_error: Option<f64>,
    /// kg: the tip mass the beam really carries, when it is not the
    /// `tip_mass` the shaper is designed for (an unexpected payload).
    pub true_tip_mass: Option<f64>,
    /// kg/m
    pub linear_density: Option<f64>,
    /// N·m²
    pub ei_x: Option<f64>,
    /// N·m²
    pub ei_y: Option<f64>,
    /// Torsional rigidity GJ, N·m² (the exact model).
    pub gj: Option<f64>,
    /// Cross-section.
    pub section: Option<SectionFile>,
    /// Material name or properties.
    pub material: Option<MaterialFile>,
    /// `[beam.damping]`
    pub damping: Option<DampingFile>,
    /// Initial tip deflection in the first mode shape.
    pub initial: Option<InitialFile>,
}

/// `section = { shape = ..., ... }`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SectionFile {
    /// "rectangle" or "circle".
    pub shape: String,
    /// m, along Y (rectangle).
    pub width: Option<f64>,
    /// m, along X (rectangle).
    pub thickness: Option<f64>,
    /// m (circle).
    pub diameter: Option<f64>,
}

/// `material = "steel"` or `material = { youngs_modulus = ..., density = ... }`
#[derive(Debug, Clone, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum MaterialFile {
    /// A named material.
    Named(String),
    /// Explicit properties.
    Props {
        /// Pa
        youngs_modulus: f64,
        /// kg/m³
        density: f64,
    },
}

/// `[beam.damping]`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DampingFile {
    /// One modal ratio.
    pub ratio: Option<f64>,
    /// Ratios per mode.
    pub ratios: Option<Vec<f64>>,
    /// Rayleigh coefficients.
    pub rayleigh: Option<RayleighFile>,
}

/// `rayleigh = { alpha = ..., beta = ... }`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct RayleighFile {
    /// 1/s
    pub alpha: f64,
    /// s
    pub beta: f64,
}

/// `initial = { tip_x = ..., tip_y = ..., shape = ... }` (m)
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct InitialFile {
    /// m
    pub tip_x: Option<f64>,
    /// m
    pub tip_y: Option<f64>,
    /// "first_mode" | "tip_load"
    pub shape: Option<String>,
}

/// `[hub]`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HubFile {
    /// kg, both axes.
    pub mass: Option<f64>,
    /// kg
    pub mass_x: Option<f64>,
    /// kg
    pub mass_y: Option<f64>,
    /// "position" | "force"
    pub drive: Option<String>,
    /// PD servo for the force drive.
    pub servo: Option<ServoFile>,
    /// Feedback beyond the servo's PD.
    pub controller: Option<ControllerFile>,
    /// N: the actuator's limit.
    pub max_force: Option<f64>,
    /// Hz: a digital controller's rate.
    pub control_rate: Option<f64>,
}

/// `[hub.controller]`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ControllerFile {
    /// "pd" | "pd+srf" | "ppf" | "lqr"
    pub kind: Option<String>,
    /// The beam sensor: "tip" | "root".
    pub sensor: Option<String>,
    /// N·s/m (pd+srf at the tip), N·s (pd+srf at the root), N/m (ppf).
    pub gain: Option<f64>,
    /// PPF: the filter's frequency (Hz) or "auto" (mode 1 under the PD).
    pub freq: Option<toml::Value>,
    /// PPF: the filter's damping ratio.
    pub damping: Option<f64>,
    /// LQR: "kalman" to act on an observer's estimate, "none" for the true state.
    pub observer: Option<String>,
    /// Observer: the unknown force's density it assumes (N/√Hz).
    pub force_noise: Option<f64>,
    /// Observer: the hub encoder's noise density (m/√Hz).
    pub hub_noise: Option<f64>,
    /// Observer: the beam sensor's noise density (m/√Hz or strain/√Hz).
    pub sensor_noise: Option<f64>,
    /// Observer: add the measurement noise in the run.
    pub noise: Option<bool>,
    /// Observer: the noise's seed.
    pub seed: Option<u64>,
    /// LQR: weight on the hub's error (1/m²).
    pub q_hub: Option<f64>,
    /// LQR: weight on twice the beam's energy (1/J).
    pub q_beam: Option<f64>,
    /// LQR: weight on the force (1/N²).
    pub r_force: Option<f64>,
}

/// `[disturbance]`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceFile {
    /// N·s: a number (along X) or [x, y].
    pub tip_impulse: Option<toml::Value>,
    /// N: a step force at the tip from `at` on, a number (along X) or [x, y].
    pub tip_force: Option<toml::Value>,
    /// s
    pub at: Option<f64>,
}

/// `servo = { kp = ..., kd = ... }`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ServoFile {
    /// N/m
    pub kp: f64,
    /// N·s/m
    pub kd: f64,
}

/// `[model]`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// "planar" | "spatial" | "exact"
    pub kind: Option<String>,
    /// "off" | "hanging" | "upright"
    pub gravity: Option<String>,
    /// Cubic coupling.
    pub nonlinear: Option<bool>,
    /// Modes carrying the cubic terms.
    pub nonlinear_modes: Option<i64>,
    /// Links of the exact model.
    pub segments: Option<i64>,
}

/// `[motion]`: every key of every motion kind; `resolve` checks which apply.
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct MotionFile {
    /// The motion kind.
    pub kind: Option<String>,
    /// m
    pub from: Option<Vec<f64>>,
    /// m
    pub to: Option<Vec<f64>>,
    /// s
    pub duration: Option<f64>,
    /// Move profile.
    pub profile: Option<String>,
    /// s
    pub start: Option<f64>,
    /// Path / drawn points.
    pub points: Option<Vec<Vec<f64>>>,
    /// m/s
    pub max_velocity: Option<f64>,
    /// m/s²
    pub max_acceleration: Option<f64>,
    /// m/s³
    pub max_jerk: Option<f64>,
    /// "stop" or a blend radius.
    pub corner: Option<toml::Value>,
    /// m
    pub center: Option<Vec<f64>>,
    /// m
    pub radius: Option<f64>,
    /// laps
    pub laps: Option<f64>,
    /// m
    pub size: Option<Vec<f64>>,
    /// "x" | "y"
    pub axis: Option<String>,
    /// m
    pub amplitude: Option<f64>,
    /// Hz
    pub f0: Option<f64>,
    /// Hz
    pub f1: Option<f64>,
    /// Hz
    pub freqs: Option<Vec<f64>>,
    /// Chirp sweep: "linear" | "exponential".
    pub sweep: Option<String>,
}

impl MotionFile {
    /// The keys given in the file (for checking they fit the kind).
    pub fn given_keys(&self) -> Vec<&'static str> {
        let mut out = Vec::new();
        let mut add = |given: bool, key: &'static str| {
            if given {
                out.push(key);
            }
        };
        add(self.kind.is_some(), "kind");
        add(self.from.is_some(), "from");
        add(self.to.is_some(), "to");
        add(self.duration.is_some(), "duration");
        add(self.profile.is_some(), "profile");
        add(self.start.is_some(), "start");
        add(self.points.is_some(), "points");
        add(self.max_velocity.is_some(), "max_velocity");
        add(self.max_acceleration.is_some(), "max_acceleration");
        add(self.max_jerk.is_some(), "max_jerk");
        add(self.corner.is_some(), "corner");
        add(self.center.is_some(), "center");
        add(self.radius.is_some(), "radius");
        add(self.laps.is_some(), "laps");
        add(self.size.is_some(), "size");
        add(self.axis.is_some(), "axis");
        add(self.amplitude.is_some(), "amplitude");
        add(self.f0.is_some(), "f0");
        add(self.f1.is_some(), "f1");
        add(self.freqs.is_some(), "freqs");
        add(self.sweep.is_some(), "sweep");
        out
    }
}

/// `[shaper]`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ShaperFile {
    /// Shaper kind.
    pub kind: Option<String>,
    /// Hz or "auto".
    pub freq: Option<toml::Value>,
    /// ratio or "auto".
    pub damping: Option<toml::Value>,
    /// Modes to shape.
    pub modes: Option<i64>,
    /// "per-axis" | "common"
    pub axes: Option<String>,
    /// ZVDⁿ order.
    pub order: Option<i64>,
    /// Controller period for impulse-time rounding (s).
    pub rounding: Option<f64>,
    /// EI closed-form tolerable vibration (fraction).
    pub tolerance: Option<f64>,
    /// SI's frequency range [low, high] as multiples of the design frequency.
    pub range: Option<Vec<f64>>,
    /// SI for an uncertain payload: tip masses [low, high] (kg).
    pub tip_mass_range: Option<Vec<f64>>,
    /// SNA negative-impulse magnitude.
    pub negative: Option<f64>,
    /// Custom impulse times (s).
    pub times: Option<Vec<f64>>,
    /// Custom impulse amplitudes.
    pub amplitudes: Option<Vec<f64>>,
}

/// `[sim]`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SimFile {
    /// s
    pub duration: Option<f64>,
    /// s
    pub dt: Option<f64>,
    /// s
    pub output_dt: Option<f64>,
}

/// `[view]`
#[derive(Debug, Clone, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ViewFile {
    /// iso | front | side | top
    pub camera: Option<String>,
    /// Deflection scale in the picture.
    pub exaggeration: Option<f64>,
    /// Static tip deflection for a still picture (m), first-mode shape.
    pub tip_deflection: Option<f64>,
    /// Time of the still picture (s), when rendering one frame of the run.
    pub time: Option<f64>,
}

/// Parses a scene text; errors carry file, line and column.
pub fn parse(text: &str, path: &str) -> Result<SceneFile, SceneError> {
    toml::from_str::<SceneFile>(text).map_err(|e| {
        let (line, column) = e
            .span()
            .map(|s| line_column(text, s.start))
            .unwrap_or((1, 1));
        SceneError::Parse {
            path: path.to_string(),
            line,
            column,
            message: e.message().trim().to_string(),
        }
    })
}

/// Parses the text as a table, applies `--set KEY=VALUE` pairs, and deserialises.
pub fn apply_overrides(
    text: &str,
    path: &str,
    overrides: &[String],
) -> Result<SceneFile, SceneError> {
    let mut table: toml::Table = toml::from_str(text).map_err(|e| {
        let (line, column) = e
            .span()
            .map(|s| line_column(text, s.start))
            .unwrap_or((1, 1));
        SceneError::Parse {
            path: path.to_string(),
            line,
            column,
            message: e.message().trim().to_string(),
        }
    })?;
    for arg in overrides {
        let Some((key, raw)) = arg.split_once('=') else {
            return Err(SceneError::Override {
                arg: arg.clone(),
                message: "expected KEY=VALUE, e.g. beam.modes=10".into(),
            });
        };
        let key = key.trim();
        let value = parse_override_value(raw.trim());
        let parts: Vec<&str> = key.split('.').collect();
        if parts.iter().any(|p| p.is_empty()) {
            return Err(SceneError::Override {
                arg: arg.clone(),
                message: "the key must be a dotted TOML key such as beam.length".into(),
            });
        }
        let mut t = &mut table;
        for p in &parts[..parts.len() - 1] {
            let entry = t
                .entry(p.to_string())
                .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            t = match entry {
                toml::Value::Table(inner) => inner,
                _ => {
                    return Err(SceneError::Override {
                        arg: arg.clone(),
                        message: format!("{p} is not a table"),
                    });
                }
            };
        }
        t.insert(parts[parts.len() - 1].to_string(), value);
    }
    toml::Value::Table(table)
        .try_into::<SceneFile>()
        .map_err(|e| SceneError::Override {
            arg: overrides.join(" "),
            message: e.message().trim().to_string(),
        })
}

/// A TOML number, bool, array or inline table; anything else is a string.
fn parse_override_value(raw: &str) -> toml::Value {
    let doc = format!("v = {raw}");
    match toml::from_str::<toml::Table>(&doc) {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or_else(|| toml::Value::String(raw.to_string())),
        Err(_) => toml::Value::String(raw.to_string()),
    }
}
