//! A run's time series by name: the columns of `beamlab simulate --csv`
//! (docs/formats.md), each read from a sample in one place, so the CSV and
//! the Python package's `simulate` arrays carry the same names and values.

use super::run::Sample;

/// One column: its name (unit in its suffix, or the formats page's) and
/// how a sample gives its value.
pub type Column = (&'static str, fn(&Sample) -> f64);

/// The columns, in the CSV's order: time (s), the unshaped command, the
/// shaped reference and the hub (m, x and y), the tip's deflection (m, x,
/// y and axial), the energies (J) and the force on the hub (N).
pub const COLUMNS: [Column; 16] = [
    ("t", |s| s.t_s),
    ("cmd_x", |s| s.cmd_m[0]),
    ("cmd_y", |s| s.cmd_m[1]),
    ("ref_x", |s| s.ref_m[0]),
    ("ref_y", |s| s.ref_m[1]),
    ("hub_x", |s| s.hub_m[0]),
    ("hub_y", |s| s.hub_m[1]),
    ("defl_x", |s| s.tip_deflection_m[0]),
    ("defl_y", |s| s.tip_deflection_m[1]),
    ("defl_z", |s| s.tip_deflection_m[2]),
    ("kinetic_j", |s| s.energy_j[0]),
    ("potential_j", |s| s.energy_j[1]),
    ("dissipated_j", |s| s.energy_j[2]),
    ("work_j", |s| s.energy_j[3]),
    ("force_x", |s| s.hub_force_n[0]),
    ("force_y", |s| s.hub_force_n[1]),
];

/// Every column of `samples`, by name, in the CSV's order.
pub fn columns(samples: &[Sample]) -> Vec<(&'static str, Vec<f64>)> {
    COLUMNS
        .iter()
        .map(|(name, get)| (*name, samples.iter().map(get).collect()))
        .collect()
}

/// The CSV `beamlab simulate --csv` writes: a header of the column names,
/// then one row per sample, each value in Rust's shortest round-trip form.
pub fn write_csv(samples: &[Sample], w: &mut dyn std::io::Write) -> std::io::Result<()> {
    let names: Vec<&str> = COLUMNS.iter().map(|c| c.0).collect();
    writeln!(w, "{}", names.join(","))?;
    for s in samples {
        let row: Vec<String> = COLUMNS.iter().map(|(_, get)| get(s).to_string()).collect();
        writeln!(w, "{}", row.join(","))?;
    }
    Ok(())
}
