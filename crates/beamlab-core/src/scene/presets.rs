//! The controllers and motions a panel or a compare variant switches to, as
//! scene edits: one place for the starting values of each kind, so the Hub
//! panel's choice and the compare panel's variants start from the same
//! gains, and the Motion panel's kind from the schema's values.
//!
//! The values are those of the scenes `feedback-srf.toml`, `feedback-ppf.toml`
//! and `feedback-lqr.toml` (tuned on the seed beam under docs/control.md's PD).

use super::edit::Edit;

/// The kinds of `hub.controller.kind` (the schema's).
pub use super::schema::CONTROLLER_KINDS;

/// Every key of `[hub.controller]` but `kind`: a switch of kind removes them
/// all before it sets the new kind's.
pub const CONTROLLER_KEYS: [&str; 13] = [
    "gain",
    "sensor",
    "q_hub",
    "q_beam",
    "r_force",
    "freq",
    "damping",
    "observer",
    "force_noise",
    "hub_noise",
    "sensor_noise",
    "noise",
    "seed",
];

/// The observer's keys, which LQR on the true state leaves out.
pub const OBSERVER_KEYS: [&str; 6] = [
    "sensor",
    "force_noise",
    "hub_noise",
    "sensor_noise",
    "noise",
    "seed",
];

/// The edits that switch a scene's controller to `kind` with its starting
/// values: tip-rate feedback at 10 N·s/m, PPF at 4.6 Hz (ζ 0.4, 200 N/m),
/// LQR with its default weights on a Kalman observer's estimate. None for
/// an unknown kind.
pub fn controller_edits(kind: &str) -> Option<Vec<Edit>> {
    let mut edits: Vec<Edit> = CONTROLLER_KEYS
        .iter()
        .map(|key| Edit::remove(&format!("hub.controller.{key}")))
        .collect();
    edits.push(Edit::set("hub.controller.kind", format!("{kind:?}")));
    let values: &[(&str, &str)] = match kind {
        "pd" => &[],
        "pd+srf" => &[("sensor", "\"tip\""), ("gain", "10.0")],
        "ppf" => &[("freq", "4.6"), ("damping", "0.4"), ("gain", "200.0")],
        "lqr" => &[
            ("q_hub", "1e6"),
            ("q_beam", "1e4"),
            ("r_force", "1e-2"),
            ("observer", "\"kalman\""),
        ],
        _ => return None,
    };
    for &(key, value) in values {
        edits.push(Edit::set(&format!("hub.controller.{key}"), value));
    }
    Some(edits)
}

/// The models a compare variant may run on: the linear model (planar for a
/// planar scene, else spatial), the cubic one (spatial, `model.nonlinear`),
/// and the exact beam.
pub const MODEL_CHOICES: [&str; 3] = ["linear", "cubic", "exact"];

/// The edits that put a scene of kind `kind` on the model `choice` (one of
/// [`MODEL_CHOICES`]), every other setting kept; None for an unknown one.
pub fn model_edits(choice: &str, kind: crate::model::ModelKind) -> Option<Vec<Edit>> {
    let linear_kind = if kind == crate::model::ModelKind::Planar {
        "\"planar\""
    } else {
        "\"spatial\""
    };
    Some(match choice {
        "linear" => vec![
            Edit::set("model.kind", linear_kind),
            Edit::remove("model.nonlinear"),
        ],
        "cubic" => vec![
            Edit::set("model.kind", "\"spatial\""),
            Edit::set("model.nonlinear", "true"),
        ],
        "exact" => vec![
            Edit::set("model.kind", "\"exact\""),
            Edit::remove("model.nonlinear"),
        ],
        _ => return None,
    })
}

/// The edits that switch tip-rate feedback (pd+srf) to another beam sensor:
/// a gain per unit of the other sensor's signal would mean something else,
/// so each sensor starts from a stable one (10 N·s/m on the tip's rate,
/// 30 N·s on the root strain's).
pub fn srf_sensor_edits(sensor: &str) -> Vec<Edit> {
    let gain = if sensor == "root" { "30.0" } else { "10.0" };
    vec![
        Edit::set("hub.controller.sensor", sensor),
        Edit::set("hub.controller.gain", gain),
    ]
}

/// The keys (dotted, `motion.…`) and values, as written, that switching to
/// `kind` starts from; empty for a kind with none (or no kind).
pub fn motion_start(kind: &str) -> Vec<(String, String)> {
    let keys = super::motion_kinds::MOTION_STARTS
        .iter()
        .find(|(k, _)| *k == kind)
        .map(|(_, keys)| *keys)
        .unwrap_or(&[]);
    keys.iter()
        .map(|(key, value)| {
            let dotted = format!("motion.{key}");
            let value = value
                .or_else(|| super::schema::starter(&dotted))
                .unwrap_or_default()
                .to_string();
            (dotted, value)
        })
        .collect()
}

/// The edits that switch the motion to `kind` with its starting keys
/// (`motion_start`); the run is made long enough to show it, and a
/// closed curve in XY gets the spatial model.
pub fn motion_switch(kind: &str, sim_duration_s: f64) -> Vec<Edit> {
    let mut e = vec![Edit::remove("motion"), Edit::set("motion.kind", kind)];
    for (key, value) in motion_start(kind) {
        e.push(Edit::set(&key, value));
    }
    // a run that shows the motion and some of what follows it
    let need_s: f64 = match kind {
        "chirp" | "multisine" => 22.0,
        "circle" | "path" | "drawn" => 4.0,
        "figure8" => 5.0,
        _ => 3.0,
    };
    if sim_duration_s < need_s {
        e.push(Edit::set("sim.duration", format!("{need_s}")));
    }
    if matches!(kind, "circle" | "figure8") {
        e.push(Edit::set("model.kind", "spatial"));
    }
    e
}
