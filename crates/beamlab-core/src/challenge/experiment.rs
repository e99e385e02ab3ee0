//! Virtual experiments on a challenge's hidden beam, measured as the
//! level's accelerometer on the tip measures: its rate (at most the
//! sensor's), a constant offset, white noise, its range (beyond which it
//! reads its range) and its resolution. A tap releases the beam from a
//! deflection; a chirp sweeps the hub 0.5–30 Hz; a step is the standard
//! move, unshaped. The record is a CSV `beamlab identify` reads. A
//! practice challenge counts its experiments in its own file (`file`).

use std::path::Path;

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

use super::ChallengeError;
use super::file::Challenge;
use crate::ident::record::STANDARD_GRAVITY_M_S2;
use crate::motion::Sweep;
use crate::sim::experiment::{Experiment, Sensor, run_experiment};

/// Which experiment.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Released from a 20 mm tip deflection, the hub held.
    Tap,
    /// The hub swept 0.5–30 Hz, then held.
    Chirp,
    /// The standard move, unshaped.
    Step,
}

impl Kind {
    /// What `--kind` takes.
    pub const NAMES: &'static str = "tap, chirp or step";

    /// Parses `--kind`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "tap" => Some(Self::Tap),
            "chirp" => Some(Self::Chirp),
            "step" => Some(Self::Step),
            _ => None,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Tap => "tap",
            Self::Chirp => "chirp",
            Self::Step => "step",
        }
    }
}

/// A measured record: times (s), the hub's position (m) where it moved,
/// the accelerometer's reading (m/s²).
#[derive(Debug, Clone, PartialEq)]
pub struct Measured {
    /// Times (s).
    pub t_s: Vec<f64>,
    /// The hub's position along x (m), for a chirp or a step.
    pub hub_m: Option<Vec<f64>>,
    /// The accelerometer's reading along x (m/s²).
    pub accel_m_s2: Vec<f64>,
    /// Its rate (Hz).
    pub rate_hz: f64,
}

/// The hub's and the tip's absolute positions at every step of the model,
/// its step a whole fraction of the sensor's period `1/rate_hz` (no longer
/// than the scene's own).
fn positions(
    ch: &Challenge,
    kind: Kind,
    rate_hz: f64,
    duration_s: Option<f64>,
) -> Result<(f64, Vec<f64>, Vec<f64>), ChallengeError> {
    let run = |e: crate::sim::RunError| ChallengeError::Run(e.to_string());
    let mut scene = ch.scene()?;
    let per_sample = (1.0 / (rate_hz * scene.dt_s) - 1e-9).ceil().max(1.0);
    scene.dt_s = 1.0 / (rate_hz * per_sample);
    let dt = scene.dt_s;
    if kind == Kind::Step {
        let mut s = scene.clone();
        s.output_dt_s = dt;
        if let Some(d) = duration_s {
            s.duration_s = d;
        }
        let r = crate::sim::run::run_scene(&s).map_err(run)?;
        let hub: Vec<f64> = r.samples.iter().map(|x| x.hub_m[0]).collect();
        let tip = r
            .samples
            .iter()
            .map(|x| x.hub_m[0] + x.tip_deflection_m[0])
            .collect();
        return Ok((dt, hub, tip));
    }
    let e = match kind {
        Kind::Tap => Experiment::Decay,
        _ => Experiment::Chirp(Sweep::Linear),
    };
    let sensor = Sensor {
        rate_hz: 1.0 / dt,
        from_tip_m: vec![0.0],
        noise: 0.0,
        seed: 1,
    };
    let r = run_experiment(&scene, e, &sensor, duration_s).map_err(run)?;
    let tip = r
        .hub_m
        .iter()
        .zip(&r.outputs[0].1)
        .map(|(h, w)| h + w)
        .collect();
    Ok((1.0 / r.rate_hz, r.hub_m, tip))
}

/// Runs experiment `kind` on `ch`'s hidden beam at `rate_hz` (the
/// sensor's fastest without it) for `duration_s`; `draw` seeds its noise.
pub fn run(
    ch: &Challenge,
    kind: Kind,
    rate_hz: Option<f64>,
    duration_s: Option<f64>,
    draw: u64,
) -> Result<Measured, ChallengeError> {
    let s = ch.hidden.beam.sensor;
    let rate = rate_hz.unwrap_or(s.max_rate_hz);
    if !(rate > 0.0 && rate <= s.max_rate_hz + 1e-9) {
        return Err(crate::setting::BadSetting::new(
            "rate",
            rate,
            &format!(
                "this challenge's sensor samples at up to {} Hz",
                s.max_rate_hz
            ),
        )
        .into());
    }
    if let Some(d) = duration_s
        && !(d > 0.5 && d <= 120.0)
    {
        return Err(crate::setting::BadSetting::new("duration", d, "expected 0.5 to 120 s").into());
    }
    let (dt, hub, tip) = positions(ch, kind, rate, duration_s)?;
    let every = ((1.0 / (rate * dt)).round() as usize).max(1);
    let mut rng = rand::rngs::StdRng::seed_from_u64(draw);
    let range = s.range_g * STANDARD_GRAVITY_M_S2;
    let (mut t, mut a, mut h) = (Vec::new(), Vec::new(), Vec::new());
    for k in (1..tip.len() - 1).step_by(every) {
        let acc = (tip[k + 1] - 2.0 * tip[k] + tip[k - 1]) / (dt * dt);
        let noise: f64 = StandardNormal.sample(&mut rng);
        let read = (acc + s.offset_m_s2 + s.noise_m_s2 * noise).clamp(-range, range);
        t.push(k as f64 * dt);
        a.push((read / s.lsb_m_s2).round() * s.lsb_m_s2);
        h.push(hub[k]);
    }
    Ok(Measured {
        t_s: t,
        hub_m: (kind != Kind::Tap).then_some(h),
        accel_m_s2: a,
        rate_hz: 1.0 / (every as f64 * dt),
    })
}

impl Measured {
    /// The record as CSV, with a `#` line that says what it is.
    pub fn to_csv(&self, ch: &Challenge, kind: Kind) -> String {
        use std::fmt::Write as _;
        let mut out = format!(
            "# beamlab challenge {}: {} experiment, accelerometer on the tip at {} Hz\n",
            ch.public.id,
            kind.name(),
            crate::ident::format_rate(self.rate_hz)
        );
        out.push_str(if self.hub_m.is_some() {
            "t [s],hub_x [m],accel_x [m/s^2]\n"
        } else {
            "t [s],accel_x [m/s^2]\n"
        });
        for (i, t) in self.t_s.iter().enumerate() {
            let _ = write!(out, "{t:.6}");
            if let Some(h) = &self.hub_m {
                let _ = write!(out, ",{:.7}", h[i]);
            }
            let _ = writeln!(out, ",{:.4}", self.accel_m_s2[i]);
        }
        out
    }
}

/// Whether the practice challenge at `path` may run one more experiment:
/// the experiments used so far (as its own file counts them), and the
/// seed of the next one's noise (each experiment draws its own); refused
/// once the budget is spent.
pub fn next(ch: &Challenge, path: &Path) -> Result<(u32, u64), ChallengeError> {
    let n = ch.hidden.experiments;
    let budget = ch.public.budget;
    if budget > 0 && n >= budget {
        return Err(ChallengeError::Refused(format!(
            "{}: the budget of {budget} experiments is spent; identify from the records you have",
            path.display()
        )));
    }
    Ok((n, draw_seed(ch.public.number, n)))
}

/// The noise seed of challenge `number`'s experiment `index` (0-based).
pub fn draw_seed(number: u32, index: u32) -> u64 {
    u64::from(number) << 32 | u64::from(index)
}

/// Counts one more experiment in the challenge file at `path` itself.
pub fn record_use(
    ch: &mut Challenge,
    path: &Path,
    kind: Kind,
    rate_hz: f64,
) -> Result<(), ChallengeError> {
    ch.add_experiment(kind.name(), rate_hz)?;
    ch.save(path)
}
