//! The camera's named viewpoints: the one list of them, which the scene
//! schema (`view.camera`), the loader, the command line's `--camera`, the
//! renderer and the sandbox's buttons all read.

/// Named viewpoints.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum CameraPreset {
    /// Three-quarter view from above.
    #[default]
    Iso,
    /// Looking along +Y: the XZ plane, where the planar beam bends.
    Front,
    /// Looking along −X: the YZ plane.
    Side,
    /// From above.
    Top,
}

impl CameraPreset {
    /// Every preset with its name, in the order the buttons show them.
    pub const ALL: [(&'static str, CameraPreset); 4] = [
        ("iso", Self::Iso),
        ("front", Self::Front),
        ("side", Self::Side),
        ("top", Self::Top),
    ];

    /// Every preset's name (`view.camera`'s choices), read off [`Self::ALL`].
    pub const NAMES: [&'static str; 4] = {
        let mut out = [""; 4];
        let mut i = 0;
        while i < Self::ALL.len() {
            out[i] = Self::ALL[i].0;
            i += 1;
        }
        out
    };

    /// The preset a name stands for.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.iter().find(|(n, _)| *n == name).map(|(_, p)| *p)
    }

    /// The preset's name.
    pub fn name(self) -> &'static str {
        Self::ALL
            .iter()
            .find(|(_, p)| *p == self)
            .map(|(n, _)| *n)
            .unwrap_or("iso")
    }
}
