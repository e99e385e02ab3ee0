//! Which columns of a table are the time, the hub and the output, and in
//! what units, when nobody says: read off the headers (names, units in
//! brackets, axis letters), the `#` metadata and the values themselves
//! (an epoch's size, a counter's whole numbers, gravity's magnitude).
//!
//! Every choice made here can be made by the caller instead (`Choices`);
//! what was inferred is said in `assumed`, so the report shows it. Two
//! columns that could each be the time (and disagree) are refused with the
//! flag that decides, never guessed between.

use super::IdentError;
use super::asks::{ASK_RATE, ASK_TIME};
use super::options::OutputKind;
use super::record::{STANDARD_GRAVITY_M_S2, Selection, TimeReading, unit_of};
use super::table::{CellKind, Table};
use crate::setting::{Ask, Refusal};

/// What the caller chose; `None` (or empty) is "infer it".
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Choices {
    /// The time column's name (`--time`).
    pub time: Option<String>,
    /// The hub column's name, or "none" for no hub (`--input`).
    pub input: Option<String>,
    /// The output column (`--output`).
    pub output: Option<String>,
    /// The time column's scale to seconds (`--time-units`).
    pub time_scale: Option<f64>,
    /// The hub column's scale to SI (`--units`).
    pub input_scale: Option<f64>,
    /// The output columns' scale to SI (`--output-units`, `--units`).
    pub output_scale: Option<f64>,
    /// The time column is a counter at this rate (`--rate`).
    pub rate_hz: Option<f64>,
    /// What the output is (`--output-kind`).
    pub output_kind: Option<OutputKind>,
}

/// The recognised layout of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// The family of file, as a person names it.
    pub format: &'static str,
    /// The columns to assemble; the outputs are the accelerometer's axes
    /// (one to three), or the one output column.
    pub selection: Selection,
    /// Each output's axis letter (x, y, z), where it has one.
    pub axes: Vec<Option<char>>,
    /// What the output is.
    pub output_kind: OutputKind,
    /// The hub column is an acceleration (its unit says so).
    pub input_is_acceleration: bool,
    /// How the time is read, in words.
    pub time: String,
    /// The outputs' unit, in words, and where it came from.
    pub units: String,
    /// What was inferred rather than read, in words.
    pub assumed: Vec<String>,
}

/// A column's bare name in lower case, its words split at what is not a
/// letter or digit.
fn words(header: &str) -> (String, Vec<String>) {
    let bare = unit_of(header).0.to_lowercase();
    let w = bare
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(str::to_string)
        .collect();
    (bare, w)
}

/// Names of gyroscope, magnetometer and other channels that are never the
/// beam's output.
const NOT_OUTPUT: [&str; 12] = [
    "gyro", "rot", "angular", "omega", "mag", "temp", "accuracy", "pressure", "heading", "yaw",
    "pitch", "roll",
];

/// What a column is, by its name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Time,
    Counter,
    Hub,
    Accel { linear: bool },
    Deflection,
    BareAxis,
    Other,
}

/// The role a header names, and its axis letter.
fn role_of(header: &str) -> (Role, Option<char>) {
    let (bare, w) = words(header);
    let axis = axis_letter(&w);
    let has = |s: &str| w.iter().any(|x| x.contains(s));
    if NOT_OUTPUT.iter().any(|n| has(n)) || bare.contains("deg/s") || bare.contains("rad/s") {
        return (Role::Other, axis);
    }
    let first = w.first().map(String::as_str).unwrap_or("");
    let role = if [
        "t",
        "time",
        "times",
        "timestamp",
        "seconds",
        "sec",
        "epoch",
        "elapsed",
    ]
    .contains(&first)
        || has("time")
        || has("epoch")
        || has("elapsed")
        || bare == "utc"
    {
        Role::Time
    } else if [
        "sample", "samples", "index", "idx", "n", "count", "counter", "frame", "nr", "no",
    ]
    .contains(&bare.as_str())
        || bare == "#"
    {
        Role::Counter
    } else if has("hub") || has("base") || has("stage") || has("carriage") || first == "input" {
        Role::Hub
    } else if has("acc")
        || first.starts_with("gf")
        || w.iter().any(|x| x == "a")
        || (axis.is_some() && ["ax", "ay", "az"].contains(&first))
    {
        Role::Accel {
            linear: has("linear") || has("lin") || has("user"),
        }
    } else if has("defl") || has("tip") || has("disp") || has("strain") || has("position") {
        Role::Deflection
    } else if axis.is_some() && (w.len() == 1 || w.last().is_some_and(|l| l == "axis")) {
        Role::BareAxis
    } else {
        Role::Other
    };
    (role, axis)
}

/// The axis letter a name's words carry: a word `x`, `y` or `z` (the last
/// one), or the last letter of the last word after an accelerometer's
/// prefix (`accx`, `gfx`, `ax`).
fn axis_letter(w: &[String]) -> Option<char> {
    if let Some(a) = w
        .iter()
        .rev()
        .find(|x| ["x", "y", "z"].contains(&x.as_str()))
    {
        return a.chars().next();
    }
    let last = w.last()?;
    let (head, tail) = last.split_at(last.len().checked_sub(1)?);
    let letter = tail.chars().next()?;
    (matches!(letter, 'x' | 'y' | 'z') && ["a", "acc", "accel", "gf", "f"].contains(&head))
        .then_some(letter)
}

/// Index of the column named `name` (with or without its unit).
fn find(table: &Table, name: &str) -> Result<usize, IdentError> {
    table
        .columns
        .iter()
        .position(|c| c.header == name || unit_of(&c.header).0 == name)
        .ok_or_else(|| {
            IdentError::Record(format!(
                "{}: no column \"{name}\"; the columns are: {}",
                table.path,
                table.headers().join(", ")
            ))
        })
}

/// A time candidate: its column, its scale to seconds, its tier (lower is
/// a surer time: 0 a named time with a unit or plain seconds, 1 an epoch,
/// 2 a date-time stamp, 3 a counter), and how it reads, in words.
struct TimeCandidate {
    index: usize,
    scale: f64,
    tier: u8,
    how: String,
}

/// How a numeric column named as a time reads: its unit, else an epoch by
/// the size of its values (s, ms, µs or ns since 1970), else seconds.
fn time_candidate(table: &Table, index: usize) -> Option<TimeCandidate> {
    // the firmware (its dump and the plugin's archive) writes seconds
    let firmware = table.family.is_some() || is_firmware_dump(table);
    let c = &table.columns[index];
    if !c.is_numeric() {
        return None;
    }
    let h = &c.header;
    if c.kind == CellKind::DateTime {
        return Some(TimeCandidate {
            index,
            scale: 1.0,
            tier: 2,
            how: format!("date-time stamps in \"{h}\""),
        });
    }
    if let (_, Some(scale)) = unit_of(h) {
        return Some(TimeCandidate {
            index,
            scale,
            tier: 0,
            how: format!("column \"{h}\""),
        });
    }
    let first = c.values.iter().copied().find(|v| !v.is_nan())?;
    let (scale, unit) = match first.abs() {
        v if v > 1e17 => (1e-9, "ns"),
        v if v > 1e14 => (1e-6, "µs"),
        v if v > 1e11 => (1e-3, "ms"),
        v if v > 1e8 => (1.0, "s"),
        _ => {
            return Some(TimeCandidate {
                index,
                scale: 1.0,
                tier: 0,
                how: if firmware {
                    format!("column \"{h}\" (s, the firmware's unit)")
                } else {
                    format!("column \"{h}\" (s, assumed: the header names no unit)")
                },
            });
        }
    };
    Some(TimeCandidate {
        index,
        scale,
        tier: 1,
        how: format!("epoch {unit} in \"{h}\" (the size of its values)"),
    })
}

/// The time base: the column `choices` names, else the surest candidate;
/// refused when two of the same tier disagree.
fn time_of(
    table: &Table,
    choices: &Choices,
) -> Result<(usize, TimeReading, String, bool), IdentError> {
    let reading = |scale: f64| TimeReading {
        scale: choices.time_scale.unwrap_or(scale),
        scale_given: choices.time_scale.is_some(),
        rate_hz: choices.rate_hz,
    };
    if let Some(name) = &choices.time {
        let i = find(table, name)?;
        let c = time_candidate(table, i);
        let scale = c.as_ref().map_or(1.0, |c| c.scale);
        let counter = role_of(name).0 == Role::Counter;
        return Ok((
            i,
            reading(scale),
            format!("column \"{name}\" (as chosen)"),
            counter,
        ));
    }
    let mut found: Vec<TimeCandidate> = Vec::new();
    for (i, c) in table.columns.iter().enumerate() {
        match role_of(&c.header).0 {
            Role::Time => found.extend(time_candidate(table, i)),
            Role::Counter if c.is_numeric() => found.push(TimeCandidate {
                index: i,
                scale: 1.0,
                tier: 3,
                how: format!("sample counter \"{}\"", c.header),
            }),
            _ if c.kind == CellKind::DateTime && c.is_numeric() => {
                found.extend(time_candidate(table, i))
            }
            _ => {}
        }
    }
    let Some(tier) = found.iter().map(|c| c.tier).min() else {
        return Err(Refusal::new(
            format!(
                "{}: no column is a time (a name such as t, time or timestamp, date-time stamps, or a sample counter); the columns are: {}",
                table.path,
                table.headers().join(", ")
            ),
            "name the time column",
            &[ASK_TIME],
        )
        .into());
    };
    let best: Vec<&TimeCandidate> = found.iter().filter(|c| c.tier == tier).collect();
    let span = |c: &TimeCandidate| {
        let v = &table.columns[c.index].values;
        let a = v.iter().find(|x| !x.is_nan()).copied().unwrap_or(0.0);
        let b = v.iter().rev().find(|x| !x.is_nan()).copied().unwrap_or(0.0);
        (b - a) * c.scale
    };
    if let Some(other) = best
        .iter()
        .skip(1)
        .find(|c| (span(c) - span(best[0])).abs() > 0.01 * span(best[0]).abs().max(1e-9))
    {
        return Err(Refusal::new(
            format!(
                "{}: two columns could be the time, \"{}\" and \"{}\", and they disagree",
                table.path, table.columns[best[0].index].header, table.columns[other.index].header
            ),
            "name the time column",
            &[ASK_TIME],
        )
        .into());
    }
    let c = best[0];
    let mut how = c.how.clone();
    if tier == 3 {
        match (choices.rate_hz, table.stated_rate()) {
            (Some(_), _) | (None, Some(_)) => {}
            (None, None) => {
                let said: String = table.notes.iter().map(|n| format!("; {n}")).collect();
                return Err(Refusal::new(
                    format!(
                        "{}: the time is the sample counter \"{}\" and the file names no rate{said}",
                        table.path, table.columns[c.index].header
                    ),
                    "give the sample rate",
                    &[ASK_RATE],
                )
                .into());
            }
        }
        how.push_str(" (timed at the rate below)");
    }
    Ok((c.index, reading(c.scale), how, tier == 3))
}

/// The output columns chosen, their axis letters, and what they are.
type Outputs = (Vec<usize>, Vec<Option<char>>, Role);

/// The outputs: the column `choices` names, else the accelerometer's axes
/// (the phone's linear acceleration where it gives one), else a
/// deflection column, else bare x, y, z columns.
fn outputs_of(table: &Table, choices: &Choices, skip: &[usize]) -> Result<Outputs, IdentError> {
    if let Some(name) = &choices.output {
        let i = find(table, name)?;
        let (role, axis) = role_of(&table.columns[i].header);
        return Ok((vec![i], vec![axis], role));
    }
    let roles: Vec<(usize, Role, Option<char>)> = table
        .columns
        .iter()
        .enumerate()
        .filter(|(i, c)| !skip.contains(i) && c.is_numeric())
        .map(|(i, c)| {
            let (r, a) = role_of(&c.header);
            (i, r, a)
        })
        .collect();
    let pick = |want: &dyn Fn(Role) -> bool| -> Vec<(usize, Option<char>)> {
        roles
            .iter()
            .filter(|(_, r, _)| want(*r))
            .map(|&(i, _, a)| (i, a))
            .collect()
    };
    let linear = pick(&|r| r == Role::Accel { linear: true });
    let accel = pick(&|r| r == Role::Accel { linear: false });
    let (chosen, role) = if !linear.is_empty() {
        (linear, Role::Accel { linear: true })
    } else if !accel.is_empty() {
        (accel, Role::Accel { linear: false })
    } else if let Some(&d) = pick(&|r| r == Role::Deflection).first() {
        (vec![d], Role::Deflection)
    } else {
        (pick(&|r| r == Role::BareAxis), Role::BareAxis)
    };
    // one column an axis, the first of each, at most three
    let mut seen = Vec::new();
    let chosen: Vec<(usize, Option<char>)> = chosen
        .into_iter()
        .filter(|&(_, a)| {
            a.is_none()
                || !seen.contains(&a) && {
                    seen.push(a);
                    true
                }
        })
        .take(3)
        .collect();
    if chosen.is_empty() {
        return Err(Refusal::new(
            format!(
                "{}: no column is an output (an accelerometer's accel_x or \"Acceleration x (m/s^2)\", a deflection defl_…); the columns are: {}",
                table.path,
                table.headers().join(", ")
            ),
            "name the output column",
            &[Ask {
                setting: "output",
                value: "COL",
            }],
        )
        .into());
    }
    Ok((
        chosen.iter().map(|c| c.0).collect(),
        chosen.iter().map(|c| c.1).collect(),
        role,
    ))
}

/// Whether the table is a printer firmware's accelerometer dump: its
/// header a `#` line naming `accel_` columns.
fn is_firmware_dump(table: &Table) -> bool {
    let header_commented = table.metadata.iter().any(|(l, _)| *l == table.header_line);
    header_commented
        && table
            .columns
            .iter()
            .any(|c| c.header.to_lowercase().starts_with("accel_"))
}

/// The family of file, from its header's shape.
fn format_of(table: &Table, role: Role, time_tier_counter: bool) -> &'static str {
    let headers = table.headers();
    if let Some(f) = table.family {
        f
    } else if is_firmware_dump(table) {
        "printer firmware accelerometer dump"
    } else if time_tier_counter {
        "USB IMU logger"
    } else if matches!(role, Role::Accel { .. } | Role::BareAxis) {
        "phone sensor app or accelerometer logger"
    } else if headers.first().is_some_and(|h| *h == "t") && headers.contains(&"hub_x") {
        "beamlab CSV"
    } else {
        "CSV"
    }
}

/// The outputs' unit scale: the one given, else their headers', else a
/// family's own (a printer firmware's mm/s², a phone's gF in g), else read
/// off gravity's magnitude (the mean of the axes is 1 g in the file's
/// unit), else SI; with the words that say which.
fn units_of(
    table: &Table,
    outputs: &[usize],
    role: Role,
    format: &str,
    choices: &Choices,
) -> (f64, String, Option<String>) {
    if let Some(s) = choices.output_scale {
        return (s, unit_name(s, role).to_string() + " (as given)", None);
    }
    if let (_, Some(s)) = unit_of(&table.columns[outputs[0]].header) {
        return (s, unit_name(s, role).to_string() + " (the header)", None);
    }
    let header = table.columns[outputs[0]].header.trim().to_lowercase();
    if header.ends_with("[px]") || header.ends_with("_px") || header.ends_with("(px)") {
        // a camera's track with no scale: f and ζ hold in any unit
        return (1.0, "px (a camera's track with no scale)".into(), None);
    }
    let (bare, _) = words(&table.columns[outputs[0]].header);
    if bare.starts_with("gf") {
        let s = STANDARD_GRAVITY_M_S2;
        return (s, "g (a gF column)".into(), None);
    }
    if format == super::m956::FAMILY {
        return (
            STANDARD_GRAVITY_M_S2,
            "g (RepRapFirmware's unit)".into(),
            None,
        );
    }
    if format.starts_with("printer") {
        // the firmware's accelerometer reports mm/s², in the dump and the archive
        return (1e-3, "mm/s² (the firmware's unit)".into(), None);
    }
    if matches!(role, Role::Accel { linear: false } | Role::BareAxis) && outputs.len() == 3 {
        let g = gravity_magnitude(table, outputs);
        for (s, name) in [(1.0, "m/s²"), (STANDARD_GRAVITY_M_S2, "g"), (1e-3, "mm/s²")] {
            if (g * s / STANDARD_GRAVITY_M_S2 - 1.0).abs() < 0.15 {
                let why =
                    format!("units {name}, from gravity's magnitude ({g:.4} in the file's unit)");
                return (s, format!("{name} (from gravity's magnitude)"), Some(why));
            }
        }
    }
    let assumed = matches!(role, Role::Accel { .. } | Role::BareAxis)
        .then(|| "units m/s² (the headers name none; a units setting says otherwise)".to_string());
    let name = unit_name(1.0, role);
    (
        1.0,
        format!("{name} (assumed: the headers name none)"),
        assumed,
    )
}

/// The magnitude of the axes' mean: gravity, in the file's unit.
fn gravity_magnitude(table: &Table, outputs: &[usize]) -> f64 {
    outputs
        .iter()
        .map(|&i| {
            let v = &table.columns[i].values;
            let (s, n) = v
                .iter()
                .filter(|x| !x.is_nan())
                .fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
            (s / n.max(1) as f64).powi(2)
        })
        .sum::<f64>()
        .sqrt()
}

/// A unit scale's name, for an accelerometer's or a position's column.
fn unit_name(scale: f64, role: Role) -> &'static str {
    let accel = matches!(role, Role::Accel { .. } | Role::BareAxis);
    match (scale, accel) {
        (1e-3, true) => "mm/s²",
        (1e-3, false) => "mm",
        (s, _) if s == STANDARD_GRAVITY_M_S2 => "g",
        (_, true) => "m/s²",
        (_, false) => "m",
    }
}

/// Recognises `table`'s layout, with what `choices` fixes.
pub fn recognise(table: &Table, choices: &Choices) -> Result<Layout, IdentError> {
    if !table.columns.iter().any(|c| c.is_numeric()) {
        return Err(IdentError::Record(format!(
            "{}: no column holds numbers (the columns are: {}); a record needs a time and an output column",
            table.path,
            table.headers().join(", ")
        )));
    }
    let (ti, time, how, counter) = time_of(table, choices)?;
    let mut assumed = Vec::new();
    let input = match choices.input.as_deref() {
        Some("none") => None,
        Some(name) => Some(find(table, name)?),
        None => table
            .columns
            .iter()
            .enumerate()
            .find(|(i, c)| *i != ti && c.is_numeric() && role_of(&c.header).0 == Role::Hub)
            .map(|(i, _)| i),
    };
    let mut skip = vec![ti];
    skip.extend(input);
    let (outputs, axes, role) = outputs_of(table, choices, &skip)?;
    let format = format_of(table, role, counter);
    let output_kind = match (choices.output_kind, role) {
        (Some(k), _) => k,
        (None, Role::Accel { .. }) => OutputKind::Acceleration,
        (None, Role::BareAxis) => {
            assumed.push(
                "the x, y, z columns are an accelerometer's (an output kind setting says otherwise)".into(),
            );
            OutputKind::Acceleration
        }
        (None, _)
            if unit_of(&table.columns[outputs[0]].header)
                .0
                .contains("strain") =>
        {
            OutputKind::Strain
        }
        (None, _) => OutputKind::Deflection,
    };
    let (scale, units, why) = units_of(table, &outputs, role, format, choices);
    assumed.extend(why);
    let input_unit = input.and_then(|i| unit_of(&table.columns[i].header).1);
    let input_header = input.map(|i| table.columns[i].header.to_lowercase());
    let input_is_acceleration =
        input_header.is_some_and(|h| h.contains("/s") || h.contains("acc") || h.ends_with("(g)"));
    let input_scale = choices.input_scale.or(input_unit).unwrap_or(1.0);
    Ok(Layout {
        format,
        selection: Selection {
            time: (ti, time),
            input: input.map(|i| (i, input_scale)),
            outputs: outputs.iter().map(|&i| (i, scale)).collect(),
        },
        axes,
        output_kind,
        input_is_acceleration,
        time: how,
        units,
        assumed,
    })
}
