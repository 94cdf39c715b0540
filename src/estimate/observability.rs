//! Observability of the Galerkin model (Lemma 3), decided structurally.
//!
//! A is block diagonal with blocks [[0, 1], [-lambda_j, 0]] and C reads only
//! the q_j. By the PBH test the pair (A, C) is observable iff, for every
//! eigenvalue, the sensor columns c_j of the modes sharing it have full rank:
//! with distinct lambda_j, iff every mode has some sensor with c_sj != 0
//! (Lemma 3). The Kalman matrix is never formed: its singular values span 25
//! decades already at N = 6, so its numerical rank means nothing.
//!
//! "c_sj != 0" is judged relative to the sensor's scale
//! ([`crate::model::galerkin::sensor_scale`]): a sensor on a node of a mode to within
//! rounding (l0 = 1.4 on a beam of 1.875 is the node 56/75 of mode 75) does
//! not see it.

pub use crate::model::galerkin::MARGIN_TOLERANCE;
use crate::model::galerkin::{Galerkin, Sensor, sensor_scale};
use crate::model::modes::Mode;
use nalgebra::DMatrix;

/// Two eigenvalues closer than this (relative) count as one repeated eigenvalue.
pub const REPEATED_TOLERANCE: f64 = 1e-12;

/// The verdict of Lemma 3 with its evidence.
#[derive(Clone, Debug, PartialEq)]
pub struct Observability {
    pub observable: bool,
    /// rank of the Kalman matrix, decided structurally
    pub rank: usize,
    /// 2N
    pub dimension: usize,
    /// 1-based indices of the modes no sensor sees
    pub unobservable_modes: Vec<usize>,
    pub distinct_eigenvalues: bool,
    /// per mode: max over sensors of |c_sj| / scale (0 = unseen, ~1 = well seen)
    pub margin: Vec<f64>,
}

/// Scale-free margin of sensor s for mode j: |c_sj| / scale.
pub fn sensor_margin(mode: &Mode, sensor: &Sensor, coefficient: f64, amplitude: f64) -> f64 {
    coefficient.abs() / sensor_scale(sensor, amplitude, mode.wavenumber())
}

/// Lemma 3 / PBH for the modal model `galerkin` of `modes` read by `sensors`
/// on a beam whose mode amplitude is sqrt(2/(rho l)).
pub fn observability(galerkin: &Galerkin, modes: &[Mode], sensors: &[Sensor], amplitude: f64) -> Observability {
    let n = modes.len();
    // sensor_margins[j][s] = |c_sj| / scale of sensor s
    let sensor_margins: Vec<Vec<f64>> = modes
        .iter()
        .enumerate()
        .map(|(j, mode)| sensors.iter().enumerate().map(|(s, sensor)| sensor_margin(mode, sensor, galerkin.c[(j, s)], amplitude)).collect())
        .collect();
    let margin: Vec<f64> = sensor_margins.iter().map(|mj| mj.iter().copied().fold(0.0, f64::max)).collect();
    // scaled[j][s] = c_sj / scale, zeroed where the sensor does not see the mode
    let scaled: Vec<Vec<f64>> = sensor_margins
        .iter()
        .enumerate()
        .map(|(j, mj)| mj.iter().enumerate().map(|(s, &m)| if m > MARGIN_TOLERANCE { galerkin.c[(j, s)].signum() * m } else { 0.0 }).collect())
        .collect();

    let mut unobservable = vec![false; n];
    let mut rank = 0;
    let mut distinct = true;
    let mut start = 0;
    while start < n {
        let mut end = start + 1;
        while end < n && galerkin.lambda[end] - galerkin.lambda[end - 1] <= REPEATED_TOLERANCE * galerkin.lambda[end] {
            end += 1;
        }
        let group = start..end;
        if group.len() > 1 {
            distinct = false;
        }
        let group_rank = column_rank(&scaled[group.clone()]);
        rank += 2 * group_rank;
        for j in group.clone() {
            // a mode no sensor sees; in a repeated group short of full rank the
            // sensors cannot tell its modes apart, so none of them is observed
            if margin[j] <= MARGIN_TOLERANCE || group_rank < group.len() {
                unobservable[j] = true;
            }
        }
        start = end;
    }
    let unobservable_modes: Vec<usize> = (0..n).filter(|&j| unobservable[j]).map(|j| j + 1).collect();
    Observability { observable: rank == 2 * n, rank, dimension: 2 * n, unobservable_modes, distinct_eigenvalues: distinct, margin }
}

/// Rank of the sensor columns (one column per mode, already scale-free).
fn column_rank(columns: &[Vec<f64>]) -> usize {
    let sensors = columns.first().map_or(0, Vec::len);
    if columns.len() == 1 {
        return usize::from(columns[0].iter().any(|&c| c != 0.0));
    }
    let matrix = DMatrix::from_fn(sensors, columns.len(), |s, j| columns[j][s]);
    let singular = matrix.singular_values();
    let largest = singular.iter().copied().fold(0.0, f64::max);
    singular.iter().filter(|&&sv| sv > MARGIN_TOLERANCE * largest.max(1.0) && sv > 0.0).count()
}
