//! Errors the model layer can report: bad parameters, buckling, divergence.

use thiserror::Error;

use super::param::Param;

/// What can go wrong when building or running a beam model.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ModelError {
    /// A parameter is outside what the model accepts.
    #[error("{param} = {value} is not allowed: expected {allowed}")]
    OutOfRange {
        /// The parameter (the scene maps it to its key).
        param: Param,
        /// The offending value as written.
        value: String,
        /// What would be accepted.
        allowed: String,
    },
    /// An upright beam at or past its buckling load.
    #[error(
        "the upright beam buckles under gravity: ρgL³/EI = {load:.5} is at or above the critical {critical:.5} \
         (with tip mass {tip_mass_kg} kg); shorten or stiffen the beam, lighten the tip mass, or use gravity = \"hanging\""
    )]
    Buckled {
        /// The beam's self-weight parameter ρgL³/EI (weakest direction).
        load: f64,
        /// The critical value of that parameter with the given tip mass.
        critical: f64,
        /// Tip mass in kg.
        tip_mass_kg: f64,
    },
    /// The state became non-finite or ran away.
    #[error("the simulation diverged at t = {time_s:.4} s: {cause}")]
    Diverged {
        /// Simulated time of the first bad state.
        time_s: f64,
        /// The likely cause, in words.
        cause: String,
    },
    /// The cubic model's tip went past the deflection it holds to.
    #[error(
        "the cubic model left its range at t = {time_s:.4} s: the tip reached {:.0} % of L, and the cubic model \
         holds to {:.0} % of L (its error against the exact beam passes 2 % there); use model.kind = \"exact\" \
         for deflections this large",
        100.0 * tip_of_l,
        100.0 * range_of_l
    )]
    LeftRange {
        /// Simulated time (s).
        time_s: f64,
        /// The tip's deflection over L.
        tip_of_l: f64,
        /// The range, over L (`model::range::CUBIC_RANGE_OF_L`).
        range_of_l: f64,
    },
    /// A tip pulled farther aside than the model holds (`model::pull`).
    #[error(
        "the tip cannot be pulled {tip_m:.4} m aside: this model holds to {reach_m:.4} m, {why}"
    )]
    PastReach {
        /// How far it was asked (m).
        tip_m: f64,
        /// How far the model holds (m).
        reach_m: f64,
        /// Why there, in words (`model::range::pull_reach_of_l`).
        why: &'static str,
    },
    /// A numerical routine failed (an eigen-decomposition, a static solve).
    #[error("numerical failure: {0}")]
    Numerical(String),
}
