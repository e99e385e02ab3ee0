//! The levels of a class and the beams they draw: each challenge is a
//! clamped strip of a real material with a tip mass, its damping and the
//! accelerometer that measures it, drawn uniformly within the level's
//! physical ranges by a generator seeded from the class's seed and the
//! challenge's number (the same seed, the same class).

use rand::{RngExt, SeedableRng};

/// How hard a class's beams are to measure.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Level {
    /// A steel strip, a clean sensor, no budget.
    Easy,
    /// Any of three metals, a noisier and slower sensor, six experiments.
    Medium,
    /// A heavy payload unlike the nominal one, a fast move that wakes the
    /// second mode, an offset and noisy sensor, four experiments.
    Hard,
}

impl Level {
    /// What `--difficulty` takes.
    pub const NAMES: &'static str = "easy, medium or hard";

    /// Parses `--difficulty`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "easy" => Some(Self::Easy),
            "medium" => Some(Self::Medium),
            "hard" => Some(Self::Hard),
            _ => None,
        }
    }

    /// The level's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Easy => "easy",
            Self::Medium => "medium",
            Self::Hard => "hard",
        }
    }

    /// Experiments a student may run (None: as many as they like).
    pub fn budget(self) -> Option<u32> {
        match self {
            Self::Easy => None,
            Self::Medium => Some(6),
            Self::Hard => Some(4),
        }
    }

    /// The standard move's duration (s): the hard level's is short enough
    /// to ring the second mode.
    pub fn move_duration_s(self) -> f64 {
        match self {
            Self::Hard => 0.05,
            _ => 0.1,
        }
    }
}

/// A metal: its name, Young's modulus (Pa) and density (kg/m³).
pub const MATERIALS: [(&str, f64, f64); 3] = [
    ("steel", 2.1e11, 7850.0),
    ("aluminium", 6.9e10, 2700.0),
    ("brass", 1.0e11, 8500.0),
];

/// The accelerometer a level measures with.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SensorSpec {
    /// Its fastest rate (Hz): `--rate` may ask for less.
    pub max_rate_hz: f64,
    /// White noise (m/s², standard deviation).
    pub noise_m_s2: f64,
    /// A constant offset (m/s²).
    pub offset_m_s2: f64,
    /// Its range (±, in g): beyond it, it reads its range.
    pub range_g: f64,
    /// Its resolution (m/s² a count).
    pub lsb_m_s2: f64,
}

/// A hidden beam: what the student must find out.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HiddenBeam {
    /// Free length (m).
    pub length_m: f64,
    /// Strip width (m).
    pub width_m: f64,
    /// Strip thickness (m), the bending direction's.
    pub thickness_m: f64,
    /// The metal.
    pub material: String,
    /// Its Young's modulus (Pa).
    pub youngs_pa: f64,
    /// Its density (kg/m³).
    pub density_kg_m3: f64,
    /// The tip mass it really carries (kg).
    pub tip_mass_kg: f64,
    /// The tip mass the challenge says it carries (kg).
    pub nominal_tip_mass_kg: f64,
    /// Modal damping ratio.
    pub damping_ratio: f64,
    /// The accelerometer on its tip.
    pub sensor: SensorSpec,
}

/// A uniform draw in [lo, hi].
fn between(rng: &mut rand::rngs::StdRng, (lo, hi): (f64, f64)) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

/// Challenge `number`'s beam in the class of `seed` at `level`.
pub fn draw(seed: u64, number: u32, level: Level) -> HiddenBeam {
    let mut rng = rand::rngs::StdRng::seed_from_u64(seed ^ (u64::from(number) << 40) ^ 0x6265_616d);
    let (lengths, widths, thick, masses, damping) = match level {
        Level::Easy => (
            (0.25, 0.45),
            (0.020, 0.030),
            (0.0008, 0.0012),
            (0.0, 0.02),
            (0.005, 0.02),
        ),
        Level::Medium => (
            (0.20, 0.60),
            (0.015, 0.040),
            (0.0005, 0.0020),
            (0.0, 0.05),
            (0.003, 0.03),
        ),
        Level::Hard => (
            (0.20, 0.60),
            (0.015, 0.040),
            (0.0005, 0.0020),
            (0.02, 0.10),
            (0.003, 0.03),
        ),
    };
    let (material, youngs, density) = match level {
        Level::Easy => MATERIALS[0],
        _ => MATERIALS[rng.random_range(0..MATERIALS.len())],
    };
    let nominal = between(&mut rng, masses);
    let tip_mass = match level {
        // the payload on the day is 20–40 % off the nominal one, either way
        Level::Hard => {
            let off = between(&mut rng, (0.2, 0.4)) * if rng.random::<bool>() { 1.0 } else { -1.0 };
            nominal * (1.0 + off)
        }
        _ => nominal,
    };
    let sensor = match level {
        Level::Easy => SensorSpec {
            max_rate_hz: 400.0,
            noise_m_s2: 0.05,
            offset_m_s2: 0.0,
            range_g: 16.0,
            lsb_m_s2: 0.005,
        },
        Level::Medium => SensorSpec {
            max_rate_hz: 200.0,
            noise_m_s2: 0.2,
            offset_m_s2: 0.0,
            range_g: 8.0,
            lsb_m_s2: 0.02,
        },
        Level::Hard => SensorSpec {
            max_rate_hz: 200.0,
            noise_m_s2: 0.5,
            offset_m_s2: between(&mut rng, (0.2, 0.6)),
            range_g: 4.0,
            lsb_m_s2: 0.04,
        },
    };
    HiddenBeam {
        length_m: between(&mut rng, lengths),
        width_m: between(&mut rng, widths),
        thickness_m: between(&mut rng, thick),
        material: material.to_string(),
        youngs_pa: youngs,
        density_kg_m3: density,
        tip_mass_kg: tip_mass,
        nominal_tip_mass_kg: nominal,
        damping_ratio: between(&mut rng, damping),
        sensor,
    }
}

impl HiddenBeam {
    /// The scene edits that make a base scene's beam this one.
    pub fn edits(&self) -> Vec<crate::scene::edit::Edit> {
        use crate::scene::edit::Edit;
        vec![
            Edit::remove("beam.linear_density"),
            Edit::remove("beam.ei_x"),
            Edit::remove("beam.ei_y"),
            Edit::set("beam.length", format!("{}", self.length_m)),
            Edit::set(
                "beam.section",
                format!(
                    "{{ shape = \"rectangle\", width = {}, thickness = {} }}",
                    self.width_m, self.thickness_m
                ),
            ),
            Edit::set(
                "beam.material",
                format!(
                    "{{ youngs_modulus = {}, density = {} }}",
                    self.youngs_pa, self.density_kg_m3
                ),
            ),
            Edit::set("beam.tip_mass", format!("{}", self.tip_mass_kg)),
            Edit::remove("beam.damping.ratios"),
            Edit::remove("beam.damping.rayleigh"),
            Edit::remove("beam.true_tip_mass"),
            Edit::remove("beam.freq_error"),
            Edit::set("beam.damping.ratio", format!("{}", self.damping_ratio)),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every draw lies in its level's ranges; the hard level's payload is
    /// 20–40 % off its nominal one; the same seed and number draw the same
    /// beam, another number another.
    #[test]
    fn draws_lie_in_their_ranges_and_repeat_by_seed() {
        for n in 1..=40 {
            let e = draw(3, n, Level::Easy);
            assert!(
                (0.25..=0.45).contains(&e.length_m) && e.material == "steel",
                "{e:?}"
            );
            assert!(
                (0.0008..=0.0012).contains(&e.thickness_m)
                    && (0.005..=0.02).contains(&e.damping_ratio)
            );
            assert_eq!(e.tip_mass_kg, e.nominal_tip_mass_kg);
            let h = draw(3, n, Level::Hard);
            let off = (h.tip_mass_kg / h.nominal_tip_mass_kg - 1.0).abs();
            assert!((0.2..=0.4).contains(&off), "payload {off}");
            assert!((0.2..=0.6).contains(&h.sensor.offset_m_s2));
            assert_eq!(draw(3, n, Level::Medium), draw(3, n, Level::Medium));
        }
        assert_ne!(draw(3, 1, Level::Easy), draw(3, 2, Level::Easy));
    }
}
