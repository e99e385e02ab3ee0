//! Galerkin matrices and cubic tensors of a cantilever in the clamped–free basis.
//!
//! Built once per model from the beam's length, mass, tip mass and gravity; the
//! bending rigidity enters only as a factor on the unit stiffness, so the two
//! bending directions of the spatial model share one `Galerkin`. All integrals
//! use the composite Gauss–Legendre rule of docs/physics.md §1 (8 panels × 50 points),
//! evaluated on a table of mode-shape values at the quadrature nodes.

use std::sync::atomic::{AtomicUsize, Ordering};

use nalgebra::{DMatrix, DVector};

use super::modes::{ClampedFreeMode, ShapeValues};
use super::params::{Gravity, ModelParams, STANDARD_GRAVITY};
use super::quadrature::{Quadrature, gauss_legendre_unit};

/// Panels of the composite rule.
pub const QUAD_PANELS: usize = 8;
/// Gauss–Legendre points per panel.
pub const QUAD_POINTS: usize = 50;

/// How many times the matrices were built in this process: the costly part
/// of every model (quadrature over 400 nodes and the mode shapes there). The
/// sandbox builds them once per edit and shares them (`Scene::galerkin`);
/// a test counts them through [`builds`].
static BUILDS: AtomicUsize = AtomicUsize::new(0);

/// The number of `Galerkin` builds so far in this process.
pub fn builds() -> usize {
    BUILDS.load(Ordering::Relaxed)
}

/// Mass, stiffness, coupling and gravity matrices for `n` modes.
#[derive(Debug, Clone)]
pub struct Galerkin {
    /// Beam length L in m.
    pub length_m: f64,
    /// Linear density ρ in kg/m.
    pub linear_density_kg_m: f64,
    /// Tip mass M_t in kg.
    pub tip_mass_kg: f64,
    /// Gravity orientation the geometric stiffness was built for.
    pub gravity: Gravity,
    /// The modes of the basis.
    pub modes: Vec<ClampedFreeMode>,
    /// The quadrature rule on [0, L].
    pub quad: Quadrature,
    /// Shape values table, `shapes[r][q]` at quadrature node q.
    pub shapes: Vec<Vec<ShapeValues>>,
    /// M_qq = ρ∫φφᵀ + M_t φ_L φ_Lᵀ (kg).
    pub mass: DMatrix<f64>,
    /// ∫φ''φ''ᵀ (1/m³): multiply by EI for the bending stiffness.
    pub stiffness_per_ei: DMatrix<f64>,
    /// E = ρ∫φ + M_t φ_L (kg): the coupling of the hub acceleration.
    pub coupling: DVector<f64>,
    /// K_g = ∫N φ'φ'ᵀ (N/m), N = −κ g [ρ(L−z) + M_t]; zero when gravity is off.
    pub geometric: DMatrix<f64>,
    /// G = ∫φ'φ'ᵀ (1/m): the foreshortening quadratic form.
    pub slope: DMatrix<f64>,
    /// ∫ρ(L−z)φ'φ'ᵀ (kg/m): self-weight part of K_g per unit g, for κ = +1 with sign flipped.
    pub self_weight_per_g: DMatrix<f64>,
    /// φ_r(L), the tip values (±2).
    pub tip: DVector<f64>,
}

impl Galerkin {
    /// The matrices of a scene's beam (its length, mass, tip mass, gravity
    /// and mode count).
    pub fn of(p: &ModelParams) -> Self {
        let b = &p.beam;
        Self::new(
            b.length_m,
            b.linear_density_kg_m,
            b.tip_mass_kg,
            p.gravity,
            b.modes,
        )
    }

    /// Whether these are the matrices of `p`'s beam: the same length, mass,
    /// tip mass, gravity and mode count (the rigidities do not enter them).
    pub fn fits(&self, p: &ModelParams) -> bool {
        let b = &p.beam;
        self.length_m == b.length_m
            && self.linear_density_kg_m == b.linear_density_kg_m
            && self.tip_mass_kg == b.tip_mass_kg
            && self.gravity == p.gravity
            && self.modes.len() == b.modes
    }

    /// Builds the matrices for `n` modes.
    pub fn new(
        length_m: f64,
        linear_density_kg_m: f64,
        tip_mass_kg: f64,
        gravity: Gravity,
        n: usize,
    ) -> Self {
        BUILDS.fetch_add(1, Ordering::Relaxed);
        let modes = ClampedFreeMode::first(n);
        let quad = Quadrature::composite(0.0, length_m, QUAD_PANELS, QUAD_POINTS);
        let shapes: Vec<Vec<ShapeValues>> = modes
            .iter()
            .map(|m| quad.nodes.iter().map(|&z| m.eval(z, length_m)).collect())
            .collect();
        let rho = linear_density_kg_m;
        let tip = DVector::from_iterator(n, modes.iter().map(|m| m.eval(length_m, length_m).phi));
        let mut mass = DMatrix::zeros(n, n);
        let mut stiff = DMatrix::zeros(n, n);
        let mut slope = DMatrix::zeros(n, n);
        let mut self_weight = DMatrix::zeros(n, n);
        let mut coupling = DVector::zeros(n);
        for i in 0..n {
            for j in i..n {
                let (mut m, mut k, mut g, mut sw) = (0.0, 0.0, 0.0, 0.0);
                for (q, (&z, &w)) in quad.nodes.iter().zip(&quad.weights).enumerate() {
                    let a = shapes[i][q];
                    let b = shapes[j][q];
                    m += w * a.phi * b.phi;
                    k += w * a.d2 * b.d2;
                    g += w * a.d1 * b.d1;
                    sw += w * (length_m - z) * a.d1 * b.d1;
                }
                mass[(i, j)] = rho * m + tip_mass_kg * tip[i] * tip[j];
                stiff[(i, j)] = k;
                slope[(i, j)] = g;
                self_weight[(i, j)] = rho * sw;
                mass[(j, i)] = mass[(i, j)];
                stiff[(j, i)] = k;
                slope[(j, i)] = g;
                self_weight[(j, i)] = self_weight[(i, j)];
            }
            let integral: f64 = quad.integrate_table(&shapes[i], |s| s.phi);
            coupling[i] = rho * integral + tip_mass_kg * tip[i];
        }
        let kappa = gravity.kappa();
        // N(z) = −κ g [ρ(L−z) + M_t]  ⇒  K_g = −κ g (∫ρ(L−z)φ'φ' + M_t G)
        let geometric = (&self_weight + &slope * tip_mass_kg) * (-kappa * STANDARD_GRAVITY);
        Self {
            length_m,
            linear_density_kg_m,
            tip_mass_kg,
            gravity,
            modes,
            quad,
            shapes,
            mass,
            stiffness_per_ei: stiff,
            coupling,
            geometric,
            slope,
            self_weight_per_g: self_weight,
            tip,
        }
    }

    /// Number of modes.
    pub fn n(&self) -> usize {
        self.modes.len()
    }

    /// The total stiffness EI·K₁ + K_g for a bending direction of rigidity `ei_n_m2`.
    pub fn stiffness(&self, ei_n_m2: f64) -> DMatrix<f64> {
        &self.stiffness_per_ei * ei_n_m2 + &self.geometric
    }

    /// Axial tension N(z) in N at height z (negative = compression).
    pub fn tension_n(&self, z_m: f64) -> f64 {
        -self.gravity.kappa()
            * STANDARD_GRAVITY
            * (self.linear_density_kg_m * (self.length_m - z_m) + self.tip_mass_kg)
    }
}

impl Quadrature {
    /// ∫ f(table value) over the rule, for a table aligned with the nodes.
    pub fn integrate_table<T>(&self, table: &[T], f: impl Fn(&T) -> f64) -> f64 {
        table
            .iter()
            .zip(&self.weights)
            .map(|(v, &w)| w * f(v))
            .sum()
    }
}

/// The cubic inextensional tensors of docs/physics.md §3.3, for the first `m` modes.
///
/// Stored flat with index ((i·m + j)·m + k)·m + l.
#[derive(Debug, Clone)]
pub struct CubicTensors {
    /// Number of modes m that carry the cubic terms.
    pub m: usize,
    /// Q_ijkl = ∫(φ_i'φ_j')'(φ_k'φ_l')' (1/m⁵).
    pub q: Vec<f64>,
    /// Y_ijkl = ∫N φ_i'φ_j'φ_k'φ_l' (N/m³).
    pub y: Vec<f64>,
    /// R_ijkl = ρ∫Γ_ijΓ_kl + M_t G_ij G_kl (kg/m).
    pub r: Vec<f64>,
}

impl CubicTensors {
    /// Computes Q, Y and R by quadrature; Γ_ij(s) by a nested Gauss rule inside each panel.
    pub fn new(g: &Galerkin, m: usize) -> Self {
        let m = m.min(g.n());
        let nq = g.quad.len();
        let l = g.length_m;
        let idx2 = |i: usize, j: usize| i * m + j;
        // Γ_ij at every node: the integral over whole panels before it plus a
        // mapped Gauss rule from the panel start to the node.
        let (sub_x, sub_w) = gauss_legendre_unit(QUAD_POINTS);
        let panel = l / QUAD_PANELS as f64;
        let mut gamma = vec![0.0; nq * m * m];
        let mut before = vec![0.0; m * m];
        let mut slope_vals = vec![0.0; m];
        for p in 0..QUAD_PANELS {
            let lo = p as f64 * panel;
            for qi in 0..QUAD_POINTS {
                let q = p * QUAD_POINTS + qi;
                let s = g.quad.nodes[q];
                let half = 0.5 * (s - lo);
                let mut acc = vec![0.0; m * m];
                for (x, w) in sub_x.iter().zip(&sub_w) {
                    let z = lo + half * (x + 1.0);
                    for (r, v) in slope_vals.iter_mut().enumerate() {
                        *v = g.modes[r].eval(z, l).d1;
                    }
                    for i in 0..m {
                        for j in 0..m {
                            acc[idx2(i, j)] += half * w * slope_vals[i] * slope_vals[j];
                        }
                    }
                }
                for k in 0..m * m {
                    gamma[q * m * m + k] = before[k] + acc[k];
                }
            }
            // whole-panel totals from the outer rule
            for qi in 0..QUAD_POINTS {
                let q = p * QUAD_POINTS + qi;
                let w = g.quad.weights[q];
                for i in 0..m {
                    for j in 0..m {
                        before[idx2(i, j)] += w * g.shapes[i][q].d1 * g.shapes[j][q].d1;
                    }
                }
            }
        }
        let n4 = m * m * m * m;
        let mut qt = vec![0.0; n4];
        let mut yt = vec![0.0; n4];
        let mut rt = vec![0.0; n4];
        let rho = g.linear_density_kg_m;
        for q in 0..nq {
            let w = g.quad.weights[q];
            let tension = g.tension_n(g.quad.nodes[q]);
            let sh: Vec<ShapeValues> = (0..m).map(|r| g.shapes[r][q]).collect();
            for i in 0..m {
                for j in 0..m {
                    let hij = sh[i].d2 * sh[j].d1 + sh[i].d1 * sh[j].d2;
                    let pij = sh[i].d1 * sh[j].d1;
                    let gij = gamma[q * m * m + idx2(i, j)];
                    for k in 0..m {
                        for ll in 0..m {
                            let hkl = sh[k].d2 * sh[ll].d1 + sh[k].d1 * sh[ll].d2;
                            let pkl = sh[k].d1 * sh[ll].d1;
                            let gkl = gamma[q * m * m + idx2(k, ll)];
                            let t = ((i * m + j) * m + k) * m + ll;
                            qt[t] += w * hij * hkl;
                            yt[t] += w * tension * pij * pkl;
                            rt[t] += w * rho * gij * gkl;
                        }
                    }
                }
            }
        }
        for i in 0..m {
            for j in 0..m {
                for k in 0..m {
                    for ll in 0..m {
                        let t = ((i * m + j) * m + k) * m + ll;
                        rt[t] += g.tip_mass_kg * g.slope[(i, j)] * g.slope[(k, ll)];
                    }
                }
            }
        }
        Self {
            m,
            q: qt,
            y: yt,
            r: rt,
        }
    }

    /// Flat index of (i, j, k, l).
    pub fn index(&self, i: usize, j: usize, k: usize, l: usize) -> usize {
        ((i * self.m + j) * self.m + k) * self.m + l
    }
}
