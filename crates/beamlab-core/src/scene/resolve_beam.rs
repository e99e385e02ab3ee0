//! `[beam]` resolved: the section, the material or the rigidities and the
//! density, the damping, the tip mass and the initial deflection.

use super::context::Ctx;
use super::error::SceneError;
use super::file::{BeamFile, MaterialFile, SceneFile};
use super::schema::{int_or_default, number_or_default, word_or_default};
use crate::model::Damping;

/// The beam's cross-section as drawn (and, with a material, as computed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Section {
    /// A strip: `width_m` along Y, `thickness_m` along X.
    Rectangle {
        /// m, along Y.
        width_m: f64,
        /// m, along X.
        thickness_m: f64,
    },
    /// A round rod.
    Circle {
        /// m.
        diameter_m: f64,
    },
}

/// The beam as the scene gives it (the true beam's mistune applied later).
pub(crate) struct BeamPart {
    pub length_m: f64,
    pub modes: usize,
    pub section: Section,
    pub ei_x_n_m2: f64,
    pub ei_y_n_m2: f64,
    pub torsion_gj_n_m2: f64,
    pub twist_inertia_kg_m: f64,
    pub linear_density_kg_m: f64,
    pub damping: Damping,
    pub tip_mass_kg: f64,
    pub true_tip_mass_kg: Option<f64>,
    pub initial_tip_deflection_m: [f64; 2],
    pub initial_shape: crate::model::InitialShape,
}

/// `[beam]`.
pub(crate) fn beam(cx: &Ctx, f: &SceneFile) -> Result<BeamPart, SceneError> {
    let b = &f.beam;
    let length = cx.number("beam.length", b.length)?;
    let modes_raw = int_or_default("beam.modes", b.modes);
    if !(1..=crate::model::modes::MAX_MODES as i64).contains(&modes_raw) {
        return Err(cx.invalid(
            "beam.modes",
            modes_raw,
            format!("an integer in 1..={}", crate::model::modes::MAX_MODES),
        ));
    }
    let section = section_of(cx, b)?;
    let (ei_x, ei_y, rho) = stiffness(cx, b, section)?;
    let section = section.unwrap_or(Section::Circle {
        diameter_m: length / 60.0,
    });
    let (gj, twist_inertia) = torsion(section, ei_x, rho);
    let gj = cx.positive("beam.gj", b.gj, gj)?;
    let damping = damping_of(cx, b)?;
    let tip_mass = cx.number("beam.tip_mass", b.tip_mass)?;
    let true_tip_mass = match b.true_tip_mass {
        None => None,
        Some(m) => Some(cx.non_negative("beam.true_tip_mass", Some(m), 0.0)?),
    };
    let initial_tip_deflection_m = initial_tip(cx, b, length)?;
    let initial_shape = initial_shape(cx, b)?;
    Ok(BeamPart {
        length_m: length,
        modes: modes_raw as usize,
        section,
        ei_x_n_m2: ei_x,
        ei_y_n_m2: ei_y,
        torsion_gj_n_m2: gj,
        twist_inertia_kg_m: twist_inertia,
        linear_density_kg_m: rho,
        damping,
        tip_mass_kg: tip_mass,
        true_tip_mass_kg: true_tip_mass,
        initial_tip_deflection_m,
        initial_shape,
    })
}

/// Poisson's ratio assumed for the torsional rigidity (G = E / 2(1 + ν)).
pub const POISSON_RATIO: f64 = 0.3;

/// The section's torsional rigidity GJ (N·m²) and rotary inertia per length
/// about the axis ρI_p (kg·m), with E taken from EI along X and the
/// section's own second moment (so a scene that gives EI directly gets the
/// same G as one that names a material). A rectangle's J is the thin-wall
/// series of Roark (t ≤ w): J = w t³ [1/3 − 0.21 (t/w)(1 − (t/w)⁴/12)].
pub fn torsion(section: Section, ei_x_n_m2: f64, linear_density_kg_m: f64) -> (f64, f64) {
    let (ix, ip_per_area, j) = match section {
        Section::Rectangle {
            width_m: w,
            thickness_m: t,
        } => {
            let (a, b) = (w.max(t), w.min(t));
            let r = b / a;
            (
                w * t.powi(3) / 12.0,
                (w * w + t * t) / 12.0,
                a * b.powi(3) * (1.0 / 3.0 - 0.21 * r * (1.0 - r.powi(4) / 12.0)),
            )
        }
        Section::Circle { diameter_m: d } => {
            let i = std::f64::consts::PI * d.powi(4) / 64.0;
            (i, d * d / 8.0, 2.0 * i)
        }
    };
    let e = ei_x_n_m2 / ix;
    let g = e / (2.0 * (1.0 + POISSON_RATIO));
    (g * j, linear_density_kg_m * ip_per_area)
}

/// `beam.section`, if given.
fn section_of(cx: &Ctx, b: &BeamFile) -> Result<Option<Section>, SceneError> {
    Ok(match &b.section {
        None => None,
        Some(s) => Some(match s.shape.as_str() {
            "rectangle" => Section::Rectangle {
                width_m: cx.positive("beam.section.width", s.width, f64::NAN)?,
                thickness_m: cx.positive("beam.section.thickness", s.thickness, f64::NAN)?,
            },
            "circle" => Section::Circle {
                diameter_m: cx.positive("beam.section.diameter", s.diameter, f64::NAN)?,
            },
            other => {
                return Err(cx.invalid("beam.section.shape", other, "\"rectangle\" or \"circle\""));
            }
        }),
    })
}

/// EI along X and Y and the mass per length: from a material and the
/// section, or as given.
fn stiffness(
    cx: &Ctx,
    b: &BeamFile,
    section: Option<Section>,
) -> Result<(f64, f64, f64), SceneError> {
    let material = match &b.material {
        None => None,
        Some(MaterialFile::Named(n)) => Some(match n.as_str() {
            "steel" => (2.0e11, 7850.0),
            "aluminium" | "aluminum" => (6.9e10, 2700.0),
            other => {
                return Err(cx.invalid(
                    "beam.material",
                    other,
                    "\"steel\", \"aluminium\" or { youngs_modulus, density }",
                ));
            }
        }),
        Some(MaterialFile::Props {
            youngs_modulus,
            density,
        }) => Some((
            cx.positive("beam.material.youngs_modulus", Some(*youngs_modulus), 0.0)?,
            cx.positive("beam.material.density", Some(*density), 0.0)?,
        )),
    };
    Ok(match (material, section) {
        (Some((e, dens)), Some(sec)) => {
            for key in ["ei_x", "ei_y", "linear_density"] {
                let given = match key {
                    "ei_x" => b.ei_x.is_some(),
                    "ei_y" => b.ei_y.is_some(),
                    _ => b.linear_density.is_some(),
                };
                if given {
                    return Err(cx.invalid(
                        &format!("beam.{key}"),
                        "given",
                        "either beam.ei_x / ei_y / linear_density, or a section with a material, not both",
                    ));
                }
            }
            match sec {
                Section::Rectangle {
                    width_m: w,
                    thickness_m: t,
                } => (
                    e * w * t.powi(3) / 12.0,
                    e * t * w.powi(3) / 12.0,
                    dens * w * t,
                ),
                Section::Circle { diameter_m: d } => {
                    let i = std::f64::consts::PI * d.powi(4) / 64.0;
                    (e * i, e * i, dens * std::f64::consts::PI * d * d / 4.0)
                }
            }
        }
        (Some(_), None) => {
            return Err(cx.invalid(
                "beam.material",
                "given",
                "a material together with beam.section",
            ));
        }
        _ => {
            let ei_x = cx.number("beam.ei_x", b.ei_x)?;
            // a strip's stiff direction follows its aspect ratio unless given
            let default_y = match section {
                Some(Section::Rectangle {
                    width_m,
                    thickness_m,
                }) => ei_x * (width_m / thickness_m).powi(2),
                _ => ei_x,
            };
            (
                ei_x,
                cx.positive("beam.ei_y", b.ei_y, default_y)?,
                cx.number("beam.linear_density", b.linear_density)?,
            )
        }
    })
}

/// `[beam.damping]`.
fn damping_of(cx: &Ctx, b: &BeamFile) -> Result<Damping, SceneError> {
    Ok(match &b.damping {
        None => Damping::default(),
        Some(d) => {
            let given = [d.ratio.is_some(), d.ratios.is_some(), d.rayleigh.is_some()]
                .iter()
                .filter(|x| **x)
                .count();
            if given > 1 {
                return Err(cx.invalid(
                    "beam.damping",
                    "several forms",
                    "one of ratio, ratios or rayleigh",
                ));
            }
            if let Some(r) = &d.rayleigh {
                Damping::Rayleigh {
                    alpha_per_s: cx.non_negative(
                        "beam.damping.rayleigh.alpha",
                        Some(r.alpha),
                        0.0,
                    )?,
                    beta_s: cx.non_negative("beam.damping.rayleigh.beta", Some(r.beta), 0.0)?,
                }
            } else if let Some(list) = &d.ratios {
                if list.is_empty() {
                    return Err(cx.invalid("beam.damping.ratios", "[]", "at least one ratio ≥ 0"));
                }
                for &z in list {
                    cx.non_negative("beam.damping.ratios", Some(z), 0.0)?;
                }
                Damping::Ratios(list.clone())
            } else {
                Damping::Ratio(cx.number("beam.damping.ratio", d.ratio)?)
            }
        }
    })
}

/// `beam.initial.shape`: the bent beam's shape.
fn initial_shape(cx: &Ctx, b: &BeamFile) -> Result<crate::model::InitialShape, SceneError> {
    use crate::model::InitialShape;
    let given = b.initial.as_ref().and_then(|i| i.shape.as_deref());
    match word_or_default("beam.initial.shape", given) {
        "first_mode" => Ok(InitialShape::FirstMode),
        "tip_load" => Ok(InitialShape::TipLoad),
        other => Err(cx.invalid(
            "beam.initial.shape",
            format!("{other:?}"),
            "\"first_mode\" or \"tip_load\"",
        )),
    }
}

/// `[beam.initial]`: the tip's initial deflection, within half the length.
fn initial_tip(cx: &Ctx, b: &BeamFile, length: f64) -> Result<[f64; 2], SceneError> {
    let initial_tip_deflection_m = match &b.initial {
        None => [0.0; 2],
        Some(i) => [
            number_or_default("beam.initial.tip_x", i.tip_x),
            number_or_default("beam.initial.tip_y", i.tip_y),
        ],
    };
    // as far as a linear model holds, the limit of a pull as well
    let reach_m = crate::model::range::LINEAR_PULL_OF_L * length;
    if initial_tip_deflection_m
        .iter()
        .any(|x| !x.is_finite() || x.abs() > reach_m)
    {
        return Err(cx.invalid(
            "beam.initial",
            format!("{initial_tip_deflection_m:?}"),
            format!("tip deflections within ±{reach_m:.3} m (half the length)"),
        ));
    }
    Ok(initial_tip_deflection_m)
}
