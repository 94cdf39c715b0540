//! The Kalman-Bucy filter beside Theorem 1's observer (`design.kalman`):
//! the filter's gain and spectrum, and both observers driven by the same
//! seeded noisy measurement.

use crate::error::InputError;
use crate::estimate::kalman;
use crate::estimate::observer::error_matrix;
use crate::model::galerkin::Galerkin;
use crate::numeric::eigen::slowest_decay_rate;
use crate::scenario::limits::MEANINGFUL_RESIDUAL;
use crate::scenario::{KalmanSpec, Scenario};
use crate::simulate::noise::noisy_error;
use crate::simulate::series::initial_error;
use nalgebra::DMatrix;
use serde::Serialize;

/// The Kalman-Bucy filter and its comparison with Theorem 1's observer.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct Kalman {
    /// 2N x S gain, state order (q_1, p_1, ...)
    pub L: Vec<Vec<f64>>,
    /// [re, im] of the eigenvalues of A - LC
    pub error_eigenvalues: Vec<[f64; 2]>,
    pub slowest_decay_rate: f64,
    /// ||Riccati(P)||_F / (||A P||_F + ||P A^T||_F + ||P C^T R^-1 C P||_F + ||G Q G^T||_F)
    pub residual: f64,
    /// "secular" or "sign" (module doc)
    pub method: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub simulation: Option<NoisySimulation>,
}

/// Both observers on the same noisy y (the plant itself is noise-free).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct NoisySimulation {
    pub seed: u64,
    /// ||e||^2 of the Kalman filter (contract.md's error_norm2 measure)
    pub error_norm2: Vec<f64>,
    /// ||e||^2 of Theorem 1's observer with the same noise
    pub paper_error_norm2: Vec<f64>,
    /// the measurement noise added to y_s at t_k
    pub noise: Vec<Vec<f64>>,
}

/// Gaussian numbers from a seeded PCG32 and Box-Muller: the same seed gives
/// the same sequence on every platform.
pub struct Gaussian {
    state: u64,
    spare: Option<f64>,
}

impl Gaussian {
    pub fn new(seed: u64) -> Gaussian {
        let mut g = Gaussian { state: seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407), spare: None };
        g.next_u32();
        g
    }

    fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        let rot = (old >> 59) as u32;
        xorshifted.rotate_right(rot)
    }

    /// Uniform in (0, 1].
    fn uniform(&mut self) -> f64 {
        let bits = (u64::from(self.next_u32()) << 21) ^ u64::from(self.next_u32() >> 11);
        (bits as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// A standard normal number.
    pub fn normal(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let (u, v) = (self.uniform(), self.uniform());
        let radius = (-2.0 * u.ln()).sqrt();
        let angle = 2.0 * std::f64::consts::PI * v;
        self.spare = Some(radius * angle.sin());
        radius * angle.cos()
    }
}

/// The Kalman-Bucy filter beside Theorem 1's observer (`design.kalman`),
/// both simulated on the same noisy measurement when the scenario simulates.
pub fn kalman(galerkin: &Galerkin, f: &DMatrix<f64>, scenario: &Scenario, spec: &KalmanSpec) -> Result<Kalman, InputError> {
    let filter = kalman::lqe(galerkin, spec.process, &spec.measurement)?;
    let refuse = |why: String| {
        InputError::new(
            "design.kalman",
            format!("{why}: noise intensities this far apart are beyond double precision; bring design.kalman.process and design.kalman.measurement closer"),
        )
    };
    if !(filter.residual <= MEANINGFUL_RESIDUAL) {
        return Err(refuse(format!(
            "the filter Riccati equation has no solution to better than a residual of {:.1e} (at most {MEANINGFUL_RESIDUAL:.0e})",
            filter.residual
        )));
    }
    if filter.error_eigenvalues.iter().any(|z| !(z.re < 0.0 && z.im.is_finite())) {
        return Err(refuse("the computed filter is not stable (an error eigenvalue with Re >= 0)".into()));
    }
    let l = &filter.gain;
    let simulation = scenario.simulation.as_ref().map(|sim| {
        let h = sim.horizon / (sim.samples - 1) as f64;
        let mut gaussian = Gaussian::new(spec.seed);
        // white noise of intensity R sampled every h: variance R / h
        let noise: Vec<Vec<f64>> = spec.measurement.iter().map(|r| (0..sim.samples).map(|_| (r / h).sqrt() * gaussian.normal()).collect()).collect();
        let n = galerkin.modes();
        let e0 = initial_error(&scenario.initial, n);
        let paper_gain = DMatrix::from_fn(2 * n, f.ncols(), |i, s| if i % 2 == 0 { f[(i / 2, s)] } else { 0.0 });
        let (kappa, m) = (scenario.beam.kappa, scenario.beam.m);
        NoisySimulation {
            seed: spec.seed,
            error_norm2: noisy_error(&kalman::error_matrix_full(galerkin, l), l, &e0, &noise, h, kappa, m),
            paper_error_norm2: noisy_error(&error_matrix(galerkin, f), &paper_gain, &e0, &noise, h, kappa, m),
            noise,
        }
    });
    if let Some(s) = &simulation
        && !s.error_norm2.iter().chain(&s.paper_error_norm2).all(|x| x.is_finite())
    {
        return Err(refuse("the noisy simulation overflowed".into()));
    }
    Ok(Kalman {
        L: (0..l.nrows()).map(|i| l.row(i).iter().copied().collect()).collect(),
        error_eigenvalues: filter.error_eigenvalues.iter().map(|z| [z.re, z.im]).collect(),
        slowest_decay_rate: slowest_decay_rate(&filter.error_eigenvalues),
        residual: filter.residual,
        method: filter.method,
        simulation,
    })
}
