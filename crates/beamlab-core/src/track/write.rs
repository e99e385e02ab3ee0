//! A track written out: as the CSV record `identify` reads (a `#` prelude
//! that says how it was made, then `t [s]`, the tip's deflection, the hub
//! or clamp column, each marker's x, y and confidence; a lost sample is an
//! empty cell), as the report's lines, and as JSON.

use std::fmt::Write as _;

use super::result::Track;

/// A number for a CSV cell: empty where lost.
fn cell(out: &mut String, v: f64, decimals: usize) {
    out.push(',');
    if v.is_finite() {
        let _ = write!(out, "{v:.decimals$}");
    }
}

impl Track {
    /// The record as CSV text.
    pub fn to_csv(&self) -> String {
        let unit = self.scale.unit();
        let mut out = String::new();
        for line in self.lines() {
            let _ = writeln!(out, "# {}", line.trim_start());
        }
        out.push_str("t [s]");
        let _ = write!(out, ",tip_deflection [{unit}]");
        let hub_name = if self.hub_is_input { "hub" } else { "clamp" };
        if self.hub_motion.is_some() {
            let _ = write!(out, ",{hub_name} [{unit}]");
        }
        for k in 1..=self.points.len() {
            let _ = write!(out, ",p{k}_x [{unit}],p{k}_y [{unit}],p{k}_conf");
        }
        out.push('\n');
        let s = self.scale.mm_per_px().unwrap_or(1.0);
        let h = self.info.height as f64;
        for (i, t) in self.t_s.iter().enumerate() {
            let _ = write!(out, "{t:.6}");
            cell(&mut out, self.deflection[i], 5);
            if let Some(m) = &self.hub_motion {
                cell(&mut out, m[i], 5);
            }
            for p in &self.points {
                cell(&mut out, s * p.x_px[i], 4);
                cell(&mut out, s * (h - p.y_px[i]), 4);
                cell(&mut out, p.confidence[i], 3);
            }
            out.push('\n');
        }
        out
    }

    /// The report's lines: what was tracked and how.
    pub fn lines(&self) -> Vec<String> {
        let i = &self.info;
        let mut out = vec![format!(
            "tracked: {}, {}, {}×{} px, {} frames",
            self.source_name,
            i.format,
            i.width,
            i.height,
            self.t_s.len()
        )];
        out.push(format!("  frames timed at {}", i.timing));
        out.extend(i.dropped.iter().map(|d| format!("  {d}")));
        if self.roi.w != i.width || self.roi.h != i.height {
            out.push(format!("  region: {} (as given)", self.roi.describe()));
        }
        for (k, p) in self.points.iter().enumerate() {
            let (x, y) = p.start_px();
            let lost = p.lost();
            out.push(format!(
                "  marker {}: {} at ({x:.1}, {y:.1}) px, radius {:.1} px{}",
                k + 1,
                p.model.kind.name(),
                p.model.radius_px,
                match lost {
                    0 => String::new(),
                    n => format!(
                        ", lost in {n} frame{} (left empty)",
                        if n == 1 { "" } else { "s" }
                    ),
                }
            ));
        }
        out.push(format!("  hub: {}", self.hub_said));
        let u = self.direction;
        let amp = self
            .deflection
            .iter()
            .filter(|v| v.is_finite())
            .fold(0.0f64, |a, v| a.max(v.abs()));
        out.push(format!(
            "  tip: marker {}, along ({:.3}, {:.3}) (x right, y up), up to {amp:.2} {} from its rest",
            self.tip + 1,
            u[0],
            u[1],
            self.scale.unit()
        ));
        out.push(format!("  scale: {}", self.scale.describe()));
        out.extend(
            self.flicker
                .iter()
                .map(|f| format!("  flicker: {:.0} Hz, {}", f.freq_hz, f.source)),
        );
        out
    }

    /// What was tracked, as JSON.
    pub fn json(&self) -> serde_json::Value {
        let markers: Vec<serde_json::Value> = self
            .points
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let (x, y) = p.start_px();
                serde_json::json!({
                    "marker": k + 1,
                    "kind": p.model.kind,
                    "start_px": [x, y],
                    "radius_px": p.model.radius_px,
                    "lost_frames": p.lost(),
                    "hub": Some(k) == self.hub,
                    "tip": k == self.tip,
                })
            })
            .collect();
        serde_json::json!({
            "source": self.source_name,
            "video": self.info,
            "frames": self.t_s.len(),
            "roi_px": [self.roi.x, self.roi.y, self.roi.w, self.roi.h],
            "markers": markers,
            "hub": self.hub_said,
            "hub_is_input": self.hub_is_input,
            "direction": self.direction,
            "unit": self.scale.unit(),
            "mm_per_px": self.scale.mm_per_px(),
            "flicker": self.flicker,
        })
    }
}
