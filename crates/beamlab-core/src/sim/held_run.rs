//! The run a physics thread holds (`sim::thread`): the model stepping
//! under its shaped command or a jog, the history it computed in shared
//! chunks, the shapes kept for scrubbing, and a tip held aside.

use std::sync::Arc;

use super::jog::Jog;
use super::snapshot::HistoryPoint;
use super::stepper::Stepper;
use crate::motion::{Kinematics, Shaped, Trajectory};

/// History points per shared chunk.
pub(super) const CHUNK: usize = 1024;

/// A run in progress.
pub(super) struct Run {
    /// The model under its shaped command (or a jog).
    pub(super) stepper: Stepper<Shaped<Box<dyn Trajectory>>>,
    /// Full chunks (shared with snapshots) and the chunk being filled.
    pub(super) chunks: Vec<Arc<[HistoryPoint]>>,
    pub(super) filling: Vec<HistoryPoint>,
    pub(super) shapes: Vec<(f64, Vec<[f64; 3]>)>,
    /// Jogging since `jog.t0_s`, if the user has grabbed the hub.
    pub(super) jog: Option<Jog>,
    /// The run goes on to here at least (s): the last tap's ringing.
    pub(super) rings_until_s: f64,
    /// The tip held aside, while it is.
    pub(super) pulled: Option<crate::model::TipPull>,
    /// Why the last pull was refused.
    pub(super) pull_refused: Option<String>,
}

impl Run {
    /// Adds the newest point.
    pub(super) fn push(&mut self, p: HistoryPoint) {
        self.filling.push(p);
        if self.filling.len() == CHUNK {
            let full: Arc<[HistoryPoint]> = std::mem::take(&mut self.filling).into();
            self.chunks.push(full);
        }
    }

    /// Replaces the newest point (the state at the latest computed time,
    /// changed by a pull).
    pub(super) fn replace_last(&mut self, p: HistoryPoint) {
        match self.filling.last_mut() {
            Some(last) => *last = p,
            None => {
                if let Some(chunk) = self.chunks.pop() {
                    let mut v = chunk.to_vec();
                    if let Some(last) = v.last_mut() {
                        *last = p;
                    }
                    self.chunks.push(v.into());
                }
            }
        }
    }

    /// The point of step `k`.
    pub(super) fn at(&self, k: usize) -> HistoryPoint {
        let (c, i) = (k / CHUNK, k % CHUNK);
        match self.chunks.get(c) {
            Some(chunk) => chunk[i],
            None => self.filling[i.min(self.filling.len().saturating_sub(1))],
        }
    }

    /// The unshaped and the shaped command at `t_s`.
    pub(super) fn commands(&self, t_s: f64) -> (Kinematics, Kinematics) {
        match &self.jog {
            None => {
                let c = self.stepper.command();
                (c.inner.sample(t_s), c.sample(t_s))
            }
            Some(j) => {
                let c = self.stepper.command();
                (
                    j.unshaped(c.inner.as_ref(), t_s),
                    j.shaped(c.inner.as_ref(), &c.impulses, t_s),
                )
            }
        }
    }
}

/// The history point at `t_s` after the model reached it under `cmd` (unshaped)
/// and `shaped` (its input): the commands are sampled once per step.
pub(super) fn point(run: &Run, t_s: f64, (cmd, shaped): (Kinematics, Kinematics)) -> HistoryPoint {
    let o = run.stepper.model().outputs();
    HistoryPoint {
        t_s,
        cmd_m: cmd.pos_m,
        ref_m: shaped.pos_m,
        hub_m: o.hub_m,
        tip_deflection_m: o.tip_deflection_m,
        hub_force_n: o.hub_force_n,
    }
}
