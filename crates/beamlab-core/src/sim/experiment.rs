//! Virtual experiments on the simulated beam, as on the seed's bench: a free
//! decay (released from a first-mode deflection), a chirp (linear or
//! exponential, 0.5–30 Hz) or a multisine on the hub, watched by a virtual
//! sensor with a sample rate, measurement points along the beam and seeded
//! Gaussian noise. The record it returns is what `identify` reads from a CSV.

use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;

use super::error::RunError;
use super::stepper::Stepper;
use crate::motion::{MotionSpec, Signal, Sweep, Trajectory};
use crate::scene::Scene;

/// Which experiment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Experiment {
    /// Released from a first-mode deflection with the hub held.
    Decay,
    /// A sweep of the hub along X, then the hub held while the beam rings down.
    Chirp(Sweep),
    /// A sum of sines on the hub along X, then held.
    Multisine,
}

/// The virtual sensor.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensor {
    /// Samples per second.
    pub rate_hz: f64,
    /// Measurement points, as distances from the tip (m).
    pub from_tip_m: Vec<f64>,
    /// Noise standard deviation as a fraction of each channel's RMS.
    pub noise: f64,
    /// Noise generator seed.
    pub seed: u64,
}

impl Default for Sensor {
    fn default() -> Self {
        // the seed's camera: 100 frames/s, points 10 mm and 225 mm from the tip
        Self {
            rate_hz: 100.0,
            from_tip_m: vec![0.01],
            noise: 0.0,
            seed: 1,
        }
    }
}

/// A sampled experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentRecord {
    /// Times (s).
    pub t_s: Vec<f64>,
    /// Hub position along X (m).
    pub hub_m: Vec<f64>,
    /// Deflection along X at each measurement point (m), labelled.
    pub outputs: Vec<(String, Vec<f64>)>,
    /// Sample rate (Hz).
    pub rate_hz: f64,
}

/// The hub motion and length of an experiment on `scene`.
fn experiment_motion(
    scene: &Scene,
    e: Experiment,
    duration_s: Option<f64>,
) -> (MotionSpec, f64, f64) {
    match e {
        Experiment::Decay => (
            MotionSpec::Hold { at_m: [0.0; 2] },
            0.0,
            duration_s.unwrap_or(30.0),
        ),
        Experiment::Chirp(sweep) => {
            let sweep_s = duration_s.unwrap_or(40.0);
            (
                MotionSpec::Excitation {
                    from_m: [0.0; 2],
                    axis: 0,
                    amplitude_m: 0.002,
                    start_s: 0.5,
                    duration_s: sweep_s,
                    signal: crate::motion::Signal::Chirp {
                        f0_hz: 0.5,
                        f1_hz: 30.0,
                        sweep,
                    },
                },
                sweep_s,
                sweep_s + 30.0,
            )
        }
        Experiment::Multisine => {
            let len = duration_s.unwrap_or(40.0);
            let _ = scene;
            // lines every 0.25 Hz from 0.5 to 30 Hz
            let freqs: Vec<f64> = (2..=120).map(|k| 0.25 * k as f64).collect();
            (
                MotionSpec::Excitation {
                    from_m: [0.0; 2],
                    axis: 0,
                    amplitude_m: 0.004,
                    start_s: 0.5,
                    duration_s: len,
                    signal: Signal::Multisine { freqs_hz: freqs },
                },
                len,
                len + 30.0,
            )
        }
    }
}

/// Linear interpolation of the centerline's X deflection at arc length `s`.
pub fn deflection_at(line: &[[f64; 3]], length_m: f64, s: f64) -> f64 {
    let n = line.len();
    let u = (s / length_m).clamp(0.0, 1.0) * (n - 1) as f64;
    let i = (u.floor() as usize).min(n - 2);
    let f = u - i as f64;
    line[i][0] * (1.0 - f) + line[i + 1][0] * f
}

/// Runs the experiment on the scene's beam (its motion and shaper ignored).
/// `duration_s` sets the decay length, or the sweep length.
pub fn run_experiment(
    scene: &Scene,
    experiment: Experiment,
    sensor: &Sensor,
    duration_s: Option<f64>,
) -> Result<ExperimentRecord, RunError> {
    let (motion, _, total_s) = experiment_motion(scene, experiment, duration_s);
    let traj: Box<dyn Trajectory> = motion.build()?;
    let mut s = scene.clone();
    if experiment == Experiment::Decay && s.initial_tip_deflection_m == [0.0; 2] {
        s.initial_tip_deflection_m = [0.02, 0.0];
    }
    let mut stepper = Stepper::new(&s, traj)?;
    let dt = s.dt_s;
    let every = (1.0 / (sensor.rate_hz * dt)).round().max(1.0) as usize;
    let steps = super::stepper::steps_in(total_s, dt);
    let l = s.params.beam.length_m;
    let mut t = Vec::with_capacity(steps / every + 1);
    let mut hub = Vec::with_capacity(steps / every + 1);
    let mut outs: Vec<Vec<f64>> =
        vec![Vec::with_capacity(steps / every + 1); sensor.from_tip_m.len()];
    let mut line = Vec::new();
    stepper.run(steps, every, |st, _| -> Result<(), RunError> {
        st.model().centerline_into(&mut line);
        t.push(st.time_s());
        hub.push(st.model().outputs().hub_m[0]);
        for (o, d) in outs.iter_mut().zip(&sensor.from_tip_m) {
            o.push(deflection_at(&line, l, l - d));
        }
        Ok(())
    })?;
    let mut rng = rand::rngs::StdRng::seed_from_u64(sensor.seed);
    if sensor.noise > 0.0 {
        for o in outs.iter_mut() {
            let rms = (o.iter().map(|v| v * v).sum::<f64>() / o.len().max(1) as f64).sqrt();
            for v in o.iter_mut() {
                let z: f64 = rng.sample(StandardNormal);
                *v += sensor.noise * rms * z;
            }
        }
    }
    Ok(ExperimentRecord {
        rate_hz: 1.0 / (every as f64 * dt),
        t_s: t,
        hub_m: hub,
        outputs: sensor
            .from_tip_m
            .iter()
            .map(|d| format!("defl_{:.0}mm_from_tip", d * 1e3))
            .zip(outs)
            .collect(),
    })
}

/// Model validation: drives the scene's beam (from rest, its own motion and
/// shaper ignored) with a measured hub position along X sampled at `rate_hz`
/// from `t0_s` (splined, so velocity and acceleration are smooth), and returns
/// the deflection at `from_tip_m` from the tip at every sample. The model steps
/// at the largest step ≤ the scene's dt that divides the sample period, so the
/// input and the model keep the same clock.
pub fn replay_hub(
    scene: &Scene,
    t0_s: f64,
    rate_hz: f64,
    hub_m: &[f64],
    from_tip_m: f64,
) -> Result<Vec<f64>, RunError> {
    let period = 1.0 / rate_hz;
    let traj = crate::motion::Sampled::new(t0_s, period, hub_m, 0)?;
    let mut s = scene.clone();
    s.initial_tip_deflection_m = [0.0; 2];
    // (the tolerance keeps 0.01 / 0.001 at 10 sub-steps, not 11)
    let sub = (period / s.dt_s - 1e-9).ceil().max(1.0) as usize;
    s.dt_s = period / sub as f64;
    if hub_m.is_empty() {
        return Ok(Vec::new());
    }
    let mut stepper = Stepper::starting_at(&s, traj, t0_s)?;
    let l = s.params.beam.length_m;
    let mut line = Vec::new();
    let mut out = Vec::with_capacity(hub_m.len());
    // a sample every `sub` steps: step j ends at t₀ + j·dt
    let last = (hub_m.len() - 1) * sub;
    stepper.run(last, sub, |st, _| -> Result<(), RunError> {
        st.model().centerline_into(&mut line);
        out.push(deflection_at(&line, l, l - from_tip_m));
        Ok(())
    })?;
    Ok(out)
}
