//! The damped curve fits of the extra-insensitive family at V_tol = 5 %
//! (docs/shaping.md §2 notes; a widely used firmware's fits). Each returns
//! (amplitudes, times) before normalisation.

/// c0 + c1 ζ + c2 ζ² + c3 ζ³.
fn cubic(c: [f64; 4], z: f64) -> f64 {
    c[0] + z * (c[1] + z * (c[2] + z * c[3]))
}

/// One-hump EI: a1, a3 quadratic in ζ with v-dependent coefficients, a2 = 1 − a1 − a3;
/// t2 cubic in ζ in units of the damped period T_d, t3 = T_d.
pub(super) fn ei1(v: f64, zeta: f64, td: f64) -> (Vec<f64>, Vec<f64>) {
    let z = zeta;
    let a1 = 0.24968 + 0.24961 * v + (0.80008 + 1.23328 * v) * z + (0.49599 + 3.17316 * v) * z * z;
    let a3 = 0.25149 + 0.21474 * v + (-0.83249 + 1.41498 * v) * z + (0.85181 - 4.90094 * v) * z * z;
    let a2 = 1.0 - a1 - a3;
    let t2 = 0.4999
        + (0.46159 * v + 8.57843 * v * v) * z
        + (4.26169 * v - 108.644 * v * v) * z * z
        + (1.75601 * v + 336.989 * v * v) * z * z * z;
    (vec![a1, a2, a3], vec![0.0, t2 * td, td])
}

const EI2_T: [[f64; 4]; 3] = [
    [0.49890, 0.16270, -0.54262, 6.16180],
    [0.99748, 0.18382, -1.58270, 8.17120],
    [1.49920, -0.09297, -0.28338, 1.85710],
];
const EI2_A: [[f64; 4]; 4] = [
    [0.16054, 0.76699, 2.26560, -1.22750],
    [0.33911, 0.45081, -2.58080, 1.73650],
    [0.34089, -0.61533, -0.68765, 0.42261],
    [0.15997, -0.60246, 1.00280, -0.93145],
];
const EI3_T: [[f64; 4]; 4] = [
    [0.49974, 0.23834, 0.44559, 12.4720],
    [0.99849, 0.29808, -2.36460, 23.3990],
    [1.49870, 0.10306, -2.01390, 17.0320],
    [1.99960, -0.28231, 0.61536, 5.40450],
];
const EI3_A: [[f64; 4]; 5] = [
    [0.11275, 0.76632, 3.29160, -1.44380],
    [0.23698, 0.61164, -2.57850, 4.85220],
    [0.30008, -0.19062, -2.14560, 0.13744],
    [0.23775, -0.73297, 0.46885, -2.08650],
    [0.11244, -0.45439, 0.96382, -1.46000],
];

/// Times and amplitudes from cubic tables; times in units of the UNDAMPED period `t_undamped`.
fn tabled(t: &[[f64; 4]], a: &[[f64; 4]], zeta: f64, t_undamped: f64) -> (Vec<f64>, Vec<f64>) {
    let amps = a.iter().map(|c| cubic(*c, zeta)).collect();
    let times = std::iter::once(0.0)
        .chain(t.iter().map(|c| cubic(*c, zeta) * t_undamped))
        .collect();
    (amps, times)
}

/// Two-hump EI fit.
pub(super) fn ei2(zeta: f64, t_undamped: f64) -> (Vec<f64>, Vec<f64>) {
    tabled(&EI2_T, &EI2_A, zeta, t_undamped)
}

/// Three-hump EI fit.
pub(super) fn ei3(zeta: f64, t_undamped: f64) -> (Vec<f64>, Vec<f64>) {
    tabled(&EI3_T, &EI3_A, zeta, t_undamped)
}
