//! The Hamiltonian of a Riccati equation for an undamped modal system, by
//! its secular equation: shared by the Kalman-Bucy filter (`kalman`) and the
//! LQR of the observer's model (`lqr`), which are dual problems.
//!
//! In balanced coordinates (omega_j q_j, p_j) the model's A is skew, and the
//! Hamiltonian is a rank-r change of a block-triangular matrix, r the
//! number of outputs (filter) or inputs (control). Its eigenvalues mu are
//! the roots of det M(zeta) in zeta = mu^2, with one vector v_j per mode
//! (the filter: c_j, the sensors' row; the control: b_j, the inputs')
//!
//! ```text
//! M(zeta) = R + sum_j w_j(zeta) v_j v_j^T / (zeta + lambda_j)^2,
//!   filter:  w_j = q                 (a white force of intensity q on every mode)
//!   control: w_j = s (lambda_j - zeta) (the state weight s on the energy sum lambda_j q_j^2 + p_j^2)
//! ```
//!
//! prod_j (zeta + lambda_j)^2 det M has degree 2N: two roots near each
//! -lambda_j, a conjugate pair zeta = -lambda_a + delta and its conjugate.
//! They are found by Aberth's iteration with each root written as its
//! offset delta from the anchor, the anchor's double pole removed by the
//! determinant lemma: delta^2 det M = det R_a (delta^2 + kappa_a(delta)),
//! kappa_a = w_a v_a^T R_a^-1 v_a with R_a the sum without the anchor's
//! term. The stable mu of each root, and the null vector u = R_a^-1 v_a of
//! M there, give the Riccati solution's eigenvectors in closed form (each
//! caller's own, as the two problems' vectors differ).
//!
//! Where the roots do not come in pairs next to their anchors (a strongly
//! weighted regulator's over-damped modes put real roots far from them) the
//! 2N roots are refined unpaired, each then real or one of a conjugate
//! pair. Where neither iteration settles, both fall back on the scaled sign
//! function of the filter form ([`filter_riccati`]; the regulator passes
//! its dual).

use crate::numeric::kernel::product;
use nalgebra::{Complex, DMatrix, DVector};

type C64 = Complex<f64>;

/// The weight w_j(zeta) of the secular matrix.
#[derive(Clone, Copy, Debug)]
pub enum Weight {
    /// w_j = q (the filter's process noise intensity)
    Constant(f64),
    /// w_j = s (lambda_j - zeta) (the control's state weight)
    Energy(f64),
}

/// The secular matrix M(zeta) of one Riccati equation.
pub struct Secular<'a> {
    pub lambda: &'a [f64],
    /// v_j per mode (r entries each)
    pub vectors: &'a [Vec<f64>],
    pub weight: Weight,
    /// the diagonal of R (r entries)
    pub diagonal: &'a [f64],
}

/// M at zeta = -lambda_a + delta with the anchor's pole taken out.
pub struct Anchored {
    /// sum over the other poles of d/dzeta log (zeta + lambda_j)^2
    pub poles: C64,
    /// tr(R_a^-1 R_a')
    pub trace: C64,
    /// w_a v_a^T R_a^-1 v_a and its derivative in delta
    pub kappa: C64,
    pub kappa_prime: C64,
    /// R_a^-1 v_a, the null vector of M at a root
    pub u: DVector<C64>,
}

const MAX_ITERATIONS: usize = crate::numeric::secular::MAX_ITERATIONS;

impl Secular<'_> {
    /// Distance from -lambda_a to its nearest other pole (or to zero).
    pub fn gap(&self, a: usize) -> f64 {
        crate::numeric::aberth::anchor_gap(self.lambda, a, self.lambda[a])
    }

    /// w_j at zeta = -lambda_a + delta and its derivative in delta.
    fn weight(&self, j: usize, a: usize, delta: C64) -> (C64, C64) {
        match self.weight {
            Weight::Constant(q) => (C64::new(q, 0.0), C64::new(0.0, 0.0)),
            // lambda_j - zeta = lambda_j + lambda_a - delta
            Weight::Energy(s) => (s * (C64::new(self.lambda[j] + self.lambda[a], 0.0) - delta), C64::new(-s, 0.0)),
        }
    }

    /// R_a and its derivative, and what the Newton step and the
    /// eigenvectors need.
    pub fn anchored(&self, a: usize, delta: C64) -> Option<Anchored> {
        let r = self.diagonal.len();
        let mut rest = DMatrix::from_fn(r, r, |i, j| C64::new(if i == j { self.diagonal[i] } else { 0.0 }, 0.0));
        let mut rest_prime = DMatrix::<C64>::zeros(r, r);
        let mut poles = C64::new(0.0, 0.0);
        for (j, vj) in self.vectors.iter().enumerate().filter(|&(j, _)| j != a) {
            let inverse = (C64::new(self.lambda[j] - self.lambda[a], 0.0) + delta).inv();
            let square = inverse * inverse;
            poles += 2.0 * inverse;
            let (w, w_prime) = self.weight(j, a, delta);
            let (value, slope) = (w * square, w_prime * square - 2.0 * w * square * inverse);
            for s in 0..r {
                for t in 0..r {
                    let vv = vj[s] * vj[t];
                    rest[(s, t)] += value * vv;
                    rest_prime[(s, t)] += slope * vv;
                }
            }
        }
        let va = DVector::from_fn(r, |s, _| C64::new(self.vectors[a][s], 0.0));
        let lu = rest.lu();
        let u = lu.solve(&va)?;
        let rest_inv_prime = lu.solve(&rest_prime)?;
        let (w, w_prime) = self.weight(a, a, delta);
        let projection = va.dot(&u);
        let kappa = w * projection;
        let kappa_prime = w_prime * projection - w * va.dot(&(&rest_inv_prime * &u));
        Some(Anchored { poles, trace: rest_inv_prime.trace(), kappa, kappa_prime, u })
    }

    /// Newton's correction p/p' at zeta = -lambda_a + delta: p ~ det R_a h,
    /// h = delta^2 + kappa, so p'/p = (other poles) + tr(R_a^-1 R_a') + h'/h.
    pub fn newton_step(&self, a: usize, delta: C64) -> Option<C64> {
        let m = self.anchored(a, delta)?;
        let h = delta * delta + m.kappa;
        let h_prime = 2.0 * delta + m.kappa_prime;
        let denominator = h * (m.poles + m.trace) + h_prime;
        (denominator != C64::new(0.0, 0.0)).then(|| h / denominator)
    }

    /// Anchor a's first-order root offset, delta^2 = -kappa_a(0) in the
    /// upper half plane, held within a quarter of the gap to its neighbours.
    fn first_guess(&self, a: usize) -> Option<C64> {
        let kappa = self.anchored(a, C64::new(0.0, 0.0))?.kappa;
        let guess = C64::new(0.0, 1.0) * kappa.sqrt();
        let limit = 0.25 * self.gap(a);
        Some(if guess.norm() > limit { guess * (limit / guess.norm()) } else { guess })
    }

    /// The offsets delta_k of the N roots zeta_k = -lambda_k + delta_k in
    /// the upper half plane, by Aberth's iteration from the first-order
    /// guesses delta^2 = -kappa_a(0); None where it does not converge
    /// cleanly (a root on the real line, or one that wanders). Roots a gap
    /// and more from their anchors are not given up early: strongly
    /// weighted filters' roots settle there, to a residual 100x below the
    /// unpaired iteration's.
    pub fn roots(&self) -> Option<Vec<C64>> {
        let n = self.lambda.len();
        let mut delta: Vec<C64> = (0..n).map(|a| self.first_guess(a)).collect::<Option<_>>()?;
        let anchors: Vec<C64> = self.lambda.iter().map(|&l| C64::new(-l, 0.0)).collect();
        let converged = crate::numeric::aberth::refine_with_conjugates(&anchors, &mut delta, MAX_ITERATIONS, |k, d| self.newton_step(k, d));
        (converged && delta.iter().all(|z| z.im > 0.0)).then_some(delta)
    }

    /// The 2N roots without the conjugate pairing, where [`Secular::roots`]
    /// does not settle (a strongly weighted regulator's over-damped modes
    /// put real roots zeta = mu^2 > 0, far from every anchor): two per
    /// anchor from its first-order guesses, made slightly asymmetric so that
    /// a pair may split on the real line, refined together by Aberth's
    /// iteration; then each is a real root (|Im| within 1e3 eps of |zeta|:
    /// Im set to 0, one real Newton step) or one of a conjugate pair (its
    /// partner the root nearest its conjugate, within 1e-8). The upper root
    /// of each pair and each real root, as (anchor, offset); None where the
    /// iteration does not settle or the roots do not pair.
    pub fn roots_unpaired(&self) -> Option<Vec<(usize, C64)>> {
        let n = self.lambda.len();
        let mut anchors = Vec::with_capacity(2 * n);
        let mut delta = Vec::with_capacity(2 * n);
        for a in 0..n {
            let guess = self.first_guess(a)?;
            for (g, turn) in [(guess, C64::new(1.0, 0.05)), (guess.conj(), C64::new(1.0, 0.03))] {
                anchors.push(a);
                delta.push(g * turn);
            }
        }
        let points: Vec<C64> = anchors.iter().map(|&a| C64::new(-self.lambda[a], 0.0)).collect();
        if !crate::numeric::aberth::refine(&points, &mut delta, MAX_ITERATIONS, |k, d| self.newton_step(anchors[k], d)) {
            return None;
        }
        let zeta = |k: usize| points[k] + delta[k];
        let mut used = vec![false; 2 * n];
        let mut kept = Vec::with_capacity(2 * n);
        for k in 0..2 * n {
            if used[k] {
                continue;
            }
            used[k] = true;
            let z = zeta(k);
            if z.im.abs() <= 1e3 * f64::EPSILON * z.norm() {
                let real = C64::new(delta[k].re, 0.0);
                let step = self.newton_step(anchors[k], real)?;
                kept.push((anchors[k], C64::new(real.re - step.re, 0.0)));
                continue;
            }
            let partner = (0..2 * n).filter(|&l| !used[l]).min_by(|&a, &b| (zeta(a) - z.conj()).norm().total_cmp(&(zeta(b) - z.conj()).norm()))?;
            if (zeta(partner) - z.conj()).norm() > 1e-8 * z.norm() {
                return None;
            }
            used[partner] = true;
            kept.push(if z.im > 0.0 { (anchors[k], delta[k]) } else { (anchors[partner], delta[partner]) });
        }
        Some(kept)
    }
}

/// Mode j's block of the stable eigenvector of root k, in what both
/// callers' closed forms need.
pub struct Column {
    pub j: usize,
    /// the stable root mu of zeta_k = mu^2 = -lambda_k + delta_k
    pub mu: C64,
    pub zeta: C64,
    /// (v_j . u) / (v_k . u) * delta_k / offset: the column scaled so that
    /// mode k's own block is the caller's normalised one
    pub weight: C64,
    /// zeta_k + lambda_j = lambda_j - lambda_k + delta_k
    pub offset: C64,
}

impl Secular<'_> {
    /// The stabilising Riccati solution X = X2 X1^-1 (symmetrised) and the
    /// 2N stable eigenvalues (two per mode, Im >= 0 first), from the roots
    /// and each caller's closed form of the eigenvectors' blocks: `block`
    /// gives ([v1 rows q_j, p_j], [v2 rows q_j, p_j]); None where the
    /// iteration does not converge cleanly or a root is not stable.
    pub fn riccati(&self, block: impl Fn(&Column) -> ([C64; 2], [C64; 2])) -> Option<(DMatrix<f64>, Vec<C64>)> {
        let n = self.lambda.len();
        // the upper root of each conjugate pair, or a real one, with its
        // anchor: each root near its own anchor where the pairs settle
        let roots: Vec<(usize, C64)> = match self.roots() {
            Some(delta) => delta.into_iter().enumerate().collect(),
            None => self.roots_unpaired()?,
        };
        let mut x1 = DMatrix::zeros(2 * n, 2 * n);
        let mut x2 = DMatrix::zeros(2 * n, 2 * n);
        let mut eigenvalues = Vec::with_capacity(2 * n);
        let mut column = 0;
        for (k, delta) in roots {
            let zeta = C64::new(-self.lambda[k], 0.0) + delta;
            let real = delta.im == 0.0;
            // a real zeta > 0 has the real stable root -sqrt(zeta)
            let mu = if real { C64::new(-zeta.re.sqrt(), 0.0) } else { stable_root(self.lambda[k], delta) };
            if mu.re.is_nan() || mu.re >= 0.0 || (real && zeta.re <= 0.0) || column + if real { 1 } else { 2 } > 2 * n {
                return None;
            }
            if real {
                eigenvalues.push(mu);
            } else {
                eigenvalues.push(mu.conj());
                eigenvalues.push(mu);
            }
            let u = self.anchored(k, delta)?.u;
            let projection = |j: usize| -> C64 { self.vectors[j].iter().zip(u.iter()).map(|(&v, &us)| v * us).sum() };
            let own = projection(k);
            if own == C64::new(0.0, 0.0) {
                return None;
            }
            for j in 0..n {
                let offset = C64::new(self.lambda[j] - self.lambda[k], 0.0) + delta;
                let weight = projection(j) / own * (delta / offset);
                let (v1, v2) = block(&Column { j, mu, zeta, weight, offset });
                for (row, (p, q)) in [(2 * j, (v1[0], v2[0])), (2 * j + 1, (v1[1], v2[1]))] {
                    x1[(row, column)] = p.re;
                    x2[(row, column)] = q.re;
                    if !real {
                        x1[(row, column + 1)] = p.im;
                        x2[(row, column + 1)] = q.im;
                    }
                }
            }
            column += if real { 1 } else { 2 };
        }
        if column != 2 * n {
            return None;
        }
        // X = X2 X1^-1: X1^T X^T = X2^T
        let transposed = x1.transpose().lu().solve(&x2.transpose())?;
        let x = (&transposed + transposed.transpose()) * 0.5;
        x.iter().all(|v| v.is_finite()).then_some((x, eigenvalues))
    }
}

/// The stable mu (Re < 0) of zeta = mu^2 = -lambda + delta, as -(i omega +
/// tau) with tau = delta / (i omega (1 + sqrt(1 - delta / lambda))) carried
/// without cancellation.
pub fn stable_root(lambda: f64, delta: C64) -> C64 {
    let omega = lambda.sqrt();
    let one = C64::new(1.0, 0.0);
    let tau = delta / (C64::new(0.0, omega) * (one + (one - delta / lambda).sqrt()));
    -(C64::new(0.0, omega) + tau)
}

/// The stabilising solution of A P + P A^T - P C^T R^-1 C P + W = 0 (all in
/// the coordinates given), by the scaled sign function of the Hamiltonian
/// H = [[A^T, -C^T R^-1 C], [-W, -A]] and Newton polishing.
pub fn filter_riccati(a: &DMatrix<f64>, c: &DMatrix<f64>, r_inv: &DMatrix<f64>, w: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = a.nrows();
    let s = c.transpose() * r_inv * c;
    let mut h = DMatrix::zeros(2 * n, 2 * n);
    h.view_mut((0, 0), (n, n)).copy_from(&a.transpose());
    h.view_mut((0, n), (n, n)).copy_from(&(-&s));
    h.view_mut((n, 0), (n, n)).copy_from(&(-w));
    h.view_mut((n, n), (n, n)).copy_from(&(-a));
    let mut z = h;
    for _ in 0..100 {
        let inverse = crate::numeric::inverse::inverse(z.clone())?;
        // Frobenius-norm scaling: |c| = sqrt(||Z^-1|| / ||Z||), suited to
        // the beam's eigenvalues spread over decades near the imaginary axis
        let scale = (inverse.norm() / z.norm()).sqrt();
        let scale = if scale.is_finite() && scale > 0.0 { scale } else { 1.0 };
        let next = (&z * scale + inverse / scale) * 0.5;
        let change = (&next - &z).norm() / next.norm();
        z = next;
        if change < 1e-13 {
            break;
        }
    }
    // [Z12; Z22 + I] P = -[Z11 + I; Z21], least squares
    let identity = DMatrix::<f64>::identity(n, n);
    let mut lhs = DMatrix::zeros(2 * n, n);
    lhs.view_mut((0, 0), (n, n)).copy_from(&z.view((0, n), (n, n)));
    lhs.view_mut((n, 0), (n, n)).copy_from(&(z.view((n, n), (n, n)) + &identity));
    let mut rhs = DMatrix::zeros(2 * n, n);
    rhs.view_mut((0, 0), (n, n)).copy_from(&(-(z.view((0, 0), (n, n)) + &identity)));
    rhs.view_mut((n, 0), (n, n)).copy_from(&(-z.view((n, 0), (n, n))));
    let normal = lhs.transpose() * &lhs;
    let mut p = normal.cholesky()?.solve(&(lhs.transpose() * rhs));
    p = (&p + p.transpose()) * 0.5;
    // Newton (Kleinman) polishing where the sign function left a residual:
    // (A - P S) X + X (A - P S)^T = -(W + P S P), solved densely (small n)
    for _ in 0..3 {
        if riccati_residual(a, c, r_inv, w, &p) < 1e-12 {
            break;
        }
        let closed = a - &p * &s;
        let rhs = -(w + &p * &s * &p);
        match lyapunov(&closed, &rhs) {
            Some(x) => p = (&x + x.transpose()) * 0.5,
            None => break,
        }
    }
    p.iter().all(|v| v.is_finite()).then_some(p)
}

/// X with M X + X M^T = Y, by the Kronecker form (small n only).
fn lyapunov(m: &DMatrix<f64>, y: &DMatrix<f64>) -> Option<DMatrix<f64>> {
    let n = m.nrows();
    if n > 20 {
        return None;
    }
    let identity = DMatrix::<f64>::identity(n, n);
    let k = identity.kronecker(m) + m.kronecker(&identity);
    let vec_y = DVector::from_column_slice(y.as_slice());
    let x = k.lu().solve(&vec_y)?;
    Some(DMatrix::from_column_slice(n, n, x.as_slice()))
}

/// The residual of the filter Riccati equation, relative to its terms.
pub fn riccati_residual(a: &DMatrix<f64>, c: &DMatrix<f64>, r_inv: &DMatrix<f64>, w: &DMatrix<f64>, p: &DMatrix<f64>) -> f64 {
    let ap = product(a, p);
    let pa = product(p, &a.transpose());
    let quadratic = product(&product(&product(p, &c.transpose()), r_inv), &product(c, p));
    let residual = &ap + &pa - &quadratic + w;
    residual.norm() / (ap.norm() + pa.norm() + quadratic.norm() + w.norm())
}
