//! A measurement being opened on a thread of its own (`measured::
//! open_measured`: a record read and identified, a clip's first frame
//! decoded), so that a two-second load leaves the window drawing and the
//! sandbox can show that it is busy past `BUSY_AFTER`. The sandbox takes
//! what it gave at the frame it is done (or waits for it: a test, a
//! headless capture).

use std::path::PathBuf;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::measured::{Opened, open_measured};

/// A load shorter than this shows no busy sign (it would only flicker).
pub const BUSY_AFTER: Duration = Duration::from_millis(300);

/// A measurement being opened.
pub struct Opening {
    /// The file or folder.
    pub path: PathBuf,
    started: Instant,
    handle: JoinHandle<Opened>,
}

impl Opening {
    /// Opens `path` (the archive's `run`; a clip's markers taken as
    /// `marker_span_mm` apart) on a thread; egui is asked to draw again
    /// when it is done.
    pub fn start(
        ctx: &egui::Context,
        path: &std::path::Path,
        run: Option<&str>,
        marker_span_mm: f64,
    ) -> Self {
        let (c, p, run) = (ctx.clone(), path.to_path_buf(), run.map(str::to_string));
        Self::spawn(ctx, path, move || {
            open_measured(&c, &p, run.as_deref(), marker_span_mm)
        })
    }

    /// Runs `read` on a thread for `path`.
    fn spawn(
        ctx: &egui::Context,
        path: &std::path::Path,
        read: impl FnOnce() -> Opened + Send + 'static,
    ) -> Self {
        // a frame when the busy sign is due, if it is still reading then
        ctx.request_repaint_after(BUSY_AFTER);
        let ctx = ctx.clone();
        let handle = std::thread::spawn(move || {
            let opened = read();
            ctx.request_repaint();
            opened
        });
        Self {
            path: path.to_path_buf(),
            started: Instant::now(),
            handle,
        }
    }

    /// Whether it is done.
    pub fn done(&self) -> bool {
        self.handle.is_finished()
    }

    /// How long it has taken so far, once that is past `BUSY_AFTER`.
    pub fn busy_for(&self) -> Option<Duration> {
        Some(self.started.elapsed()).filter(|t| *t >= BUSY_AFTER)
    }

    /// What it gave (waiting for it if need be); a thread that panicked is
    /// said as a record that would not open.
    pub fn take(self) -> Result<Opened, String> {
        self.handle
            .join()
            .map_err(|_| format!("{}: reading it failed", self.path.display()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_read_is_busy_past_its_threshold_and_done_when_its_thread_is() {
        let ctx = egui::Context::default();
        let path = std::path::Path::new("slow.csv");
        let o = Opening::spawn(&ctx, path, || {
            std::thread::sleep(2 * BUSY_AFTER);
            Opened::Clip {
                path: "slow.csv".into(),
                setup: Err("a clip of nothing".into()),
            }
        });
        assert!(o.busy_for().is_none() && !o.done());
        std::thread::sleep(BUSY_AFTER + Duration::from_millis(20));
        assert!(o.busy_for().is_some_and(|t| t >= BUSY_AFTER));
        assert_eq!(o.take().unwrap().path(), path);
    }
}
