//! The physics thread of the sandbox: it owns the run, steps it at the
//! scene's fixed dt in step with the wall clock (times the playback speed),
//! keeps a history of everything it computed for scrubbing, and publishes the
//! latest snapshot through an `ArcSwap` (the reader never waits; no lock is
//! held across a frame). Commands come over a bounded channel. After each
//! publish it calls the `on_publish` hook (the window passes egui's
//! `request_repaint`), so `sim` knows nothing about egui.
//!
//! A divergence or a panic inside a run is caught and published as an error;
//! the thread stays alive and a reset or a new scene recovers.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, RecvTimeoutError, SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use arc_swap::ArcSwap;

pub use super::snapshot::{HistoryPoint, Snapshot};

use super::command::{scene_trajectory, shape, shaper_impulses};
use super::held_run::{CHUNK, Run, point};
use super::jog::Jog;
use super::stepper::Stepper;
use crate::scene::Scene;
use crate::shaping::Impulse;

/// What a physics thread runs: a scene and the impulses its shaper gives,
/// per axis. The sandbox takes them from the scene's `Analysis`, so a thread
/// designs nothing and builds no matrices (it steps on the scene's own,
/// `Scene::galerkin`); a shaper that could not be designed is the run's error.
#[derive(Debug, Clone)]
pub struct Program {
    /// The scene.
    pub scene: Scene,
    /// Its shaper's impulses per axis, or why there are none.
    pub impulses: Result<[Vec<Impulse>; 2], String>,
}

impl Program {
    /// A scene and its shaper's impulses, designed here.
    pub fn of(scene: Scene) -> Self {
        let impulses = shaper_impulses(&scene).map_err(|e| e.to_string());
        Self { scene, impulses }
    }
}

/// Slowest and fastest playback (× real time).
pub const SPEED_RANGE: (f64, f64) = (1.0 / 128.0, 4.0);
/// How far back the history reaches at least (s of simulated time): all of
/// a run is kept, and runs are the scene's duration.
pub const HISTORY_S: f64 = 60.0;
/// How long a jog may go on past the scene's duration (s): the history of
/// a jog is kept whole, and this bounds its memory (~60 MB).
pub const JOG_HORIZON_S: f64 = 120.0;
/// How long a tap's ringing runs on past the tap (s), where that is past
/// the scene's end: a tap at the end of a run (it stands still, its move
/// done) rings on screen instead of freezing with the run. Within the jog
/// horizon, which bounds its history.
pub const TAP_RING_S: f64 = 10.0;
/// Interval of the stored centerlines in the history (s).
const SHAPE_EVERY_S: f64 = 0.01;

/// What the UI can ask.
#[derive(Debug, Clone)]
pub enum SimCommand {
    /// Start or resume playback.
    Play,
    /// Pause.
    Pause,
    /// Playback speed (× real time), clamped to `SPEED_RANGE`.
    SetSpeed(f64),
    /// Advance this many steps (paused stepping).
    Step(usize),
    /// Show the state at this time: from the history if computed, else simulate to it.
    Seek(f64),
    /// Restart the run from t = 0.
    Reset,
    /// Replace the scene (a parameter edit or a new file) and restart.
    Load(Box<Program>),
    /// Live jog: the hub follows this target (m), shaped by the scene's
    /// shaper. The first one switches the run from its planned command to
    /// jogging at the latest computed time and starts playback; jogging ends
    /// with a reset or a new scene, or `JOG_HORIZON_S` past the scene's end.
    Jog([f64; 2]),
    /// A knock at the beam's tip (N·s along X and Y) at the latest computed
    /// time, shown from there and played on, as a jog is, for at least
    /// `TAP_RING_S` (past the scene's end, where the run stood still).
    Tap([f64; 2]),
    /// The tip held aside at this deflection from the hub's axis (m, X
    /// and Y), in the static shape of a dead tip load, at the latest
    /// computed time; the clock stands still until `Release`.
    Pull([f64; 2]),
    /// The held tip let go: it rings from there, played on as a tap is.
    Release,
    /// Fault injection, for tests of the error path: the next step of the
    /// run panics with this message, as a bug in the model would.
    InjectPanic(String),
    /// Stop the thread.
    Shutdown,
}

/// The handle the UI keeps.
pub struct SimThread {
    commands: SyncSender<SimCommand>,
    latest: Arc<ArcSwap<Snapshot>>,
    handle: Option<JoinHandle<()>>,
}

impl std::fmt::Debug for SimThread {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimThread").finish_non_exhaustive()
    }
}

struct Worker {
    scene: Scene,
    impulses: Result<[Vec<Impulse>; 2], String>,
    run: Option<Run>,
    generation: u64,
    playing: bool,
    speed: f64,
    shown_s: f64,
    error: Option<String>,
    /// A panic to raise at the next step (`SimCommand::InjectPanic`).
    fault: Option<String>,
    latest: Arc<ArcSwap<Snapshot>>,
    on_publish: Box<dyn Fn() + Send>,
}

impl Worker {
    fn start_run(&mut self) {
        self.error = None;
        self.shown_s = 0.0;
        let built = (|| -> Result<Run, String> {
            let impulses = self.impulses.as_ref().map_err(Clone::clone)?;
            let command = shape(
                scene_trajectory(&self.scene).map_err(|e| e.to_string())?,
                impulses,
            );
            let stepper = Stepper::new(&self.scene, command).map_err(|e| e.to_string())?;
            let mut run = Run {
                stepper,
                chunks: Vec::new(),
                filling: Vec::with_capacity(CHUNK),
                shapes: Vec::new(),
                jog: None,
                rings_until_s: 0.0,
                pulled: None,
                pull_refused: None,
            };
            let p = point(&run, 0.0, run.commands(0.0));
            run.push(p);
            let mut line = Vec::new();
            run.stepper.model().centerline_into(&mut line);
            run.shapes.push((0.0, line));
            Ok(run)
        })();
        match built {
            Ok(r) => self.run = Some(r),
            Err(e) => {
                self.run = None;
                self.error = Some(e);
            }
        }
    }

    /// The run's last time: the scene's duration, or the jog horizon.
    fn end_s(&self) -> f64 {
        let Some(run) = self.run.as_ref() else {
            return self.scene.duration_s;
        };
        let end = match run.jog {
            Some(_) => self.scene.duration_s + JOG_HORIZON_S,
            None => self.scene.duration_s,
        };
        end.max(run.rings_until_s)
    }

    /// Simulates up to time `t_s` (or the scene's end); a panic or a divergence becomes the error.
    fn advance_to(&mut self, t_s: f64) {
        let dt = self.scene.dt_s;
        let end = self.end_s();
        let Some(run) = self.run.as_mut() else { return };
        if run.pulled.is_some() {
            // a held tip stops the clock
            return;
        }
        let target = super::stepper::steps_in(t_s.min(end), dt);
        let every = super::stepper::steps_in(SHAPE_EVERY_S, dt).max(1);
        let fault = &mut self.fault;
        let result = catch_unwind(AssertUnwindSafe(|| -> Result<(), String> {
            while run.stepper.steps() < target {
                if let Some(m) = fault.take() {
                    panic!("{m}");
                }
                let t = run.stepper.time_at(run.stepper.steps() + 1);
                if let Some(j) = run.jog.as_mut() {
                    j.advance();
                }
                // the jog, if any, replaces the command: sampled here once
                let commands = run.commands(t);
                run.stepper
                    .step_under(commands.1)
                    .map_err(|e| e.to_string())?;
                let p = point(run, t, commands);
                run.push(p);
                if run.stepper.steps() % every == 0 {
                    let mut line = Vec::with_capacity(65);
                    run.stepper.model().centerline_into(&mut line);
                    run.shapes.push((t, line));
                }
            }
            Ok(())
        }));
        let failed = match result {
            Ok(Ok(())) => None,
            Ok(Err(e)) => Some(e),
            Err(panic) => Some(format!(
                "the simulation panicked: {}",
                panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "unknown cause".into())
            )),
        };
        if let Some(e) = failed {
            self.error = Some(e);
            self.playing = false;
        }
    }

    fn computed_s(&self) -> f64 {
        self.run.as_ref().map(|r| r.stepper.time_s()).unwrap_or(0.0)
    }

    fn publish(&mut self) {
        let mut snap = Snapshot {
            generation: self.generation,
            t_s: self.shown_s,
            computed_s: self.computed_s(),
            playing: self.playing,
            speed: self.speed,
            error: self.error.clone(),
            end_s: self.end_s(),
            ..Default::default()
        };
        if let Some(run) = &self.run {
            let dt = self.scene.dt_s;
            let k = super::stepper::steps_in(self.shown_s, dt).min(run.stepper.steps());
            snap.point = run.at(k);
            if k == run.stepper.steps() {
                run.stepper.model().centerline_into(&mut snap.centerline);
            } else {
                // the stored shape nearest the time shown
                let i = run
                    .shapes
                    .partition_point(|s| s.0 <= self.shown_s + 0.5 * dt)
                    .saturating_sub(1);
                snap.centerline = run.shapes[i].1.clone();
            }
            snap.jog_target_m = run.jog.as_ref().map(|j| j.target_m());
            snap.pull = run.pulled;
            snap.pull_refused = run.pull_refused.clone();
            snap.history = run.chunks.clone();
            if !run.filling.is_empty() {
                snap.history.push(run.filling.as_slice().into());
            }
        }
        self.latest.store(Arc::new(snap));
        (self.on_publish)();
    }

    fn handle(&mut self, c: SimCommand) -> bool {
        log::debug!("physics command {c:?}");
        match c {
            SimCommand::Play => {
                if self.shown_s >= self.end_s() - 0.5 * self.scene.dt_s {
                    self.shown_s = 0.0;
                }
                self.playing = self.error.is_none();
            }
            SimCommand::Pause => self.playing = false,
            SimCommand::SetSpeed(s) => {
                if s.is_finite() {
                    self.speed = s.clamp(SPEED_RANGE.0, SPEED_RANGE.1);
                }
            }
            SimCommand::Step(n) => {
                self.playing = false;
                let t = self.shown_s + n as f64 * self.scene.dt_s;
                self.advance_to(t);
                self.shown_s = t.min(self.computed_s());
            }
            SimCommand::Seek(t) => {
                if t.is_finite() {
                    let t = t.clamp(0.0, self.end_s());
                    self.advance_to(t);
                    self.shown_s = t.min(self.computed_s());
                }
            }
            SimCommand::Reset => {
                self.start_run();
            }
            SimCommand::Load(program) => {
                let Program { scene, impulses } = *program;
                self.scene = scene;
                self.impulses = impulses;
                self.generation += 1;
                self.start_run();
            }
            SimCommand::Jog(target) => {
                if self.error.is_none()
                    && let Some(run) = self.run.as_mut()
                {
                    let dt = self.scene.dt_s;
                    if run.jog.is_none() {
                        let t0 = run.stepper.time_s();
                        let at = run.stepper.command().inner.sample(t0);
                        run.jog = Some(Jog::new(t0, dt, at));
                    }
                    if let Some(j) = run.jog.as_mut() {
                        j.set_target(target);
                    }
                    // jogging is live: show the newest state and keep playing
                    self.shown_s = run.stepper.time_s();
                    self.playing = true;
                }
            }
            SimCommand::Tap(impulse) => {
                if self.error.is_none()
                    && let Some(run) = self.run.as_mut()
                {
                    run.stepper.model_mut().apply_tip_impulse(impulse);
                    let t = run.stepper.time_s();
                    let horizon = self.scene.duration_s + JOG_HORIZON_S;
                    run.rings_until_s = (t + TAP_RING_S).min(horizon);
                    self.shown_s = t;
                    self.playing = true;
                }
            }
            SimCommand::Pull(tip_m) => self.pull(tip_m),
            SimCommand::Release => {
                if let Some(run) = self.run.as_mut()
                    && run.pulled.take().is_some()
                {
                    let t = run.stepper.time_s();
                    let horizon = self.scene.duration_s + JOG_HORIZON_S;
                    run.rings_until_s = (t + TAP_RING_S).min(horizon);
                    run.pull_refused = None;
                    self.playing = true;
                }
            }
            SimCommand::InjectPanic(m) => self.fault = Some(m),
            SimCommand::Shutdown => return false,
        }
        true
    }
}

impl Worker {
    /// Holds the tip at `tip_m` at the latest computed time, the history's
    /// last point and the picture showing it; a refusal is kept for the
    /// snapshot and the beam stays as it was.
    fn pull(&mut self, tip_m: [f64; 2]) {
        if self.error.is_some() {
            return;
        }
        let Some(run) = self.run.as_mut() else { return };
        let t = run.stepper.time_s();
        match run.stepper.model_mut().pull_tip(tip_m) {
            Ok(p) => {
                run.pulled = Some(p);
                run.pull_refused = None;
                let now = point(run, t, run.commands(t));
                run.replace_last(now);
            }
            Err(e) => run.pull_refused = Some(e.to_string()),
        }
        self.playing = false;
        self.shown_s = t;
    }
}

impl SimThread {
    /// Starts the thread on `scene`, paused at t = 0. `on_publish` is called
    /// after every snapshot (pass the UI's repaint request).
    pub fn spawn(scene: Scene, on_publish: Box<dyn Fn() + Send>) -> Self {
        Self::run(Program::of(scene), on_publish)
    }

    /// Starts the thread on a program (a scene and its impulses), paused at
    /// t = 0.
    pub fn run(program: Program, on_publish: Box<dyn Fn() + Send>) -> Self {
        let (tx, rx) = sync_channel::<SimCommand>(64);
        let latest = Arc::new(ArcSwap::from_pointee(Snapshot::default()));
        let shared = latest.clone();
        let handle = std::thread::Builder::new()
            .name("beamlab physics".into())
            .spawn(move || worker_loop(program, rx, shared, on_publish))
            .expect("the OS refused a thread for the physics");
        Self {
            commands: tx,
            latest,
            handle: Some(handle),
        }
    }

    /// Sends a command; false when the queue is full or the thread has stopped.
    pub fn send(&self, c: SimCommand) -> bool {
        match self.commands.try_send(c) {
            Ok(()) => true,
            Err(TrySendError::Full(_)) | Err(TrySendError::Disconnected(_)) => false,
        }
    }

    /// Gives the thread a new program (it restarts on it from t = 0). Unlike
    /// [`SimThread::send`] this waits for room in the queue: a lost load
    /// would leave the thread on the old scene.
    pub fn load(&self, program: Program) -> bool {
        self.commands
            .send(SimCommand::Load(Box::new(program)))
            .is_ok()
    }

    /// The OS thread's id (a test checks that a new scene reuses the thread).
    pub fn id(&self) -> Option<std::thread::ThreadId> {
        self.handle.as_ref().map(|h| h.thread().id())
    }

    /// The latest snapshot (never blocks).
    pub fn snapshot(&self) -> Arc<Snapshot> {
        self.latest.load_full()
    }

    /// Stops the thread and waits for it.
    pub fn shutdown(mut self) {
        self.stop();
    }

    fn stop(&mut self) {
        let _ = self.commands.send(SimCommand::Shutdown);
        if let Some(h) = self.handle.take() {
            let _ = h.join();
        }
    }
}

impl Drop for SimThread {
    fn drop(&mut self) {
        self.stop();
    }
}

fn worker_loop(
    Program { scene, impulses }: Program,
    rx: Receiver<SimCommand>,
    latest: Arc<ArcSwap<Snapshot>>,
    on_publish: Box<dyn Fn() + Send>,
) {
    let mut w = Worker {
        scene,
        impulses,
        run: None,
        generation: 0,
        playing: false,
        speed: 1.0,
        shown_s: 0.0,
        error: None,
        fault: None,
        latest,
        on_publish,
    };
    w.start_run();
    w.publish();
    let mut last = Instant::now();
    loop {
        // paused: wait for a command; playing: take what is there and tick at ~250 Hz
        let first = if w.playing {
            match rx.recv_timeout(Duration::from_millis(4)) {
                Ok(c) => Some(c),
                Err(RecvTimeoutError::Timeout) => None,
                Err(RecvTimeoutError::Disconnected) => return,
            }
        } else {
            match rx.recv() {
                Ok(c) => Some(c),
                Err(_) => return,
            }
        };
        let mut changed = false;
        let was_playing = w.playing;
        if let Some(c) = first {
            if !w.handle(c) {
                return;
            }
            changed = true;
            while let Ok(c) = rx.try_recv() {
                if !w.handle(c) {
                    return;
                }
            }
            // the wall clock restarts only when playback starts, so that a
            // stream of commands (a jog) does not stop time
            if w.playing && !was_playing {
                last = Instant::now();
            }
        }
        if w.playing {
            let now = Instant::now();
            // never try to catch up more than 50 ms of wall time at once
            let wall = (now - last).as_secs_f64().min(0.05);
            last = now;
            let t = w.shown_s + wall * w.speed;
            w.advance_to(t);
            w.shown_s = t.min(w.computed_s());
            if w.shown_s >= w.end_s() - 0.5 * w.scene.dt_s {
                w.playing = false;
            }
            changed = true;
        }
        if changed {
            w.publish();
        }
    }
}
