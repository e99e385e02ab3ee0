//! What to track and how: the options `track` and `identify VIDEO` take
//! (which markers, where, the scale, the rate, the clamp's marker).

use super::detect::MarkerSpec;
use super::frame::Roi;

/// What to track and how (the command line's flags).
#[derive(Debug, Clone, PartialEq)]
pub struct TrackOptions {
    /// How many markers (`--points`); all found, up to 8, without it.
    pub points: Option<usize>,
    /// The region to look in (`--roi`), in the frame's pixels.
    pub roi: Option<Roi>,
    /// What the markers are (`--marker`).
    pub marker: MarkerSpec,
    /// Pixels to mm (`--scale`, `--calibrate`).
    pub scale: Scale,
    /// The capture rate (`--fps`).
    pub fps: Option<f64>,
    /// Which marker is the clamp's (`--hub`).
    pub hub: HubChoice,
    /// Points the user picked in the first frame (px): a marker is looked
    /// for near each, instead of over the whole region.
    pub at: Vec<(f64, f64)>,
}

impl Default for TrackOptions {
    fn default() -> Self {
        Self {
            points: None,
            roi: None,
            marker: MarkerSpec::Auto,
            scale: Scale::Pixels,
            fps: None,
            hub: HubChoice::Auto,
            at: Vec::new(),
        }
    }
}

/// Pixels to millimetres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scale {
    /// No scale: the record is in pixels.
    Pixels,
    /// Millimetres per pixel (`--scale`).
    MmPerPx(f64),
    /// A known length between two points of the frame (`--calibrate
    /// X1,Y1,X2,Y2,MM`, px and mm).
    Calibrated {
        /// One end (px).
        from: (f64, f64),
        /// The other end (px).
        to: (f64, f64),
        /// The length between them (mm).
        mm: f64,
    },
}

impl Scale {
    /// Parses `--calibrate X1,Y1,X2,Y2,MM`.
    pub fn calibrate(s: &str) -> Option<Self> {
        let v: Vec<f64> = s
            .split(',')
            .map(|p| p.trim().parse().ok())
            .collect::<Option<_>>()?;
        match v[..] {
            [x1, y1, x2, y2, mm]
                if mm > 0.0 && mm.is_finite() && (x1 - x2).hypot(y1 - y2) >= 1.0 =>
            {
                Some(Self::Calibrated {
                    from: (x1, y1),
                    to: (x2, y2),
                    mm,
                })
            }
            _ => None,
        }
    }

    /// Millimetres per pixel, if known.
    pub fn mm_per_px(&self) -> Option<f64> {
        match *self {
            Self::Pixels => None,
            Self::MmPerPx(s) => Some(s),
            Self::Calibrated { from, to, mm } => Some(mm / (from.0 - to.0).hypot(from.1 - to.1)),
        }
    }

    /// The scale in words.
    pub fn describe(&self) -> String {
        match *self {
            Self::Pixels => {
                "none: the record is in pixels (give a scale in mm/px, or two points a known distance apart, for mm)".into()
            }
            Self::MmPerPx(s) => format!("{s:.5} mm/px (as given)"),
            Self::Calibrated { from, to, mm } => format!(
                "{:.5} mm/px ({mm} mm between ({:.1}, {:.1}) and ({:.1}, {:.1}) px, as calibrated)",
                self.mm_per_px().unwrap_or(f64::NAN),
                from.0,
                from.1,
                to.0,
                to.1
            ),
        }
    }

    /// The record's length unit.
    pub fn unit(&self) -> &'static str {
        if self.mm_per_px().is_some() {
            "mm"
        } else {
            "px"
        }
    }
}

/// Which marker is the clamp's.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HubChoice {
    /// The marker at an end of the line that barely moves, if there is one.
    Auto,
    /// None: every marker is on the beam.
    None,
    /// This one (1-based, as the report numbers them).
    Point(usize),
}

impl HubChoice {
    /// Parses `--hub`.
    pub fn parse(s: &str) -> Option<Self> {
        match s.trim() {
            "auto" => Some(Self::Auto),
            "none" => Some(Self::None),
            n => n.parse().ok().filter(|k| *k >= 1).map(Self::Point),
        }
    }
}
