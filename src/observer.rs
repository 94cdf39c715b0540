//! The Luenberger observer of Theorem 1 (`observer`) and the spectrum of its
//! error matrix A - FC.
//!
//! F has rows q_j: f_js = gamma_s c_sj / (lambda_j ||W_j||_H^2) = gamma_s c_sj
//! / lambda_j (unit H-norm), zero rows p_j. The error e = z - zbar obeys
//! e' = (A - FC) e and V = 1/2 sum (delta_j^2 + lambda_j Delta_j^2) decays:
//! dV/dt = -sum_s gamma_s (C_s e)^2.
//!
//! ## Error eigenvalues without a dense eigensolver
//!
//! In the coordinates (omega_j Delta_j, delta_j), omega_j = sqrt(lambda_j),
//! A - FC = J - G G^T with J skew (blocks [[0, omega_j], [-omega_j, 0]]) and
//! G nonzero in the first row of each block: g_js = sqrt(gamma_s) c_sj /
//! omega_j. Its characteristic polynomial is
//!
//! ```text
//! p(s) = prod_j (s^2 + omega_j^2) det M(s),
//! M(s) = I + sum_j s / (s^2 + omega_j^2) g_j g_j^T        (S x S).
//! ```
//!
//! Each root lies near a pole i omega_a (shifted by about -|g_a|^2/2, tiny
//! for the paper's gains). The roots are found together by Aberth's
//! iteration, each written as s = i omega_a + tau with tau carried on its
//! own, so that a decay rate of 1e-16 next to omega = 1e7 keeps its digits.
//! Near its anchor the determinant lemma removes the pole exactly: with
//! M = g_a g_a^T / (2 tau) + R(tau), tau det M = det R (tau + g_a^T R^-1 g_a / 2),
//! so p'/p is evaluated without cancellation.
//! Modes that no sensor sees (g_j = 0) keep their eigenvalues +-i omega_j.
//! Where the iteration cannot converge (repeated eigenvalues, gains so large
//! that modes become overdamped) a dense Schur decomposition takes over.

use crate::galerkin::Galerkin;
use crate::error::InputError;
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// Largest error matrix (2N) for the dense Schur fallback.
pub const DENSE_LIMIT: usize = 1200;
const MAX_ITERATIONS: usize = 200;

/// The observer gain and the error spectrum.
#[derive(Clone, Debug, PartialEq)]
pub struct Observer {
    /// f[j][s] = f_js, the q_j row of F (the p_j rows are zero)
    pub f: Vec<Vec<f64>>,
    /// the 2N eigenvalues of A - FC, in mode order: for mode j the root near
    /// +i omega_j, then its conjugate
    pub error_eigenvalues: Vec<C64>,
    /// per mode: -Re of its error eigenvalue
    pub decay_rate: Vec<f64>,
    /// -max Re over all error eigenvalues
    pub slowest_decay_rate: f64,
    /// "secular" (Aberth on the secular equation) or "dense" (Schur)
    pub method: &'static str,
}

/// F of Theorem 1: f_js = gamma_s c_sj / lambda_j.
pub fn gain(galerkin: &Galerkin, gamma: &[f64]) -> Vec<Vec<f64>> {
    galerkin
        .c
        .iter()
        .zip(&galerkin.lambda)
        .map(|(cj, &lambda)| cj.iter().zip(gamma).map(|(&c, &g)| g * c / lambda).collect())
        .collect()
}

/// The dense error matrix A - FC (2N x 2N), state order (q_1, p_1, ...).
pub fn error_matrix(galerkin: &Galerkin, f: &[Vec<f64>]) -> DMatrix<f64> {
    let n = galerkin.modes();
    let mut m = DMatrix::zeros(2 * n, 2 * n);
    for j in 0..n {
        m[(2 * j, 2 * j + 1)] = 1.0;
        m[(2 * j + 1, 2 * j)] = -galerkin.lambda[j];
        for k in 0..n {
            let fc: f64 = f[j].iter().zip(&galerkin.c[k]).map(|(a, b)| a * b).sum();
            m[(2 * j, 2 * k)] -= fc;
        }
    }
    m
}

/// Builds the observer of Theorem 1 for gains gamma (one per sensor) and
/// computes the eigenvalues of A - FC.
pub fn observer(galerkin: &Galerkin, gamma: &[f64]) -> Result<Observer, InputError> {
    let f = gain(galerkin, gamma);
    let n = galerkin.modes();
    let omega: Vec<f64> = galerkin.lambda.iter().map(|l| l.sqrt()).collect();
    let g: Vec<Vec<f64>> = galerkin
        .c
        .iter()
        .zip(&omega)
        .map(|(cj, &w)| cj.iter().zip(gamma).map(|(&c, &gs)| gs.sqrt() * c / w).collect())
        .collect();
    let seen: Vec<usize> = (0..n).filter(|&j| g[j].iter().any(|&x| x != 0.0)).collect();

    let secular = secular_roots(&seen.iter().map(|&j| omega[j]).collect::<Vec<_>>(), &seen.iter().map(|&j| g[j].clone()).collect::<Vec<_>>());
    let (pairs, method) = match secular {
        Some(roots) => {
            let mut pairs: Vec<[C64; 2]> = omega.iter().map(|&w| [C64::new(0.0, w), C64::new(0.0, -w)]).collect();
            for (&j, root) in seen.iter().zip(roots) {
                pairs[j] = [root, root.conj()];
            }
            (pairs, "secular")
        }
        None => (dense_roots(galerkin, &f)?, "dense"),
    };
    let error_eigenvalues: Vec<C64> = pairs.iter().flatten().copied().collect();
    let decay_rate: Vec<f64> = pairs.iter().map(|[x, y]| -x.re.max(y.re)).collect();
    let slowest_decay_rate = slowest_decay_rate(&error_eigenvalues);
    Ok(Observer { f, error_eigenvalues, decay_rate, slowest_decay_rate, method })
}

/// -max Re over the eigenvalues of an error matrix: the decay rate of its
/// slowest mode (Theorem 1's observer, the Kalman filter).
pub fn slowest_decay_rate(eigenvalues: &[C64]) -> f64 {
    eigenvalues.iter().map(|z| -z.re).fold(f64::INFINITY, f64::min)
}

/// The roots near +i omega_a of p(s) (module doc), by Aberth's iteration in
/// anchored coordinates; None when it does not converge cleanly.
fn secular_roots(omega: &[f64], g: &[Vec<f64>]) -> Option<Vec<C64>> {
    let n = omega.len();
    if n == 0 {
        return Some(Vec::new());
    }
    let sensors = g[0].len();
    let mut work = Work::new(sensors);
    // first-order guesses: tau = -g_a^T R(0)^-1 g_a / 2, kept inside the gap
    let mut tau: Vec<C64> = (0..n)
        .map(|a| {
            let gap = neighbour_gap(omega, a);
            let guess = work.first_order(omega, g, a);
            let limit = 0.25 * gap;
            if guess.norm() > limit { guess * (limit / guess.norm()) } else { guess }
        })
        .collect();
    let anchors: Vec<C64> = omega.iter().map(|&w| C64::new(0.0, w)).collect();
    // a root that wanders a whole gap from its anchor has left the regime
    // of this iteration (overdamped or colliding modes): give up at once
    // for the dense fallback instead of iterating on (accepted roots stay
    // within half a gap throughout, in every case the tests and the gain
    // sweeps run)
    let gaps: Vec<f64> = (0..n).map(|a| neighbour_gap(omega, a)).collect();
    let newton = |k: usize, t: C64| if t.norm() > gaps[k] { None } else { work.newton_step(omega, g, k, t) };
    if !crate::aberth::refine_with_conjugates(&anchors, &mut tau, MAX_ITERATIONS, newton) {
        return None;
    }
    let roots: Vec<C64> = (0..n).map(|k| C64::new(tau[k].re, omega[k] + tau[k].im)).collect();
    // each root stays in the upper half plane, near its own anchor,
    // and (Theorem 1) in the closed left half plane
    let sane = roots.iter().enumerate().all(|(k, z)| z.im > 0.0 && z.re <= 0.0 && tau[k].norm() < 0.5 * gaps[k]);
    sane.then_some(roots)
}

/// Distance from omega_a to its nearest other pole (+-i omega_j or the
/// conjugate of itself, 2 omega_a away).
fn neighbour_gap(omega: &[f64], a: usize) -> f64 {
    crate::aberth::anchor_gap(omega, a, 2.0 * omega[a])
}

/// The eigenvalues of a small dense matrix by a Schur decomposition of at
/// most `max_iterations` QR sweeps; None when it does not converge or gives
/// a value that is not finite (the observer's and the filter's fallback).
pub(crate) fn dense_eigenvalues(m: DMatrix<f64>, max_iterations: usize) -> Option<Vec<C64>> {
    let schur = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, max_iterations)?;
    let values: Vec<C64> = schur.complex_eigenvalues().iter().copied().collect();
    values.iter().all(|z| z.re.is_finite() && z.im.is_finite()).then_some(values)
}

/// Scratch S x S matrices of the secular equation.
struct Work {
    sensors: usize,
    r: DMatrix<C64>,
    r_prime: DMatrix<C64>,
}

impl Work {
    fn new(sensors: usize) -> Work {
        Work { sensors, r: DMatrix::zeros(sensors, sensors), r_prime: DMatrix::zeros(sensors, sensors) }
    }

    /// R(tau) and R'(tau) at s = i omega_a + tau, and the sum over the other
    /// factors of p: sum_{j != a} 1/(s - i omega_j) + sum_j 1/(s + i omega_j).
    fn fill(&mut self, omega: &[f64], g: &[Vec<f64>], a: usize, tau: C64) -> C64 {
        let one = C64::new(1.0, 0.0);
        self.r.fill(C64::new(0.0, 0.0));
        self.r_prime.fill(C64::new(0.0, 0.0));
        for i in 0..self.sensors {
            self.r[(i, i)] = one;
        }
        let mut poles = C64::new(0.0, 0.0);
        for (j, gj) in g.iter().enumerate() {
            let plus = (C64::new(0.0, omega[a] + omega[j]) + tau).inv();
            poles += plus;
            let (value, slope) = if j == a {
                (0.5 * plus, -0.5 * plus * plus)
            } else {
                let minus = (C64::new(0.0, omega[a] - omega[j]) + tau).inv();
                poles += minus;
                (0.5 * (plus + minus), -0.5 * (plus * plus + minus * minus))
            };
            for p in 0..self.sensors {
                for q in 0..self.sensors {
                    let gg = gj[p] * gj[q];
                    self.r[(p, q)] += value * gg;
                    self.r_prime[(p, q)] += slope * gg;
                }
            }
        }
        poles
    }

    /// -g_a^T R(0)^-1 g_a / 2, the first-order shift of the root near i omega_a.
    fn first_order(&mut self, omega: &[f64], g: &[Vec<f64>], a: usize) -> C64 {
        self.fill(omega, g, a, C64::new(0.0, 0.0));
        if self.sensors == 1 {
            let r = self.r[(0, 0)];
            return if r == C64::new(0.0, 0.0) { C64::new(-0.5 * g[a][0] * g[a][0], 0.0) } else { -0.5 * g[a][0] * g[a][0] / r };
        }
        let ga = DMatrix::from_fn(self.sensors, 1, |p, _| C64::new(g[a][p], 0.0));
        match self.r.clone().lu().solve(&ga) {
            Some(x) => -0.5 * (ga.transpose() * x)[(0, 0)],
            None => C64::new(-0.5 * g[a].iter().map(|x| x * x).sum::<f64>(), 0.0),
        }
    }

    /// Newton's correction p/p' at s = i omega_a + tau, with the anchor's pole
    /// removed analytically: p ~ det R(tau) h(tau), h = tau + g_a^T R^-1 g_a / 2,
    /// so p'/p = (other poles) + tr(R^-1 R') + h'/h.
    fn newton_step(&mut self, omega: &[f64], g: &[Vec<f64>], a: usize, tau: C64) -> Option<C64> {
        let poles = self.fill(omega, g, a, tau);
        let (trace, h, h_prime) = if self.sensors == 1 {
            // the paper's case, one sensor: R, R' are numbers
            let (r, r_prime, ga2) = (self.r[(0, 0)], self.r_prime[(0, 0)], g[a][0] * g[a][0]);
            if r == C64::new(0.0, 0.0) {
                return None;
            }
            let r_inv = r.inv();
            (r_prime * r_inv, tau + 0.5 * ga2 * r_inv, C64::new(1.0, 0.0) - 0.5 * ga2 * r_prime * r_inv * r_inv)
        } else {
            let ga = DMatrix::from_fn(self.sensors, 1, |p, _| C64::new(g[a][p], 0.0));
            let lu = self.r.clone().lu();
            let r_inv_g = lu.solve(&ga)?;
            let r_inv_r_prime = lu.solve(&self.r_prime)?;
            (
                r_inv_r_prime.trace(),
                tau + 0.5 * (ga.transpose() * &r_inv_g)[(0, 0)],
                C64::new(1.0, 0.0) - 0.5 * (ga.transpose() * (&r_inv_r_prime * &r_inv_g))[(0, 0)],
            )
        };
        let denominator = h * (poles + trace) + h_prime;
        if denominator == C64::new(0.0, 0.0) {
            return None;
        }
        Some(h / denominator)
    }
}

/// The error eigenvalues by a dense Schur decomposition, two per mode (modes
/// in ascending order of |Im|; the one with Im >= 0 first).
fn dense_roots(galerkin: &Galerkin, f: &[Vec<f64>]) -> Result<Vec<[C64; 2]>, InputError> {
    let n = galerkin.modes();
    let refuse = || {
        InputError::new(
            "observer.gamma",
            format!(
                "the error eigenvalues of A - FC could not be computed reliably for {n} modes with this gain \
                 (repeated eigenvalues or overdamped modes); lower gamma or the number of modes"
            ),
        )
    };
    if 2 * n > DENSE_LIMIT {
        return Err(refuse());
    }
    let mut all = dense_eigenvalues(error_matrix(galerkin, f), 100 * n.max(10)).ok_or_else(refuse)?;
    all.sort_by(|x, y| x.im.abs().total_cmp(&y.im.abs()).then(y.im.total_cmp(&x.im)).then(x.re.total_cmp(&y.re)));
    // pair them up by |Im|: a conjugate pair, or two real roots of one mode
    Ok(all.chunks(2).map(|pair| [pair[0], pair[1]]).collect())
}
