//! The settings a refusal to read a record asks for, by the words the
//! command line, the sandbox and the Python package each name them in
//! (`setting::Ask`): one place, for every reader that asks.

use crate::setting::Ask;

/// The time column, named.
pub(crate) const ASK_TIME: Ask = Ask {
    setting: "time",
    value: "COL",
};

/// A sample counter's rate, given (Hz).
pub(crate) const ASK_RATE: Ask = Ask {
    setting: "rate",
    value: "HZ",
};
