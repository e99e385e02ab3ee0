//! `beamlab tune klipper://SOCKET --axis x`: the printer's resonance test
//! run and fitted in one command. It moves the printer, so it first says
//! what it will send and asks (`--yes` skips the question; without a
//! terminal to ask on, it refuses unless given). The accelerometer is
//! captured through Klipper's API socket while the firmware's own
//! `TEST_RESONANCES` shakes the toolhead (`live::klipper::Klipper::
//! capture_while`), written as a record (`--record FILE`, else a file of
//! the session's own), and that record is what `tune` then fits, as if it
//! had been given as a file.

use std::io::{BufRead, IsTerminal, Write};
use std::path::PathBuf;
use std::time::Duration;

use beamlab::live::Address;
use beamlab::live::klipper::Klipper;
use beamlab::live::record::Recorder;
use beamlab::live::rows::Rows;

use crate::cli_tune::TuneArgs;
use crate::failure::{BadInput, Failure};

/// The longest a resonance test may take (the firmware's default sweep of
/// one axis takes about two minutes).
const TEST_MOST: Duration = Duration::from_secs(600);

/// Runs the resonance test `source` names and records it; the record.
pub(crate) fn capture(a: &TuneArgs, source: &str) -> Result<PathBuf, Failure> {
    let bad = |m: String| Failure::from(BadInput(m));
    let address = Address::parse(source).map_err(|e| bad(e.to_string()))?;
    if address.scheme != "klipper" {
        return Err(bad(format!(
            "{source}: tune runs a resonance test on a printer (klipper://SOCKET) or reads a file; a {}:// source streams plucks: `beamlab live {source}`",
            address.scheme
        )));
    }
    let axis = match a.axis.as_str() {
        "x" | "y" => a.axis.to_uppercase(),
        other => {
            return Err(bad(format!(
                "--axis {other}: expected x or y, the printer axis to shake"
            )));
        }
    };
    let script = format!("TEST_RESONANCES AXIS={axis}");
    eprintln!(
        "tune: this moves the printer: beamlab sends \"{script}\" to Klipper on {}, and records its accelerometer while the toolhead shakes",
        address.target
    );
    if !a.yes {
        ask(&script)?;
    }
    let mut printer = Klipper::open(&address).map_err(|e| bad(e.to_string()))?;
    let (rows, said) = printer
        .capture_while(&script, TEST_MOST)
        .map_err(|e| bad(e.to_string()))?;
    for s in said {
        eprintln!("tune: {s}");
    }
    let path = a.record.clone().unwrap_or_else(|| {
        std::env::temp_dir().join(format!("beamlab-resonance-test-{}.csv", std::process::id()))
    });
    let mut r = Recorder::create(&path, printer.device()).map_err(|e| bad(e.to_string()))?;
    r.write(&rows).map_err(|e| bad(e.to_string()))?;
    eprintln!(
        "tune: {} samples recorded to {}",
        rows.len(),
        path.display()
    );
    Ok(path)
}

/// Asks on the terminal whether to go on; refused where there is none to
/// ask on, or the answer is not yes.
fn ask(script: &str) -> Result<(), Failure> {
    let stdin = std::io::stdin();
    if !stdin.is_terminal() {
        return Err(BadInput(format!(
            "not run: \"{script}\" moves the printer, and there is no terminal to ask on; give --yes to run it without asking"
        ))
        .into());
    }
    eprint!("go on? [y/N] ");
    let _ = std::io::stderr().flush();
    let mut answer = String::new();
    stdin.lock().read_line(&mut answer)?;
    match answer.trim().to_lowercase().as_str() {
        "y" | "yes" => Ok(()),
        _ => Err(BadInput("not run: the printer was not moved".into()).into()),
    }
}
