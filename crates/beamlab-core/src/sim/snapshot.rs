//! What the physics thread publishes for the UI to read (`sim::thread`):
//! the state shown, the run's history in shared chunks, and the run's
//! condition (its error, a jog, a tip held aside).

use std::sync::Arc;

use crate::model::TipPull;

/// One step in the history (for plots and scrubbing).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct HistoryPoint {
    /// s
    pub t_s: f64,
    /// Unshaped command (m).
    pub cmd_m: [f64; 2],
    /// Shaped command (m).
    pub ref_m: [f64; 2],
    /// Hub (m).
    pub hub_m: [f64; 2],
    /// Tip deflection x, y, axial (m).
    pub tip_deflection_m: [f64; 3],
    /// The force on the hub x, y (N): 0 on a position-driven hub.
    pub hub_force_n: [f64; 2],
}

/// What the UI reads: the state to show and where it is in the run.
#[derive(Debug, Clone, Default)]
pub struct Snapshot {
    /// Counts scene loads, so the UI knows when the run was replaced.
    pub generation: u64,
    /// Time shown (s).
    pub t_s: f64,
    /// Furthest time simulated (s).
    pub computed_s: f64,
    /// Playing.
    pub playing: bool,
    /// Playback speed.
    pub speed: f64,
    /// Centerline relative to the hub (m), root to tip.
    pub centerline: Vec<[f64; 3]>,
    /// The state at `t_s`.
    pub point: HistoryPoint,
    /// The run's history so far (every step), oldest first, in shared
    /// chunks: publishing copies at most one chunk.
    pub history: Vec<Arc<[HistoryPoint]>>,
    /// An error that stopped the run.
    pub error: Option<String>,
    /// The jog target (m) while the run is jogging.
    pub jog_target_m: Option<[f64; 2]>,
    /// The run's last time (s): the scene's duration, or the jog horizon.
    pub end_s: f64,
    /// The tip held aside (`SimCommand::Pull`) until it is let go; the
    /// clock stands still meanwhile.
    pub pull: Option<TipPull>,
    /// Why the last pull could not be held (the beam stays where the pull
    /// before it left it).
    pub pull_refused: Option<String>,
}

impl Snapshot {
    /// Every history point, oldest first.
    pub fn history_points(&self) -> impl Iterator<Item = &HistoryPoint> {
        self.history.iter().flat_map(|c| c.iter())
    }
}
