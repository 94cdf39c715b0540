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
use crate::numeric::kernel::dot;
use crate::numeric::poles::{POLE_SUM_CANCELLATION, PoleSum};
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
    /// the residual modes' products c_ja b_jk, entry (a, k) of G_R after
    /// entry (column-major), each a row over the residual modes: G_R's
    /// entries are dot products of these rows with 1 / d_j(s)
    cb: Vec<f64>,
    /// 1 / d_j(s) over the residual modes (real parts, then imaginary)
    scratch: std::cell::RefCell<Vec<f64>>,
    /// the core's eigenvalues (H's poles)
    core_eigenvalues: Vec<C64>,
}

impl<'a> Evaluator<'a> {
    fn new(s: &Structure<'a>) -> Self {
        let shifted = Shifted::new(s.core.clone());
        let p_reduced = shifted.reduce(&s.p).map(|v| C64::new(v, 0.0));
        // Q (sI - M)^-1 P = (Q Qh) (sI - H)^-1 (Qh^T P)
        let q_reduced = shifted.expand_left(&s.q);
        let scale = s.core.amax();
        let poles = PoleSum::new(&shifted, &s.core_eigenvalues, &p_reduced, &q_reduced, scale);
        let plant = s.plant;
        let (sensors, inputs) = (plant.sensors(), plant.inputs());
        let cb = (0..inputs).flat_map(|k| (0..sensors).flat_map(move |a| (s.n..plant.modes()).map(move |j| plant.c[(j, a)] * plant.b[(j, k)]))).collect();
        Evaluator { plant, n: s.n, scale, shifted, p_reduced, q_reduced, poles, cb, scratch: Default::default(), core_eigenvalues: s.core_eigenvalues.clone() }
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
        let rest = self.n..self.plant.modes();
        let (damping, lambda) = (&self.plant.damping[rest.clone()], &self.plant.lambda[rest.clone()]);
        let modes = rest.len();
        let square = s * s;
        // 1 / d_j(s) = conj(d_j) / |d_j|^2 for every residual mode (one
        // division each, in a loop that vectorises) into the scratch rows,
        // then each entry the dot products of its row of c_ja b_jk with them
        let mut scratch = self.scratch.borrow_mut();
        scratch.resize(2 * modes, 0.0);
        let (re, im) = scratch.split_at_mut(modes);
        for (((re, im), &d), &l) in re.iter_mut().zip(im.iter_mut()).zip(damping).zip(lambda) {
            let (z_re, z_im) = (square.re + s.re * d + l, square.im + s.im * d);
            let scale = 1.0 / (z_re * z_re + z_im * z_im);
            (*re, *im) = (z_re * scale, -z_im * scale);
        }
        if let Some(j) = skip.filter(|j| rest.contains(j)) {
            (re[j - self.n], im[j - self.n]) = (0.0, 0.0);
        }
        // column-major, as the matrix it becomes
        let g: Vec<C64> = if modes == 0 {
            vec![C64::new(0.0, 0.0); sensors * inputs]
        } else {
            self.cb.chunks_exact(modes).map(|row| C64::new(dot(re, row), dot(im, row))).collect()
        };
        DMatrix::from_vec(sensors, inputs, g)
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

/// The root of f near 0 (an offset from an anchor) by the secant
/// iteration from x0, x1; None where it does not settle. It has settled
/// where a step is at rounding of the offset or below `floor` (what the
/// eigenvalue itself can hold), or where the steps stop shrinking once they
/// are below 1e-8 of the offset (f's own rounding: the best iterate is
/// kept). An offset within `zero` of 0 where f cannot be evaluated is the
/// anchor itself to working precision (a core eigenvalue the residual
/// modes do not move: H is singular there). `f0`: f(x0) where the caller
/// has it already (each evaluation costs a sum over the residual modes).
///
/// `max_step` bounds each step (a trust region: infinite for the anchored
/// roots, the distance to the next singular point of f for a root sought
/// again with its twin divided out, where f is flat and an unbounded step
/// would leave for infinity).
fn secant(f: impl Fn(C64) -> Option<C64>, x0: C64, f0: Option<C64>, x1: C64, floor: f64, zero: f64, max_step: f64) -> Option<C64> {
    let at = |x: C64| -> Result<C64, ()> { f(x).ok_or(()) };
    let (mut a, mut b) = (x0, x1);
    let (mut fa, mut fb) = (
        match f0 {
            Some(v) => v,
            None => at(a).ok()?,
        },
        at(b).ok()?,
    );
    let mut best = (fb.norm(), b);
    let mut last_step = f64::INFINITY;
    for iteration in 0..SECANT_ITERATIONS {
        if fb == C64::new(0.0, 0.0) {
            return Some(b);
        }
        let mut step = fb / ((fb - fa) / (b - a));
        if step.norm() > max_step {
            step *= max_step / step.norm();
        }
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
    let mut core: Vec<(C64, C64)> = Vec::with_capacity(upper_or_real.len());
    for mu in upper_or_real {
        let root = solve_core(&evaluator, mu, tiny, &[])?;
        core.push((mu, root));
    }
    separate_twins(&evaluator, &mut core, tiny)?;
    for (mu, root) in core {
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
    let tau = secant(f, C64::new(0.0, 0.0), Some(start), first, 1e-3 * tiny, 0.0, f64::INFINITY)?;
    Some(pole + if real { C64::new(tau.re, 0.0) } else { tau })
}

/// Two anchors the coupling moved far onto one root (real core
/// eigenvalues carried past each other, as in an over-damped loop): the
/// anchor farther from it solves its equation again with that root divided
/// out, so that it cannot settle there twice, until no two moved roots
/// coincide (a few rounds at most; None beyond, for the dense fallback).
fn separate_twins(e: &Evaluator, core: &mut [(C64, C64)], tiny: f64) -> Option<()> {
    let mut deflated: Vec<Vec<C64>> = vec![Vec::new(); core.len()];
    for _ in 0..4 * core.len().min(8) {
        let twins = (0..core.len()).flat_map(|a| (a + 1..core.len()).map(move |b| (a, b))).find(|&(a, b)| {
            let ((mu_a, ra), (mu_b, rb)) = (core[a], core[b]);
            let unmoved = ra == mu_a && rb == mu_b;
            !unmoved && (ra - rb).norm() <= 1e-8 * ra.norm().max(rb.norm()).max(f64::MIN_POSITIVE)
        });
        let Some((a, b)) = twins else { return Some(()) };
        let root = core[a].1;
        let farther = if (root - core[a].0).norm() >= (root - core[b].0).norm() { a } else { b };
        deflated[farther].push(root);
        let mu = core[farther].0;
        core[farther].1 = solve_core(e, mu, tiny, &deflated[farther])?;
    }
    None
}

/// A core eigenvalue from its anchor mu; the roots `deflated` (found
/// already) divided out of its equation, so that the iteration cannot
/// settle on them again.
fn solve_core(e: &Evaluator, mu: C64, tiny: f64, deflated: &[C64]) -> Option<C64> {
    let real = mu.im == 0.0;
    // within this of mu, sI - L_core is singular to working precision: an
    // offset below it is mu itself to what the core's rounding holds
    let rounding = 1e3 * f64::EPSILON * (e.scale + mu.norm());
    // two points off the pole of H at mu (it is singular there)
    let delta = (1e-7 * mu.norm()).max(10.0 * rounding).max(tiny);
    let d = if real { C64::new(delta, 0.0) } else { C64::new(delta, delta) };
    let f = |sigma: C64| {
        let sigma = if real { C64::new(sigma.re, 0.0) } else { sigma };
        let value = e.core(mu, sigma)?;
        Some(deflated.iter().fold(value, |v, &r| v / (mu + sigma - r)))
    };
    // s = mu + sigma holds sigma to rounding of |mu|
    // a root sought again steps at most a quarter of the way to the
    // nearest other core eigenvalue (a pole of f) at a time
    let max_step = if deflated.is_empty() {
        f64::INFINITY
    } else {
        0.25 * e.core_eigenvalues.iter().filter(|&&z| z != mu).map(|&z| (z - mu).norm()).fold(f64::INFINITY, f64::min).min(mu.norm().max(tiny))
    };
    let sigma = secant(f, d, None, 2.0 * d, 4.0 * f64::EPSILON * mu.norm(), rounding, max_step)?;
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
            // two unmoved copies of a repeated core eigenvalue are both
            // right, each its own anchor (known to full relative accuracy):
            // a mode neither moved nor seen is an eigenvalue of A - BK and
            // of A - FC, computed by the two routes to within rounding of
            // each other, not always to the same bits (the verdict took
            // the dense path on one platform and not on the other)
            let repeated = kept[a] && kept[b];
            if !repeated && (roots[a] - roots[b]).norm() <= tolerance {
                return None;
            }
        }
    }
    Some(roots)
}
