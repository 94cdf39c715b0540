//! The linear-quadratic regulator of the observer's Galerkin model: the
//! gain K of the feedback u = u_ext - K z_hat that minimises
//!
//! ```text
//! integral of ( s E(z) + u^T R u ) dt,   E(z) = sum_j (lambda_j q_j^2 + p_j^2),
//! ```
//!
//! the model's energy in the H-norm (`state_weight` s, `input_weight` R =
//! diag(r_i), one per input: the shaker force, then the piezo patches). K =
//! R^-1 B^T X with X the stabilising solution of the control Riccati
//! equation A^T X + X A - X B R^-1 B^T X + Q = 0.
//!
//! In balanced coordinates x = (omega_j q_j, p_j) the energy is |x|^2, so Q
//! = s I, and A = J is skew: the Hamiltonian's eigenvalues come from the
//! secular equation of [`crate::numeric::riccati`] with w_j = s (lambda_j - zeta)
//! and the inputs' b_j. For a root zeta = mu^2 with null vector u, the
//! stable invariant subspace has, mode by mode,
//!
//! ```text
//! v1_j = -(b_j . u) / (zeta + lambda_j) [omega_j; mu],
//! v2_j =  s (b_j . u) / (zeta + lambda_j)^2 [2 mu omega_j; zeta - lambda_j],
//! ```
//!
//! so X = X2 X1^-1 is one real 2N x 2N solve, and the closed loop's
//! eigenvalues (those of A - BK) are the stable mu, to full relative
//! accuracy. A strongly weighted regulator has over-damped modes, whose
//! roots zeta = mu^2 are real and positive, far from every anchor: there
//! the 2N roots are refined unpaired ([`Secular::roots_unpaired`]), each real
//! root giving one real column of X1, X2. Where neither iteration settles
//! (near-repeated eigenvalues) or X's residual is above 1e-11, the matrix
//! sign function of the dual filter problem takes over
//! (`riccati::filter_riccati`). A mode no
//! input moves (its controllability margin, `galerkin::input_margin`, at
//! most `MARGIN_TOLERANCE`: the shaker on its node, a patch symmetric about
//! one, l0 a few ulps off one) has no stabilising solution, and a b_j of
//! rounding size would make its gain rounding too; it is left out of the
//! design (its columns of K are zero) and keeps its eigenvalues +-i
//! omega_j, which the analysis reports. With no mode any input moves, K = 0.

use crate::error::InputError;
use crate::model::balanced::Balanced;
use crate::model::galerkin::Galerkin;
use crate::numeric::riccati::{Secular, Weight, riccati_residual};
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// Residual above which the secular solution gives way to the sign function.
const SECULAR_RESIDUAL: f64 = 1e-11;

/// The regulator of the model.
#[derive(Clone, Debug, PartialEq)]
pub struct Regulator {
    /// K (inputs x 2N), state order (q_1, p_1, ...)
    pub gain: DMatrix<f64>,
    /// the control Riccati equation's relative residual
    pub residual: f64,
    /// the 2N eigenvalues of A - BK, two per mode (Im >= 0 first); +-i
    /// omega_j for a mode no input moves
    pub eigenvalues: Vec<C64>,
    /// "secular" or "sign", "none" when no input moves any mode (K = 0)
    pub method: &'static str,
    /// 1-based modes no input moves
    pub uncontrollable: Vec<usize>,
}

/// The LQR of `galerkin` for the state weight `s` and the input weights `r`
/// (one per input).
pub fn lqr(galerkin: &Galerkin, s: f64, r: &[f64]) -> Result<Regulator, InputError> {
    let n = galerkin.modes();
    // the modes an input moves; the others stay out of the design
    let controllable: Vec<usize> = (0..n).filter(|&j| galerkin.controllable(j)).collect();
    let uncontrollable: Vec<usize> = (0..n).filter(|j| !controllable.contains(j)).map(|j| j + 1).collect();
    // a mode no input moves keeps its own poles (+-i omega_j undamped)
    let balanced = Balanced::of(galerkin);
    let undamped = |j: usize| balanced.poles(j);
    if controllable.is_empty() {
        let eigenvalues = (0..n).flat_map(undamped).collect();
        return Ok(Regulator { gain: DMatrix::zeros(galerkin.inputs(), 2 * n), residual: 0.0, eigenvalues, method: "none", uncontrollable });
    }
    let moved = galerkin.selected(&controllable);
    let b: Vec<Vec<f64>> = (0..moved.modes()).map(|k| moved.b_row(k)).collect();
    let lambda = moved.lambda.clone();
    let problem = Problem::new(&moved, s, r);
    // the secular equation is that of undamped modes (A skew); with damping
    // the sign function of the dual filter problem solves it
    let secular_solution = if moved.is_damped() { None } else { secular(&lambda, &b, s, r) };
    let solved = match secular_solution {
        Some((x, eigenvalues)) if problem.residual(&x) < SECULAR_RESIDUAL => Some((x, eigenvalues, "secular")),
        other => {
            let sign = problem.by_sign_function();
            match (other, sign) {
                (Some((x, e)), Some((y, f))) => Some(if problem.residual(&x) <= problem.residual(&y) { (x, e, "secular") } else { (y, f, "sign") }),
                (Some((x, e)), None) => Some((x, e, "secular")),
                (None, Some((y, f))) => Some((y, f, "sign")),
                (None, None) => None,
            }
        }
    };
    let (x, sub_eigenvalues, method) = solved.ok_or_else(|| {
        InputError::new("control", "the control Riccati equation has no stabilising solution for these weights in double precision; bring control.state_weight and control.input_weight closer")
    })?;
    let residual = problem.residual(&x);
    if !(residual <= crate::scenario::limits::MEANINGFUL_RESIDUAL) {
        return Err(InputError::new(
            "control",
            format!(
                "the control Riccati equation has no solution to better than a residual of {residual:.1e} (at most {:.0e}) for these weights in double precision; bring control.state_weight and control.input_weight closer",
                crate::scenario::limits::MEANINGFUL_RESIDUAL
            ),
        ));
    }
    // K_x = R^-1 B^T X in balanced coordinates, then K_z = K_x D
    let k_balanced = problem.gain(&x);
    let d = &balanced.scale;
    let inputs = galerkin.inputs();
    let mut gain = DMatrix::zeros(inputs, 2 * n);
    for (k, &j) in controllable.iter().enumerate() {
        for i in 0..inputs {
            gain[(i, 2 * j)] = k_balanced[(i, 2 * k)] * d[2 * j];
            gain[(i, 2 * j + 1)] = k_balanced[(i, 2 * k + 1)];
        }
    }
    let mut eigenvalues = Vec::with_capacity(2 * n);
    let mut sub = sub_eigenvalues.chunks(2);
    for j in 0..n {
        if controllable.contains(&j) {
            eigenvalues.extend_from_slice(sub.next().expect("two per mode"));
        } else {
            eigenvalues.extend(undamped(j));
        }
    }
    Ok(Regulator { gain, residual, eigenvalues, method, uncontrollable })
}

/// X in balanced coordinates and the 2N eigenvalues of A - BK (two per
/// mode, Im >= 0 first) from the secular equation (module doc); None where
/// the iteration does not converge cleanly.
fn secular(lambda: &[f64], b: &[Vec<f64>], s: f64, r: &[f64]) -> Option<(DMatrix<f64>, Vec<C64>)> {
    let secular = Secular { lambda, vectors: b, weight: Weight::Energy(s), diagonal: r };
    let omega = Balanced::new(lambda).omega;
    // the column scaled by -delta_k / (b_k . u), so that v1_k = [omega_k; mu]
    secular.riccati(|col| {
        let (w, mu, o) = (col.weight, col.mu, omega[col.j]);
        let v2 = -s * w / col.offset;
        ([w * o, w * mu], [v2 * (2.0 * mu * o), v2 * (col.zeta - lambda[col.j])])
    })
}

/// The control problem in balanced coordinates (`model::balanced`): A = J
/// skew, B in the p rows, Q = s I, R = diag(r).
struct Problem {
    a: DMatrix<f64>,
    b: DMatrix<f64>,
    r_inv: DMatrix<f64>,
    q: DMatrix<f64>,
}

impl Problem {
    fn new(model: &Galerkin, s: f64, r: &[f64]) -> Problem {
        let n = model.modes();
        let inputs = r.len();
        let balanced = Balanced::of(model);
        let r_inv = DMatrix::from_fn(inputs, inputs, |i, j| if i == j { 1.0 / r[i] } else { 0.0 });
        Problem { a: balanced.a(), b: balanced.b(model), r_inv, q: DMatrix::identity(2 * n, 2 * n) * s }
    }

    /// ||A^T X + X A - X B R^-1 B^T X + Q|| relative to its terms: the
    /// filter equation's residual for the dual (A^T, B^T) (infinite where
    /// it is not a number).
    fn residual(&self, x: &DMatrix<f64>) -> f64 {
        let value = riccati_residual(&self.a.transpose(), &self.b.transpose(), &self.r_inv, &self.q, x);
        if value.is_finite() { value } else { f64::INFINITY }
    }

    fn gain(&self, x: &DMatrix<f64>) -> DMatrix<f64> {
        &self.r_inv * self.b.transpose() * x
    }

    /// The sign function of the dual filter problem: A^T P + P A - P (B R^-1
    /// B^T) P + Q = 0 is the filter equation of (A^T, B^T, Q); the
    /// eigenvalues of A - BK by a dense Schur decomposition.
    fn by_sign_function(&self) -> Option<(DMatrix<f64>, Vec<C64>)> {
        let x = crate::numeric::riccati::filter_riccati(&self.a.transpose(), &self.b.transpose(), &self.r_inv, &self.q)?;
        let closed = &self.a - &self.b * self.gain(&x);
        let mut all = crate::numeric::eigen::dense_eigenvalues(closed, 100 * self.a.nrows().max(10))?;
        all.sort_by(|x, y| x.im.abs().total_cmp(&y.im.abs()).then(y.im.total_cmp(&x.im)));
        Some((x, all))
    }
}

#[cfg(test)]
mod tests {
    use super::secular;
    use crate::model::balanced::Balanced;
    use crate::numeric::riccati::{Secular, Weight, riccati_residual};
    use nalgebra::{Complex, DMatrix};

    /// The secular solution against the Hamiltonian's dense stable
    /// eigenvalues and the Riccati equation's residual, for regulators
    /// lightly and strongly weighted: with s = 1e4 and r = 1e-4 the closed
    /// loop has over-damped modes (real eigenvalues), the conjugate-paired
    /// roots do not settle (checked), and the unpaired ones answer.
    #[test]
    fn the_secular_regulator_has_the_hamiltonians_stable_eigenvalues() {
        let n = 8;
        let lambda: Vec<f64> = (1..=n).map(|j| 97.0 * (j as f64).powi(4)).collect();
        let b: Vec<Vec<f64>> = (0..n).map(|j| vec![(0.7 * j as f64 + 0.3).sin(), (1.3 * j as f64 + 0.1).cos()]).collect();
        let balanced = Balanced::new(&lambda);
        let a = balanced.j();
        let bx = DMatrix::from_fn(2 * n, 2, |row, i| if row % 2 == 1 { b[row / 2][i] } else { 0.0 });
        for (s, r, paired) in [(1.0, 1.0, true), (1e4, 1e-4, false), (1e6, 1e-6, false)] {
            let weights = [r, r];
            let equation = Secular { lambda: &lambda, vectors: &b, weight: Weight::Energy(s), diagonal: &weights };
            assert_eq!(equation.roots().is_some(), paired, "s {s}: the conjugate pairs settle only for the light weights");
            let (x, eigenvalues) = secular(&lambda, &b, s, &weights).expect("the secular solution");
            let r_inv = DMatrix::identity(2, 2) / r;
            let q = DMatrix::identity(2 * n, 2 * n) * s;
            let residual = riccati_residual(&a.transpose(), &bx.transpose(), &r_inv, &q, &x);
            assert!(residual < 1e-10, "s {s}: Riccati residual {residual:e}");
            // the Hamiltonian [[A, -B R^-1 B^T], [-Q, -A^T]]: its 2N stable eigenvalues
            let mut h = DMatrix::zeros(4 * n, 4 * n);
            h.view_mut((0, 0), (2 * n, 2 * n)).copy_from(&a);
            h.view_mut((0, 2 * n), (2 * n, 2 * n)).copy_from(&(-(&bx * &r_inv * bx.transpose())));
            h.view_mut((2 * n, 0), (2 * n, 2 * n)).copy_from(&(-&q));
            h.view_mut((2 * n, 2 * n), (2 * n, 2 * n)).copy_from(&(-a.transpose()));
            let mut dense: Vec<Complex<f64>> = h.complex_eigenvalues().iter().copied().filter(|z| z.re < 0.0).collect();
            assert_eq!(dense.len(), 2 * n);
            let real = eigenvalues.iter().filter(|z| z.im == 0.0).count();
            assert!(paired || real > 0, "s {s}: over-damped modes give real eigenvalues");
            let size = h.norm();
            let mut mine = eigenvalues.clone();
            let order = |a: &Complex<f64>, b: &Complex<f64>| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im));
            mine.sort_by(order);
            dense.sort_by(order);
            for (m, d) in mine.iter().zip(&dense) {
                assert!((m - d).norm() <= 1e-9 * size, "s {s}: {m} against the dense {d}");
            }
            // and A - BK has them (K = R^-1 B^T X)
            let closed = &a - &bx * (&r_inv * bx.transpose() * &x);
            let mut loop_values: Vec<Complex<f64>> = closed.complex_eigenvalues().iter().copied().collect();
            loop_values.sort_by(order);
            for (m, d) in mine.iter().zip(&loop_values) {
                assert!((m - d).norm() <= 1e-9 * size, "s {s}: {m} against eig(A - BK) {d}");
            }
        }
    }
}
