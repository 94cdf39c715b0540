//! The Galerkin model `Galerkin3` with the input coefficients `b_coeff` and
//! the outputs `outp`, in modal form:
//!
//! ```text
//! q_j'' + lambda_j q_j = sum_i b_ji u_i,     y_s = sum_j c_sj q_j,
//! ```
//!
//! i.e. z' = A z + B u, y = C z with z = (q_1, p_1, ..., q_N, p_N),
//! A = diag([[0, 1], [-lambda_j, -d_j]]) (d_j the Rayleigh damping, 0
//! undamped), B rows p_j = b_j, C columns q_j = c_j.
//! The modes have unit H-norm, so b_j0 = W_j(l0) for the shaker force.
//! The sensors and actuators the scenario names live here, with what they
//! read of a mode and how it moves them.

use crate::model::beam::Damping;
use crate::model::modes::Mode;
use nalgebra::DMatrix;
use serde::Serialize;

/// A sensor of `outp`: what the output row c_s measures.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Sensor {
    /// w(at, t): c_sj = W_j(at) (the paper's y0 at at = l0)
    Displacement { at: f64 },
    /// strain gauge w''(at, t): c_sj = W_j''(at)
    Strain { at: f64 },
    /// distributed strain sensor, integral of w'' over [from, to]:
    /// c_sj = W_j'(to) - W_j'(from)
    StrainPatch { from: f64, to: f64 },
}

/// A piezo actuator of `Hamilton_beam` with uniform shape psi = 1 on [from, to].
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Actuator {
    PiezoPatch { from: f64, to: f64 },
}

/// A mode is moved by an input (seen by a sensor) when its margin, the
/// coefficient over the input's (sensor's) scale, exceeds this: one rule
/// for controllability and observability (Lemma 3).
pub const MARGIN_TOLERANCE: f64 = 1e-9;

/// W_j(x), exactly 0 for a node mode at the shaker's point l0 (where its
/// kind says it has a node: the shaker cannot move it, nor a displacement
/// sensor there see it, whatever digits sin(n pi l0 / l) keeps of the
/// rounding of l0).
fn displacement(mode: &Mode, x: f64, l0: f64) -> f64 {
    if x == l0 && mode.is_node_mode() { 0.0 } else { mode.shape(x).w }
}

/// c_sj of `outp`: what sensor s reads of mode j, on a beam whose shaker
/// sits at l0.
pub fn sensor_coefficient(mode: &Mode, sensor: &Sensor, l0: f64) -> f64 {
    match *sensor {
        Sensor::Displacement { at } => displacement(mode, at, l0),
        Sensor::Strain { at } => mode.shape(at).ddw,
        Sensor::StrainPatch { from, to } => mode.slope_difference(from, to),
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

/// b_ji of `b_coeff` for input i: i = 0 the shaker force (W_j(l0), 0 for a
/// node mode), then one per uniform piezo patch on [c, d] (integral of W_j''
/// = W_j'(d) - W_j'(c)).
pub fn input_coefficients(mode: &Mode, l0: f64, actuators: &[Actuator]) -> Vec<f64> {
    let mut b = Vec::with_capacity(1 + actuators.len());
    b.push(displacement(mode, l0, l0));
    for actuator in actuators {
        match *actuator {
            Actuator::PiezoPatch { from, to } => b.push(mode.slope_difference(from, to)),
        }
    }
    b
}

/// The controllability margin of a mode: max over the inputs of |b_ji| over
/// the input's scale (the force: the amplitude sqrt(2/(rho l)) of W; a
/// patch: 2 mu times it, as W'(d) - W'(c) ~ 2 mu W), the twin of the
/// sensors' observability margin. Below [`MARGIN_TOLERANCE`] no input moves
/// the mode: its b is rounding of a zero (a patch symmetric about a node,
/// l0 a few ulps off one), and a gain on it means nothing.
pub fn input_margin(mode: &Mode, b: &[f64]) -> f64 {
    let patch_scale = 2.0 * mode.amplitude * mode.wavenumber();
    b.iter().enumerate().map(|(i, &bi)| bi.abs() / if i == 0 { mode.amplitude } else { patch_scale }).fold(0.0, f64::max)
}

/// The modal Galerkin model of N modes (`Galerkin3`, `outp`).
#[derive(Clone, Debug, PartialEq)]
pub struct Galerkin {
    /// lambda_j, ascending
    pub lambda: Vec<f64>,
    /// b[(j, i)] = b_ji: modes x inputs (the force, then the patches)
    pub b: DMatrix<f64>,
    /// c[(j, s)] = c_sj: modes x sensors (mode first, like `modes[j].c` of the contract)
    pub c: DMatrix<f64>,
    /// per mode: the controllability margin ([`input_margin`])
    pub input_margin: Vec<f64>,
    /// per mode: d_j = alpha + beta lambda_j = 2 zeta_j omega_j, the damping
    /// of its equation q_j'' + d_j q_j' + lambda_j q_j = b_j . u (0 undamped)
    pub damping: Vec<f64>,
}

impl Galerkin {
    /// Builds the model from normalised modes, the shaker position l0 and the
    /// sensors and actuators.
    pub fn new(modes: &[Mode], l0: f64, sensors: &[Sensor], actuators: &[Actuator]) -> Galerkin {
        let rows: Vec<Vec<f64>> = modes.iter().map(|m| input_coefficients(m, l0, actuators)).collect();
        let b = DMatrix::from_fn(modes.len(), 1 + actuators.len(), |j, i| rows[j][i]);
        let c = DMatrix::from_fn(modes.len(), sensors.len(), |j, s| sensor_coefficient(&modes[j], &sensors[s], l0));
        Galerkin {
            lambda: modes.iter().map(|m| m.lambda).collect(),
            input_margin: modes.iter().zip(&rows).map(|(m, bj)| input_margin(m, bj)).collect(),
            damping: vec![0.0; modes.len()],
            b,
            c,
        }
    }

    /// The model with Rayleigh damping: d_j = alpha + beta lambda_j.
    pub fn damped(mut self, damping: &Damping) -> Galerkin {
        self.damping = self.lambda.iter().map(|&l| damping.of(l)).collect();
        self
    }

    /// True when some mode is damped.
    pub fn is_damped(&self) -> bool {
        self.damping.iter().any(|&d| d != 0.0)
    }

    /// True when some input moves mode j (its margin exceeds [`MARGIN_TOLERANCE`]).
    pub fn controllable(&self, j: usize) -> bool {
        self.input_margin[j] > MARGIN_TOLERANCE
    }

    /// Refuses, naming the beam, a model whose eigenvalues or mode
    /// coefficients are not finite numbers: a beam whose parameters lie
    /// beyond what double precision computes its modes with (l = 1e40 gives
    /// lambda_1 = 2e-157 and shapes of 0/0), which the wings would
    /// otherwise refuse in their own terms (a gain, an iteration).
    pub fn computable(&self) -> Result<(), crate::error::InputError> {
        for j in 0..self.modes() {
            let finite = self.b.row(j).iter().chain(self.c.row(j).iter()).all(|x| x.is_finite());
            if !(self.lambda[j].is_finite() && self.lambda[j] > 0.0 && finite) {
                return Err(crate::error::InputError::new(
                    "beam",
                    format!(
                        "mode {}'s shape is not a finite number in double precision (lambda = {}): the beam's parameters lie beyond the range the modes can be computed in",
                        j + 1,
                        crate::error::short(self.lambda[j])
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The model of the first n modes (the observer's, when the plant has more).
    pub fn truncated(&self, n: usize) -> Galerkin {
        Galerkin {
            lambda: self.lambda[..n].to_vec(),
            b: self.b.rows(0, n).clone_owned(),
            c: self.c.rows(0, n).clone_owned(),
            input_margin: self.input_margin[..n].to_vec(),
            damping: self.damping[..n].to_vec(),
        }
    }

    /// The model of the modes `chosen` (0-based, ascending): the modes an
    /// input moves, for the regulator.
    pub fn selected(&self, chosen: &[usize]) -> Galerkin {
        Galerkin {
            lambda: chosen.iter().map(|&j| self.lambda[j]).collect(),
            b: self.b.select_rows(chosen),
            c: self.c.select_rows(chosen),
            input_margin: chosen.iter().map(|&j| self.input_margin[j]).collect(),
            damping: chosen.iter().map(|&j| self.damping[j]).collect(),
        }
    }

    /// Number of modes N.
    pub fn modes(&self) -> usize {
        self.lambda.len()
    }

    /// Number of sensors (rows of C).
    pub fn sensors(&self) -> usize {
        self.c.ncols()
    }

    /// Number of inputs (columns of B).
    pub fn inputs(&self) -> usize {
        self.b.ncols()
    }

    /// b_j, mode j's input coefficients (one per input).
    pub fn b_row(&self, j: usize) -> Vec<f64> {
        self.b.row(j).iter().copied().collect()
    }

    /// c_j, what each sensor reads of mode j.
    pub fn c_row(&self, j: usize) -> Vec<f64> {
        self.c.row(j).iter().copied().collect()
    }

    /// Dense A (2N x 2N), rows of a nested Vec.
    pub fn a_dense(&self) -> Vec<Vec<f64>> {
        let n = 2 * self.modes();
        let mut a = vec![vec![0.0; n]; n];
        for (j, &lambda) in self.lambda.iter().enumerate() {
            a[2 * j][2 * j + 1] = 1.0;
            a[2 * j + 1][2 * j] = -lambda;
            if self.damping[j] != 0.0 {
                a[2 * j + 1][2 * j + 1] = -self.damping[j];
            }
        }
        a
    }

    /// Dense B (2N x inputs): b_j in the p_j rows.
    pub fn b_dense(&self) -> Vec<Vec<f64>> {
        let mut b = Vec::with_capacity(2 * self.modes());
        for j in 0..self.modes() {
            b.push(vec![0.0; self.inputs()]);
            b.push(self.b_row(j));
        }
        b
    }

    /// Dense C (sensors x 2N): c_sj in the q_j columns.
    pub fn c_dense(&self) -> Vec<Vec<f64>> {
        (0..self.sensors()).map(|s| (0..self.modes()).flat_map(|j| [self.c[(j, s)], 0.0]).collect()).collect()
    }
}

/// X Y^T, each entry x_i . y_j summed in index order: F C^T (the gain's
/// rows against the sensors' coefficients of each mode), B K^T and their
/// like, written once.
pub fn row_products(x: &DMatrix<f64>, y: &DMatrix<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(x.nrows(), y.nrows(), |i, j| (0..x.ncols()).map(|k| x[(i, k)] * y[(j, k)]).sum())
}
