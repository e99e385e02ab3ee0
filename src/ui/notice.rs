//! A notice for the banner over the 3D view: news that fades, or a
//! problem kept until dismissed.

/// A banner's message: what happened, and whether it went wrong.
#[derive(Debug, Clone, PartialEq)]
pub struct Notice {
    /// The message.
    pub text: String,
    /// It says something went wrong (red, kept until dismissed); else it
    /// is news (green, fades after `NOTICE_FADE_S`).
    pub problem: bool,
    /// egui's time when it was first shown (s), for the fade.
    pub shown_s: Option<f64>,
}

impl Notice {
    /// News: something done (a file written).
    pub fn ok(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            problem: false,
            shown_s: None,
        }
    }

    /// Something that went wrong.
    pub fn problem(text: impl Into<String>) -> Self {
        Self {
            text: text.into(),
            problem: true,
            shown_s: None,
        }
    }
}

/// How long news stays before it has faded (s); the last second fades.
pub const NOTICE_FADE_S: f64 = 6.0;
