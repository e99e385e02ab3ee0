//! A printer's resonance test written again as the printer firmware
//! RepRapFirmware's `M956` writes its captures (its
//! `src/Accelerometers/Accelerometers.cpp`): a `Sample,X,Y,Z` header, each
//! row a sample number and each axis in g, and the trailer
//! `Rate <Hz>, overflows 0`; or, a capture that broke off, the firmware's
//! words where its rows stop, and no trailer.

/// Standard gravity (mm/s² per g).
const G_MM_S2: f64 = 9806.65;

/// `klipper_csv` (the firmware Klipper's raw `#time,accel_x,accel_y,accel_z`
/// CSV, in mm/s²) as an M956 capture at `rate_hz`, in g to four decimals.
/// With `cut_with`, the capture stops three quarters of the way with those
/// words instead of the trailer.
pub fn klipper_csv_as_m956(klipper_csv: &str, rate_hz: f64, cut_with: Option<&str>) -> String {
    let rows: Vec<&str> = klipper_csv.lines().skip(1).collect();
    let keep = if cut_with.is_some() {
        rows.len() * 3 / 4
    } else {
        rows.len()
    };
    let mut out = String::from("Sample,X,Y,Z\n");
    for (k, line) in rows[..keep].iter().enumerate() {
        let g: Vec<String> = line
            .split(',')
            .skip(1)
            .map(|v| {
                let mm: f64 = v.parse().expect("a number in the Klipper CSV");
                format!("{:.4}", mm / G_MM_S2)
            })
            .collect();
        out += &format!("{k},{}\n", g.join(","));
    }
    match cut_with {
        Some(words) => out += &format!("{words}\n"),
        None => out += &format!("Rate {rate_hz}, overflows 0\n"),
    }
    out
}
