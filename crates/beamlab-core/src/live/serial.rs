//! `serial:///dev/ttyUSB0[?baud=921600&rate=HZ]`: lines of text from a USB
//! IMU or a microcontroller, read through the `serialport` crate. Cells
//! are comma, semicolon, tab or space separated; a header is optional.
//! The columns are recognised as a file's are (`ident::recognise`: the
//! time column and its unit, a sample counter timed by `rate`, the
//! accelerometer's axes and their unit), on the first lines that arrive;
//! the rest are read with what that found. Without a header the columns
//! are taken by their count (time and one or three axes, in m/s²), and
//! that is said.
//!
//! A line cut short, or bytes that are no line of numbers (noise, or a
//! baud rate that is not the device's), are left out and counted; a line
//! that carries no rows at all within the first seconds is refused with
//! the baud rate to check.

use std::io::{ErrorKind, Read};
use std::time::{Duration, Instant};

use super::address::Address;
use super::error::LiveError;
use super::rows::{Delivery, Device, Row, Rows};
use crate::ident::analysis::OutputKind;
use crate::ident::recognise::{Choices, recognise};
use crate::ident::table::{cell_value, read_table};

/// The baud rate when the address gives none.
const DEFAULT_BAUD: u32 = 115_200;
/// Data lines the columns are recognised on.
const FIRST_LINES: usize = 32;
/// How long the first lines may take.
const FIRST_WAIT: Duration = Duration::from_secs(3);

/// How a data line is read, as recognised.
#[derive(Debug, Clone)]
struct Reading {
    separator: char,
    cells: usize,
    /// The time column, its scale to s, or the counter's rate.
    time: (usize, f64, Option<f64>),
    /// The axes' columns and scales to SI.
    outputs: Vec<(usize, f64)>,
}

/// A serial line read.
pub struct Serial {
    port: Box<dyn serialport::SerialPort>,
    device: Device,
    reading: Reading,
    partial: Vec<u8>,
    /// Lines left out since last said: cut short, and not numbers.
    cut: usize,
    noise: usize,
    rows_read: usize,
}

/// A line's cells split: its separator is the first of `,`, `;`, tab
/// present, else runs of spaces.
fn split(line: &str) -> (char, Vec<&str>) {
    for sep in [',', ';', '\t'] {
        if line.contains(sep) {
            return (sep, line.split(sep).map(str::trim).collect());
        }
    }
    (' ', line.split_whitespace().collect())
}

/// Whether a line is cells of numbers.
fn numeric(line: &str) -> bool {
    let (sep, cells) = split(line);
    !cells.is_empty()
        && cells
            .iter()
            .all(|c| cell_value(c, sep).is_some_and(|v| !v.is_nan()))
}

/// The header assumed for a line of `n` numbers, in words; None where the
/// count says nothing.
fn assumed_header(n: usize) -> Option<(&'static str, &'static str)> {
    Some(match n {
        1 => (
            "acc [m/s^2]",
            "one axis in m/s², its rate from the address's rate=",
        ),
        2 => ("time [s],acc [m/s^2]", "time in s and one axis in m/s²"),
        3 => (
            "acc_x [m/s^2],acc_y [m/s^2],acc_z [m/s^2]",
            "three axes in m/s², their rate from the address's rate=",
        ),
        4 => (
            "time [s],acc_x [m/s^2],acc_y [m/s^2],acc_z [m/s^2]",
            "time in s and three axes in m/s²",
        ),
        _ => return None,
    })
}

impl Serial {
    /// Opens the line `address` names and recognises its columns.
    pub fn open(address: &Address) -> Result<Self, LiveError> {
        address.only(&["baud", "rate"])?;
        let open = |m: String| LiveError::Open(format!("{}: {m}", address.text));
        let baud = address.number(
            "baud",
            DEFAULT_BAUD as f64,
            |b| (50.0..=1e7).contains(&b) && b.fract() == 0.0,
            "a baud rate (9600, 115200, 921600…)",
        )? as u32;
        let rate = address
            .option("rate")
            .map(|_| address.number("rate", 0.0, |r| r > 0.0, "the sample counter's rate in Hz"))
            .transpose()?;
        let port = serialport::new(&address.target, baud)
            .timeout(Duration::from_millis(50))
            .open()
            .map_err(|e| {
                open(format!(
                    "cannot open the serial port ({e}); check the cable, the device's name (ls /dev/ttyUSB* /dev/ttyACM*), and that you may use it (the dialout group)"
                ))
            })?;
        let mut me = Self {
            port,
            device: Device {
                about: String::new(),
                axes: Vec::new(),
                output_kind: OutputKind::Acceleration,
            },
            reading: Reading {
                separator: ',',
                cells: 0,
                time: (0, 1.0, None),
                outputs: Vec::new(),
            },
            partial: Vec::new(),
            cut: 0,
            noise: 0,
            rows_read: 0,
        };
        let (header, data) = me.first_lines(baud).map_err(&open)?;
        me.recognise(address, baud, rate, header, &data)
            .map_err(open)?;
        Ok(me)
    }

    /// The whole lines read within `wait`; Err at the line's end.
    fn lines(&mut self, wait: Duration) -> Result<Vec<String>, String> {
        let until = Instant::now() + wait;
        let mut buf = [0u8; 8192];
        loop {
            match self.port.read(&mut buf) {
                Ok(0) => return Err("the serial line closed".into()),
                Ok(n) => self.partial.extend_from_slice(&buf[..n]),
                Err(e) if e.kind() == ErrorKind::TimedOut || e.kind() == ErrorKind::WouldBlock => {}
                Err(e) => return Err(format!("the serial line broke ({e})")),
            }
            if self.partial.contains(&b'\n') || Instant::now() >= until {
                break;
            }
        }
        let mut out = Vec::new();
        while let Some(end) = self.partial.iter().position(|b| *b == b'\n') {
            let bytes: Vec<u8> = self.partial.drain(..=end).collect();
            match std::str::from_utf8(&bytes) {
                Ok(s) if s.chars().all(|c| !c.is_control() || c.is_whitespace()) => {
                    let s = s.trim();
                    if !s.is_empty() {
                        out.push(s.to_string());
                    }
                }
                _ => self.noise += 1,
            }
        }
        Ok(out)
    }

    /// The header (the last text line before the numbers, if any) and the
    /// first data lines.
    fn first_lines(&mut self, baud: u32) -> Result<(Option<String>, Vec<String>), String> {
        let started = Instant::now();
        let (mut header, mut data) = (None, Vec::new());
        while data.len() < FIRST_LINES && started.elapsed() < FIRST_WAIT {
            for l in self.lines(Duration::from_millis(200))? {
                if numeric(&l) {
                    data.push(l);
                } else if data.is_empty() {
                    header = Some(l);
                } else {
                    self.noise += 1;
                }
            }
        }
        if data.len() < 8 {
            return Err(if self.noise > 0 || header.is_some() {
                format!(
                    "in {:.0} s the line carried {} lines that are no rows of numbers and {} that are; is {baud} the device's baud rate (baud=…)?",
                    FIRST_WAIT.as_secs_f64(),
                    self.noise + usize::from(header.is_some()),
                    data.len()
                )
            } else {
                format!(
                    "nothing arrived in {:.0} s; is the device sending (powered, its sketch printing)?",
                    FIRST_WAIT.as_secs_f64()
                )
            });
        }
        self.noise = 0;
        Ok((header, data))
    }

    /// Recognises the columns as a file's, on the header and first lines.
    fn recognise(
        &mut self,
        address: &Address,
        baud: u32,
        rate: Option<f64>,
        header: Option<String>,
        data: &[String],
    ) -> Result<(), String> {
        let cells = split(&data[0]).1.len();
        let (header, assumed) = match header.filter(|h| split(h).1.len() == cells) {
            Some(h) => (h, None),
            None => {
                let (h, words) = assumed_header(cells).ok_or_else(|| {
                    format!("its lines hold {cells} numbers and no header names them; send a header line first (for example t,ax,ay,az)")
                })?;
                (h.to_string(), Some(words))
            }
        };
        let comma = |l: &str| split(l).1.join(",");
        let mut text = comma(&header);
        for l in data {
            text.push('\n');
            text.push_str(&comma(l));
        }
        let table = read_table(text.as_bytes(), &address.text).map_err(|e| e.to_string())?;
        let choices = Choices {
            rate_hz: rate,
            ..Choices::default()
        };
        let layout = recognise(&table, &choices).map_err(|e| e.to_string())?;
        let sel = &layout.selection;
        let (tcol, tr) = sel.time;
        self.reading = Reading {
            separator: split(&data[0]).0,
            cells,
            time: (tcol, tr.scale, tr.rate_hz),
            outputs: sel.outputs.iter().take(3).copied().collect(),
        };
        let letters = ['x', 'y', 'z'];
        self.device = Device {
            about: format!(
                "the serial line {} at {baud} baud ({}{})",
                address.target,
                layout.units,
                assumed
                    .map(|a| format!("; no header: read as {a}"))
                    .unwrap_or_default()
            ),
            axes: (0..self.reading.outputs.len())
                .map(|k| layout.axes.get(k).copied().flatten().unwrap_or(letters[k]))
                .collect(),
            output_kind: layout.output_kind,
        };
        // the first lines are rows too: read again on the first poll
        self.partial.splice(0..0, rows_text(data));
        Ok(())
    }

    /// One data line's row; None (counted) where it is cut or not numbers.
    fn row(&mut self, line: &str) -> Option<Row> {
        let (_, cells) = split(line);
        if cells.len() < self.reading.cells {
            self.cut += 1;
            return None;
        }
        let sep = self.reading.separator;
        let num = |k: usize| {
            cells
                .get(k)
                .and_then(|c| cell_value(c, sep))
                .filter(|v| v.is_finite())
        };
        let (tcol, scale, counter) = self.reading.time;
        let t = num(tcol);
        let Some(t) = t else {
            self.noise += 1;
            return None;
        };
        let t_s = counter.map_or(t * scale, |r| t / r);
        let mut values = [0.0; 3];
        for (v, (col, s)) in values.iter_mut().zip(&self.reading.outputs) {
            let Some(x) = num(*col) else {
                self.noise += 1;
                return None;
            };
            *v = x * s;
        }
        self.rows_read += 1;
        Some(Row { t_s, values })
    }
}

/// Lines as the bytes they came in, to be read again as rows.
fn rows_text(lines: &[String]) -> Vec<u8> {
    let mut b = Vec::new();
    for l in lines {
        b.extend_from_slice(l.as_bytes());
        b.push(b'\n');
    }
    b
}

impl Rows for Serial {
    fn device(&self) -> &Device {
        &self.device
    }

    fn poll_rows(&mut self, wait: Duration) -> Result<Delivery, LiveError> {
        if self.cut + self.noise > 0 {
            let said = format!(
                "{} lines left out: {} cut short, {} not numbers (noise on the line?)",
                self.cut + self.noise,
                self.cut,
                self.noise
            );
            (self.cut, self.noise) = (0, 0);
            return Ok(Delivery::Notice(said));
        }
        let lines = match self.lines(wait) {
            Ok(l) => l,
            Err(why) => {
                return Ok(Delivery::Ended(format!(
                    "{why} after {} rows",
                    self.rows_read
                )));
            }
        };
        let rows: Vec<Row> = lines.iter().filter_map(|l| self.row(l)).collect();
        Ok(if rows.is_empty() {
            Delivery::Waiting
        } else {
            Delivery::Rows(rows)
        })
    }
}
