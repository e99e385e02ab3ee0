//! The points a curve is drawn with: the part of it the plot shows, and
//! that part reduced to its envelope, so that a run of any length draws in
//! a few hundred segments (a software rasterizer pays per segment) without
//! aliasing a fast ringing.

/// Points of a curve drawn in a plot: buckets of equal count, each reduced
/// to its lowest and highest point in time order, so a curve of any length
/// keeps its envelope (no aliasing of a fast ringing) in about
/// `2 * buckets` points. A software rasterizer pays per line segment.
pub fn envelope(points: &[[f64; 2]], buckets: usize) -> Vec<[f64; 2]> {
    let mut out = extremes(points, buckets);
    drop_flat_interiors(&mut out);
    out
}

/// Each bucket's lowest and highest point, in time order.
fn extremes(points: &[[f64; 2]], buckets: usize) -> Vec<[f64; 2]> {
    if points.len() <= 2 * buckets.max(1) {
        return points.to_vec();
    }
    let per = points.len().div_ceil(buckets.max(1));
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for chunk in points.chunks(per) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p[1] < chunk[lo][1] {
                lo = i;
            }
            if p[1] > chunk[hi][1] {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out
}

/// Leaves out the points inside a run of equal values: a flat stretch (a
/// zero component, a hub at rest) draws as one segment, not hundreds,
/// and looks the same.
fn drop_flat_interiors(points: &mut Vec<[f64; 2]>) {
    if points.len() < 3 {
        return;
    }
    // in place: a point stays unless it and both its neighbours (the one
    // kept before it, the next) share a value
    let n = points.len();
    let mut kept = 1;
    for i in 1..n - 1 {
        let (before, p, next) = (points[kept - 1][1], points[i][1], points[i + 1][1]);
        if !(before == p && p == next) {
            points[kept] = points[i];
            kept += 1;
        }
    }
    points[kept] = points[n - 1];
    points.truncate(kept + 1);
}

/// The points of `pts` (in time order) within the time span `visible`
/// widened by its own length either side; all of them without a span.
pub fn visible_part(pts: &[[f64; 2]], visible: Option<[f64; 2]>) -> &[[f64; 2]] {
    let Some([t0, t1]) = visible else {
        return pts;
    };
    let span = (t1 - t0).abs();
    let from = pts.partition_point(|p| p[0] < t0 - span).saturating_sub(1);
    let to = (pts.partition_point(|p| p[0] <= t1 + span) + 1).min(pts.len());
    &pts[from.min(to)..to]
}

#[cfg(test)]
mod flat_tests {
    #[test]
    fn a_flat_run_keeps_its_ends_and_what_moves_keeps_every_point() {
        let mut pts: Vec<[f64; 2]> = (0..10).map(|i| [f64::from(i), 0.0]).collect();
        pts.extend((10..20).map(|i| [f64::from(i), f64::from(i - 9)]));
        pts.extend((20..30).map(|i| [f64::from(i), 11.0]));
        let e = super::envelope(&pts, 1000);
        // 0..9 at zero: ends 0 and 9; 10..19 rising: all; 20..29 at 11 after
        // 19 at 10: 20 and 29
        let want: Vec<f64> = [0.0, 9.0]
            .into_iter()
            .chain((10..=20).map(f64::from))
            .chain([29.0])
            .collect();
        let got: Vec<f64> = e.iter().map(|p| p[0]).collect();
        assert_eq!(got, want);
    }
}

#[cfg(test)]
mod visible_tests {
    #[test]
    fn the_visible_part_keeps_a_span_either_side() {
        let pts: Vec<[f64; 2]> = (0..=100).map(|i| [f64::from(i) * 0.1, 0.0]).collect();
        let part = super::visible_part(&pts, Some([4.0, 5.0]));
        assert!(part.first().unwrap()[0] <= 3.0 && part.first().unwrap()[0] >= 2.8);
        assert!(part.last().unwrap()[0] >= 6.0 && part.last().unwrap()[0] <= 6.2);
        assert_eq!(super::visible_part(&pts, None).len(), 101);
        // past the end: the last points, for the line to reach the edge
        assert!(super::visible_part(&pts, Some([20.0, 30.0])).len() <= 2);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_envelope_keeps_every_extreme_of_a_fast_ringing() {
        // 20 000 samples of a 30 Hz sine over 20 s: a plain step of 40 would alias it
        let pts: Vec<[f64; 2]> = (0..20_000)
            .map(|i| {
                let t = i as f64 * 1e-3;
                [
                    t,
                    (2.0 * std::f64::consts::PI * 30.0 * t).sin() * (-0.1 * t).exp(),
                ]
            })
            .collect();
        let e = envelope(&pts, 240);
        assert!(e.len() <= 480);
        // every sample lies between envelope points less than a bucket away
        // (84 samples = 84 ms here): no ringing is lost between them; a plain
        // every-84th-sample decimation fails the same check (it aliases)
        let bucket_s = 20_000usize.div_ceil(240) as f64 * 1e-3;
        let outside = |kept: &[[f64; 2]]| {
            pts.iter()
                .filter(|p| {
                    let near = kept.iter().filter(|q| (q[0] - p[0]).abs() <= bucket_s);
                    let (lo, hi) = near.fold((f64::MAX, f64::MIN), |(lo, hi), q| {
                        (lo.min(q[1]), hi.max(q[1]))
                    });
                    p[1] < lo || p[1] > hi
                })
                .count()
        };
        assert_eq!(outside(&e), 0);
        let plain: Vec<[f64; 2]> = pts.iter().step_by(84).cloned().collect();
        assert!(outside(&plain) > 1000, "{}", outside(&plain));
        let true_peak = pts.iter().fold(0.0f64, |m, p| m.max(p[1].abs()));
        assert_eq!(e.iter().fold(0.0f64, |m, p| m.max(p[1].abs())), true_peak);
        // time order kept
        assert!(e.windows(2).all(|w| w[0][0] < w[1][0]));
        // short curves pass through unchanged
        assert_eq!(envelope(&pts[..100], 240), pts[..100].to_vec());
    }
}
