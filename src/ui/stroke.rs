//! Freehand strokes on the path canvas: thinned, then smoothed within a
//! tolerance (mm) so the hand's jitter goes and the shape stays. A stroke is
//! never snapped to the grid; snapping is for waypoints.

/// A stroke smoothed: its points thinned to `STROKE_STEP_M` apart, then
/// relaxed towards their neighbours' mean (Taubin's shrink-free
/// smoothing), each kept within `tolerance_m` of where it was drawn and
/// the ends fixed. The hand's jitter under the tolerance goes, the shape
/// stays within it.
pub fn smooth(stroke: &[[f64; 2]], tolerance_m: f64) -> Vec<[f64; 2]> {
    let drawn = thin(stroke, STROKE_STEP_M);
    let tol = tolerance_m.max(0.0);
    let mut p = drawn.clone();
    for pass in 0..SMOOTHING_PASSES {
        // Taubin's λ|μ pair: a smoothing pass, then a slightly larger
        // inflating one, so jitter goes while a curve keeps its radius
        // (plain Laplacian smoothing shrinks a circle)
        let f = if pass % 2 == 0 { 0.5 } else { -0.53 };
        let prev = p.clone();
        for k in 1..p.len().saturating_sub(1) {
            let mean = [
                0.5 * (prev[k - 1][0] + prev[k + 1][0]),
                0.5 * (prev[k - 1][1] + prev[k + 1][1]),
            ];
            let mut q = [
                prev[k][0] + f * (mean[0] - prev[k][0]),
                prev[k][1] + f * (mean[1] - prev[k][1]),
            ];
            // never further than the tolerance from the drawn point
            let (dx, dy) = (q[0] - drawn[k][0], q[1] - drawn[k][1]);
            let d = dx.hypot(dy);
            if d > tol {
                let s = tol / d;
                q = [drawn[k][0] + dx * s, drawn[k][1] + dy * s];
            }
            p[k] = q;
        }
    }
    p
}

/// Smallest distance between two kept points of a stroke (m).
const STROKE_STEP_M: f64 = 0.002;

/// Relaxation passes of a stroke's smoothing (pairs of λ and μ): enough to
/// take out jitter a few points long; the tolerance bounds how far any
/// point moves.
const SMOOTHING_PASSES: usize = 40;

/// `stroke`'s points at least `step_m` apart; the first and last kept.
fn thin(stroke: &[[f64; 2]], step_m: f64) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    for (i, &p) in stroke.iter().enumerate() {
        let last = i + 1 == stroke.len();
        match out.last() {
            None => out.push(p),
            Some(q) => {
                let d = (p[0] - q[0]).hypot(p[1] - q[1]);
                if d >= step_m * 0.999 || (last && d > 1e-12) {
                    out.push(p);
                }
            }
        }
    }
    out
}
