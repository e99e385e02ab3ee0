//! `klipper:///path/to/klippy.sock[?chip=adxl345&sensor=NAME]`: the
//! printer firmware Klipper's API server (its docs/API_Server.md), a Unix
//! socket of JSON messages each ended by the byte 0x03. The accelerometer
//! is read through its chip's dump endpoint (`adxl345/dump_adxl345`,
//! `lis2dw/dump_lis2dw`, … as `chip` says), which answers with a `header`
//! naming the columns and then sends batches of `params.data` rows
//! (`[time, x, y, z]`, the MCU's clock in s and mm/s²) with the counts of
//! `errors` and `overflows` so far; a count that grows is said in words.
//!
//! The socket is on the printer's host: run beamlab there, or forward it
//! (`ssh -N -L /tmp/klippy.sock:/home/pi/printer_data/comms/klippy.sock
//! pi@printer`) and give the forwarded path.

use std::io::{ErrorKind, Read, Write};
use std::os::unix::net::UnixStream;
use std::time::Duration;

use serde_json::{Value, json};

use super::address::Address;
use super::error::LiveError;
use super::rows::{Delivery, Device, Row, Rows};
use crate::ident::analysis::OutputKind;

/// A message's end on the socket.
const END: u8 = 0x03;
/// Klipper's accelerations are in mm/s².
const MM: f64 = 1e-3;
/// How long the printer may take to answer a request.
const ANSWER_WAIT: Duration = Duration::from_secs(5);
/// The request id of the dump subscription.
const DUMP_ID: u64 = 2;

/// A printer's accelerometer, streamed.
pub struct Klipper {
    socket: UnixStream,
    device: Device,
    /// Bytes read and not yet a whole message.
    partial: Vec<u8>,
    /// The columns of time, x, y, z in a data row.
    columns: [usize; 4],
    overflows: u64,
    errors: u64,
    rows_read: usize,
    /// Words to say on the next poll (they came with rows).
    notice: Option<String>,
    /// Messages read while waiting for an answer (batches that came with
    /// the header), handed on by the first poll.
    early: Vec<Value>,
}

impl Klipper {
    /// Connects to the socket `address` names and subscribes to its
    /// accelerometer's samples.
    pub fn open(address: &Address) -> Result<Self, LiveError> {
        address.only(&["chip", "sensor"])?;
        let open = |m: String| LiveError::Open(format!("{}: {m}", address.text));
        let chip = address.option("chip").unwrap_or("adxl345");
        let sensor = address.option("sensor").unwrap_or(chip);
        let socket = UnixStream::connect(&address.target).map_err(|e| {
            open(format!(
                "no Klipper API socket there ({e}); klippy must run with -a {0} (Moonraker's installs use ~/printer_data/comms/klippy.sock), and from another computer forward it first: ssh -N -L /tmp/klippy.sock:{0} pi@printer",
                address.target
            ))
        })?;
        let mut me = Self {
            socket,
            device: Device {
                about: format!("Klipper's {chip} \"{sensor}\" on {}", address.target),
                axes: vec!['x', 'y', 'z'],
                output_kind: OutputKind::Acceleration,
            },
            partial: Vec::new(),
            columns: [0, 1, 2, 3],
            overflows: 0,
            errors: 0,
            rows_read: 0,
            notice: None,
            early: Vec::new(),
        };
        let io = |e: std::io::Error| open(format!("the socket broke ({e})"));
        me.send(&json!({"id": 1, "method": "info",
            "params": {"client_info": {"program": "beamlab", "version": env!("CARGO_PKG_VERSION")}}}))
            .map_err(io)?;
        let info = me.answer(1).map_err(&open)?;
        if let Some(state) = info["state"].as_str().filter(|s| *s != "ready") {
            let why = info["state_message"].as_str().unwrap_or("");
            return Err(open(format!(
                "the printer is not ready ({state}: {why}); fix that in its console first"
            )));
        }
        me.send(
            &json!({"id": DUMP_ID, "method": format!("{chip}/dump_{chip}"),
            "params": {"sensor": sensor, "response_template": {}}}),
        )
        .map_err(io)?;
        let header = me.answer(DUMP_ID).map_err(&open)?;
        me.columns = columns(&header["header"]).map_err(&open)?;
        Ok(me)
    }

    /// Sends one message.
    fn send(&mut self, message: &Value) -> std::io::Result<()> {
        let mut bytes = serde_json::to_vec(message)?;
        bytes.push(END);
        self.socket.write_all(&bytes)
    }

    /// The whole messages read within `wait`; Ok(None) at the socket's end.
    fn messages(&mut self, wait: Duration) -> std::io::Result<Option<Vec<Value>>> {
        self.socket
            .set_read_timeout(Some(wait.max(Duration::from_millis(1))))?;
        let mut buf = [0u8; 65536];
        match self.socket.read(&mut buf) {
            Ok(0) => return Ok(None),
            Ok(n) => self.partial.extend_from_slice(&buf[..n]),
            Err(e) if matches!(e.kind(), ErrorKind::WouldBlock | ErrorKind::TimedOut) => {}
            Err(e) => return Err(e),
        }
        let mut out = Vec::new();
        while let Some(end) = self.partial.iter().position(|b| *b == END) {
            let message: Vec<u8> = self.partial.drain(..=end).collect();
            if let Ok(v) = serde_json::from_slice::<Value>(&message[..end]) {
                out.push(v);
            }
        }
        Ok(Some(out))
    }

    /// The result of request `id`, waiting up to `ANSWER_WAIT`; the
    /// printer's error in its words.
    fn answer(&mut self, id: u64) -> Result<Value, String> {
        let until = std::time::Instant::now() + ANSWER_WAIT;
        while std::time::Instant::now() < until {
            let got = self
                .messages(Duration::from_millis(100))
                .map_err(|e| format!("the socket broke ({e})"))?;
            let Some(messages) = got else {
                return Err("the printer closed the socket before it answered".into());
            };
            let (mine, others): (Vec<Value>, Vec<Value>) =
                messages.into_iter().partition(|m| m["id"] == json!(id));
            self.early.extend(others);
            let Some(m) = mine.into_iter().next() else {
                continue;
            };
            if let Some(e) = m.get("error") {
                let said = e["message"].as_str().unwrap_or("no reason given");
                return Err(format!(
                    "the printer refused: {said}{}",
                    if id == DUMP_ID {
                        "; check the chip and the sensor's name in printer.cfg ([adxl345] is chip=adxl345, [lis2dw bed] is chip=lis2dw&sensor=bed)"
                    } else {
                        ""
                    }
                ));
            }
            return Ok(m["result"].clone());
        }
        Err(format!(
            "no answer within {:.0} s; is klippy running and not busy?",
            ANSWER_WAIT.as_secs_f64()
        ))
    }

    /// The rows of one batch; what grew in its counts, in words.
    fn batch(&mut self, params: &Value) -> (Vec<Row>, Option<String>) {
        let [t, x, y, z] = self.columns;
        let rows: Vec<Row> = params["data"]
            .as_array()
            .into_iter()
            .flatten()
            .filter_map(|r| {
                let v = |k: usize| r.get(k).and_then(Value::as_f64);
                Some(Row {
                    t_s: v(t)?,
                    values: [v(x)? * MM, v(y)? * MM, v(z)? * MM],
                })
            })
            .collect();
        self.rows_read += rows.len();
        let overflows = params["overflows"].as_u64().unwrap_or(self.overflows);
        let errors = params["errors"].as_u64().unwrap_or(self.errors);
        let mut said = Vec::new();
        if overflows > self.overflows {
            said.push(format!(
                "the printer reports {} overflows (samples its MCU could not pass on: a busy host, or a rate too high for the link)",
                overflows - self.overflows
            ));
        }
        if errors > self.errors {
            said.push(format!(
                "the printer reports {} bad reads from the chip (its wiring?)",
                errors - self.errors
            ));
        }
        (self.overflows, self.errors) = (overflows, errors);
        (rows, (!said.is_empty()).then(|| said.join("; ")))
    }
}

/// The request id of a G-code script run while capturing.
const SCRIPT_ID: u64 = 3;

impl Klipper {
    /// Runs the G-code `script` (a resonance test: `TEST_RESONANCES
    /// AXIS=X`) and captures the accelerometer's rows until the printer
    /// says it is done, waiting at most `most`: the rows, and what the
    /// printer reported on the way (overflows, bad reads) in words. The
    /// printer's refusal is its words.
    pub fn capture_while(
        &mut self,
        script: &str,
        most: Duration,
    ) -> Result<(Vec<Row>, Vec<String>), LiveError> {
        let broke =
            |e: std::io::Error| LiveError::Open(format!("the printer's socket broke ({e})"));
        self.send(
            &json!({"id": SCRIPT_ID, "method": "gcode/script", "params": {"script": script}}),
        )
        .map_err(broke)?;
        let until = std::time::Instant::now() + most;
        let (mut rows, mut said) = (Vec::new(), Vec::new());
        let mut early = std::mem::take(&mut self.early);
        while std::time::Instant::now() < until {
            let got = self.messages(Duration::from_millis(100)).map_err(broke)?;
            let Some(got) = got else {
                return Err(LiveError::Open(format!(
                    "the printer closed its socket during \"{script}\", after {} samples",
                    rows.len()
                )));
            };
            for m in early.drain(..).chain(got) {
                if m["id"] == json!(SCRIPT_ID) {
                    if let Some(e) = m.get("error") {
                        return Err(LiveError::Open(format!(
                            "the printer refused \"{script}\": {}",
                            e["message"].as_str().unwrap_or("no reason given")
                        )));
                    }
                    return Ok((rows, said));
                }
                if m.get("id").is_none() {
                    let (r, s) = self.batch(&m["params"]);
                    rows.extend(r);
                    said.extend(s);
                }
            }
        }
        Err(LiveError::Open(format!(
            "\"{script}\" had not finished after {:.0} s; the printer may still be moving",
            most.as_secs_f64()
        )))
    }
}

/// Where time, x, y and z are in a row, from the dump's header.
fn columns(header: &Value) -> Result<[usize; 4], String> {
    let names: Vec<&str> = header
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(Value::as_str)
        .collect();
    let at = |want: &str| names.iter().position(|n| *n == want);
    match (
        at("time"),
        at("x_acceleration"),
        at("y_acceleration"),
        at("z_acceleration"),
    ) {
        (Some(t), Some(x), Some(y), Some(z)) => Ok([t, x, y, z]),
        _ => Err(format!(
            "the endpoint's header is {names:?}, not an accelerometer's (time, x_acceleration, y_acceleration, z_acceleration)"
        )),
    }
}

impl Rows for Klipper {
    fn device(&self) -> &Device {
        &self.device
    }

    fn poll_rows(&mut self, wait: Duration) -> Result<Delivery, LiveError> {
        if let Some(s) = self.notice.take() {
            return Ok(Delivery::Notice(s));
        }
        let early = std::mem::take(&mut self.early);
        let messages = match self.messages(wait) {
            Ok(Some(m)) => early.into_iter().chain(m).collect::<Vec<_>>(),
            Ok(None) => {
                return Ok(Delivery::Ended(format!(
                    "the printer closed its socket after {} samples",
                    self.rows_read
                )));
            }
            Err(e) => {
                return Ok(Delivery::Ended(format!(
                    "the printer's socket broke after {} samples ({e})",
                    self.rows_read
                )));
            }
        };
        let mut rows = Vec::new();
        let mut said = None;
        for m in messages.iter().filter(|m| m.get("id").is_none()) {
            let (r, s) = self.batch(&m["params"]);
            rows.extend(r);
            said = s.or(said);
        }
        Ok(match (said, rows.is_empty()) {
            // the rows before the notice: a source says one thing a poll,
            // and rows come again on the next
            (Some(s), true) => Delivery::Notice(s),
            (Some(s), false) => {
                self.notice = Some(s);
                Delivery::Rows(rows)
            }
            (None, true) => Delivery::Waiting,
            (None, false) => Delivery::Rows(rows),
        })
    }
}
