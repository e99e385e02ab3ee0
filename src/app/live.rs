//! The Live panel's worker: a live source (`live::open`) read on a thread
//! of its own, so a slow phone, a pluck being identified or a device that
//! never answers cannot freeze the window. It keeps the last
//! `TRACE_S` of the channel (a ring of samples, bounded whatever the
//! rate), the spectrum of its last `SPECTRUM_S`, each pluck as
//! `live::pluck::Plucks` identifies it, and the stream's words, in a
//! `LiveView` the panel draws; everything that comes in is written to a
//! record of the session's own, which "Save the record" copies.

use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use crate::ident::axis::AxisChoice;
use crate::ident::spectrum::magnitude_spectrum;
use crate::live::pluck::Plucks;
use crate::live::{Event, OpenWith, open};
use crate::ui::live_panel::LiveView;

/// The trace's length (s).
const TRACE_S: f64 = 10.0;
/// The most points drawn of the trace.
const TRACE_POINTS: usize = 2000;
/// The spectrum's window (s).
const SPECTRUM_S: f64 = 4.0;
/// How often the view's trace and spectrum are made again.
const REDRAW: Duration = Duration::from_millis(100);
/// Notices kept on screen.
const NOTICES: usize = 4;

/// A source being read.
pub struct LiveJob {
    view: Arc<Mutex<LiveView>>,
    stop: Arc<AtomicBool>,
    done: Arc<AtomicBool>,
    /// The record of what came in (the session's own file).
    pub record: PathBuf,
}

impl LiveJob {
    /// Opens `address` on a thread of its own and reads it until it ends
    /// or is let go; `repaint` is called when the view changed.
    pub fn start(address: &str, axis: AxisChoice, repaint: Box<dyn Fn() + Send>) -> Self {
        let record = std::env::temp_dir().join(format!(
            "beamlab-live-{}-{}.csv",
            std::process::id(),
            std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map_or(0, |d| d.as_millis())
        ));
        let view = Arc::new(Mutex::new(LiveView {
            status: format!("connecting to {address}…"),
            ..LiveView::default()
        }));
        let (stop, done) = (
            Arc::new(AtomicBool::new(false)),
            Arc::new(AtomicBool::new(false)),
        );
        let job = Self {
            view: view.clone(),
            stop: stop.clone(),
            done: done.clone(),
            record: record.clone(),
        };
        let address = address.to_string();
        std::thread::spawn(move || {
            let with = OpenWith {
                axis,
                record: Some(record),
            };
            run(&address, &with, &view, &stop, &*repaint);
            done.store(true, Ordering::SeqCst);
            repaint();
        });
        job
    }

    /// The view now.
    pub fn view(&self) -> LiveView {
        self.view.lock().map(|v| v.clone()).unwrap_or_default()
    }

    /// Whether the worker has stopped (the source ended, failed or was let
    /// go).
    pub fn done(&self) -> bool {
        self.done.load(Ordering::SeqCst)
    }

    /// Lets the source go; the worker ends at its next poll.
    pub fn stop(&self) {
        self.stop.store(true, Ordering::SeqCst);
    }
}

impl Drop for LiveJob {
    /// The source let go, and the session's record with it (saved or not:
    /// it is the next Connect's to make anew, and no temporary file stays
    /// behind).
    fn drop(&mut self) {
        self.stop();
        let _ = std::fs::remove_file(&self.record);
    }
}

/// Reads the source into `view` until it ends or `stop`.
fn run(
    address: &str,
    with: &OpenWith,
    view: &Mutex<LiveView>,
    stop: &AtomicBool,
    repaint: &dyn Fn(),
) {
    let set = |f: &mut dyn FnMut(&mut LiveView)| {
        if let Ok(mut v) = view.lock() {
            f(&mut v);
        }
    };
    let mut source = match open(address, with) {
        Ok(s) => s,
        Err(e) => {
            set(&mut |v| v.ended = Some(format!("not connected: {e}")));
            return;
        }
    };
    let stream = source.stream().clone();
    set(&mut |v| {
        v.status = format!(
            "connected: {}; {}; {} samples/s measured",
            stream.about,
            stream.channel,
            crate::ident::format_rate(stream.rate_hz)
        );
        v.unit = stream.unit.clone();
    });
    repaint();
    let rate = stream.rate_hz;
    let mut plucks = Plucks::new(&stream);
    let mut ring: VecDeque<f64> = VecDeque::new();
    let keep = (TRACE_S * rate) as usize;
    let (mut seen, mut drawn) = (0usize, Instant::now());
    let ended = loop {
        if stop.load(Ordering::SeqCst) {
            break "disconnected; the record so far is kept".to_string();
        }
        match source.poll(Duration::from_millis(100)) {
            Ok(Event::Samples(c)) => {
                seen += c.values.len();
                ring.extend(&c.values);
                while ring.len() > keep {
                    ring.pop_front();
                }
                let found = plucks.push(&c);
                if !found.is_empty() {
                    set(&mut |v| v.plucks.extend(found.iter().cloned()));
                }
                if drawn.elapsed() >= REDRAW || !found.is_empty() {
                    drawn = Instant::now();
                    let (trace, spectrum) = pictures(&ring, seen, rate);
                    set(&mut |v| {
                        v.trace = trace.clone();
                        v.spectrum = spectrum.clone();
                        v.streamed_s = seen as f64 / rate;
                    });
                    repaint();
                }
            }
            Ok(Event::Waiting) => {}
            Ok(Event::Notice(n)) => {
                set(&mut |v| {
                    v.notices.push(n.clone());
                    let extra = v.notices.len().saturating_sub(NOTICES);
                    v.notices.drain(..extra);
                });
                repaint();
            }
            Ok(Event::Ended(why)) => break why,
            Err(e) => break e.to_string(),
        }
    };
    if let Some(p) = plucks.finish() {
        set(&mut |v| v.plucks.push(p.clone()));
    }
    set(&mut |v| v.ended = Some(ended.clone()));
}

/// The trace (its time since the stream began) and the spectrum of the
/// ring's last seconds, in the channel's unit (a sinusoid of amplitude A
/// shows as A), each at most `TRACE_POINTS` points (the spectrum's
/// largest of each run of bins, so no peak is lost).
fn pictures(ring: &VecDeque<f64>, seen: usize, rate: f64) -> (Vec<[f64; 2]>, Vec<[f64; 2]>) {
    let n = ring.len();
    let first = seen - n;
    let stride = n.div_ceil(TRACE_POINTS).max(1);
    let trace = ring
        .iter()
        .enumerate()
        .step_by(stride)
        .map(|(k, v)| [(first + k) as f64 / rate, *v])
        .collect();
    let m = ((SPECTRUM_S * rate) as usize).min(n);
    if m < 64 {
        return (trace, Vec::new());
    }
    let last: Vec<f64> = ring.range(n - m..).copied().collect();
    let (f, mag) = magnitude_spectrum(&last, rate, 1);
    // the Hann window `magnitude_spectrum` applies sums to (m − 1)/2
    let gain = 4.0 / (m - 1) as f64;
    let bins = f.len().div_ceil(TRACE_POINTS).max(1);
    let spectrum = f
        .chunks(bins)
        .zip(mag.chunks(bins))
        .skip(1)
        .map(|(f, a)| [f[0], a.iter().fold(0.0f64, |m, v| m.max(*v)) * gain])
        .collect();
    (trace, spectrum)
}
