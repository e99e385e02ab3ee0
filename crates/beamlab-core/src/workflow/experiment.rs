//! The virtual experiment and the model's validation, as use cases: a
//! record measured on a scene's simulated beam by a virtual sensor (its
//! settings each checked), ready to identify as a file's would be; and a
//! scene's model driven by a record's hub column, its fit against the
//! record. `beamlab identify SCENE` and `--validate`, and the sandbox's
//! Identify panel, go through here.

use super::BadSetting;
use super::identify::Measured;
use crate::ident::analysis::OutputKind;
use crate::motion::Sweep;
use crate::scene::Scene;
use crate::sim::RunError;
use crate::sim::experiment::{Experiment, ExperimentRecord, Sensor, run_experiment};

/// A virtual experiment's sensor rate when none is given (Hz).
pub const EXPERIMENT_RATE_HZ: f64 = 100.0;

/// The longest virtual experiment (s).
pub const MAX_EXPERIMENT_S: f64 = 3600.0;

/// The experiments, by name.
pub const EXPERIMENT_NAMES: &str = "decay, chirp or multisine";

/// Why a virtual experiment or a validation was not done.
#[derive(Debug, Clone, thiserror::Error)]
pub enum ExperimentError {
    /// A setting that is not allowed.
    #[error(transparent)]
    Setting(#[from] BadSetting),
    /// The run itself failed (the model left its range, …).
    #[error(transparent)]
    Run(#[from] RunError),
}

/// The experiment called `name`, a chirp's sweep called `sweep`.
pub fn experiment_of(name: &str, sweep: &str) -> Result<Experiment, BadSetting> {
    match name {
        "decay" => Ok(Experiment::Decay),
        "chirp" => Ok(Experiment::Chirp(match sweep {
            "linear" => Sweep::Linear,
            "exponential" => Sweep::Exponential,
            s => {
                return Err(BadSetting::new(
                    "sweep",
                    s,
                    "expected linear or exponential",
                ));
            }
        })),
        "multisine" => Ok(Experiment::Multisine),
        e => Err(BadSetting::new(
            "experiment",
            e,
            &format!("expected {EXPERIMENT_NAMES}"),
        )),
    }
}

/// What a caller asks of a virtual experiment.
#[derive(Debug, Clone, PartialEq)]
pub struct ExperimentSettings {
    /// The experiment.
    pub experiment: Experiment,
    /// The sensor's rate (Hz); `EXPERIMENT_RATE_HZ` when None.
    pub rate_hz: Option<f64>,
    /// The measuring points, as distances from the tip (m); the first is
    /// the record's output.
    pub from_tip_m: Vec<f64>,
    /// The noise, a fraction of each channel's RMS.
    pub noise: f64,
    /// The noise generator's seed.
    pub seed: u64,
    /// The record's length (s); the experiment's own when None.
    pub duration_s: Option<f64>,
}

impl Default for ExperimentSettings {
    /// A free decay, measured by the default sensor (`Sensor::default`).
    fn default() -> Self {
        let sensor = Sensor::default();
        Self {
            experiment: Experiment::Decay,
            rate_hz: Some(sensor.rate_hz),
            from_tip_m: sensor.from_tip_m,
            noise: sensor.noise,
            seed: sensor.seed,
            duration_s: None,
        }
    }
}

impl ExperimentSettings {
    /// The sensor these settings make on `scene`, each checked against it.
    fn sensor(&self, scene: &Scene) -> Result<Sensor, BadSetting> {
        let rate = self.rate_hz.unwrap_or(EXPERIMENT_RATE_HZ);
        let fastest_hz = 1.0 / scene.dt_s;
        if !(rate.is_finite() && rate > 0.0 && rate <= fastest_hz) {
            return Err(BadSetting::new(
                "rate",
                rate,
                &format!("expected a rate in (0, {fastest_hz}] Hz (one sample per sim.dt at most)"),
            ));
        }
        if !(self.noise.is_finite() && (0.0..=1.0).contains(&self.noise)) {
            return Err(BadSetting::new(
                "noise",
                self.noise,
                "expected a fraction in [0, 1]",
            ));
        }
        let l = scene.params.beam.length_m;
        if let Some(z) = self
            .from_tip_m
            .iter()
            .find(|z| !(z.is_finite() && **z >= 0.0 && **z < l))
        {
            return Err(BadSetting::new(
                "at",
                z,
                &format!("expected a distance from the tip in [0, {l}) m"),
            ));
        }
        if let Some(d) = self.duration_s
            && !(d.is_finite() && d > 0.0 && d <= MAX_EXPERIMENT_S)
        {
            return Err(BadSetting::new(
                "duration",
                d,
                &format!("expected (0, {MAX_EXPERIMENT_S}] s"),
            ));
        }
        Ok(Sensor {
            rate_hz: rate,
            from_tip_m: self.from_tip_m.clone(),
            noise: self.noise,
            seed: self.seed,
        })
    }
}

/// The name of an experiment in reports.
pub fn experiment_name(e: Experiment) -> &'static str {
    match e {
        Experiment::Decay => "decay",
        Experiment::Chirp(_) => "chirp",
        Experiment::Multisine => "multisine",
    }
}

/// The record of the virtual experiment `s` asks for on `scene`'s beam,
/// as a record to identify (its first measuring point's deflection, the
/// hub's position as its input), and the whole record (every point).
pub fn virtual_record(
    scene: &Scene,
    s: &ExperimentSettings,
) -> Result<(Measured, ExperimentRecord), ExperimentError> {
    if s.from_tip_m.is_empty() {
        return Err(BadSetting::said("at", ": give at least one measuring point").into());
    }
    let sensor = s.sensor(scene)?;
    let rec = run_experiment(scene, s.experiment, &sensor, s.duration_s)?;
    let label = format!(
        "{} ({} experiment on the simulated beam, {} noise)",
        scene.name,
        experiment_name(s.experiment),
        s.noise
    );
    let m = Measured {
        t_s: rec.t_s.clone(),
        input: Some(rec.hub_m.clone()),
        input_is_acceleration: false,
        output: rec.outputs[0].1.clone(),
        output_kind: OutputKind::Deflection,
        rate_hz: rec.rate_hz,
        label,
        report: None,
        track: None,
    };
    Ok((m, rec))
}

/// A model validated against a record: the fit (%, `ident::fit_percent`),
/// the measured deflection and the model's, sample by sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Validation {
    /// 100 × (1 − NRMSE) of the model's deflection against the record's.
    pub fit_pct: f64,
    /// The record's deflection (m): its output, less the hub where the
    /// output is absolute.
    pub measured_m: Vec<f64>,
    /// The model's deflection at the same point (m).
    pub simulated_m: Vec<f64>,
}

/// `scene`'s model driven by the record's hub column, its deflection at
/// `from_tip_m` against the record's.
pub fn validate(
    scene: &Scene,
    m: &Measured,
    from_tip_m: f64,
) -> Result<Validation, ExperimentError> {
    let Some(hub) = &m.input else {
        return Err(BadSetting::said(
            "validate",
            ": a validation drives the model with the record's hub column, and the record has none",
        )
        .into());
    };
    let measured_m: Vec<f64> = match m.output_kind {
        OutputKind::Absolute => m.output.iter().zip(hub).map(|(y, h)| y - h).collect(),
        OutputKind::Deflection => m.output.clone(),
        other => {
            return Err(BadSetting::said(
                "validate",
                format!(
                    ": a validation compares deflections, and the record's output is {other:?}"
                ),
            )
            .into());
        }
    };
    let simulated_m =
        crate::sim::experiment::replay_hub(scene, m.t_s[0], m.rate_hz, hub, from_tip_m)?;
    Ok(Validation {
        fit_pct: crate::ident::fit_percent(&measured_m, &simulated_m),
        measured_m,
        simulated_m,
    })
}
