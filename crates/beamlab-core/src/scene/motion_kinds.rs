//! The motion kinds as the scene knows them: which kinds there are, which
//! `motion.` keys each takes (the loader refuses the others), and what the
//! Motion panel writes when the user switches to a kind. `scene::schema`
//! re-exports them with the rest of the key table.

/// The motion kinds, in the order the Motion panel offers them.
pub const MOTION_KINDS: &[&str] = &[
    "hold",
    "move",
    "path",
    "drawn",
    "circle",
    "figure8",
    "chirp",
    "multisine",
];

/// The motion keys each kind takes besides `kind`: the loader refuses the
/// others, so a key of another kind (or a typo'd kind) does not go
/// unnoticed. Each motion key's `only` names exactly these kinds (a test
/// holds them together).
pub const MOTION_KEYS: &[(&str, &[&str])] = &[
    ("hold", &["from"]),
    (
        "move",
        &[
            "from",
            "to",
            "duration",
            "profile",
            "start",
            "max_velocity",
            "max_acceleration",
            "max_jerk",
        ],
    ),
    (
        "path",
        &[
            "from",
            "points",
            "start",
            "max_velocity",
            "max_acceleration",
            "max_jerk",
            "corner",
        ],
    ),
    (
        "drawn",
        &[
            "from",
            "points",
            "start",
            "max_velocity",
            "max_acceleration",
        ],
    ),
    (
        "circle",
        &["from", "center", "radius", "duration", "laps", "start"],
    ),
    (
        "figure8",
        &["from", "center", "size", "duration", "laps", "start"],
    ),
    (
        "chirp",
        &[
            "from",
            "axis",
            "amplitude",
            "f0",
            "f1",
            "duration",
            "start",
            "sweep",
        ],
    ),
    (
        "multisine",
        &["from", "axis", "amplitude", "freqs", "duration", "start"],
    ),
];

/// The motion keys (after `motion.`) that `kind` takes; None when it is no
/// motion kind.
pub fn motion_keys(kind: &str) -> Option<&'static [&'static str]> {
    MOTION_KEYS
        .iter()
        .find(|(k, _)| *k == kind)
        .map(|(_, keys)| *keys)
}

/// One key a motion kind starts with (after `motion.`), and its value as
/// written, or None for the schema's starting value.
pub type MotionStart = (&'static str, Option<&'static str>);

/// What switching to a motion kind writes, key by key (after `motion.`):
/// the schema's starting value (None), or the value given where the kind
/// needs its own: a move of 0.1 s that starts after 0.1 s of rest, a lap
/// time, a 20 s excitation, the drawn default stroke.
pub const MOTION_STARTS: &[(&str, &[MotionStart])] = &[
    ("hold", &[]),
    (
        "move",
        &[
            ("to", None),
            ("duration", Some("0.1")),
            ("profile", None),
            ("start", Some("0.1")),
        ],
    ),
    (
        "path",
        &[
            ("points", None),
            ("max_velocity", None),
            ("max_acceleration", None),
            ("corner", None),
        ],
    ),
    (
        "drawn",
        &[
            (
                "points",
                Some("[[0.0, 0.0], [0.03, 0.02], [0.07, 0.02], [0.1, 0.0]]"),
            ),
            ("max_velocity", None),
            ("max_acceleration", None),
        ],
    ),
    (
        "circle",
        &[("radius", None), ("duration", Some("1.0")), ("laps", None)],
    ),
    (
        "figure8",
        &[("size", None), ("duration", Some("2.0")), ("laps", None)],
    ),
    (
        "chirp",
        &[
            ("axis", None),
            ("amplitude", None),
            ("f0", None),
            ("f1", None),
            ("duration", Some("20.0")),
        ],
    ),
    (
        "multisine",
        &[
            ("axis", None),
            ("amplitude", None),
            ("freqs", None),
            ("duration", Some("20.0")),
        ],
    ),
];
