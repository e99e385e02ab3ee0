//! The controllers a panel or a compare variant switches to, as scene edits:
//! one place for the starting values of each kind, so the Hub panel's
//! choice and the compare panel's variants start from the same gains.
//!
//! The values are those of the scenes `feedback-srf.toml`, `feedback-ppf.toml`
//! and `feedback-lqr.toml` (tuned on the seed beam under control.md's PD).

use super::edit::Edit;

/// The kinds of `hub.controller.kind`, in the order the panels offer them.
pub const CONTROLLER_KINDS: [&str; 4] = ["pd", "pd+srf", "ppf", "lqr"];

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
