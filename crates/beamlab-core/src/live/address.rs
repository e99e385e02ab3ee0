//! A live source's address, one string the command line and the sandbox
//! both take: `scheme://target[?key=value&…]`, as `replay://FILE?speed=2`.
//! Parsed here once, its options read by key with what each allows.

use super::error::LiveError;

/// The schemes a source takes, as a refusal lists them.
pub const SCHEMES: &str = "phyphox://HOST[:PORT] (a phone running phyphox, remote access on), \
serial://DEVICE[?baud=B&rate=HZ] (lines of numbers from a USB sensor), \
klipper://SOCKET[?chip=adxl345&sensor=NAME] (a printer's accelerometer through Klipper's API socket), \
replay://FILE[?speed=S] (a record played at its own rate; speed 0: at once)";

/// A parsed address.
#[derive(Debug, Clone, PartialEq)]
pub struct Address {
    /// The whole address, as given.
    pub text: String,
    /// Its scheme ("replay").
    pub scheme: String,
    /// What follows `://` up to the options (a file, a host, a device).
    pub target: String,
    /// Its options, in order.
    pub options: Vec<(String, String)>,
}

impl Address {
    /// Parses `text` (`scheme://target?key=value&…`).
    pub fn parse(text: &str) -> Result<Self, LiveError> {
        let bad =
            |why: &str| LiveError::Address(format!("{text}: {why}; the sources are {SCHEMES}"));
        let (scheme, rest) = text
            .split_once("://")
            .ok_or_else(|| bad("an address is scheme://target"))?;
        if scheme.is_empty() || !scheme.chars().all(|c| c.is_ascii_alphanumeric()) {
            return Err(bad("its scheme is letters and digits before ://"));
        }
        let (target, query) = rest.split_once('?').unwrap_or((rest, ""));
        if target.is_empty() {
            return Err(bad("nothing after ://"));
        }
        let mut options = Vec::new();
        for pair in query.split('&').filter(|p| !p.is_empty()) {
            let (k, v) = pair
                .split_once('=')
                .ok_or_else(|| bad(&format!("option {pair:?} is key=value")))?;
            options.push((k.to_string(), v.to_string()));
        }
        Ok(Self {
            text: text.to_string(),
            scheme: scheme.to_ascii_lowercase(),
            target: target.to_string(),
            options,
        })
    }

    /// The option `key` as given, if it is.
    pub fn option(&self, key: &str) -> Option<&str> {
        self.options
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// The option `key` as a number, `default` when absent; refused in
    /// words when it is not a number within `allowed` (said as `allows`).
    pub fn number(
        &self,
        key: &str,
        default: f64,
        allowed: impl Fn(f64) -> bool,
        allows: &str,
    ) -> Result<f64, LiveError> {
        let Some(v) = self.option(key) else {
            return Ok(default);
        };
        match v.parse::<f64>() {
            Ok(x) if x.is_finite() && allowed(x) => Ok(x),
            _ => Err(LiveError::Address(format!(
                "{}: {key}={v}: expected {allows}",
                self.text
            ))),
        }
    }

    /// Refuses an option other than `known`, naming those it takes.
    pub fn only(&self, known: &[&str]) -> Result<(), LiveError> {
        match self
            .options
            .iter()
            .find(|(k, _)| !known.contains(&k.as_str()))
        {
            Some((k, _)) => Err(LiveError::Address(format!(
                "{}: no option {k:?}; {}:// takes {}",
                self.text,
                self.scheme,
                known.join(", ")
            ))),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_address_is_its_scheme_target_and_options() {
        let a = Address::parse("replay://data/decay.csv?speed=2&x=y").unwrap();
        assert_eq!(
            (a.scheme.as_str(), a.target.as_str()),
            ("replay", "data/decay.csv")
        );
        assert_eq!(
            a.options,
            [("speed".into(), "2".into()), ("x".into(), "y".into())]
        );
        assert_eq!(
            a.number("speed", 1.0, |s| s >= 0.0, "a speed").unwrap(),
            2.0
        );
        assert_eq!(a.number("rate", 7.0, |_| true, "").unwrap(), 7.0);
        assert!(
            a.only(&["speed"])
                .unwrap_err()
                .to_string()
                .contains("no option \"x\"")
        );
        for bad in [
            "decay.csv",
            "://x",
            "replay://",
            "rep lay://x",
            "replay://x?speed",
        ] {
            let e = Address::parse(bad).unwrap_err().to_string();
            assert!(e.starts_with(bad) && e.contains("replay://FILE"), "{e}");
        }
        let a = Address::parse("replay://x?speed=-1").unwrap();
        let e = a
            .number("speed", 1.0, |s| s >= 0.0, "0 or more")
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "replay://x?speed=-1: speed=-1: expected 0 or more"
        );
    }
}
