//! The exact beam's small vector algebra: 3-vectors as arrays, the frame
//! turn of one joint, and the sine and cosine of a joint's angle.
//!
//! A sweep turns three joints per link and a step runs a few sweeps, so
//! these are the innermost operations of the model; they are plain
//! functions on `[f64; 3]` that the compiler inlines.

/// A vector in the clamp's frame (m, m/s, …).
pub type V3 = [f64; 3];

/// a × b.
pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// a · b.
pub fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// y ← y + a x.
pub fn axpy(y: &mut V3, a: f64, x: V3) {
    y[0] += a * x[0];
    y[1] += a * x[1];
    y[2] += a * x[2];
}

/// a + b.
pub fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// a x.
pub fn scale(a: f64, x: V3) -> V3 {
    [a * x[0], a * x[1], a * x[2]]
}

/// Below this angle (rad) [`sin_cos`] sums the series.
const SERIES_RAD: f64 = 0.5;

/// (sin x, cos x). A joint turns by less than half a radian (the model
/// refuses more), where the Taylor series to x¹³ and x¹⁴ is within one unit
/// in the last place (the first terms left out, x¹⁵/15! and x¹⁶/16!, are
/// 2e-17 and 7e-19 at 0.5); inlined it costs a fraction of the library's
/// call. Larger angles take the library's.
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() > SERIES_RAD {
        return x.sin_cos();
    }
    let x2 = x * x;
    // Horner in x², from the highest term down
    let s = 1.0
        - x2 * (1.0 / 6.0)
            * (1.0
                - x2 * (1.0 / 20.0)
                    * (1.0
                        - x2 * (1.0 / 42.0)
                            * (1.0
                                - x2 * (1.0 / 72.0)
                                    * (1.0 - x2 * (1.0 / 110.0) * (1.0 - x2 * (1.0 / 156.0))))));
    let c = 1.0
        - x2 * (1.0 / 2.0)
            * (1.0
                - x2 * (1.0 / 12.0)
                    * (1.0
                        - x2 * (1.0 / 30.0)
                            * (1.0
                                - x2 * (1.0 / 56.0)
                                    * (1.0
                                        - x2 * (1.0 / 90.0)
                                            * (1.0
                                                - x2 * (1.0 / 132.0)
                                                    * (1.0 - x2 * (1.0 / 182.0)))))));
    (x * s, c)
}

/// (sin, cos) of the angle a + d from those of a and the increment d: a
/// link's direction from the last one's and its joint's turn.
pub fn rotate((s, c): (f64, f64), d: f64) -> (f64, f64) {
    let (sd, cd) = sin_cos(d);
    (s * cd + c * sd, c * cd - s * sd)
}

/// Rotates the columns of `q` (a frame, columns the body axes in space) about
/// its own axis `axis` by `angle`: Q ← Q·R_axis(angle).
pub fn turn(q: &mut [V3; 3], axis: usize, angle: f64) {
    let (s, c) = sin_cos(angle);
    let (i, j) = match axis {
        0 => (1, 2),
        1 => (2, 0),
        _ => (0, 1),
    };
    let (ci, cj) = (q[i], q[j]);
    q[i] = add(scale(c, ci), scale(s, cj));
    q[j] = add(scale(-s, ci), scale(c, cj));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_is_the_librarys_sine_and_cosine() {
        // every angle a joint may turn, and a little past the switch
        for i in -600..=600 {
            let x = i as f64 * 1e-3;
            let (s, c) = sin_cos(x);
            assert!((s - x.sin()).abs() <= 2.0 * f64::EPSILON * x.abs().max(1e-300));
            assert!((c - x.cos()).abs() <= 2.0 * f64::EPSILON);
        }
    }
}
