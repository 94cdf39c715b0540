//! The balanced coordinates of the undamped modes, x = D z, D =
//! diag(omega_j, 1) per mode: (omega_j q_j, p_j). There an oscillator block is the
//! rotation [[0, omega_j], [-omega_j, 0]] (A is the skew J), a mode's energy
//! (lambda_j q_j^2 + p_j^2) / 2 is |x_j|^2 / 2, and an exponential keeps full
//! accuracy for high modes, as no entry is of size lambda_j. Every wing
//! computes there: the observer's error matrix J - G G^T, the Riccati
//! equations of the filter and the regulator, the feedback loop, the
//! propagation. Here are the scale, J and the model's B and C in them, once.

use crate::model::galerkin::Galerkin;
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

/// The balanced form of a Galerkin model's modes.
#[derive(Clone, Debug, PartialEq)]
pub struct Balanced {
    /// omega_j = sqrt(lambda_j)
    pub omega: Vec<f64>,
    /// D's diagonal: (omega_j, 1) per mode
    pub scale: Vec<f64>,
    /// d_j, the damping of each mode (0 undamped)
    pub damping: Vec<f64>,
}

impl Balanced {
    /// The undamped modes of these eigenvalues.
    pub fn new(lambda: &[f64]) -> Balanced {
        Balanced { omega: lambda.iter().map(|l| l.sqrt()).collect(), scale: scale(lambda, 0), damping: vec![0.0; lambda.len()] }
    }

    /// A model's modes, with its damping.
    pub fn of(model: &Galerkin) -> Balanced {
        Balanced { damping: model.damping.clone(), ..Balanced::new(&model.lambda) }
    }

    /// The poles of mode j, s^2 + d_j s + omega_j^2 = 0 ([`poles`]).
    pub fn poles(&self, j: usize) -> [C64; 2] {
        poles(self.omega[j], self.damping[j])
    }

    /// A in these coordinates: J with -d_j in each p row's diagonal.
    pub fn a(&self) -> DMatrix<f64> {
        let mut a = self.j();
        for (k, &d) in self.damping.iter().enumerate().filter(|(_, d)| **d != 0.0) {
            a[(2 * k + 1, 2 * k + 1)] = -d;
        }
        a
    }

    /// J = blockdiag([[0, omega_j], [-omega_j, 0]]): A of the undamped modes.
    pub fn j(&self) -> DMatrix<f64> {
        let n = self.omega.len();
        let mut j = DMatrix::zeros(2 * n, 2 * n);
        for (k, &w) in self.omega.iter().enumerate() {
            j[(2 * k, 2 * k + 1)] = w;
            j[(2 * k + 1, 2 * k)] = -w;
        }
        j
    }

    /// B_x = D B (2N x inputs): b_j in the p rows (D leaves them as they are).
    pub fn b(&self, model: &Galerkin) -> DMatrix<f64> {
        DMatrix::from_fn(2 * self.omega.len(), model.inputs(), |row, i| if row % 2 == 1 { model.b[(row / 2, i)] } else { 0.0 })
    }

    /// C_x = C D^-1 (sensors x 2N): c_j / omega_j in the q columns.
    pub fn c(&self, model: &Galerkin) -> DMatrix<f64> {
        DMatrix::from_fn(model.sensors(), 2 * self.omega.len(), |s, col| if col % 2 == 0 { model.c[(col / 2, s)] / self.scale[col] } else { 0.0 })
    }
}

/// M in the balanced coordinates scale_i x_i: D M D^-1, D = diag(scale).
pub fn balance(m: &DMatrix<f64>, scale: &[f64]) -> DMatrix<f64> {
    let d = m.nrows();
    DMatrix::from_fn(d, d, |i, j| m[(i, j)] * scale[i] / scale[j])
}

/// The scale of a state made of `lambda.len()` (q, p) pairs and `extra`
/// other states (an exosystem's): (sqrt(lambda_j), 1) per pair, 1 for the rest.
pub fn scale(lambda: &[f64], extra: usize) -> Vec<f64> {
    lambda.iter().flat_map(|l| [l.sqrt(), 1.0]).chain(std::iter::repeat_n(1.0, extra)).collect()
}

/// The roots of s^2 + d s + omega^2 ([`crate::numeric::oscillator::poles`]).
pub use crate::numeric::oscillator::poles;
