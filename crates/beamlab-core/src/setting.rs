//! A refused setting, as every layer says it: the setting by its
//! keyword and what is wrong with it. The lowest layer of the crate (it
//! imports nothing), so the numerics that check their own options
//! (`shaping::firmware::FitOptions::checked`) and the use cases above them
//! (`workflow`) refuse alike.

/// A value a caller set that is not allowed: the setting, by the name the
/// Python package's keyword gives it (`max_smoothing`), and what is wrong
/// with it. The command line says it with its flag (`--max-smoothing
/// 0.01: must be at least 0.05 …`), Python with its keyword, through
/// `BadSetting::said_as`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.said_as(str::to_string))]
pub struct BadSetting {
    /// The setting, as a keyword (lower case, words joined by `_`).
    pub setting: &'static str,
    /// What is wrong: the value given and what is allowed (`0.01: must be
    /// at least 0.05`), or, beginning with `:`, words of the setting as a
    /// whole (`: give at least one shaper`).
    pub detail: String,
}

impl BadSetting {
    /// The setting `setting` refused: `value` given, `allowed` allowed.
    pub fn new(setting: &'static str, value: impl std::fmt::Display, allowed: &str) -> Self {
        Self {
            setting,
            detail: format!("{value}: {allowed}"),
        }
    }

    /// The setting `setting` refused in words that already name the value
    /// (`freq:1..0: expected LO < HI`), or begin with `:`.
    pub fn said(setting: &'static str, detail: impl Into<String>) -> Self {
        Self {
            setting,
            detail: detail.into(),
        }
    }

    /// The refusal with the setting named as `name` says it (a flag, a
    /// keyword), then what is wrong.
    pub fn said_as(&self, name: impl Fn(&str) -> String) -> String {
        let gap = if self.detail.starts_with(':') {
            ""
        } else {
            " "
        };
        format!("{}{gap}{}", name(self.setting), self.detail)
    }

    /// The command line's flag for a setting: `--` and the keyword with
    /// `-` between its words.
    pub fn flag(setting: &str) -> String {
        format!("--{}", setting.replace('_', "-"))
    }
}
