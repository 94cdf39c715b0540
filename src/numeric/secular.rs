//! The spectrum of B = J - G G^T, J skew with 2 x 2 blocks [[0, omega_j],
//! [-omega_j, 0]] and G (2N x S) nonzero in the first row of each block,
//! without a dense eigensolver: the error matrix of Theorem 1's observer in
//! its balanced coordinates (`estimate::observer`).
//!
//! Its characteristic polynomial is
//!
//! ```text
//! p(s) = prod_j (s^2 + omega_j^2) det M(s),
//! M(s) = I + sum_j s / (s^2 + omega_j^2) g_j g_j^T        (S x S).
//! ```
//!
//! Each root lies near a pole i omega_a (shifted by about -|g_a|^2/2). The
//! roots are found together by Aberth's iteration ([`anchored_roots`]), each
//! written as s = i omega_a + tau with tau carried on its own, so that a
//! decay rate of 1e-16 next to omega = 1e7 keeps its digits. Near its anchor
//! the determinant lemma removes the pole exactly: with M = g_a g_a^T / (2
//! tau) + R(tau), tau det M = det R (tau + g_a^T R^-1 g_a / 2), so p'/p is
//! evaluated without cancellation. Where the iteration cannot converge
//! (repeated eigenvalues, gains so large that roots become real and slow) a
//! dense Schur decomposition locates them and the secular equation itself
//! refines them ([`dense_roots`]).

use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// Iteration caps of the anchored and the unanchored (dense fallback)
/// secular iterations: the work model (`scenario::limits`) counts them.
pub const MAX_ITERATIONS: usize = 100;
pub const POLISH_ITERATIONS: usize = 60;

/// J = blockdiag([[0, omega_j], [-omega_j, 0]]).
pub fn skew_blocks(omega: &[f64]) -> DMatrix<f64> {
    let mut j = DMatrix::zeros(2 * omega.len(), 2 * omega.len());
    for (k, &w) in omega.iter().enumerate() {
        j[(2 * k, 2 * k + 1)] = w;
        j[(2 * k + 1, 2 * k)] = -w;
    }
    j
}

/// B = J - D - G G^T: J skew with blocks [[0, omega_j], [-omega_j, 0]], D
/// the damping d_j of each block's second row, G in its first row.
pub fn matrix(omega: &[f64], damping: &[f64], g: &[Vec<f64>]) -> DMatrix<f64> {
    let n = omega.len();
    let mut b = skew_blocks(omega);
    for (k, &d) in damping.iter().enumerate().filter(|(_, d)| **d != 0.0) {
        b[(2 * k + 1, 2 * k + 1)] = -d;
    }
    for j in 0..n {
        for k in 0..n {
            b[(2 * j, 2 * k)] -= g[j].iter().zip(&g[k]).map(|(x, y)| x * y).sum::<f64>();
        }
    }
    b
}

/// The roots near +i omega_a of p(s) (module doc), by Aberth's iteration in
/// anchored coordinates, as their offsets tau_a; None when it does not
/// converge cleanly.
pub fn anchored_roots(omega: &[f64], g: &[Vec<f64>]) -> Option<Vec<C64>> {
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
    if !crate::numeric::aberth::refine_with_conjugates(&anchors, &mut tau, MAX_ITERATIONS, newton) {
        return None;
    }
    let roots: Vec<C64> = (0..n).map(|k| C64::new(tau[k].re, omega[k] + tau[k].im)).collect();
    // each root stays in the upper half plane and (Theorem 1) in the closed
    // left half plane, near its own anchor; or, where large gains carry
    // some beyond half a gap (tau ~ |g_a|^2 / 2 of tens of rad/s), the roots
    // as a set are those of B: in the anchors' order of Im (the dense
    // fallback's pairing of modes and roots), their sum B's trace
    let upper_left = roots.iter().all(|z| z.im > 0.0 && z.re <= 0.0);
    let near = (0..n).all(|k| tau[k].norm() < 0.5 * gaps[k]);
    (upper_left && (near || as_a_set(&roots, g))).then_some(tau)
}

/// The anchored roots of B = J - G G^T as a set: Im strictly increasing with
/// the anchors (so distinct, each mode's pair the dense fallback's), and
/// 2 sum Re = trace B = -sum |g_j|^2 to 1e-10 of it (a root taken twice and
/// one missed would move the sum by their difference).
fn as_a_set(roots: &[C64], g: &[Vec<f64>]) -> bool {
    let ordered = roots.windows(2).all(|w| w[1].im > w[0].im);
    let trace: f64 = -g.iter().map(|gj| gj.iter().map(|x| x * x).sum::<f64>()).sum::<f64>();
    let sum: f64 = 2.0 * roots.iter().map(|z| z.re).sum::<f64>();
    ordered && (sum - trace).abs() <= 1e-10 * trace.abs()
}

/// Distance from omega_a to its nearest other pole (+-i omega_j or the
/// conjugate of itself, 2 omega_a away).
fn neighbour_gap(omega: &[f64], a: usize) -> f64 {
    crate::numeric::aberth::anchor_gap(omega, a, 2.0 * omega[a])
}

/// All 2N roots of the secular equation from the Schur values `located`:
/// together by Aberth's iteration, unanchored, from the Schur values spread
/// apart (Schur may place several slow roots on one point of its noise), or
/// where that does not settle, each by Newton's iteration from its Schur
/// value; then real roots made exactly real and complex ones exact conjugate
/// pairs. None when neither gives distinct roots that pair up.
fn polish(work: &mut Work, omega: &[f64], damping: &[f64], g: &[Vec<f64>], located: &[C64], scale: f64) -> Option<Vec<C64>> {
    let omega_max = omega.iter().copied().fold(0.0, f64::max);
    let together = aberth_all(work, omega, damping, g, located, scale, omega_max).and_then(|z| paired(&z, omega_max));
    together.or_else(|| {
        let each: Option<Vec<C64>> = located.iter().map(|&x| newton_from(work, omega, damping, g, x, omega_max)).collect();
        paired(&each?, omega_max)
    })
}

/// Aberth's iteration on all roots at once (see [`polish`]).
fn aberth_all(work: &mut Work, omega: &[f64], damping: &[f64], g: &[Vec<f64>], located: &[C64], scale: f64, omega_max: f64) -> Option<Vec<C64>> {
    let count = located.len();
    let mut z: Vec<C64> = located
        .iter()
        .enumerate()
        .map(|(k, &x)| {
            let angle = 0.4 + 2.0 * std::f64::consts::PI * k as f64 / count as f64;
            // apart by more than the Schur values' own uncertainty, eps ||B||
            x + C64::from_polar(1e-8 * x.norm() + 64.0 * f64::EPSILON * scale, angle)
        })
        .collect();
    let mut done = vec![false; count];
    for iteration in 0..POLISH_ITERATIONS {
        let mut all = true;
        for k in 0..count {
            if done[k] {
                continue;
            }
            let newton = work.unanchored_step(omega, damping, g, z[k])?;
            let repulsion: C64 = (0..count).filter(|&j| j != k).map(|j| (z[k] - z[j]).inv()).sum();
            let step = newton / (C64::new(1.0, 0.0) - newton * repulsion);
            if !(step.re.is_finite() && step.im.is_finite()) {
                return None;
            }
            z[k] -= step;
            if step.norm() <= settled(z[k], iteration, omega_max) {
                done[k] = true;
            } else {
                all = false;
            }
        }
        if all {
            return Some(z);
        }
    }
    None
}

/// Newton's iteration on the secular equation from one Schur value; a real
/// value stays real.
fn newton_from(work: &mut Work, omega: &[f64], damping: &[f64], g: &[Vec<f64>], x: C64, omega_max: f64) -> Option<C64> {
    let mut z = x;
    for iteration in 0..POLISH_ITERATIONS {
        let mut step = work.unanchored_step(omega, damping, g, z)?;
        if x.im == 0.0 {
            step.im = 0.0;
        }
        if !(step.re.is_finite() && step.im.is_finite()) {
            return None;
        }
        z -= step;
        if step.norm() <= settled(z, iteration, omega_max) {
            return Some(z);
        }
    }
    None
}

/// When a step is small enough to stop: rounding, or after half the allowed
/// steps about sqrt(eps), as a (nearly) double root at critical damping
/// converges only linearly and only that far.
fn settled(z: C64, iteration: usize, omega_max: f64) -> f64 {
    if iteration < POLISH_ITERATIONS / 2 { 4.0 * f64::EPSILON * z.norm() } else { 1e-9 * (z.norm() + omega_max) }
}

/// The roots with real ones made exactly real (their imaginary part is
/// rounding noise of the size eps omega_max) and each upper one with its
/// exact conjugate; None when they do not pair up or two coincide.
fn paired(z: &[C64], omega_max: f64) -> Option<Vec<C64>> {
    let tiny = |x: &C64| x.im.abs() <= 1e-9 * (x.norm() + omega_max);
    let mut roots: Vec<C64> = z.iter().filter(|x| tiny(x)).map(|x| C64::new(x.re, 0.0)).collect();
    let upper: Vec<C64> = z.iter().copied().filter(|x| !tiny(x) && x.im > 0.0).collect();
    let lower: Vec<C64> = z.iter().copied().filter(|x| !tiny(x) && x.im < 0.0).collect();
    if upper.len() != lower.len() || !upper.iter().all(|u| lower.iter().any(|l| (u.conj() - l).norm() <= 1e-8 * u.norm())) {
        return None;
    }
    for u in upper {
        roots.push(u);
        roots.push(u.conj());
    }
    let distinct = roots.iter().enumerate().all(|(i, a)| roots[..i].iter().all(|b| (a - b).norm() > 1e-12 * a.norm().max(b.norm())));
    distinct.then_some(roots)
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

    /// u = R(tau)^-1 g_a, the null vector of M at the anchored root s = i
    /// omega_a + tau (the determinant lemma's), [1] for one sensor.
    fn anchored_null_vector(&mut self, omega: &[f64], g: &[Vec<f64>], a: usize, tau: C64) -> Vec<C64> {
        if self.sensors == 1 {
            return vec![C64::new(1.0, 0.0)];
        }
        self.fill(omega, g, a, tau);
        let ga = DMatrix::from_fn(self.sensors, 1, |p, _| C64::new(g[a][p], 0.0));
        match self.r.clone().lu().solve(&ga) {
            Some(x) => x.iter().copied().collect(),
            None => g[a].iter().map(|&x| C64::new(x, 0.0)).collect(),
        }
    }

    /// The null vector of M(s) at an unanchored root, by two steps of
    /// inverse iteration; [1] for one sensor.
    fn null_vector(&mut self, omega: &[f64], damping: &[f64], g: &[Vec<f64>], s: C64) -> Vec<C64> {
        if self.sensors == 1 {
            return vec![C64::new(1.0, 0.0)];
        }
        self.unanchored_step(omega, damping, g, s);
        let lu = self.r.clone().lu();
        let mut u = DMatrix::from_element(self.sensors, 1, C64::new(1.0, 0.0));
        for _ in 0..2 {
            let Some(next) = lu.solve(&u) else { break };
            let norm = next.norm();
            if !(norm.is_finite() && norm > 0.0) {
                break;
            }
            u = next / C64::new(norm, 0.0);
        }
        u.iter().copied().collect()
    }

    /// Newton's correction p(s) / p'(s) of the secular equation, unanchored:
    /// p'/p = sum_j (2 s + d_j) / Delta_j + tr(M^-1 M'), Delta_j = s^2 +
    /// d_j s + omega_j^2 and M = I + sum_j (s + d_j) / Delta_j g_j g_j^T; 0 where
    /// M(s) is exactly singular (s is a root to rounding). Also leaves M(s)
    /// in `r`.
    fn unanchored_step(&mut self, omega: &[f64], damping: &[f64], g: &[Vec<f64>], s: C64) -> Option<C64> {
        let one = C64::new(1.0, 0.0);
        let zero = C64::new(0.0, 0.0);
        self.r.fill(zero);
        self.r_prime.fill(zero);
        for i in 0..self.sensors {
            self.r[(i, i)] = one;
        }
        let mut poles = zero;
        for ((gj, &w), &d) in g.iter().zip(omega).zip(damping) {
            let (value, slope) = if d == 0.0 {
                // the poles +-i omega apart: no cancellation next to either
                let (minus, plus) = ((s - C64::new(0.0, w)).inv(), (s + C64::new(0.0, w)).inv());
                poles += minus + plus;
                (0.5 * (minus + plus), -0.5 * (minus * minus + plus * plus))
            } else {
                // s^2 + d s + omega^2 as (s - p1)(s - p2): next to a damped
                // pole the sum cancels to nothing (a root within rounding
                // of it, where the coupling is weak, gave 0 and then NaN)
                let [p1, p2] = crate::numeric::oscillator::poles(w, d);
                let factor = |z: C64| if z == zero { C64::new(f64::EPSILON * (s.norm() + w), 0.0) } else { z };
                let delta = (factor(s - p1) * factor(s - p2)).inv();
                poles += (2.0 * s + d) * delta;
                ((s + d) * delta, (delta - (s + d) * (2.0 * s + d) * delta * delta))
            };
            for p in 0..self.sensors {
                for q in 0..self.sensors {
                    let gg = gj[p] * gj[q];
                    self.r[(p, q)] += value * gg;
                    self.r_prime[(p, q)] += slope * gg;
                }
            }
        }
        let trace = if self.sensors == 1 {
            if self.r[(0, 0)] == zero {
                return Some(zero);
            }
            self.r_prime[(0, 0)] / self.r[(0, 0)]
        } else {
            match self.r.clone().lu().solve(&self.r_prime) {
                Some(x) => x.trace(),
                None => return Some(zero),
            }
        };
        let total = poles + trace;
        (total != zero).then(|| total.inv())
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

/// The roots where the anchored iteration gives up (gains so
/// large that modes are overdamped, near-repeated eigenvalues): a dense
/// Schur decomposition of the balanced J - G G^T locates them, to an
/// absolute accuracy of eps ||J - G G^T||, which is no accuracy at all for a
/// decay rate of 1e-8 beside gains of 1e10. So all of them are then refined
/// together by Aberth's iteration on the secular equation p(s) = prod_j
/// (s^2 + omega_j^2) det M(s) itself ([`polish`]), whose slow overdamped
/// roots (s ~ -omega^2 / g^2) are well-conditioned: the decay rates come out to full
/// relative accuracy.
/// With damping (d_j > 0) this is the only path: the poles of p are the
/// damped ones, -d_j / 2 +- i sqrt(omega_j^2 - d_j^2 / 4), and the roots
/// near them are known to eps |s|, which is relative accuracy of their decay
/// rates to eps / zeta_j.
/// Theorem 1 (Re s <= 0) and the trace (sum of the roots = -sum |g_j|^2 - sum d_j) are
/// checked; where double precision cannot resolve the spectrum the gain is
/// refused. Two per mode, modes in ascending order of |Im|, the one with
/// Im >= 0 first.
pub fn dense_roots(omega: &[f64], damping: &[f64], g: &[Vec<f64>]) -> Result<Vec<[C64; 2]>, &'static str> {
    let n = omega.len();
    let refuse = |why: &'static str| why;
    if n == 0 {
        return Ok(Vec::new());
    }
    let sensors = g[0].len();
    let b = matrix(omega, damping, g);
    let trace = b.trace();
    let scale = b.norm();
    let located = crate::numeric::eigen::dense_eigenvalues(b, 10 * 2 * n.max(10)).ok_or_else(|| refuse("the Schur iteration did not converge"))?;
    let mut work = Work::new(sensors);
    let mut roots =
        polish(&mut work, omega, damping, g, &located, scale).ok_or_else(|| refuse("the secular iteration from the Schur values did not settle"))?;
    let sum: f64 = roots.iter().map(|z| z.re).sum();
    if roots.iter().any(|z| z.re > 0.0 || !z.re.is_finite() || !z.im.is_finite()) || (sum - trace).abs() > 1e-8 * trace.abs().max(scale) {
        return Err(refuse("the refined roots contradict Theorem 1 or the trace"));
    }
    roots.sort_by(|x, y| x.im.abs().total_cmp(&y.im.abs()).then(y.im.total_cmp(&x.im)).then(x.re.total_cmp(&y.re)));
    // pair them up by |Im|: a conjugate pair, or two real roots of one mode
    Ok(roots.chunks(2).map(|pair| [pair[0], pair[1]]).collect())
}

/// u = R(tau)^-1 g_a, the null vector of M at the anchored root s = i
/// omega_a + tau ([1] for one sensor): G^T v = u for its eigenvector v.
pub fn anchored_null_vector(omega: &[f64], g: &[Vec<f64>], a: usize, tau: C64) -> Vec<C64> {
    Work::new(g.first().map_or(0, Vec::len)).anchored_null_vector(omega, g, a, tau)
}

/// The null vector of M(s) at an unanchored root (two steps of inverse
/// iteration; [1] for one sensor).
pub fn null_vector(omega: &[f64], damping: &[f64], g: &[Vec<f64>], s: C64) -> Vec<C64> {
    Work::new(g.first().map_or(0, Vec::len)).null_vector(omega, damping, g, s)
}
