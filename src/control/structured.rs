//! The feedback loop's spectrum by its structure, without a dense
//! decomposition of the whole loop. The plant's first N modes and the
//! observer form the core loop (4N x 4N; by separation its spectrum is
//! eig(A - BK) and eig(A - FC), both known to full relative accuracy); the
//! plant's other modes (the residual R, one 2 x 2 block each) meet it only
//! through the inputs and the sensors. With w the core's state, u = -Q w
//! (Q = [0, K]) the inputs, y_R = G_R(s) u the residual modes' output
//! (G_R(s) = sum over j > N of c_j b_j^T / d_j(s), d_j(s) = s^2 +
//! (alpha + beta lambda_j) s + lambda_j) and P = [0; F] where the observer
//! reads it,
//!
//! ```text
//! det(sI - loop) = prod_(j > N) d_j(s) . det(sI - L_core) . det(I_S + G_R(s) H(s)),
//! H(s) = Q (sI - L_core)^-1 P   (inputs x sensors),
//! ```
//!
//! an S x S determinant (S the sensors). The determinant lemma takes one
//! pole out at a time, so that every eigenvalue solves a scalar equation
//! anchored at its open-loop value:
//!
//! - residual mode j, s = p_j + tau next to its pole p_j (p_j' the other):
//!   tau (tau + p_j - p_j') + b_j^T H (I_S + G_(R, i != j) H)^-1 c_j = 0;
//! - core eigenvalue mu, s = mu + sigma: sigma det(I_S + G_R(s) H(s)) = 0
//!   (H's pole at mu cancels against sigma).
//!
//! Each is solved by the secant iteration in its own offset (tau, sigma), so
//! that a spillover mode's small shift of Re s keeps its digits and its
//! sign. H(s) is one shifted Hessenberg solve of the core (reduced once,
//! O((4N)^2 S) per s) and G_R(s) a sum over the residual modes (O(R S I)):
//! all 2 plant_modes + 2N eigenvalues cost O((R + 4N) (R S I + (4N)^2 S))
//! per iteration, not the O((2 plant_modes + 2N)^3) of a dense Schur
//! decomposition. The roots are checked as a set: as many as the loop's
//! dimension, no two on one root, their sum the loop's trace; where a check
//! fails (a cluster, a defective core eigenvalue, an iteration that does
//! not settle) the caller falls back to the dense decomposition.

use crate::model::balanced::Balanced;
use crate::model::galerkin::Galerkin;
use crate::numeric::hessenberg::Shifted;
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// The secant iteration's cap per eigenvalue.
pub const SECANT_ITERATIONS: usize = 60;

/// The loop's structure: the core in balanced coordinates with where the
/// residual modes enter it (P) and what drives them (Q).
pub struct Structure<'a> {
    pub plant: &'a Galerkin,
    pub n: usize,
    /// the core loop (4N x 4N, balanced coordinates: the plant's first N
    /// modes, then the observer)
    pub core: DMatrix<f64>,
    /// where the sensors' output enters the core (4N x S): F_x in the observer's rows
    pub p: DMatrix<f64>,
    /// what the inputs read of the core (inputs x 4N): K_x on the observer's state
    pub q: DMatrix<f64>,
    /// the core's eigenvalues, each to full relative accuracy
    pub core_eigenvalues: Vec<C64>,
    /// the whole loop's trace and Frobenius norm (balanced coordinates)
    pub trace: f64,
    pub size: f64,
}

/// The residual modes' transfer function and H(s) at one s.
struct Evaluator<'a> {
    plant: &'a Galerkin,
    n: usize,
    /// the core's largest entry: sI - L_core is singular to working
    /// precision within about eps times it of an eigenvalue
    scale: f64,
    shifted: Shifted,
    /// Q^T P in the Hessenberg coordinates, and Q in them (inputs x 4N)
    p_reduced: DMatrix<C64>,
    q_reduced: DMatrix<C64>,
    /// H(s) as a sum over the core's eigenvalues, where its eigenvectors
    /// are a well-conditioned basis
    poles: Option<PoleSum>,
}

impl<'a> Evaluator<'a> {
    fn new(s: &Structure<'a>) -> Self {
        let shifted = Shifted::new(s.core.clone());
        let p_reduced = shifted.reduce(&s.p).map(|v| C64::new(v, 0.0));
        // Q (sI - M)^-1 P = (Q Qh) (sI - H)^-1 (Qh^T P)
        let q_reduced = shifted.expand_left(&s.q);
        let scale = s.core.amax();
        let poles = PoleSum::new(&shifted, &s.core_eigenvalues, &p_reduced, &q_reduced, scale);
        Evaluator { plant: s.plant, n: s.n, scale, shifted, p_reduced, q_reduced, poles }
    }

    /// H(s) = Q (sI - L_core)^-1 P (inputs x sensors); None where sI - L_core is singular.
    /// By the pole sum where its bound on rounding holds at s (below about
    /// 1e4 eps of |H(s)|), else by one shifted Hessenberg solve.
    fn h(&self, s: C64) -> Option<DMatrix<C64>> {
        if let Some(poles) = &self.poles {
            let (h, magnitude) = poles.at(s, self.scale)?;
            if poles.condition * magnitude <= POLE_SUM_CANCELLATION * h.norm() {
                return Some(h);
            }
        }
        let x = self.shifted.solve(s, self.p_reduced.clone())?;
        Some(&self.q_reduced * x)
    }

    /// G_R(s) over the residual modes (sensors x inputs), mode `skip` left out.
    fn g(&self, s: C64, skip: Option<usize>) -> DMatrix<C64> {
        let (sensors, inputs) = (self.plant.sensors(), self.plant.inputs());
        let mut g = DMatrix::<C64>::zeros(sensors, inputs);
        for j in (self.n..self.plant.modes()).filter(|&j| Some(j) != skip) {
            let inverse = (s * s + s * self.plant.damping[j] + self.plant.lambda[j]).inv();
            for a in 0..sensors {
                let ca = self.plant.c[(j, a)] * inverse;
                for b in 0..inputs {
                    g[(a, b)] += ca * self.plant.b[(j, b)];
                }
            }
        }
        g
    }

    /// I_S + G H.
    fn coupling(g: &DMatrix<C64>, h: &DMatrix<C64>) -> DMatrix<C64> {
        let mut m = g * h;
        for i in 0..m.nrows() {
            m[(i, i)] += C64::new(1.0, 0.0);
        }
        m
    }

    /// Residual mode j's equation at s = pole + tau (module doc).
    fn residual(&self, j: usize, pole: C64, other: C64, tau: C64) -> Option<C64> {
        let s = pole + tau;
        let h = self.h(s)?;
        let m = Self::coupling(&self.g(s, Some(j)), &h);
        let c = DMatrix::from_fn(self.plant.sensors(), 1, |a, _| C64::new(self.plant.c[(j, a)], 0.0));
        let x = m.lu().solve(&c)?;
        let hx = &h * x;
        let coupling: C64 = (0..self.plant.inputs()).map(|b| hx[(b, 0)] * self.plant.b[(j, b)]).sum();
        Some(tau * (tau + pole - other) + coupling)
    }

    /// A core eigenvalue's equation at s = mu + sigma (module doc).
    fn core(&self, mu: C64, sigma: C64) -> Option<C64> {
        let s = mu + sigma;
        let h = self.h(s)?;
        let m = Self::coupling(&self.g(s, None), &h);
        Some(sigma * m.lu().determinant())
    }
}

/// The pole sum is used at s only where cond(W) sum_k |a_k| |b_k| / |s - mu_k|
/// stays within this factor of |H(s)|: its rounding is then about this
/// many eps of H (the Hessenberg solve's is a few eps of the core).
const POLE_SUM_CANCELLATION: f64 = 1e4;

/// The core's eigenvectors are a basis the pole sum may use up to this
/// condition number |W|_F |W^-1|_F / n.
const POLE_SUM_CONDITION: f64 = 1e6;

/// H(s) = Q (sI - L_core)^-1 P = sum_k a_k b_k^T / (s - mu_k) over the
/// core's eigenvalues mu_k (L_core = W diag(mu) W^-1, a_k = Q w_k, b_k^T
/// the k-th row of W^-1 P): O(4N I S) per s instead of a Hessenberg solve's
/// O((4N)^2 S). Built only where every eigenvector's residual is at
/// rounding and W is well conditioned; [`Evaluator::h`] checks its rounding
/// at each s.
struct PoleSum {
    mu: Vec<C64>,
    a: Vec<Vec<C64>>,
    b: Vec<Vec<C64>>,
    /// |a_k| |b_k|
    size: Vec<f64>,
    condition: f64,
}

impl PoleSum {
    /// The eigenvectors of the Hessenberg H at `mu` (all its eigenvalues)
    /// by inverse iteration; None where one is not found to rounding or W
    /// is ill-conditioned.
    fn new(shifted: &Shifted, mu: &[C64], p_reduced: &DMatrix<C64>, q_reduced: &DMatrix<C64>, scale: f64) -> Option<PoleSum> {
        let n = shifted.dimension();
        if n == 0 || mu.len() != n {
            return None;
        }
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let start = DMatrix::from_fn(n, 1, |_, _| C64::new(next(), next()));
        let unit = |v: DMatrix<C64>| -> Option<DMatrix<C64>> {
            let norm = v.norm();
            (norm.is_finite() && norm > 0.0).then(|| v / C64::new(norm, 0.0))
        };
        let residual = |v: &DMatrix<C64>, m: C64| -> f64 { shifted.times(v.as_slice()).iter().zip(v.iter()).map(|(hv, x)| (hv - m * x).norm_sqr()).sum::<f64>().sqrt() };
        let mut w = DMatrix::<C64>::zeros(n, n);
        for (k, &m) in mu.iter().enumerate() {
            // a pair's lower eigenvector is the conjugate of its upper one
            if let Some(j) = (m.im < 0.0).then(|| mu[..k].iter().position(|&x| x == m.conj())).flatten() {
                let upper = w.column(j).map(|z| z.conj());
                w.set_column(k, &upper);
                continue;
            }
            let bound = |factor: f64| factor * f64::EPSILON * (m.norm() + scale);
            let delta = bound(1e2);
            let shift = m + C64::new(delta, delta);
            let mut v = unit(shifted.solve(shift, start.clone())?)?;
            if residual(&v, m) > bound(64.0) {
                v = unit(shifted.solve(shift, v)?)?;
                if residual(&v, m) > bound(1e3) {
                    return None;
                }
            }
            w.column_mut(k).copy_from(&v);
        }
        let inverse = w.clone().try_inverse()?;
        let condition = w.norm() * inverse.norm() / n as f64;
        if !(condition <= POLE_SUM_CONDITION) {
            return None;
        }
        // each pole where the core has it to its own rounding: mu + z_k (H
        // w_k - mu w_k) (z_k the k-th row of W^-1, z_k w_k = 1), a first-order
        // correction of the anchor by the core itself, as a Hessenberg
        // solve holds its pole (the anchors may be a few roundings off it)
        let mut poles: Vec<C64> = mu.to_vec();
        for (k, &m) in mu.iter().enumerate() {
            if let Some(j) = (m.im < 0.0).then(|| mu[..k].iter().position(|&x| x == m.conj())).flatten() {
                poles[k] = poles[j].conj();
                continue;
            }
            let v: Vec<C64> = w.column(k).iter().copied().collect();
            let correction: C64 = shifted.times(&v).iter().zip(&v).zip(inverse.row(k).iter()).map(|((hv, x), z)| z * (hv - m * x)).sum();
            poles[k] = m + if m.im == 0.0 { C64::new(correction.re, 0.0) } else { correction };
        }
        let qw = q_reduced * &w;
        let zp = inverse * p_reduced;
        let a: Vec<Vec<C64>> = (0..n).map(|k| qw.column(k).iter().copied().collect()).collect();
        let b: Vec<Vec<C64>> = (0..n).map(|k| zp.row(k).iter().copied().collect()).collect();
        let norm = |v: &[C64]| v.iter().map(|z| z.norm_sqr()).sum::<f64>().sqrt();
        let size = a.iter().zip(&b).map(|(x, y)| norm(x) * norm(y)).collect();
        Some(PoleSum { mu: poles, a, b, size, condition })
    }

    /// H(s) and sum_k |a_k| |b_k| / |s - mu_k|; None within rounding of a
    /// pole (where sI - L_core is singular to working precision).
    fn at(&self, s: C64, scale: f64) -> Option<(DMatrix<C64>, f64)> {
        let (inputs, sensors) = (self.a[0].len(), self.b[0].len());
        let mut h = DMatrix::<C64>::zeros(inputs, sensors);
        let mut magnitude = 0.0;
        let singular = f64::EPSILON * (scale + s.norm());
        for (k, &m) in self.mu.iter().enumerate() {
            let d = s - m;
            if d.re.abs() + d.im.abs() <= singular {
                return None;
            }
            let inverse = d.inv();
            for (i, &ai) in self.a[k].iter().enumerate() {
                let ai = ai * inverse;
                for (j, &bj) in self.b[k].iter().enumerate() {
                    h[(i, j)] += ai * bj;
                }
            }
            magnitude += self.size[k] * inverse.norm();
        }
        // the core is real: H is real on the real axis (the sum's rounding
        // leaves an imaginary part there, which a real root cannot cancel)
        if s.im == 0.0 {
            h.iter_mut().for_each(|z| z.im = 0.0);
        }
        Some((h, magnitude))
    }
}

/// The root of f near 0 (an offset from an anchor) by the secant
/// iteration from x0, x1; None where it does not settle. It has settled
/// where a step is at rounding of the offset or below `floor` (what the
/// eigenvalue itself can hold), or where the steps stop shrinking once they
/// are below 1e-8 of the offset (f's own rounding: the best iterate is
/// kept). An offset within `zero` of 0 where f cannot be evaluated is the
/// anchor itself to working precision (a core eigenvalue the residual
/// modes do not move: H is singular there).
fn secant(f: impl Fn(C64) -> Option<C64>, x0: C64, x1: C64, floor: f64, zero: f64) -> Option<C64> {
    let at = |x: C64| -> Result<C64, ()> { f(x).ok_or(()) };
    let (mut a, mut b) = (x0, x1);
    let (mut fa, mut fb) = (at(a).ok()?, at(b).ok()?);
    let mut best = (fb.norm(), b);
    let mut last_step = f64::INFINITY;
    for iteration in 0..SECANT_ITERATIONS {
        if fb == C64::new(0.0, 0.0) {
            return Some(b);
        }
        let step = fb / ((fb - fa) / (b - a));
        if !(step.re.is_finite() && step.im.is_finite()) {
            return (best.0 <= 1e-8 * fa.norm().max(fb.norm())).then_some(best.1);
        }
        let next = b - step;
        let size = step.norm();
        if size <= 4.0 * f64::EPSILON * next.norm() || size <= floor {
            return Some(next);
        }
        if iteration > 2 && size >= 0.5 * last_step && size <= 1e-8 * next.norm() {
            return Some(best.1);
        }
        last_step = size;
        (a, fa) = (b, fb);
        b = next;
        fb = match at(b) {
            Ok(v) => v,
            Err(()) => return (b.norm() <= zero).then_some(b),
        };
        if fb.norm() < best.0 {
            best = (fb.norm(), b);
        }
    }
    None
}

/// The loop's 2 plant_modes + 2N eigenvalues by its structure (module
/// doc), or None where the checks fail (the caller's dense fallback).
pub fn loop_roots(s: &Structure) -> Option<Vec<C64>> {
    let plant = s.plant;
    let n = s.n;
    let evaluator = Evaluator::new(s);
    let balanced = Balanced::of(plant);
    let total = 2 * plant.modes() + 2 * n;
    let mut roots: Vec<C64> = Vec::with_capacity(total);
    let tiny = f64::EPSILON * s.size;
    // the residual modes, each from its own pole
    let residual = plant.modes() - n;
    for (count, j) in (n..plant.modes()).enumerate() {
        if count % 64 == 0 {
            crate::progress::report(0.8 + 0.15 * count as f64 / residual.max(1) as f64);
        }
        let [upper, lower] = balanced.poles(j);
        let moved = (0..plant.inputs()).any(|b| plant.b[(j, b)] != 0.0) && (0..plant.sensors()).any(|a| plant.c[(j, a)] != 0.0);
        let pairs: &[(C64, C64)] = if upper.im > 0.0 { &[(upper, lower)] } else { &[(upper, lower), (lower, upper)] };
        for &(pole, other) in pairs {
            let root = if moved { solve_residual(&evaluator, j, pole, other, tiny)? } else { pole };
            roots.push(root);
            if pole.im > 0.0 {
                roots.push(root.conj());
            }
        }
    }
    // the core's eigenvalues, each from itself; one the residual modes do
    // not move keeps its value exactly (a repeated one, as a mode neither
    // moved nor seen gives, A - BK's and A - FC's, counts as often as it is
    // repeated)
    let upper_or_real: Vec<C64> = s.core_eigenvalues.iter().copied().filter(|z| z.im >= 0.0).collect();
    let mut kept = vec![false; roots.len()];
    for mu in upper_or_real {
        let root = solve_core(&evaluator, mu, tiny)?;
        let unmoved = root == mu;
        roots.push(root);
        kept.push(unmoved);
        if mu.im > 0.0 {
            roots.push(root.conj());
            kept.push(unmoved);
        }
    }
    crate::progress::report(0.97);
    checked(roots, &kept, total, s.trace, s.size)
}

fn solve_residual(e: &Evaluator, j: usize, pole: C64, other: C64, tiny: f64) -> Option<C64> {
    let real = pole.im == 0.0;
    let f = |tau: C64| e.residual(j, pole, other, if real { C64::new(tau.re, 0.0) } else { tau });
    let start = f(C64::new(0.0, 0.0))?;
    if start == C64::new(0.0, 0.0) {
        return Some(pole);
    }
    // Newton's first step with the pole factor's slope alone
    let first = -start / (pole - other);
    let tau = secant(f, C64::new(0.0, 0.0), first, 1e-3 * tiny, 0.0)?;
    Some(pole + if real { C64::new(tau.re, 0.0) } else { tau })
}

fn solve_core(e: &Evaluator, mu: C64, tiny: f64) -> Option<C64> {
    let real = mu.im == 0.0;
    // within this of mu, sI - L_core is singular to working precision: an
    // offset below it is mu itself to what the core's rounding holds
    let rounding = 1e3 * f64::EPSILON * (e.scale + mu.norm());
    // two points off the pole of H at mu (it is singular there)
    let delta = (1e-7 * mu.norm()).max(10.0 * rounding).max(tiny);
    let d = if real { C64::new(delta, 0.0) } else { C64::new(delta, delta) };
    let f = |sigma: C64| e.core(mu, if real { C64::new(sigma.re, 0.0) } else { sigma });
    // s = mu + sigma holds sigma to rounding of |mu|
    let sigma = secant(f, d, 2.0 * d, 4.0 * f64::EPSILON * mu.norm(), rounding)?;
    // below what s = mu + sigma can hold (or where the core is singular
    // to working precision and nothing moved it further): mu itself
    if sigma.norm() <= 4.0 * f64::EPSILON * mu.norm() {
        return Some(mu);
    }
    Some(mu + if real { C64::new(sigma.re, 0.0) } else { sigma })
}

/// The roots as a set: the loop's count, no two on one root (within 1e-10
/// of their size), their sum the loop's trace (to 1e-8 of its scale).
fn checked(roots: Vec<C64>, kept: &[bool], total: usize, trace: f64, size: f64) -> Option<Vec<C64>> {
    if roots.len() != total || roots.iter().any(|z| !(z.re.is_finite() && z.im.is_finite())) {
        return None;
    }
    let sum: f64 = roots.iter().map(|z| z.re).sum();
    if !((sum - trace).abs() <= 1e-8 * (size * total as f64).max(trace.abs())) {
        return None;
    }
    // distinct: sorted by Im, each compared with its neighbours within the tolerance's band
    let mut order: Vec<usize> = (0..roots.len()).collect();
    order.sort_by(|&a, &b| roots[a].im.total_cmp(&roots[b].im));
    for (k, &a) in order.iter().enumerate() {
        for &b in &order[k + 1..] {
            let tolerance = 1e-10 * roots[a].norm().max(roots[b].norm()).max(f64::MIN_POSITIVE);
            if roots[b].im - roots[a].im > tolerance {
                break;
            }
            // two unmoved copies of a repeated core eigenvalue are both right
            let repeated = kept[a] && kept[b] && roots[a] == roots[b];
            if !repeated && (roots[a] - roots[b]).norm() <= tolerance {
                return None;
            }
        }
    }
    Some(roots)
}



#[cfg(test)]
mod tests {
    use super::*;

    /// The pole sum against the dense solve Q (sI - M)^-1 P on random
    /// cores (real, 4 to 24 states, 1 to 3 inputs and sensors), at points
    /// 1e-3 of |mu| + 1 off each pole and far from them (nearer a pole both
    /// hold |H| to about eps |M| / |s - mu|: the pole's own rounding); and
    /// refused for a defective core.
    #[test]
    fn the_pole_sum_is_the_resolvent() {
        let mut seed = 17u64;
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for case in 0..24 {
            let n = 4 + case % 21;
            let (inputs, sensors) = (1 + case % 3, 1 + (case / 3) % 3);
            let m = DMatrix::from_fn(n, n, |_, _| 10.0 * next());
            let p = DMatrix::from_fn(n, sensors, |_, _| next());
            let q = DMatrix::from_fn(inputs, n, |_, _| next());
            let shifted = Shifted::new(m.clone());
            let mu: Vec<C64> = m.complex_eigenvalues().iter().copied().collect();
            let p_reduced = shifted.reduce(&p).map(|v| C64::new(v, 0.0));
            let q_reduced = shifted.expand_left(&q);
            let sum = PoleSum::new(&shifted, &mu, &p_reduced, &q_reduced, m.amax()).expect("a diagonalisable core");
            let points = mu.iter().map(|&z| z + C64::new(1e-3, 3e-4) * (1.0 + z.norm())).chain([C64::new(0.3, 2.0), C64::new(-40.0, 100.0)]);
            for s in points {
                let (h, magnitude) = sum.at(s, m.amax()).expect("off the poles");
                let dense = DMatrix::<C64>::identity(n, n) * s - m.map(|v| C64::new(v, 0.0));
                let exact = q.map(|v| C64::new(v, 0.0)) * dense.lu().solve(&p.map(|v| C64::new(v, 0.0))).expect("regular");
                let error = (&h - &exact).norm();
                // to first order: the eigenvalues' rounding (condition x eps |M|) over the distance to the nearest
                let distance = mu.iter().map(|&z| (s - z).norm()).fold(f64::INFINITY, f64::min);
                let bound = 1e2 * f64::EPSILON * sum.condition * (exact.norm() + magnitude) * (1.0 + m.norm() / distance);
                assert!(error <= bound, "case {case} at {s}: {error:e} (|H| {:e}, sum of sizes {magnitude:e}, bound {bound:e})", exact.norm());
            }
        }
        // a Jordan block: no basis of eigenvectors
        let jordan = DMatrix::from_row_slice(2, 2, &[1.0, 1.0, 0.0, 1.0]);
        let shifted = Shifted::new(jordan.clone());
        let p = shifted.reduce(&DMatrix::from_element(2, 1, 1.0)).map(|v| C64::new(v, 0.0));
        let q = shifted.expand_left(&DMatrix::from_element(1, 2, 1.0));
        assert!(PoleSum::new(&shifted, &[C64::new(1.0, 0.0); 2], &p, &q, 1.0).is_none());
    }
}
