//! Dense eigenvalues, for the fallbacks and the checks of the wings, and the
//! decay rate read off a spectrum.

use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// The eigenvalues of a small dense matrix by a Schur decomposition of at
/// most `max_iterations` QR sweeps; None when it does not converge or gives
/// a value that is not finite (the observer's and the filter's fallback).
pub fn dense_eigenvalues(m: DMatrix<f64>, max_iterations: usize) -> Option<Vec<C64>> {
    let schur = nalgebra::linalg::Schur::try_new(m, f64::EPSILON, max_iterations)?;
    let values: Vec<C64> = schur.complex_eigenvalues().iter().copied().collect();
    values.iter().all(|z| z.re.is_finite() && z.im.is_finite()).then_some(values)
}

/// -max Re over the eigenvalues of an error matrix: the decay rate of its
/// slowest mode (Theorem 1's observer, the Kalman filter).
pub fn slowest_decay_rate(eigenvalues: &[C64]) -> f64 {
    eigenvalues.iter().map(|z| -z.re).fold(f64::INFINITY, f64::min)
}
