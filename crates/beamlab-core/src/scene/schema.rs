//! Every key a scene file may hold, in one table: its form, unit, default,
//! what values it allows, a line of documentation, and the kind it belongs
//! to (a motion kind, a shaper kind, a controller kind). The loader takes
//! its defaults and ranges from here (`Ctx::number`), `beamlab keys` prints
//! it, and docs/guide/scene-reference.md is made from it (a test keeps that file
//! current and checks the table against the file's serde types).
//!
//! The physical ranges of the beam and the hub are the model's
//! (`model::params::PHYSICAL_RANGES`, checked by `validate`): the table
//! names them, it does not repeat them.

use crate::model::params::PHYSICAL_RANGES;

/// What a key's value is written as.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Form {
    /// A number.
    Number,
    /// A whole number.
    Integer,
    /// true or false.
    Bool,
    /// Free text.
    Text,
    /// One of these words.
    Choice(&'static [&'static str]),
    /// A number, or this word ("auto").
    NumberOr(&'static str),
    /// A list of numbers (or of [x, y] points).
    List,
    /// A number or a list [x, y].
    NumberOrPair,
    /// A table of its own (its keys follow).
    Table,
}

/// What a number may be.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Range {
    /// Anything (or not a number).
    Any,
    /// Finite and > 0.
    Positive,
    /// Finite and ≥ 0.
    NonNegative,
    /// Finite and within [lo, hi].
    Within(f64, f64),
    /// Finite, > 0 and ≤ hi.
    PositiveUpTo(f64),
}

impl Range {
    /// The range's upper end, where it has one.
    pub fn upper(self) -> Option<f64> {
        match self {
            Within(_, hi) | PositiveUpTo(hi) => Some(hi),
            _ => None,
        }
    }

    /// `x` is finite and within the range.
    pub fn allows(self, x: f64) -> bool {
        x.is_finite()
            && match self {
                Any => true,
                Positive => x > 0.0,
                NonNegative => x >= 0.0,
                Within(lo, hi) => (lo..=hi).contains(&x),
                PositiveUpTo(hi) => x > 0.0 && x <= hi,
            }
    }
}

/// A key's default.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fallback {
    /// This value, as it would be written.
    Is(&'static str),
    /// Required where it belongs; the panels start a new one from this value.
    Required(&'static str),
    /// Worked out from other keys, as described.
    Derived(&'static str),
}

/// One key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key {
    /// The dotted key, as in the file and `--set`.
    pub key: &'static str,
    /// How it is written.
    pub form: Form,
    /// Its unit ("" for none).
    pub unit: &'static str,
    /// Its default.
    pub default: Fallback,
    /// What values it allows (numbers).
    pub range: Range,
    /// Where it belongs ("" everywhere, else e.g. `motion.kind = "move"`).
    pub only: &'static str,
    /// One line of documentation.
    pub doc: &'static str,
    /// The panels' short label ("" for the key's last word, see `label`).
    pub short: &'static str,
}

const fn k(
    key: &'static str,
    form: Form,
    unit: &'static str,
    default: Fallback,
    range: Range,
    only: &'static str,
    doc: &'static str,
) -> Key {
    Key {
        key,
        form,
        unit,
        default,
        range,
        only,
        doc,
        short: "",
    }
}

impl Key {
    /// The same key with the panels' label `short`.
    const fn labelled(self, short: &'static str) -> Key {
        Key { short, ..self }
    }
}

use Fallback::{Derived, Is, Required};
use Form::*;
use Range::{Any, NonNegative, Positive, PositiveUpTo, Within};

const R: PhysicalBounds = PhysicalBounds::of();

/// The model's physical ranges as (lo, hi) pairs a `Range` can hold.
struct PhysicalBounds {
    length: Range,
    density: Range,
    stiffness: Range,
    mass: Range,
    tip_mass: Range,
}

impl PhysicalBounds {
    const fn of() -> Self {
        let p = PHYSICAL_RANGES;
        Self {
            length: Within(p.length_m.0, p.length_m.1),
            density: Within(p.linear_density_kg_m.0, p.linear_density_kg_m.1),
            stiffness: Within(p.bending_stiffness_n_m2.0, p.bending_stiffness_n_m2.1),
            mass: Within(p.mass_kg.0, p.mass_kg.1),
            tip_mass: Within(0.0, p.mass_kg.1),
        }
    }
}

pub use super::motion_kinds::{MOTION_KEYS, MOTION_KINDS, MOTION_STARTS, motion_keys};

/// The kinds of `hub.controller.kind`, in the order the panels offer them.
pub const CONTROLLER_KINDS: [&str; 4] = ["pd", "pd+srf", "ppf", "lqr"];

use super::camera_preset::CameraPreset;
use crate::shaping::{
    EI_VTOL_TEXT, SHAPER_KINDS, SI_RANGE_TEXT, SNA_NEGATIVE_TEXT, ZVDN_ORDER_TEXT,
};

/// Every key, table by table (one line each: a table to read down).
#[rustfmt::skip]
pub const KEYS: &[Key] = &[
    k("name", Text, "", Is("\"untitled\""), Any, "", "the scene's name, shown in the sandbox's title"),
    k("description", Text, "", Is("\"\""), Any, "", "what the scene shows, under its name"),
    // [beam]
    k("beam.length", Number, "m", Is("0.45"), R.length, "", "the beam's free length L"),
    k("beam.modes", Integer, "", Is("6"), Within(1.0, crate::model::modes::MAX_MODES as f64), "", "Galerkin modes per bending direction").labelled("modes per axis"),
    k("beam.linear_density", Number, "kg/m", Is("0.2"), R.density, "", "mass per length ρ (or from beam.section and beam.material)").labelled("ρ (mass / length)"),
    k("beam.ei_x", Number, "N·m²", Is("0.332714"), R.stiffness, "", "bending rigidity for deflection along X (or from beam.section and beam.material)").labelled("EI along X"),
    k("beam.ei_y", Number, "N·m²", Derived("beam.ei_x (a circle), the section's other axis (a rectangle)"), R.stiffness, "", "bending rigidity for deflection along Y").labelled("EI along Y"),
    k("beam.gj", Number, "N·m²", Derived("the section's, with ν = 0.3 (G = E/2.6)"), R.stiffness, "model.kind = \"exact\"", "torsional rigidity GJ").labelled("GJ (torsion)"),
    k("beam.tip_mass", Number, "kg", Is("0.0"), R.tip_mass, "", "a point mass at the tip (its rotary inertia neglected); the payload the shaper is designed for"),
    k("beam.true_tip_mass", Number, "kg", Derived("beam.tip_mass"), R.tip_mass, "", "the payload the beam really carries, when it differs from the design's"),
    k("beam.freq_error", Number, "", Is("0.0"), Within(-0.5, 1.0), "", "the true beam's frequencies over the design's, minus 1 (EI × (1 + e)²): a mistuned shaper or controller"),
    k("beam.section", Table, "", Derived("none: ρ and EI given directly"), Any, "", "the cross-section (inline table), for ρ and EI from a material and for strains"),
    k("beam.section.shape", Choice(&["rectangle", "circle"]), "", Required("\"rectangle\""), Any, "beam.section", "the section's shape"),
    k("beam.section.width", Number, "m", Required("0.0288"), Positive, "beam.section.shape = \"rectangle\"", "the rectangle's width along Y").labelled("width (along Y)"),
    k("beam.section.thickness", Number, "m", Required("0.00088"), Positive, "beam.section.shape = \"rectangle\"", "the rectangle's thickness along X (the strain gauge sits at half of it)").labelled("thickness (along X)"),
    k("beam.section.diameter", Number, "m", Required("0.006"), Positive, "beam.section.shape = \"circle\"", "the round rod's diameter"),
    k("beam.material", Form::NumberOrPair, "", Derived("none: ρ and EI given directly"), Any, "beam.section", "a material's name (\"steel\", \"aluminium\", ...) or { youngs_modulus, density }"),
    k("beam.material.youngs_modulus", Number, "Pa", Required("2.1e11"), Positive, "beam.material as a table", "Young's modulus E").labelled("Young's modulus"),
    k("beam.material.density", Number, "kg/m³", Required("7850.0"), Positive, "beam.material as a table", "the material's density"),
    k("beam.damping", Table, "", Derived("ratio = 0.0075"), Any, "", "the flexible modes' damping: one of ratio, ratios, rayleigh"),
    k("beam.damping.ratio", Number, "", Is("0.0075"), NonNegative, "", "one modal damping ratio ζ for every mode").labelled("damping ratio"),
    k("beam.damping.ratios", List, "", Derived("beam.damping.ratio"), NonNegative, "", "a damping ratio per mode (the last repeats)"),
    k("beam.damping.rayleigh", Table, "", Derived("none"), Any, "", "Rayleigh damping C = αM + βK"),
    k("beam.damping.rayleigh.alpha", Number, "1/s", Required("0.0"), NonNegative, "beam.damping.rayleigh", "the mass-proportional coefficient α"),
    k("beam.damping.rayleigh.beta", Number, "s", Required("0.0"), NonNegative, "beam.damping.rayleigh", "the stiffness-proportional coefficient β"),
    k("beam.initial", Table, "", Derived("straight"), Any, "", "an initial tip deflection, released at t = 0"),
    k("beam.initial.tip_x", Number, "m", Is("0.0"), Any, "beam.initial", "the initial tip deflection along X (within half the length)"),
    k("beam.initial.tip_y", Number, "m", Is("0.0"), Any, "beam.initial", "the initial tip deflection along Y (within half the length)"),
    k("beam.initial.shape", Choice(&["first_mode", "tip_load"]), "", Is("\"first_mode\""), Any, "beam.initial", "the bent beam's shape: the first mode's, or the static shape a dead load at the tip gives it (a pluck: the elastica on the exact model)"),
    // [hub]
    k("hub.mass", Number, "kg", Is("1.5"), R.mass, "", "the hub carriage's moving mass, both axes"),
    k("hub.mass_x", Number, "kg", Derived("hub.mass"), R.mass, "", "the moving mass along X (gantries differ by axis)"),
    k("hub.mass_y", Number, "kg", Derived("hub.mass"), R.mass, "", "the moving mass along Y"),
    k("hub.drive", Choice(&["position", "force"]), "", Is("\"position\""), Any, "", "the hub follows its command exactly, or a force drives a hub of finite mass"),
    k("hub.servo", Table, "", Derived("none"), Any, "hub.drive = \"force\"", "the PD servo { kp, kd } that lets a command drive the force"),
    k("hub.servo.kp", Number, "N/m", Required("2000.0"), NonNegative, "hub.servo", "the servo's proportional gain").labelled("servo kp"),
    k("hub.servo.kd", Number, "N·s/m", Required("80.0"), NonNegative, "hub.servo", "the servo's derivative gain").labelled("servo kd"),
    k("hub.max_force", Number, "N", Derived("no limit"), Positive, "hub.servo", "the actuator's limit: the force is clamped and the time at it reported"),
    k("hub.control_rate", Number, "Hz", Derived("continuous"), Positive, "hub.servo", "a digital controller's rate (a whole number of steps): zero-order hold"),
    k("hub.controller", Table, "", Derived("kind = \"pd\""), Any, "hub.servo", "feedback beyond the servo's PD (docs/control.md)"),
    k("hub.controller.kind", Choice(&CONTROLLER_KINDS), "", Is("\"pd\""), Any, "hub.servo", "PD alone, PD plus a sensor's rate, positive position feedback, or LQR"),
    k("hub.controller.sensor", Choice(&["tip", "root"]), "", Is("\"tip\""), Any, "kind = \"pd+srf\", \"ppf\" (tip), or \"lqr\" with an observer", "the beam sensor: the tip's deflection or the root's strain").labelled("sensor"),
    k("hub.controller.gain", Number, "N·s/m (tip rate), N·s (root strain rate), N/m (ppf)", Required("10.0"), Within(-1e9, 1e9), "kind = \"pd+srf\" or \"ppf\"", "the beam sensor's gain on the hub force"),
    k("hub.controller.freq", NumberOr("auto"), "Hz", Is("\"auto\""), Within(0.01, 1e4), "kind = \"ppf\"", "PPF's filter frequency; \"auto\": mode 1 under the PD alone").labelled("filter frequency"),
    k("hub.controller.damping", Number, "", Is("0.3"), Within(1e-6, 2.0), "kind = \"ppf\"", "PPF's filter damping ratio").labelled("filter damping ratio"),
    k("hub.controller.q_hub", Number, "1/m²", Is("1e6"), NonNegative, "kind = \"lqr\"", "LQR's weight on the hub's error").labelled("weight: hub error"),
    k("hub.controller.q_beam", Number, "1/J", Is("1e4"), NonNegative, "kind = \"lqr\"", "LQR's weight on twice the beam's energy").labelled("weight: beam energy"),
    k("hub.controller.r_force", Number, "1/N²", Is("1e-2"), Positive, "kind = \"lqr\"", "LQR's weight on the force").labelled("weight: force"),
    k("hub.controller.observer", Choice(&["none", "kalman"]), "", Is("\"none\""), Any, "kind = \"lqr\"", "LQR on the true state, or on a steady-state Kalman estimate from the hub and one beam sensor").labelled("state from"),
    k("hub.controller.force_noise", Number, "N/√Hz", Is("0.1"), Within(1e-300, 1e3), "observer = \"kalman\"", "the unknown hub force the observer's design assumes").labelled("assumed force noise"),
    k("hub.controller.hub_noise", Number, "m/√Hz", Is("1e-6"), Within(1e-300, 1e3), "observer = \"kalman\"", "the hub encoder's noise density").labelled("hub encoder noise"),
    k("hub.controller.sensor_noise", Number, "m/√Hz (tip), strain/√Hz (root)", Derived("1e-6 for the tip, 1e-8 for the root"), Within(1e-300, 1e3), "observer = \"kalman\"", "the beam sensor's noise density").labelled("beam sensor noise"),
    k("hub.controller.noise", Bool, "", Is("false"), Any, "observer = \"kalman\"", "add the sensors' noise to the run (white at the step)"),
    k("hub.controller.seed", Integer, "", Is("1"), NonNegative, "observer = \"kalman\"", "the noise's seed: a run repeats exactly"),
    // [disturbance]
    k("disturbance", Table, "", Derived("none"), Any, "", "a knock at the tip, or a step force on it, during the run"),
    k("disturbance.tip_impulse", Form::NumberOrPair, "N·s", Derived("none (a knock or a step force is required)"), Within(-100.0, 100.0), "disturbance", "a knock: the tip's momentum jump, along X or [x, y]"),
    k("disturbance.tip_force", Form::NumberOrPair, "N", Derived("none (a knock or a step force is required)"), Within(-100.0, 100.0), "disturbance", "a step force on the tip from `at` on, along X or [x, y]"),
    k("disturbance.at", Number, "s", Is("0.0"), NonNegative, "disturbance", "when the knock lands and the force starts"),
    // [model]
    k("model.kind", Choice(&["planar", "spatial", "exact"]), "", Is("\"planar\""), Any, "", "bending along X only, the coupled 3D model (X, Y, axial shortening), or the geometrically exact beam (any deflection, with twist)").labelled("model"),
    k("model.gravity", Choice(&["off", "hanging", "upright"]), "", Is("\"off\""), Any, "", "gravity along the beam: none, hanging below the hub, or standing on it"),
    k("model.nonlinear", Bool, "", Is("false"), Any, "model.kind = \"spatial\", hub.drive = \"position\"", "the cubic inextensional coupling"),
    k("model.segments", Integer, "", Is("24"), Within(4.0, 400.0), "model.kind = \"exact\"", "the exact model's links, at least beam.modes (docs/exact.md: 10 give f1 to 0.1 %, 24 mode 3 to 1 %)").labelled("links"),
    k("model.nonlinear_modes", Integer, "", Is("3"), Within(1.0, 6.0), "model.nonlinear = true", "modes per direction that carry the cubic terms"),
    // [motion]
    k("motion.kind", Choice(MOTION_KINDS), "", Is("\"hold\""), Any, "", "what the hub's command does"),
    k("motion.start", Number, "s", Is("0.0"), NonNegative, "kind = \"move\", \"path\", \"drawn\", \"circle\", \"figure8\", \"chirp\", \"multisine\"", "when the motion begins"),
    k("motion.from", List, "m", Is("[0.0, 0.0]"), Any, "", "where the hub starts (and holds, for \"hold\") [x, y]"),
    k("motion.to", List, "m", Is("[0.05, 0.0]"), Any, "kind = \"move\"", "where the move ends [x, y]"),
    k("motion.duration", Number, "s", Derived("a move: required unless its limits set it; a lap: 1 s (circle), 2 s (figure8); an excitation: 20 s"),
    Positive,
    "kind = \"move\", \"circle\", \"figure8\", \"chirp\", \"multisine\"",
    "the motion's length (a lap's for a figure)",
    ),
    k("motion.profile", Choice(&["quintic", "cycloidal", "trapezoid", "scurve"]), "", Is("\"quintic\""), Any, "kind = \"move\"", "the move's profile"),
    k("motion.max_velocity", Number, "m/s", Required("0.5"), Positive, "kind = \"move\" (with limits), \"path\", \"drawn\"", "the speed limit").labelled("max velocity"),
    k("motion.max_acceleration", Number, "m/s²", Required("5.0"), Positive, "kind = \"move\" (with limits), \"path\", \"drawn\"", "the acceleration limit").labelled("max acceleration"),
    k("motion.max_jerk", Number, "m/s³", Derived("none (the s-curve needs one)"), Positive, "kind = \"move\" (profile = \"scurve\"), \"path\"", "the jerk limit"),
    k("motion.points", List, "m", Required("[[0.0, 0.0], [0.1, 0.0], [0.1, 0.05]]"), Any, "kind = \"path\", \"drawn\"", "the waypoints, or the drawn stroke, as [x, y] pairs"),
    k("motion.corner", NumberOr("stop"), "m", Is("\"stop\""), Positive, "kind = \"path\"", "stop at each corner, or blend it with an arc of this radius"),
    k("motion.center", List, "m", Derived("motion.from"), Any, "kind = \"circle\", \"figure8\"", "the figure's centre [x, y]"),
    k("motion.radius", Number, "m", Is("0.05"), Positive, "kind = \"circle\"", "the circle's radius"),
    k("motion.laps", Number, "", Is("1"), Positive, "kind = \"circle\", \"figure8\"", "laps around the figure"),
    k("motion.size", List, "m", Is("[0.1, 0.05]"), Any, "kind = \"figure8\"", "the figure eight's width and height"),
    k("motion.axis", Choice(&["x", "y"]), "", Is("\"x\""), Any, "kind = \"chirp\", \"multisine\"", "the axis the excitation moves along"),
    k("motion.amplitude", Number, "m", Is("0.002"), Positive, "kind = \"chirp\", \"multisine\"", "the excitation's amplitude"),
    k("motion.f0", Number, "Hz", Is("0.5"), NonNegative, "kind = \"chirp\"", "the sweep's first frequency"),
    k("motion.f1", Number, "Hz", Is("30.0"), Positive, "kind = \"chirp\"", "the sweep's last frequency"),
    k("motion.sweep", Choice(&["linear", "exponential"]), "", Is("\"linear\""), Any, "kind = \"chirp\"", "how the frequency sweeps"),
    k("motion.freqs", List, "Hz", Required("[1.0, 3.5, 22.0]"), Positive, "kind = \"multisine\"", "the sines' frequencies").labelled("frequencies"),
    // [shaper]
    k("shaper.kind", Choice(&SHAPER_KINDS), "", Is("\"none\""), Any, "", "the input shaper on the hub's command"),
    k("shaper.freq", NumberOr("auto"), "Hz", Is("\"auto\""), Positive, "shaper.kind ≠ \"none\"", "the design frequency; \"auto\": the model's (the closed loop's under feedback)"),
    k("shaper.damping", NumberOr("auto"), "", Is("\"auto\""), Within(0.0, 0.99), "shaper.kind ≠ \"none\"", "the design damping ratio; \"auto\": the model's"),
    k("shaper.modes", Integer, "", Is("1"), Within(1.0, 30.0), "shaper.kind ≠ \"none\"", "modes to shape (a shaper per mode, convolved; one programme for si)"),
    k("shaper.axes", Choice(&["per-axis", "common"]), "", Is("\"per-axis\""), Any, "model.kind = \"spatial\"", "a shaper per bending direction, or one for both"),
    k("shaper.order", Integer, "", Is(ZVDN_ORDER_TEXT), Within(0.0, 8.0), "shaper.kind = \"zvdn\"", "the ZVDⁿ order"),
    k("shaper.rounding", Number, "s", Derived("none"), PositiveUpTo(0.1), "shaper.kind ≠ \"none\"", "a controller period the impulse times are rounded to"),
    k("shaper.tolerance", Number, "", Is(EI_VTOL_TEXT), PositiveUpTo(0.2), "shaper.kind = \"ei\", \"ei2\", \"ei3\", \"si\"", "the tolerable vibration V (a fraction)"),
    k("shaper.range", List, "", Is(SI_RANGE_TEXT), Positive, "shaper.kind = \"si\"", "SI's frequency band [low, high], as multiples of the design frequency"),
    k("shaper.tip_mass_range", List, "kg", Required("[0.0, 0.01]"), NonNegative, "shaper.kind = \"si\"", "SI for an uncertain payload: the tip masses [low, high]"),
    k("shaper.negative", Number, "", Is(SNA_NEGATIVE_TEXT), PositiveUpTo(2.0), "shaper.kind = \"sna\"", "the negative impulse's magnitude"),
    k("shaper.times", List, "s", Required("[0.0, 0.14]"), NonNegative, "shaper.kind = \"custom\"", "the impulses' times"),
    k("shaper.amplitudes", List, "", Required("[0.5, 0.5]"), Any, "shaper.kind = \"custom\"", "the impulses' amplitudes (they sum to 1)"),
    // [sim]
    k("sim.duration", Number, "s", Is("3.0"), Positive, "", "the simulated time").labelled("run length"),
    k("sim.dt", Number, "s", Is("0.001"), Positive, "", "the fixed step"),
    k("sim.output_dt", Number, "s", Derived("sim.dt"), Positive, "", "the output interval (a whole number of steps)"),
    // [view]
    k("view.camera", Choice(&CameraPreset::NAMES), "", Is("\"iso\""), Any, "", "the camera preset"),
    k("view.exaggeration", Number, "", Is("1.0"), Positive, "", "the deflection's scale in the picture"),
    k("view.tip_deflection", Number, "m", Derived("the run's"), Any, "", "a static tip deflection for a still picture, in the first mode's shape"),
    k("view.time", Number, "s", Derived("none"), NonNegative, "", "the time of the still picture, when rendering one frame of the run"),
];

/// The key named `name`.
pub fn key(name: &str) -> Option<&'static Key> {
    KEYS.iter().find(|k| k.key == name)
}

/// The value a panel starts a new `name` at, as the panels show it (a word
/// without its TOML quotes; an edit takes it as it is): its default, or
/// for a key required where it belongs, the schema's starting value.
pub fn starter(name: &str) -> Option<&'static str> {
    match key(name)?.default {
        Is(v) | Required(v) => Some(v.trim_matches('"')),
        Derived(_) => None,
    }
}

/// A number key's default (NaN where it has none of its own).
pub fn default_number(name: &str) -> f64 {
    match key(name).map(|k| k.default) {
        Some(Is(v)) => v.parse().unwrap_or(f64::NAN),
        _ => f64::NAN,
    }
}

/// `v` as the file gives it, else the integer key `name`'s default from the
/// table: the resolvers read every default here, so none is restated.
/// (Every integer key's default parses: a test reads the table.)
pub fn int_or_default(name: &str, v: Option<i64>) -> i64 {
    v.or_else(|| match key(name)?.default {
        Is(d) => d.parse().ok(),
        _ => None,
    })
    .unwrap_or_default()
}

/// `v` as the file gives it, else the word key `name`'s default from the
/// table, without its TOML quotes ("" where it has none, which a test
/// rules out for every word key).
pub fn word_or_default<'a>(name: &str, v: Option<&'a str>) -> &'a str {
    v.unwrap_or_else(|| match key(name).map(|k| k.default) {
        Some(Is(d)) => d.trim_matches('"'),
        _ => "",
    })
}

/// A number key's default, for a resolver that reads the number without
/// `Ctx::number`'s range check (0 where the key has none, which a test
/// rules out for the keys read so).
pub fn number_or_default(name: &str, v: Option<f64>) -> f64 {
    v.unwrap_or_else(|| match default_number(name) {
        d if d.is_finite() => d,
        _ => 0.0,
    })
}

/// The unit of a key whose unit depends on its context (the controller's
/// sensor, the filter): (key, context, unit). The key's own `unit` lists
/// them all, for the reference; a test holds the two together.
pub const CONTEXT_UNITS: &[(&str, &str, &str)] = &[
    ("hub.controller.gain", "tip rate", "N·s/m"),
    ("hub.controller.gain", "root strain rate", "N·s"),
    ("hub.controller.gain", "ppf", "N/m"),
    ("hub.controller.sensor_noise", "tip", "m/√Hz"),
    ("hub.controller.sensor_noise", "root", "strain/√Hz"),
];

/// The unit of `key` in `context` (one of `CONTEXT_UNITS`), else its own.
pub fn unit_in(key: &str, context: &str) -> &'static str {
    CONTEXT_UNITS
        .iter()
        .find(|(k, c, _)| *k == key && *c == context)
        .map(|(_, _, u)| *u)
        .or_else(|| self::key(key).map(|k| k.unit))
        .unwrap_or("")
}

impl Key {
    /// The panels' label: its own short one, else the key's last word
    /// with spaces (`beam.tip_mass` → "tip mass").
    pub fn label(&self) -> String {
        if self.short.is_empty() {
            let last = self.key.rsplit('.').next().unwrap_or(self.key);
            last.replace('_', " ")
        } else {
            self.short.to_string()
        }
    }

    /// The words a choice key takes, in the schema's order.
    pub fn choices(&self) -> Option<&'static [&'static str]> {
        match self.form {
            Choice(words) => Some(words),
            _ => None,
        }
    }

    /// A field's hover text: what the key is, what it allows, its default.
    pub fn hover(&self) -> String {
        format!(
            "{}\n{}: {}; default {}",
            self.doc,
            self.key,
            self.allowed(),
            self.default_text().replace('`', "")
        )
    }

    /// What the key allows, in words (the loader's refusals say this).
    pub fn allowed(&self) -> String {
        let unit = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let number = match self.range {
            Any => format!("a number{unit}"),
            Positive => format!("a finite number > 0{}", in_unit(self.unit)),
            NonNegative => format!("a finite number ≥ 0{}", in_unit(self.unit)),
            Within(lo, hi) => format!("a number from {} to {}{unit}", readable(lo), readable(hi)),
            PositiveUpTo(hi) => format!("a number > 0 and ≤ {}{unit}", readable(hi)),
        };
        match self.form {
            Number => number,
            Integer => number.replacen("a number", "a whole number", 1).replacen(
                "a finite number",
                "a whole number",
                1,
            ),
            Bool => "true or false".into(),
            Text => "text".into(),
            Choice(words) => words
                .iter()
                .map(|w| format!("\"{w}\""))
                .collect::<Vec<_>>()
                .join(", "),
            NumberOr(word) => format!("{number}, or \"{word}\""),
            List => format!("a list{unit}"),
            NumberOrPair => format!("a number or [x, y]{unit}"),
            Table => "a table".into(),
        }
    }

    /// The default in words.
    pub fn default_text(&self) -> String {
        match self.default {
            Is(v) => format!("`{v}`"),
            Required(start) => format!("required (the panels start at `{start}`)"),
            Derived(how) => how.to_string(),
        }
    }
}

/// " in UNIT", or nothing without a unit.
fn in_unit(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" in {unit}")
    }
}

/// A number as a person writes it: plain between 10⁻⁴ and 10⁷, else in
/// exponent form (1e-30, not 0.000…0001), as the model's refusals print it.
pub(crate) fn readable(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&v.abs()) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

/// The reference of every key as Markdown: docs/guide/scene-reference.md.
pub fn markdown() -> String {
    let mut out = String::from(
        "# Scene keys\n\nEvery key a scene file may hold (and `--set KEY=VALUE` may change), made by `beamlab keys --markdown` from `src/scene/schema.rs`. A key under a table is written in that table (`[beam]` then `length = 0.45`) or dotted (`--set beam.length=0.45`).\n",
    );
    let mut table = "";
    for k in KEYS {
        let top = k.key.split('.').next().unwrap_or("");
        let top = if k.key.contains('.') {
            top
        } else {
            "(top level)"
        };
        if top != table {
            table = top;
            let title = if top == "(top level)" {
                "The scene".to_string()
            } else {
                format!("`[{top}]`")
            };
            out.push_str(&format!(
                "\n## {title}\n\n| key | allows | default | where | what |\n|---|---|---|---|---|\n"
            ));
        }
        let only = if k.only.is_empty() { "" } else { k.only };
        out.push_str(&format!(
            "| `{}` | {} | {} | {} | {} |\n",
            k.key,
            k.allowed().replace('|', "\\|"),
            k.default_text().replace('|', "\\|"),
            only.replace('|', "\\|"),
            k.doc.replace('|', "\\|")
        ));
    }
    out
}

/// The reference as plain text lines (`beamlab keys`): key, allows, default.
pub fn text() -> String {
    let width = KEYS.iter().map(|k| k.key.len()).max().unwrap_or(0);
    let mut out = String::new();
    for k in KEYS {
        out.push_str(&format!(
            "{:width$}  {}; default {}{}\n{:width$}  {}\n",
            k.key,
            k.allowed(),
            k.default_text().replace('`', ""),
            if k.only.is_empty() {
                String::new()
            } else {
                format!("; only with {}", k.only)
            },
            "",
            k.doc,
        ));
    }
    out
}
