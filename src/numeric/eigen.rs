//! Dense eigenvalues, for the fallbacks and the checks of the wings, and the
//! decay rate read off a spectrum.

use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// The eigenvalues of a small dense matrix by a Schur decomposition of at
/// most `max_iterations` QR sweeps, or where that does not converge (it has
/// no exceptional shifts, and cycles on some undamped error matrices: a
/// 20 x 20 one was refused as beyond double precision) by Francis's
/// iteration with them ([`crate::numeric::francis`]); None when neither
/// converges or a value is not finite (the observer's and the filter's
/// fallback).
pub fn dense_eigenvalues(m: DMatrix<f64>, max_iterations: usize) -> Option<Vec<C64>> {
    let finite = |values: Vec<C64>| values.iter().all(|z| z.re.is_finite() && z.im.is_finite()).then_some(values);
    match nalgebra::linalg::Schur::try_new(m.clone(), f64::EPSILON, max_iterations) {
        Some(schur) => finite(schur.complex_eigenvalues().iter().copied().collect()),
        None => finite(crate::numeric::francis::eigenvalues(m)?),
    }
}

/// -max Re over the eigenvalues of an error matrix: the decay rate of its
/// slowest mode (Theorem 1's observer, the Kalman filter).
pub fn slowest_decay_rate(eigenvalues: &[C64]) -> f64 {
    eigenvalues.iter().map(|z| -z.re).fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The cyclic permutation of 6 to 20 states (eigenvalues the n-th roots
    /// of 1), on which nalgebra's Schur iteration cycles without
    /// converging at any iteration limit: the fallback resolves it.
    #[test]
    fn a_matrix_the_schur_iteration_cycles_on_is_resolved() {
        for n in [6usize, 10, 20] {
            let m = DMatrix::from_fn(n, n, |i, j| if i == (j + 1) % n { 1.0 } else { 0.0 });
            assert!(nalgebra::linalg::Schur::try_new(m.clone(), f64::EPSILON, 100 * n).is_none(), "n = {n}: the Schur iteration converged");
            let values = dense_eigenvalues(m, 100 * n).expect("resolved");
            assert!(values.iter().all(|z| (z.powu(n as u32) - 1.0).norm() < 1e-11), "n = {n}");
        }
    }
}
