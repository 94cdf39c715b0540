//! The error of an observer driven by sampled noise: e' = E e - L v with v
//! held over each sample interval (zero-order hold), propagated exactly.

use crate::simulate::series::error_energy;
use nalgebra::{DMatrix, DVector};

/// e_{k+1} = exp(E h) e_k + Gamma v_k with v held over each interval
/// (zero-order hold of the sampled noise), exactly; returns ||e||^2.
pub fn noisy_error(error: &DMatrix<f64>, gain: &DMatrix<f64>, e0: &[f64], noise: &[Vec<f64>], h: f64, kappa: f64, m: f64) -> Vec<f64> {
    let n = error.nrows();
    let sensors = gain.ncols();
    let samples = noise.first().map_or(0, Vec::len);
    // [[E, -L], [0, 0]] h exponentiated: [[Phi, Gamma], [0, I]]
    let mut augmented = DMatrix::zeros(n + sensors, n + sensors);
    augmented.view_mut((0, 0), (n, n)).copy_from(error);
    augmented.view_mut((0, n), (n, sensors)).copy_from(&(-gain));
    let step = crate::numeric::expm::expm(&(augmented * h));
    let phi = step.view((0, 0), (n, n)).clone_owned();
    let gamma = step.view((0, n), (n, sensors)).clone_owned();
    let mut e = DVector::from_column_slice(e0);
    let mut out = Vec::with_capacity(samples);
    #[allow(clippy::needless_range_loop)] // k indexes every sensor's noise row
    for k in 0..samples {
        out.push((0..n / 2).map(|j| error_energy(kappa, m, e[2 * j], e[2 * j + 1])).sum());
        let v = DVector::from_fn(sensors, |s, _| noise[s][k]);
        e = &phi * &e + &gamma * v;
    }
    out
}
