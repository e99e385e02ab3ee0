//! Composite Gauss–Legendre quadrature on an interval.
//!
//! Every Galerkin integral in beamlab (mass, stiffness, geometric stiffness, the
//! cubic tensors) is evaluated on one shared rule: `panels` equal panels of
//! `points` Gauss–Legendre nodes each. Nodes and weights are computed here by
//! Newton iteration on the Legendre polynomial, so no table is needed and any
//! order works.

/// Nodes and weights of a quadrature rule on some interval.
#[derive(Debug, Clone)]
pub struct Quadrature {
    /// Abscissae, increasing.
    pub nodes: Vec<f64>,
    /// Weights, one per node; they sum to the interval length.
    pub weights: Vec<f64>,
}

/// Gauss–Legendre nodes and weights on [-1, 1] for `n` points.
pub fn gauss_legendre_unit(n: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = vec![0.0; n];
    let mut weights = vec![0.0; n];
    let nf = n as f64;
    for i in 0..n.div_ceil(2) {
        // Tricomi's initial guess, then Newton on P_n.
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (p, d) = legendre_with_derivative(n, x);
            dp = d;
            let dx = p / d;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let (_, d) = legendre_with_derivative(n, x);
        dp = if d != 0.0 { d } else { dp };
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        nodes[i] = -x;
        nodes[n - 1 - i] = x;
        weights[i] = w;
        weights[n - 1 - i] = w;
    }
    (nodes, weights)
}

/// P_n(x) and P_n'(x) by the three-term recurrence.
fn legendre_with_derivative(n: usize, x: f64) -> (f64, f64) {
    let mut p0 = 1.0;
    let mut p1 = x;
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 2..=n {
        let kf = k as f64;
        let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
        p0 = p1;
        p1 = p2;
    }
    let d = n as f64 * (x * p1 - p0) / (x * x - 1.0);
    (p1, d)
}

impl Quadrature {
    /// A composite rule on [a, b]: `panels` equal panels with `points` nodes each.
    pub fn composite(a: f64, b: f64, panels: usize, points: usize) -> Self {
        let (x, w) = gauss_legendre_unit(points);
        let h = (b - a) / panels as f64;
        let mut nodes = Vec::with_capacity(panels * points);
        let mut weights = Vec::with_capacity(panels * points);
        for p in 0..panels {
            let lo = a + p as f64 * h;
            for (xi, wi) in x.iter().zip(&w) {
                nodes.push(lo + 0.5 * h * (xi + 1.0));
                weights.push(0.5 * h * wi);
            }
        }
        Self { nodes, weights }
    }

    /// ∫ f over the rule's interval.
    pub fn integrate(&self, f: impl Fn(f64) -> f64) -> f64 {
        self.nodes
            .iter()
            .zip(&self.weights)
            .map(|(&x, &w)| w * f(x))
            .sum()
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when the rule has no nodes.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_polynomials_exactly() {
        let q = Quadrature::composite(0.0, 2.0, 3, 5);
        // Degree 9 is exact for 5 points per panel.
        let exact = 2f64.powi(10) / 10.0;
        assert!((q.integrate(|x| x.powi(9)) - exact).abs() < 1e-10);
        assert!((q.weights.iter().sum::<f64>() - 2.0).abs() < 1e-14);
    }

    #[test]
    fn high_order_rule_is_accurate() {
        let q = Quadrature::composite(0.0, 1.0, 8, 50);
        assert!((q.integrate(|x| (10.0 * x).sin()) - (1.0 - 10f64.cos()) / 10.0).abs() < 1e-14);
    }
}
