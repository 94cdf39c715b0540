//! The Galerkin model `Galerkin3` with the input coefficients `b_coeff` and
//! the outputs `outp`, in modal form:
//!
//! ```text
//! q_j'' + lambda_j q_j = sum_i b_ji u_i,     y_s = sum_j c_sj q_j,
//! ```
//!
//! i.e. z' = A z + B u, y = C z with z = (q_1, p_1, ..., q_N, p_N),
//! A = diag([[0, 1], [-lambda_j, 0]]), B rows p_j = b_j, C columns q_j = c_j.
//! The modes have unit H-norm, so b_j0 = W_j(l0) for the shaker force.

use crate::modes::Mode;
use crate::scenario::{Actuator, Sensor};

/// c_sj of `outp`: what sensor s reads of mode j.
pub fn sensor_coefficient(mode: &Mode, sensor: &Sensor) -> f64 {
    match *sensor {
        Sensor::Displacement { at } => mode.shape(at).w,
        Sensor::Strain { at } => mode.shape(at).ddw,
        Sensor::StrainPatch { from, to } => mode.shape(to).dw - mode.shape(from).dw,
    }
}

/// The size of c_sj for a mode of this wavenumber that is not near a node of
/// the sensor: the amplitude sqrt(2/(rho l)) of W, times mu^2 for a strain
/// gauge (W'' ~ mu^2 W) and 2 mu for a patch (W'(d) - W'(c) ~ 2 mu W). Dividing
/// by it makes the observability margin scale-free.
pub fn sensor_scale(sensor: &Sensor, amplitude: f64, wavenumber: f64) -> f64 {
    match sensor {
        Sensor::Displacement { .. } => amplitude,
        Sensor::Strain { .. } => amplitude * wavenumber * wavenumber,
        Sensor::StrainPatch { .. } => 2.0 * amplitude * wavenumber,
    }
}

/// b_ji of `b_coeff` for input i: i = 0 the shaker force (W_j(l0)), then one
/// per uniform piezo patch on [c, d] (integral of W_j'' = W_j'(d) - W_j'(c)).
pub fn input_coefficients(mode: &Mode, l0: f64, actuators: &[Actuator]) -> Vec<f64> {
    let mut b = Vec::with_capacity(1 + actuators.len());
    b.push(mode.shape(l0).w);
    for actuator in actuators {
        match *actuator {
            Actuator::PiezoPatch { from, to } => b.push(mode.shape(to).dw - mode.shape(from).dw),
        }
    }
    b
}

/// The modal Galerkin model of N modes (`Galerkin3`, `outp`).
#[derive(Clone, Debug, PartialEq)]
pub struct Galerkin {
    /// lambda_j, ascending
    pub lambda: Vec<f64>,
    /// b[j][i] = b_ji
    pub b: Vec<Vec<f64>>,
    /// c[j][s] = c_sj (indexed by mode first, like `modes[j].c` of the contract)
    pub c: Vec<Vec<f64>>,
}

impl Galerkin {
    /// Builds the model from normalised modes, the shaker position l0 and the
    /// sensors and actuators.
    pub fn new(modes: &[Mode], l0: f64, sensors: &[Sensor], actuators: &[Actuator]) -> Galerkin {
        Galerkin {
            lambda: modes.iter().map(|m| m.lambda).collect(),
            b: modes.iter().map(|m| input_coefficients(m, l0, actuators)).collect(),
            c: modes.iter().map(|m| sensors.iter().map(|s| sensor_coefficient(m, s)).collect()).collect(),
        }
    }

    /// The model of the first n modes (the observer's, when the plant has more).
    pub fn truncated(&self, n: usize) -> Galerkin {
        Galerkin { lambda: self.lambda[..n].to_vec(), b: self.b[..n].to_vec(), c: self.c[..n].to_vec() }
    }

    /// Number of modes N.
    pub fn modes(&self) -> usize {
        self.lambda.len()
    }

    /// Number of sensors (rows of C).
    pub fn sensors(&self) -> usize {
        self.c.first().map_or(0, Vec::len)
    }

    /// Number of inputs (columns of B).
    pub fn inputs(&self) -> usize {
        self.b.first().map_or(0, Vec::len)
    }

    /// Dense A (2N x 2N), rows of a nested Vec.
    pub fn a_dense(&self) -> Vec<Vec<f64>> {
        let n = 2 * self.modes();
        let mut a = vec![vec![0.0; n]; n];
        for (j, &lambda) in self.lambda.iter().enumerate() {
            a[2 * j][2 * j + 1] = 1.0;
            a[2 * j + 1][2 * j] = -lambda;
        }
        a
    }

    /// Dense B (2N x inputs): b_j in the p_j rows.
    pub fn b_dense(&self) -> Vec<Vec<f64>> {
        let mut b = Vec::with_capacity(2 * self.modes());
        for bj in &self.b {
            b.push(vec![0.0; bj.len()]);
            b.push(bj.clone());
        }
        b
    }

    /// Dense C (sensors x 2N): c_sj in the q_j columns.
    pub fn c_dense(&self) -> Vec<Vec<f64>> {
        (0..self.sensors())
            .map(|s| self.c.iter().flat_map(|cj| [cj[s], 0.0]).collect())
            .collect()
    }
}
