//! `phyphox://HOST[:PORT]`: the phone app phyphox, through the remote
//! access it serves (its documentation, "Remote-interface communication").
//! `/config` names the experiment's inputs and the buffers each writes:
//! the accelerometer's, with g (`accelerometer`) or without
//! (`linear_acceleration`), x, y, z and t, never assumed by name. `/get`
//! reads them: first the last time stamp alone, then every poll what came
//! after the last one read (`t=T&accX=T|t…`: the values at the indices
//! whose time is past T). A measurement not running is started
//! (`/control?cmd=start`) and said.
//!
//! The phone's server takes one connection at a time and breaks a kept
//! alive one, so each request has its own (`http`). A request that fails
//! is tried again on the next poll from the same time stamp, so a slow or
//! dropped connection loses nothing the phone kept; a phone silent for
//! `GIVE_UP` ends the stream with what to check. A new session (the
//! experiment restarted or cleared on the phone) is read from its start.

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use serde_json::Value;

use super::address::Address;
use super::error::LiveError;
use super::http::{self, HttpError};
use super::rows::{Delivery, Device, Row, Rows};
use crate::ident::analysis::OutputKind;

/// phyphox's port on Android (an iPhone's is 80: give it).
const DEFAULT_PORT: u16 = 8080;
/// The inputs read, with the words for them.
const INPUTS: [(&str, &str); 2] = [
    ("linear_acceleration", "acceleration without g"),
    ("accelerometer", "acceleration with g"),
];
/// How long one request may take.
const REQUEST_WAIT: Duration = Duration::from_secs(2);
/// How long the phone may stay silent before the stream ends.
const GIVE_UP: Duration = Duration::from_secs(20);
/// The least time between two reads.
const POLL_EVERY: Duration = Duration::from_millis(100);

/// The buffers of the accelerometer input.
#[derive(Debug, Clone)]
struct Buffers {
    t: String,
    axes: Vec<(char, String)>,
}

/// A phone read over Wi-Fi.
pub struct Phyphox {
    addr: SocketAddr,
    device: Device,
    buffers: Buffers,
    /// The last time stamp read (s, the phone's experiment clock).
    last_t_s: Option<f64>,
    session: Option<String>,
    /// Since when the phone has not answered, and whether that was said.
    silent_since: Option<(Instant, bool)>,
    paused_said: bool,
    last_poll: Option<Instant>,
}

impl Phyphox {
    /// Connects to the phone `address` names and finds its accelerometer.
    pub fn open(address: &Address) -> Result<Self, LiveError> {
        address.only(&[])?;
        let open = |m: String| LiveError::Open(format!("{}: {m}", address.text));
        let addr = http::resolve(&address.target, DEFAULT_PORT).map_err(open)?;
        let unreachable = |e: HttpError| {
            open(if e.unreachable {
                format!(
                    "{}; check that the phone and this computer are on the same network, that phyphox shows \"Allow remote access\" checked in its menu, and the address it shows under the experiment",
                    e.said
                )
            } else {
                e.said
            })
        };
        let config = http::get(addr, "/config", REQUEST_WAIT).map_err(unreachable)?;
        let config: Value = serde_json::from_slice(&config).map_err(|e| {
            open(format!(
                "its /config is not phyphox's JSON ({e}); is this phyphox's remote access?"
            ))
        })?;
        let (buffers, kind) = accelerometer(&config).map_err(open)?;
        let title = config["localTitle"]
            .as_str()
            .or(config["title"].as_str())
            .unwrap_or("an experiment");
        let mut me = Self {
            addr,
            device: Device {
                about: format!("phyphox on {addr}, \"{title}\" ({kind})"),
                axes: buffers.axes.iter().map(|(c, _)| *c).collect(),
                output_kind: OutputKind::Acceleration,
            },
            buffers,
            last_t_s: None,
            session: None,
            silent_since: None,
            paused_said: false,
            last_poll: None,
        };
        let now = me
            .read(&format!("/get?{}=", me.buffers.t))
            .map_err(unreachable)?;
        me.session = now["status"]["session"].as_str().map(str::to_string);
        me.last_t_s = now["buffer"][&me.buffers.t]["buffer"][0].as_f64();
        if now["status"]["measuring"] == Value::Bool(false) {
            let started = me.read("/control?cmd=start").map_err(unreachable)?;
            if started["result"] != Value::Bool(true) {
                return Err(open(
                    "the measurement is not running, and phyphox refused to start it; press ▶ on the phone".into(),
                ));
            }
        }
        Ok(me)
    }

    /// One request's JSON.
    fn read(&self, path: &str) -> Result<Value, HttpError> {
        let body = http::get(self.addr, path, REQUEST_WAIT)?;
        serde_json::from_slice(&body).map_err(|e| HttpError {
            said: format!("{} answered {path} with what is not JSON ({e})", self.addr),
            unreachable: false,
        })
    }

    /// The request for what came after the last time stamp read.
    fn request(&self) -> String {
        let from = self.last_t_s.map_or("full".to_string(), |t| format!("{t}"));
        let b = &self.buffers;
        let mut q = format!("/get?{}={from}", b.t);
        for (_, name) in &b.axes {
            match self.last_t_s {
                Some(_) => q.push_str(&format!("&{name}={from}|{}", b.t)),
                None => q.push_str(&format!("&{name}=full")),
            }
        }
        q
    }

    /// The rows of one reply.
    fn rows_of(&mut self, reply: &Value) -> Vec<Row> {
        let column = |name: &str| -> Vec<f64> {
            reply["buffer"][name]["buffer"]
                .as_array()
                .map(|a| a.iter().map(|v| v.as_f64().unwrap_or(f64::NAN)).collect())
                .unwrap_or_default()
        };
        let t = column(&self.buffers.t);
        let axes: Vec<Vec<f64>> = self.buffers.axes.iter().map(|(_, n)| column(n)).collect();
        let n = axes.iter().map(Vec::len).fold(t.len(), usize::min);
        let mut rows = Vec::with_capacity(n);
        for k in 0..n {
            let mut values = [0.0; 3];
            for (v, a) in values.iter_mut().zip(&axes) {
                *v = a[k];
            }
            if t[k].is_finite() && values.iter().all(|v| v.is_finite()) {
                rows.push(Row { t_s: t[k], values });
            }
        }
        if let Some(last) = t[..n].iter().rev().find(|v| v.is_finite()) {
            self.last_t_s = Some(*last);
        }
        rows
    }

    /// A failed request: said once, and the end after `GIVE_UP`.
    fn silent(&mut self, e: HttpError) -> Delivery {
        let (since, said) = self.silent_since.get_or_insert((Instant::now(), false));
        if since.elapsed() >= GIVE_UP {
            return Delivery::Ended(format!(
                "the phone stopped answering: {} for {:.0} s; check that phyphox is still open on the phone with the screen on, and on the same network",
                e.said,
                GIVE_UP.as_secs_f64()
            ));
        }
        if *said {
            return Delivery::Waiting;
        }
        *said = true;
        Delivery::Notice(format!(
            "{}; trying again (nothing is lost: the phone keeps its samples)",
            e.said
        ))
    }
}

/// The accelerometer input's buffers, and its kind in words.
fn accelerometer(config: &Value) -> Result<(Buffers, &'static str), String> {
    let inputs = config["inputs"].as_array().cloned().unwrap_or_default();
    for (source, words) in INPUTS {
        let Some(input) = inputs.iter().find(|i| i["source"] == source) else {
            continue;
        };
        let mut t = None;
        let mut axes = Vec::new();
        for o in input["outputs"].as_array().into_iter().flatten() {
            let Some((k, v)) = o.as_object().and_then(|m| m.iter().next()) else {
                continue;
            };
            let Some(name) = v.as_str() else { continue };
            match k.as_str() {
                "t" => t = Some(name.to_string()),
                "x" | "y" | "z" => axes.push((k.chars().next().unwrap_or('x'), name.to_string())),
                _ => {}
            }
        }
        return match t {
            Some(t) if !axes.is_empty() => Ok((Buffers { t, axes }, words)),
            _ => Err(format!(
                "its {source} input writes no time buffer and axes (outputs: {}); choose one of phyphox's Acceleration experiments",
                input["outputs"]
            )),
        };
    }
    let have: Vec<String> = inputs
        .iter()
        .filter_map(|i| i["source"].as_str().map(str::to_string))
        .collect();
    Err(format!(
        "the experiment open on the phone has no accelerometer input (its inputs: {}); open \"Acceleration (without g)\" or \"Acceleration with g\" in phyphox",
        if have.is_empty() {
            "none".into()
        } else {
            have.join(", ")
        }
    ))
}

impl Rows for Phyphox {
    fn device(&self) -> &Device {
        &self.device
    }

    fn poll_rows(&mut self, wait: Duration) -> Result<Delivery, LiveError> {
        if let Some(last) = self.last_poll {
            let due = POLL_EVERY.saturating_sub(last.elapsed()).min(wait);
            std::thread::sleep(due);
        }
        self.last_poll = Some(Instant::now());
        let reply = match self.read(&self.request()) {
            Ok(r) => r,
            Err(e) => return Ok(self.silent(e)),
        };
        if self.silent_since.take().is_some_and(|(_, said)| said) {
            return Ok(Delivery::Notice("the phone answers again".into()));
        }
        let session = reply["status"]["session"].as_str().map(str::to_string);
        if session.is_some() && self.session.is_some() && session != self.session {
            self.session = session;
            self.last_t_s = None;
            return Ok(Delivery::Notice(
                "the experiment on the phone was restarted (a new session): reading it from its start".into(),
            ));
        }
        let rows = self.rows_of(&reply);
        let measuring = reply["status"]["measuring"] != Value::Bool(false);
        if rows.is_empty() && !measuring && !self.paused_said {
            self.paused_said = true;
            return Ok(Delivery::Notice(
                "the measurement on the phone is stopped; press ▶ on the phone to go on".into(),
            ));
        }
        self.paused_said &= !measuring;
        Ok(if rows.is_empty() {
            Delivery::Waiting
        } else {
            Delivery::Rows(rows)
        })
    }
}
