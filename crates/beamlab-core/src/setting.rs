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

/// A setting that would get a refused input through: the setting by its
/// keyword (`time`) and what its value is (`COL`, `HZ`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ask {
    /// The setting, as a keyword (lower case, words joined by `_`).
    pub setting: &'static str,
    /// What the value is, in capitals (`COL`, `HZ`, `X,Y,W,H`).
    pub value: &'static str,
}

/// An input refused in the domain's words, whose fix is a setting: what is
/// wrong (`the record has no time column …; its columns are a, b`), what
/// to do (`name the time column`), and the settings that do it, as data.
/// Shown as it stands it names no front end's controls; each front end
/// adds its own names for the settings through `said_as`.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{problem}; {fix}")]
pub struct Refusal {
    /// What is wrong.
    pub problem: String,
    /// What to do, in words (`name the time column`).
    pub fix: String,
    /// The settings that do it: any one of them, or all together.
    pub asks: Vec<Ask>,
    /// The asks go together (a column and its kind), not one of them.
    pub together: bool,
}

impl Refusal {
    /// A refusal `problem`, fixed by doing `fix` through any of `asks`.
    pub fn new(problem: impl Into<String>, fix: impl Into<String>, asks: &[Ask]) -> Self {
        Self {
            problem: problem.into(),
            fix: fix.into(),
            asks: asks.to_vec(),
            together: false,
        }
    }

    /// A refusal `problem`, fixed by doing `fix` through all of `asks`
    /// together.
    pub fn all(problem: impl Into<String>, fix: impl Into<String>, asks: &[Ask]) -> Self {
        Self {
            together: true,
            ..Self::new(problem, fix, asks)
        }
    }

    /// The refusal with its settings named as `speaker` names them
    /// (`…; name the time column: --time COL`).
    pub fn said_as(&self, speaker: &dyn Speaker) -> String {
        let mut asks: Vec<String> = Vec::new();
        for a in &self.asks {
            // two settings may be one control where a front end has one
            let said = speaker.ask(a);
            if !asks.contains(&said) {
                asks.push(said);
            }
        }
        if asks.is_empty() {
            return self.to_string();
        }
        let joined = asks.join(if self.together { " " } else { " or " });
        format!("{}; {}: {joined}", self.problem, self.fix)
    }
}

/// How a front end names a setting: the command line by its flag, Python
/// by its keyword, the sandbox by its control.
pub trait Speaker {
    /// The setting `setting` (a keyword) as this front end names it.
    fn setting(&self, setting: &str) -> String;
    /// The setting with a placeholder for its value (`--time COL`).
    fn ask(&self, ask: &Ask) -> String {
        format!("{} {}", self.setting(ask.setting), ask.value)
    }
}

/// Settings named by their keywords, as the Python package takes them
/// (`time=COL`).
pub struct Keywords;

impl Speaker for Keywords {
    fn setting(&self, setting: &str) -> String {
        setting.to_string()
    }
    fn ask(&self, ask: &Ask) -> String {
        format!("{}={}", ask.setting, ask.value)
    }
}

/// An error that may ask for a setting: shown with the settings named as a
/// front end names them.
pub trait SaidAs: std::fmt::Display {
    /// The error with its settings named as `speaker` names them; as
    /// `Display` shows it where it names none.
    fn said_as(&self, speaker: &dyn Speaker) -> String {
        let _ = speaker;
        self.to_string()
    }
}

impl SaidAs for BadSetting {
    fn said_as(&self, speaker: &dyn Speaker) -> String {
        BadSetting::said_as(self, |s| speaker.setting(s))
    }
}

impl SaidAs for Refusal {
    fn said_as(&self, speaker: &dyn Speaker) -> String {
        Refusal::said_as(self, speaker)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A front end with controls: two settings are one control.
    struct OneControl;
    impl Speaker for OneControl {
        fn setting(&self, _: &str) -> String {
            "a click on the marker".into()
        }
        fn ask(&self, a: &Ask) -> String {
            self.setting(a.setting)
        }
    }

    const ROI: Ask = Ask {
        setting: "roi",
        value: "X,Y,W,H",
    };
    const MARKER: Ask = Ask {
        setting: "marker",
        value: "KIND",
    };

    #[test]
    fn a_refusal_is_said_in_each_front_ends_names() {
        let r = Refusal::new("no marker found", "say where it is", &[ROI, MARKER]);
        assert_eq!(r.to_string(), "no marker found; say where it is");
        assert_eq!(
            r.said_as(&Keywords),
            "no marker found; say where it is: roi=X,Y,W,H or marker=KIND"
        );
        assert_eq!(
            r.said_as(&OneControl),
            "no marker found; say where it is: a click on the marker"
        );
        let both = Refusal::all("no hub", "name it and its kind", &[ROI, MARKER]);
        assert_eq!(
            both.said_as(&Keywords),
            "no hub; name it and its kind: roi=X,Y,W,H marker=KIND"
        );
        let bad = BadSetting::new("rate", 0, "expected a rate above 0");
        assert_eq!(
            SaidAs::said_as(&bad, &Keywords),
            "rate 0: expected a rate above 0"
        );
    }
}
