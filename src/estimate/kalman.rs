//! A second observer, the steady-state Kalman-Bucy filter (LQE) of the
//! Galerkin model (its comparison with Theorem 1's observer on one noisy
//! measurement is `design::comparison`).
//!
//! Model: z' = A z + B u + G w, y = C z + v, with w a white force on every
//! mode (G = the p rows, intensity `process`) and v white measurement noise
//! (intensity `measurement[s]` per sensor). The gain is L = P C^T R^-1 with P
//! the stabilising solution of the filter Riccati equation
//!
//! ```text
//! A P + P A^T - P C^T R^-1 C P + G Q G^T = 0.
//! ```
//!
//! It is solved in balanced coordinates (omega_j q_j, p_j), where A is skew.
//!
//! ## The filter from a secular equation
//!
//! The Hamiltonian H = [[A^T, -S], [-W, -A]] (S = C^T R^-1 C, W = G Q G^T)
//! is H0 - [I; 0] C^T R^-1 C [0, I] with H0 block-triangular, so its
//! eigenvalues mu are the roots of det M(mu) with
//!
//! ```text
//! M = R + q sum_j c_j c_j^T / (mu^2 + lambda_j)^2      (S x S, q = process)
//! ```
//!
//! (the spectral factorisation of R + G(mu) Q G(-mu)^T). In zeta = mu^2 the
//! polynomial prod_j (zeta + lambda_j)^2 det M has degree 2N: two roots near
//! each -lambda_j, a conjugate pair zeta = -lambda_a + delta, conj. They are
//! found by Aberth's iteration with each root written as its offset delta
//! from the anchor, the anchor's double pole removed by the determinant
//! lemma (delta^2 det M = det R_a (delta^2 + q c_a^T R_a^-1 c_a)), as in
//! `observer`. The stable mu of each root are the filter's error eigenvalues
//! (those of A - LC), and its eigenvector (mu - H0)^-1 [I; 0] C^T u, u =
//! R_a^-1 c_a, is known in closed form, mode by mode:
//!
//! ```text
//! v1_j = -c_j^T u / (zeta + lambda_j) [mu / omega_j; 1],
//! v2_j = q c_j^T u / (zeta + lambda_j)^2 [-omega_j; mu],
//! ```
//!
//! so P = X2 X1^-1 needs one real 2N x 2N solve. Scaled by its anchor's
//! block, X1 is close to block-diagonal wherever the filter's shifts are
//! small beside the gaps of the spectrum, which is the beam's regime.
//! No root is real (M is positive definite for real zeta), so the filter
//! has no overdamped mode. Where the iteration does not converge cleanly
//! (near-repeated eigenvalues) or the solution's residual is above 1e-11
//! (noise ratios of 1e20 and beyond, where X1 is far from block-diagonal),
//! the matrix sign function of H with Frobenius-norm scaling takes over
//! (polished by Newton steps up to 10 modes), and a dense Schur
//! decomposition gives the eigenvalues.

use crate::error::InputError;
use crate::estimate::observer::error_matrix;
use crate::model::balanced::Balanced;
use crate::model::galerkin::Galerkin;
use crate::numeric::riccati::{Secular, Weight, filter_riccati, riccati_residual};
use nalgebra::{Complex, DMatrix};

/// The steady-state Kalman-Bucy filter of a Galerkin model.
#[derive(Clone, Debug, PartialEq)]
pub struct Filter {
    /// L = P C^T R^-1 (2N x S), state order (q_1, p_1, ...)
    pub gain: DMatrix<f64>,
    /// the Riccati residual of P, relative to its terms
    pub residual: f64,
    /// the 2N eigenvalues of A - LC
    pub error_eigenvalues: Vec<C64>,
    /// "secular" (eigenvectors from the secular equation) or "sign" (matrix
    /// sign function and dense Schur)
    pub method: &'static str,
}

type C64 = Complex<f64>;

/// Residual above which the secular solution gives way to the sign function.
const SECULAR_RESIDUAL: f64 = 1e-11;

/// The LQE for the model `galerkin` with noise intensities `process` (a
/// white force on every mode) and `measurement` (per sensor): by the
/// secular equation, or where that does not give a residual below 1e-11 by
/// [`lqe_by_sign_function`] (the one with the smaller residual is kept).
pub fn lqe(galerkin: &Galerkin, process: f64, measurement: &[f64]) -> Result<Filter, InputError> {
    let balanced = Problem::new(galerkin, process, measurement)?;
    let rows: Vec<Vec<f64>> = (0..galerkin.modes()).map(|j| galerkin.c_row(j)).collect();
    // the secular equation is that of undamped modes (A skew); with damping
    // the sign function solves the filter equation
    let secular = (!galerkin.is_damped())
        .then(|| secular_riccati(&galerkin.lambda, &rows, process, measurement))
        .flatten()
        .map(|(p, error_eigenvalues)| Filter { gain: balanced.gain(&p), residual: balanced.residual(&p), error_eigenvalues, method: "secular" });
    match secular {
        Some(filter) if filter.residual < SECULAR_RESIDUAL => Ok(filter),
        // a strongly coupled filter (noise ratios of 1e20): the better of the two
        Some(filter) => match balanced.by_sign_function(galerkin) {
            Ok(sign) if sign.residual < filter.residual => Ok(sign),
            _ => Ok(filter),
        },
        None => balanced.by_sign_function(galerkin),
    }
}

/// The LQE by the matrix sign function of the Hamiltonian and the error
/// eigenvalues by a dense Schur decomposition (the fallback of [`lqe`],
/// and an independent check of it).
pub fn lqe_by_sign_function(galerkin: &Galerkin, process: f64, measurement: &[f64]) -> Result<Filter, InputError> {
    Problem::new(galerkin, process, measurement)?.by_sign_function(galerkin)
}

/// The filter problem in balanced coordinates x = D z (`model::balanced`),
/// where A is skew.
struct Problem {
    d: Vec<f64>,
    a: DMatrix<f64>,
    c: DMatrix<f64>,
    r_inv: DMatrix<f64>,
    w: DMatrix<f64>,
}

impl Problem {
    fn new(galerkin: &Galerkin, process: f64, measurement: &[f64]) -> Result<Problem, InputError> {
        let n = galerkin.modes();
        let sensors = galerkin.sensors();
        if let Some(j) = (0..n).position(|j| galerkin.c.row(j).iter().all(|&x| x == 0.0)) {
            return Err(InputError::new(
                "design.kalman",
                format!("mode {} is seen by no sensor but driven by the process noise: the Riccati equation has no stabilising solution", j + 1),
            ));
        }
        let balanced = Balanced::of(galerkin);
        let r_inv = DMatrix::from_fn(sensors, sensors, |i, j| if i == j { 1.0 / measurement[i] } else { 0.0 });
        let w = DMatrix::from_fn(2 * n, 2 * n, |i, j| if i == j && i % 2 == 1 { process } else { 0.0 });
        Ok(Problem { a: balanced.a(), c: balanced.c(galerkin), d: balanced.scale, r_inv, w })
    }

    fn residual(&self, p: &DMatrix<f64>) -> f64 {
        riccati_residual(&self.a, &self.c, &self.r_inv, &self.w, p)
    }

    /// L = P C^T R^-1 in balanced coordinates, then back: L_z = D^-1 L_x.
    fn gain(&self, p: &DMatrix<f64>) -> DMatrix<f64> {
        let l_balanced = p * self.c.transpose() * &self.r_inv;
        DMatrix::from_fn(l_balanced.nrows(), l_balanced.ncols(), |i, s| l_balanced[(i, s)] / self.d[i])
    }

    fn by_sign_function(&self, galerkin: &Galerkin) -> Result<Filter, InputError> {
        let refuse =
            || InputError::new("design.kalman", "the Riccati equation has no stabilising solution for these noise intensities (is the model observable?)");
        let p = filter_riccati(&self.a, &self.c, &self.r_inv, &self.w).ok_or_else(refuse)?;
        let gain = self.gain(&p);
        let error = error_matrix_full(galerkin, &gain);
        let dimension = error.nrows();
        let error_eigenvalues = crate::numeric::eigen::dense_eigenvalues(error, 100 * dimension.max(10))
            .ok_or_else(|| InputError::new("design.kalman", "the eigenvalues of A - LC could not be computed"))?;
        Ok(Filter { gain, residual: self.residual(&p), error_eigenvalues, method: "sign" })
    }
}

/// The stabilising P of the filter Riccati equation (balanced coordinates)
/// and the eigenvalues of A - LC, two per mode in mode order (Im >= 0 first),
/// from the secular equation (module doc, [`crate::numeric::riccati`]); None
/// where Aberth's iteration does not converge cleanly.
fn secular_riccati(lambda: &[f64], c: &[Vec<f64>], process: f64, measurement: &[f64]) -> Option<(DMatrix<f64>, Vec<C64>)> {
    // M is positive definite for real zeta, so no root is real
    let secular = Secular { lambda, vectors: c, weight: Weight::Constant(process), diagonal: measurement };
    let omega = Balanced::new(lambda).omega;
    let q = process;
    // the column scaled by -delta_k / (c_k^T u) so that v1_k = [mu / omega_k; 1]
    secular.riccati(|col| {
        let (w, mu, o) = (col.weight, col.mu, omega[col.j]);
        ([w * mu / o, w], [w * (q * o) / col.offset, -w * q * mu / col.offset])
    })
}

/// The error matrix A - LC for a full 2N x S gain.
pub fn error_matrix_full(galerkin: &Galerkin, l: &DMatrix<f64>) -> DMatrix<f64> {
    let mut m = error_matrix(galerkin, &DMatrix::zeros(galerkin.modes(), galerkin.sensors()));
    let lc = crate::model::galerkin::row_products(l, &galerkin.c);
    for i in 0..m.nrows() {
        for k in 0..galerkin.modes() {
            m[(i, 2 * k)] -= lc[(i, k)];
        }
    }
    m
}
