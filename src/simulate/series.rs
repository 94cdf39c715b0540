//! The simulated series (contract.md `simulation`) assembled from the
//! propagated states: the error measures of Figs. 1-3 and Theorem 1's V(e),
//! the observer's estimate, the outputs, the deflection field, and what
//! Theorem 1 guarantees of them.

use crate::error::InputError;
use crate::model::modes::Mode;
use crate::numeric::kernel::block_product;
use crate::scenario::{Initial, SimulationSpec};
use crate::simulate::Loop;
use serde::Serialize;
use std::sync::Arc;

/// The simulated series (contract.md `simulation`). Per-mode and per-sensor
/// series are indexed [mode or sensor][sample].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Simulation {
    pub t: Vec<f64>,
    /// kappa/2 sum Delta_j^2 + m/2 sum delta_j^2 over the observer's modes (Fig. 1)
    pub error_norm2: Vec<f64>,
    /// V(e) = 1/2 sum (delta_j^2 + lambda_j Delta_j^2) (Theorem 1)
    pub lyapunov: Vec<f64>,
    /// kappa/2 Delta_j^2 + m/2 delta_j^2 (Figs. 2-3)
    pub mode_error_energy: Vec<Vec<f64>>,
    /// ||w - w_hat||^2 in the H-norm's position part, rho int (w - w_hat)^2 +
    /// m (w - w_hat)(l0)^2 = sum_{j<=N} Delta_j^2 + sum_{j>N} q_j^2
    pub deflection_error2: Vec<f64>,
    /// the plant's modal coordinates (plant_modes of them), shared with the
    /// plant response they come from
    pub q: Arc<Vec<Vec<f64>>>,
    pub p: Arc<Vec<Vec<f64>>>,
    /// the observer's (N of them)
    pub q_hat: Vec<Vec<f64>>,
    pub p_hat: Vec<Vec<f64>>,
    /// measured outputs y_s = sum_j c_sj q_j over the plant's modes
    pub y: Vec<Vec<f64>>,
    /// the estimate's outputs sum_{j<=N} c_sj q_hat_j
    pub y_hat: Vec<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<DeflectionField>,
    /// with feedback (`control`): the applied inputs and the plant's energy
    /// with and without it
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub control: Option<ControlSeries>,
}

/// The series of a simulation with feedback (contract.md, "Feedback control").
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ControlSeries {
    /// u_i(t_k) = u_ext,i - (K z_hat)_i, per input (the force, then the patches)
    pub u: Vec<Vec<f64>>,
    /// E = sum over the plant's modes of lambda_j q_j^2 + p_j^2, with feedback
    pub energy: Vec<f64>,
    /// the same without feedback
    pub open_loop_energy: Vec<f64>,
    /// how the loop was propagated: "eigenvectors" (with spillover, by the
    /// loop's eigenvectors found by its structure) or "exponential" (its
    /// dense exponential: without spillover, or where the eigenvectors are
    /// not a trusted basis)
    pub propagation: &'static str,
}

impl Simulation {
    /// True when every value is a finite number.
    pub fn is_finite(&self) -> bool {
        // x * 0 is NaN exactly for infinite or NaN x; summed in sixteen
        // independent lanes, so that the sum vectorises and eight vector
        // additions are in flight at once (four lanes waited on the
        // latency of each addition)
        let finite = |v: &[f64]| {
            let mut lanes = [0.0f64; 16];
            let chunks = v.chunks_exact(16);
            let rest: f64 = chunks.remainder().iter().map(|x| x * 0.0).sum();
            for chunk in chunks {
                for (lane, x) in lanes.iter_mut().zip(chunk) {
                    *lane += x * 0.0;
                }
            }
            lanes.iter().sum::<f64>() + rest == 0.0
        };
        let all = |rows: &[Vec<f64>]| rows.iter().all(|r| finite(r));
        finite(&self.error_norm2)
            && finite(&self.lyapunov)
            && finite(&self.deflection_error2)
            && all(&self.mode_error_energy)
            && all(&self.q)
            && all(&self.p)
            && all(&self.q_hat)
            && all(&self.p_hat)
            && all(&self.y)
            && all(&self.y_hat)
            && self.field.as_ref().is_none_or(|f| all(&f.w) && all(&f.w_hat))
            && self.control.as_ref().is_none_or(|c| all(&c.u) && finite(&c.energy) && finite(&c.open_loop_energy))
    }
}

/// w(x, t) and w_hat(x, t) on a grid, for animation.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DeflectionField {
    pub x: Vec<f64>,
    /// the sample times of the frames
    pub t: Vec<f64>,
    /// w[frame][point]
    pub w: Vec<Vec<f64>>,
    pub w_hat: Vec<Vec<f64>>,
}

/// t_k = k h, k < samples (the last exactly the horizon), and h.
pub fn time_grid(spec: &SimulationSpec) -> (Vec<f64>, f64) {
    let samples = spec.samples;
    let h = spec.horizon / (samples - 1) as f64;
    ((0..samples).map(|k| if k + 1 == samples { spec.horizon } else { k as f64 * h }).collect(), h)
}

/// kappa/2 Delta^2 + m/2 delta^2: a mode's share of error_norm2 (Fig. 1).
pub fn error_energy(kappa: f64, m: f64, delta_q: f64, delta_p: f64) -> f64 {
    0.5 * kappa * delta_q * delta_q + 0.5 * m * delta_p * delta_p
}

/// e(0) = z(0) - zbar(0) over the observer's n modes: (Delta_1, delta_1, ...).
pub fn initial_error(initial: &Initial, n: usize) -> Vec<f64> {
    (0..n).flat_map(|j| [initial.q.value(j) - initial.q_hat.value(j), initial.p.value(j) - initial.p_hat.value(j)]).collect()
}

/// The simulated series from the plant's modal coordinates q, p (all its
/// modes) and the error e = z_N - z_hat of the observer's n modes, held in
/// `errors` as one column of `d` balanced states per sample (the error's 2n
/// first, balanced by `scale`): the error measures, the observer's
/// estimate, the outputs and the deflection field.
#[allow(clippy::too_many_arguments)]
pub fn assemble(lp: &Loop, spec: &SimulationSpec, t: Vec<f64>, errors: &[f64], d: usize, scale: &[f64], q: Arc<Vec<Vec<f64>>>, p: Arc<Vec<Vec<f64>>>) -> Simulation {
    let (plant, modes, n, kappa, m) = (lp.plant, lp.modes, lp.n(), lp.kappa, lp.m);
    let samples = t.len();
    let sensors = plant.sensors();
    let ErrorSeries { error_norm2, lyapunov, mut deflection_error2, mode_error_energy, q_hat, p_hat } =
        ErrorSeries::new(errors, d, scale, &plant.lambda[..n], &q, &p, kappa, m);
    for row in &q[n..] {
        for (d, qk) in deflection_error2.iter_mut().zip(row) {
            *d += qk * qk;
        }
    }
    let output = |coords: &[Vec<f64>], s: usize| -> Vec<f64> {
        let mut y = vec![0.0; samples];
        for (j, qj) in coords.iter().enumerate() {
            let c = plant.c[(j, s)];
            for (yk, qk) in y.iter_mut().zip(qj) {
                *yk += c * qk;
            }
        }
        y
    };
    let y = (0..sensors).map(|s| output(&q, s)).collect();
    let y_hat = (0..sensors).map(|s| output(&q_hat, s)).collect();
    let field = spec.field.as_ref().map(|fs| deflection_field(modes, fs.points, fs.every, &t, &q, &q_hat));
    Simulation { t, error_norm2, lyapunov, mode_error_energy, deflection_error2, q, p, q_hat, p_hat, y, y_hat, field, control: None }
}

/// Theorem 1 without spillover: V(e) never increases (to rounding), or the
/// propagation could not keep it so in double precision.
pub fn lyapunov_holds(s: &Simulation) -> Result<(), InputError> {
    for k in 1..s.lyapunov.len() {
        if s.lyapunov[k] > s.lyapunov[k - 1] * (1.0 + 1e-12) + f64::MIN_POSITIVE {
            return Err(InputError::new(
                "simulation",
                format!(
                    "the propagation cannot keep Theorem 1's V(e) non-increasing (it grows from {:.6e} to {:.6e} at t = {:.4e}) in double precision at this gain and sample spacing; lower observer.gamma or simulation.horizon, or raise simulation.samples",
                    s.lyapunov[k - 1], s.lyapunov[k], s.t[k]
                ),
            ));
        }
    }
    Ok(())
}

/// w = sum_j q_j W_j and w_hat = sum_{j<=N} q_hat_j W_j on `points` x values.
fn deflection_field(
    modes: &[Mode],
    points: usize,
    every: usize,
    t: &[f64],
    q: &[Vec<f64>],
    q_hat: &[Vec<f64>],
) -> DeflectionField {
    let l = modes.first().map_or(1.0, Mode::length);
    let x: Vec<f64> = (0..points).map(|i| l * i as f64 / (points - 1) as f64).collect();
    // W_j(x_i), column-major points x modes
    let shapes: Vec<f64> = modes.iter().take(q.len()).flat_map(|mode| x.iter().map(|&xi| mode.w(xi))).collect();
    let frames: Vec<usize> = (0..t.len()).step_by(every).collect();
    // every frame at once: [w(x_i, t_f)] = [W_j(x_i)] [q_j(t_f)], one product
    let field = |coords: &[Vec<f64>]| -> Vec<Vec<f64>> {
        let frame_coords: Vec<f64> = frames.iter().flat_map(|&k| coords.iter().map(move |c| c[k])).collect();
        let mut w = vec![0.0; points * frames.len()];
        block_product(&shapes[..points * coords.len()], points, &frame_coords, &mut w);
        w.chunks_exact(points).map(<[f64]>::to_vec).collect()
    };
    DeflectionField { x, t: frames.iter().map(|&k| t[k]).collect(), w: field(q), w_hat: field(q_hat) }
}

/// The series of the observer's n modes, from the error e = (Delta_j,
/// delta_j) in balanced coordinates (omega_j Delta_j, delta_j) and the
/// plant's q_j, p_j.
struct ErrorSeries {
    error_norm2: Vec<f64>,
    lyapunov: Vec<f64>,
    /// sum_j Delta_j^2 (the plant's modes beyond n are added by the caller)
    deflection_error2: Vec<f64>,
    mode_error_energy: Vec<Vec<f64>>,
    q_hat: Vec<Vec<f64>>,
    p_hat: Vec<Vec<f64>>,
}

/// Samples per chunk of the pass over the error's columns: a chunk of
/// columns stays in cache while each mode's series is written from it.
const SERIES_CHUNK: usize = 256;

impl ErrorSeries {
    /// `errors` holds one column of `d` balanced states per sample, the
    /// error's 2n first, balanced by `scale`; `lambda` the observer's n
    /// eigenvalues.
    #[allow(clippy::too_many_arguments)]
    fn new(errors: &[f64], d: usize, scale: &[f64], lambda: &[f64], q: &[Vec<f64>], p: &[Vec<f64>], kappa: f64, m: f64) -> ErrorSeries {
        let n = lambda.len();
        let samples = errors.len() / d;
        let mut s = ErrorSeries {
            error_norm2: vec![0.0; samples],
            lyapunov: vec![0.0; samples],
            deflection_error2: vec![0.0; samples],
            mode_error_energy: vec![vec![0.0; samples]; n],
            q_hat: vec![vec![0.0; samples]; n],
            p_hat: vec![vec![0.0; samples]; n],
        };
        for (chunk, columns) in errors.chunks(SERIES_CHUNK * d).enumerate() {
            let range = chunk * SERIES_CHUNK..chunk * SERIES_CHUNK + columns.len() / d;
            for (j, &lambda) in lambda.iter().enumerate() {
                let inverse_omega = 1.0 / scale[2 * j];
                // zipped slices of one length: no bounds checks in the loop
                let totals = s.error_norm2[range.clone()]
                    .iter_mut()
                    .zip(&mut s.lyapunov[range.clone()])
                    .zip(&mut s.deflection_error2[range.clone()]);
                let estimates = s.mode_error_energy[j][range.clone()]
                    .iter_mut()
                    .zip(&mut s.q_hat[j][range.clone()])
                    .zip(&mut s.p_hat[j][range.clone()]);
                let plant = q[j][range.clone()].iter().zip(&p[j][range.clone()]);
                for ((column, (&qk, &pk)), (((norm2, v), deflection), ((energy, qh), ph))) in
                    columns.chunks_exact(d).zip(plant).zip(totals.zip(estimates))
                {
                    let (dq, dp) = (column[2 * j] * inverse_omega, column[2 * j + 1]);
                    let e = error_energy(kappa, m, dq, dp);
                    *energy = e;
                    *norm2 += e;
                    *v += 0.5 * (dp * dp + lambda * dq * dq);
                    *deflection += dq * dq;
                    *qh = qk - dq;
                    *ph = pk - dp;
                }
            }
        }
        s
    }
}
