//! A free decay as a sum of damped sinusoids, fitted in the time domain.
//!
//! Model: y(t) = c₀ + c₁ t + Σ_r e^{−σ_r t} (a_r cos ω_r t + b_r sin ω_r t),
//! t from the segment's start. The offset and the linear trend absorb a
//! sensor's bias and drift. Amplitudes enter linearly, so they are solved
//! exactly for given (σ_r, ω_r) (variable projection), and only the 2K
//! nonlinear parameters are refined, by Levenberg–Marquardt with Kaufman's
//! Jacobian of the projected residual.
//!
//! Modes are found one at a time (as CLEAN does for images): the strongest
//! peak of the residual's spectrum starts a new mode, all modes are refitted
//! together, and the loop stops when no peak of the residual stands
//! [`DETECT_DB`] above the residual's own noise floor. A side lobe of a
//! strong mode goes away with that mode, and noise never starts one.

use nalgebra::{DMatrix, DVector};

use super::spectrum::{decay_spectrum, median};

/// A residual spectrum peak must stand this far above the residual's median
/// magnitude to start a mode (dB). The largest of the ~N/2 bins of pure
/// white noise sits about 11–12 dB above their median for the record
/// lengths met here; 16 dB leaves that margin.
pub const DETECT_DB: f64 = 16.0;

/// One fitted damped sinusoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DampedComponent {
    /// Undamped natural frequency (Hz).
    pub freq_hz: f64,
    /// Damping ratio σ/ωₙ.
    pub damping_ratio: f64,
    /// Envelope at the segment's start.
    pub amplitude: f64,
    /// Σ of the component's squared samples over the segment.
    pub energy: f64,
    /// The component's energy over the residual variance per sample, in dB:
    /// the matched-filter SNR of this mode in this record.
    pub snr_db: f64,
}

/// A fitted free decay.
#[derive(Debug, Clone, PartialEq)]
pub struct SinusoidFit {
    /// Components, in frequency order.
    pub components: Vec<DampedComponent>,
    /// Offset c₀ and trend c₁ (per s).
    pub offset: f64,
    /// Linear trend (units per s).
    pub trend_per_s: f64,
    /// The fitted signal, sample for sample.
    pub fitted: Vec<f64>,
    /// R² of the fit over the segment (variance about the mean).
    pub r2: f64,
    /// ‖y − ŷ‖ / ‖y − ȳ‖.
    pub nrmse: f64,
}

/// Builds the basis [1, t, e^{−σt}cos ωt, e^{−σt}sin ωt, ...] column-major
/// (n rows), by complex rotation with an exact restart every 1024 samples.
fn basis(n: usize, dt: f64, poles: &[(f64, f64)]) -> Option<Vec<f64>> {
    let p = 2 + 2 * poles.len();
    let mut phi = vec![0.0; n * p];
    for i in 0..n {
        phi[i] = 1.0;
        phi[n + i] = i as f64 * dt;
    }
    for (r, &(sigma, w)) in poles.iter().enumerate() {
        if !(sigma.is_finite() && w.is_finite()) || sigma * dt * (n as f64) < -40.0 {
            return None;
        }
        let (qc, qs) = {
            let m = (-sigma * dt).exp();
            (m * (w * dt).cos(), m * (w * dt).sin())
        };
        let (mut zc, mut zs) = (1.0, 0.0);
        let (cc, cs) = (n * (2 + 2 * r), n * (3 + 2 * r));
        for i in 0..n {
            if i % 1024 == 0 {
                let t = i as f64 * dt;
                let m = (-sigma * t).exp();
                zc = m * (w * t).cos();
                zs = m * (w * t).sin();
            }
            phi[cc + i] = zc;
            phi[cs + i] = zs;
            let nc = zc * qc - zs * qs;
            zs = zc * qs + zs * qc;
            zc = nc;
        }
    }
    Some(phi)
}

/// Σ a_i b_i, in four running sums: a strict left-to-right sum cannot be
/// vectorised, and these products over ~10⁵ samples are the fit's hot loop.
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 4];
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    acc[0] + acc[1] + acc[2] + acc[3] + tail
}

/// The linear least-squares part: Gram matrix (Cholesky), coefficients, residual.
struct Projection {
    phi: Vec<f64>,
    chol: nalgebra::Cholesky<f64, nalgebra::Dyn>,
    coef: DVector<f64>,
    residual: Vec<f64>,
    cost: f64,
}

fn project(y: &[f64], dt: f64, poles: &[(f64, f64)]) -> Option<Projection> {
    let n = y.len();
    let phi = basis(n, dt, poles)?;
    let p = phi.len() / n;
    let col = |j: usize| &phi[j * n..(j + 1) * n];
    let mut g = DMatrix::zeros(p, p);
    // scale-free regularisation: a column that duplicates another (two
    // poles that merged) must not make the system singular
    for a in 0..p {
        for b in 0..=a {
            let v = dot(col(a), col(b));
            g[(a, b)] = v;
            g[(b, a)] = v;
        }
    }
    for a in 0..p {
        g[(a, a)] *= 1.0 + 1e-12;
        g[(a, a)] += 1e-300;
    }
    let rhs = DVector::from_iterator(p, (0..p).map(|j| dot(col(j), y)));
    let chol = g.cholesky()?;
    let coef = chol.solve(&rhs);
    let mut residual = y.to_vec();
    for j in 0..p {
        let c = coef[j];
        for (r, v) in residual.iter_mut().zip(col(j)) {
            *r -= c * v;
        }
    }
    let cost = residual.iter().map(|r| r * r).sum::<f64>();
    cost.is_finite().then_some(Projection {
        phi,
        chol,
        coef,
        residual,
        cost,
    })
}

/// Refines the poles (σ 1/s, ω_d rad/s) by Levenberg–Marquardt on the
/// projected residual. Returns the refined poles and their projection.
fn refine(
    y: &[f64],
    dt: f64,
    mut poles: Vec<(f64, f64)>,
    nyquist_rad_s: f64,
) -> Option<(Vec<(f64, f64)>, Projection)> {
    let n = y.len();
    let k = poles.len();
    let valid = |ps: &[(f64, f64)]| {
        ps.iter()
            .all(|&(s, w)| w > 0.0 && w < nyquist_rad_s && s > -w)
    };
    let mut cur = project(y, dt, &poles)?;
    let mut lambda = 1e-3;
    for _ in 0..60 {
        // Kaufman: J_k = −(I − P) ∂Φ/∂θ_k c; ∂/∂σ of a column is −t·column,
        // ∂/∂ω rotates the cos/sin pair: d(cos)/dω = −t sin, d(sin)/dω = t cos
        let p = 2 + 2 * k;
        let col = |j: usize| &cur.phi[j * n..(j + 1) * n];
        let mut jac = vec![0.0; n * 2 * k];
        for r in 0..k {
            let (a, b) = (cur.coef[2 + 2 * r], cur.coef[3 + 2 * r]);
            let (cc, cs) = (col(2 + 2 * r), col(3 + 2 * r));
            for i in 0..n {
                let t = i as f64 * dt;
                let g = a * cc[i] + b * cs[i];
                jac[(2 * r) * n + i] = -t * g;
                jac[(2 * r + 1) * n + i] = t * (-a * cs[i] + b * cc[i]);
            }
        }
        for q in 0..2 * k {
            // J_q = −(u − Φ G⁻¹ Φᵀ u), in place over u
            let u = &jac[q * n..(q + 1) * n];
            let proj = DVector::from_iterator(p, (0..p).map(|j| dot(col(j), u)));
            let w = cur.chol.solve(&proj);
            let column = &mut jac[q * n..(q + 1) * n];
            for j in 0..p {
                let c = w[j];
                for (x, f) in column.iter_mut().zip(col(j)) {
                    *x -= c * f;
                }
            }
            column.iter_mut().for_each(|x| *x = -*x);
        }
        let m = 2 * k;
        let mut jtj = DMatrix::zeros(m, m);
        let mut jtr = DVector::zeros(m);
        for a in 0..m {
            let ja = &jac[a * n..(a + 1) * n];
            jtr[a] = dot(ja, &cur.residual);
            for b in 0..=a {
                let v = dot(ja, &jac[b * n..(b + 1) * n]);
                jtj[(a, b)] = v;
                jtj[(b, a)] = v;
            }
        }
        let mut improved = false;
        for _ in 0..12 {
            let mut aug = jtj.clone();
            for d in 0..m {
                aug[(d, d)] += lambda * jtj[(d, d)].max(1e-300);
            }
            let Some(delta) = aug.lu().solve(&(-&jtr)) else {
                lambda *= 10.0;
                continue;
            };
            let trial: Vec<(f64, f64)> = (0..k)
                .map(|r| (poles[r].0 + delta[2 * r], poles[r].1 + delta[2 * r + 1]))
                .collect();
            if valid(&trial)
                && let Some(next) = project(y, dt, &trial)
                && next.cost < cur.cost
            {
                let rel = (cur.cost - next.cost) / cur.cost.max(1e-300);
                poles = trial;
                cur = next;
                lambda = (lambda * 0.3).max(1e-12);
                improved = rel > 1e-12;
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            break;
        }
    }
    Some((poles, cur))
}

/// The initial decay rate of a peak from its half-power width in the
/// spectrum (σ = π·Δf), kept between ζ = 0.0005 and 0.2.
fn initial_sigma(freqs: &[f64], mag: &[f64], k: usize) -> f64 {
    let target = mag[k] / std::f64::consts::SQRT_2;
    let (mut lo, mut hi) = (k, k);
    while lo > 0 && mag[lo] > target {
        lo -= 1;
    }
    while hi + 1 < mag.len() && mag[hi] > target {
        hi += 1;
    }
    let w = 2.0 * std::f64::consts::PI * freqs[k];
    (std::f64::consts::PI * (freqs[hi] - freqs[lo])).clamp(0.0005 * w, 0.2 * w)
}

/// No two poles closer in frequency than `resolution_hz`: two components
/// on one mode split its amplitude and are one mode.
fn distinct(poles: &[(f64, f64)], resolution_hz: f64) -> bool {
    let f: Vec<f64> = poles
        .iter()
        .map(|&(s, w)| (s * s + w * w).sqrt() / (2.0 * std::f64::consts::PI))
        .collect();
    (0..f.len()).all(|a| (a + 1..f.len()).all(|b| (f[a] - f[b]).abs() >= resolution_hz))
}

/// Finds and fits the damped sinusoids of a free decay `y` sampled at
/// `rate_hz`, with frequencies in `band_hz`, at most `max_modes`. `None`
/// when no peak stands [`DETECT_DB`] above the floor.
pub fn fit_decay_modes(
    y: &[f64],
    rate_hz: f64,
    band_hz: (f64, f64),
    max_modes: usize,
) -> Option<SinusoidFit> {
    let n = y.len();
    if n < 16 {
        return None;
    }
    let dt = 1.0 / rate_hz;
    let nyquist = std::f64::consts::PI * rate_hz;
    let resolution_hz = rate_hz / n as f64;
    // the first residual: the record less its straight line
    let mut residual = project(y, dt, &[])?.residual;
    let mut poles: Vec<(f64, f64)> = Vec::new();
    let mut best: Option<Projection> = None;
    let mut refused: Vec<f64> = Vec::new();
    let mut attempts = 0;
    while poles.len() < max_modes && attempts < max_modes + 4 {
        attempts += 1;
        let (freqs, mag) = decay_spectrum(&residual, rate_hz, 2);
        let in_band: Vec<usize> = (1..freqs.len() - 1)
            .filter(|&i| freqs[i] >= band_hz.0 && freqs[i] <= band_hz.1)
            .collect();
        if in_band.is_empty() {
            break;
        }
        let floor = median(in_band.iter().map(|&i| mag[i]).collect());
        // the strongest local maximum away from every mode already held
        let taken = |f: f64| {
            poles
                .iter()
                .map(|&(s, w)| (s * s + w * w).sqrt() / (2.0 * std::f64::consts::PI))
                .chain(refused.iter().copied())
                .any(|g| (g - f).abs() < 2.0 * resolution_hz)
        };
        let peak = in_band
            .iter()
            .copied()
            .filter(|&i| mag[i] > mag[i - 1] && mag[i] >= mag[i + 1] && !taken(freqs[i]))
            .max_by(|&a, &b| mag[a].total_cmp(&mag[b]));
        let Some(k) = peak else { break };
        if 20.0 * (mag[k] / floor.max(1e-300)).log10() < DETECT_DB {
            break;
        }
        let w = 2.0 * std::f64::consts::PI * freqs[k];
        let mut trial = poles.clone();
        trial.push((initial_sigma(&freqs, &mag, k), w));
        match refine(y, dt, trial, nyquist) {
            Some((p, proj))
                if proj.cost < best.as_ref().map_or(f64::INFINITY, |b| b.cost)
                    && distinct(&p, resolution_hz) =>
            {
                poles = p;
                residual = proj.residual.clone();
                best = Some(proj);
            }
            _ => refused.push(freqs[k]),
        }
    }
    let proj = best?;
    let mean = y.iter().sum::<f64>() / n as f64;
    let spread: f64 = y.iter().map(|v| (v - mean).powi(2)).sum();
    let p = 2 + 2 * poles.len();
    let noise_var = proj.cost / (n.saturating_sub(p + 2 * poles.len())).max(1) as f64;
    let col = |j: usize| &proj.phi[j * n..(j + 1) * n];
    let mut components: Vec<DampedComponent> = poles
        .iter()
        .enumerate()
        .map(|(r, &(sigma, w))| {
            let (a, b) = (proj.coef[2 + 2 * r], proj.coef[3 + 2 * r]);
            let (cc, cs) = (col(2 + 2 * r), col(3 + 2 * r));
            let energy = a * a * dot(cc, cc) + 2.0 * a * b * dot(cc, cs) + b * b * dot(cs, cs);
            let wn = (sigma * sigma + w * w).sqrt();
            DampedComponent {
                freq_hz: wn / (2.0 * std::f64::consts::PI),
                damping_ratio: sigma / wn,
                amplitude: a.hypot(b),
                energy,
                snr_db: 10.0 * (energy / noise_var.max(1e-300)).log10(),
            }
        })
        .collect();
    components.sort_by(|a, b| a.freq_hz.total_cmp(&b.freq_hz));
    let fitted: Vec<f64> = y.iter().zip(&proj.residual).map(|(v, r)| v - r).collect();
    Some(SinusoidFit {
        components,
        offset: proj.coef[0],
        trend_per_s: proj.coef[1],
        fitted,
        r2: 1.0 - proj.cost / spread.max(1e-300),
        nrmse: (proj.cost / spread.max(1e-300)).sqrt(),
    })
}
