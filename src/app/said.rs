//! The sandbox's names for the core's settings, so that a refusal which
//! asks for a setting points at the control that gives it (the capture
//! rate field, a click on the frame) instead of a command-line flag. A
//! record's reading has no controls in the window: it reads what the file
//! says, so a refusal there says what to change in the file.

use crate::setting::{Ask, Speaker};

/// The sandbox's words for each setting the core may ask for.
pub(crate) struct Controls;

impl Speaker for Controls {
    fn setting(&self, setting: &str) -> String {
        match setting {
            "fps" => "the capture rate field (fps) of the video panel".into(),
            "roi" | "marker" | "points" => {
                "a click on each marker in the video's first frame".into()
            }
            "hub" => "the markers you click, the clamp's first".into(),
            "time" => "a time column the reader knows by its header (t, time, timestamp)".into(),
            "rate" => "a `# data rate: … Hz` line above the header".into(),
            "output" => "an output column the reader knows by its header (accel_x, defl_…)".into(),
            "input" | "input_kind" => "a hub column headed hub_x (a position, m)".into(),
            other => format!("the setting {other}"),
        }
    }

    /// A control is named without the command line's placeholder.
    fn ask(&self, ask: &Ask) -> String {
        self.setting(ask.setting)
    }
}
