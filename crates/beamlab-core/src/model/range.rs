//! Where each model holds, measured against the exact beam (docs/exact.md
//! §5): the one place the cubic model's range is known, for its warning
//! and for its refusal past it.
//!
//! Measured with `model.kind = "exact"` as the reference, on the 4 mm round
//! rod under a dead tip load: the cubic model's static tip is 1.5 % stiffer
//! at α = 1.1 (tip 33 % of L), 2.0 % at α = 1.2 (35 %), 2.5 % at α = 1.3
//! (37 %); on a whip its swing stays within 1 % to 40 % of L, and past
//! half of L it runs away. `tests/core/exact` asserts the crossing.

/// The tip deflection, as a fraction of L, past which the cubic model's
/// error against the exact beam exceeds 2 %.
pub const CUBIC_RANGE_OF_L: f64 = 0.35;

/// The tip deflection (fraction of L) past which the cubic run is refused:
/// its terms no longer bound the motion there.
pub const CUBIC_LIMIT_OF_L: f64 = 0.5;

/// How far the exact beam's tip may be pulled aside, over L: the dead-load
/// elastica is checked to 81 % of L (docs/exact.md §4).
pub const EXACT_PULL_OF_L: f64 = 0.8;

/// How far a tip may be pulled aside or start deflected, over L, on the
/// linear models: half the length, past which the linear picture has no
/// meaning left.
pub const LINEAR_PULL_OF_L: f64 = 0.5;

/// How far `params`' model lets its tip be pulled aside (over L), and why
/// there, in words.
pub fn pull_reach_of_l(params: &super::params::ModelParams) -> (f64, &'static str) {
    use super::params::ModelKind;
    match (params.kind, params.nonlinear) {
        (ModelKind::Exact, _) => (
            EXACT_PULL_OF_L,
            "80 % of L, as far as its elastica is checked",
        ),
        (_, true) => (
            CUBIC_RANGE_OF_L,
            "the cubic model's range; for more, use model.kind = \"exact\"",
        ),
        _ => (
            LINEAR_PULL_OF_L,
            "half its length; for large deflections, use model.kind = \"exact\"",
        ),
    }
}

/// The warning for a cubic run whose tip reached `tip_of_l` of L, if past
/// its range.
pub fn cubic_warning(tip_of_l: f64) -> Option<String> {
    (tip_of_l > CUBIC_RANGE_OF_L).then(|| {
        format!(
            "the tip reached {:.0} % of L, past the {:.0} % where the cubic model's error against the exact beam \
             passes 2 %: for deflections this large, use model.kind = \"exact\"",
            100.0 * tip_of_l,
            100.0 * CUBIC_RANGE_OF_L
        )
    })
}

/// The warning for a run of `params` whose tip went through `tips_m`
/// (relative to the hub, m; its largest excursion across the axis counts),
/// if its model is the cubic one and the tip went past the cubic model's
/// range.
pub fn run_warning(
    params: &super::params::ModelParams,
    tips_m: impl IntoIterator<Item = [f64; 3]>,
) -> Option<String> {
    if !params.nonlinear {
        return None;
    }
    let peak = tips_m
        .into_iter()
        .map(|t| t[0].hypot(t[1]))
        .fold(0.0, f64::max);
    cubic_warning(peak / params.beam.length_m)
}
