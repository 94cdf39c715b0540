//! The simulated series (contract.md `simulation`) assembled from the
//! propagated states: the error measures of Figs. 1-3 and Theorem 1's V(e),
//! the observer's estimate, the outputs, the deflection field, and what
//! Theorem 1 guarantees of them.

use crate::error::InputError;
use crate::model::modes::Mode;
use crate::numeric::kernel::{block_product, finite};
use crate::scenario::{Initial, SimulationSpec};
use crate::simulate::{Filling, Loop, Rows};
use nalgebra::DMatrix;
use serde::Serialize;
use std::ops::Range;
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
    pub mode_error_energy: Rows,
    /// ||w - w_hat||^2 in the H-norm's position part, rho int (w - w_hat)^2 +
    /// m (w - w_hat)(l0)^2 = sum_{j<=N} Delta_j^2 + sum_{j>N} q_j^2
    pub deflection_error2: Vec<f64>,
    /// the plant's modal coordinates (plant_modes of them), shared with the
    /// plant response they come from
    pub q: Arc<Rows>,
    pub p: Arc<Rows>,
    /// the observer's (N of them)
    pub q_hat: Rows,
    pub p_hat: Rows,
    /// measured outputs y_s = sum_j c_sj q_j over the plant's modes
    pub y: Rows,
    /// the estimate's outputs sum_{j<=N} c_sj q_hat_j
    pub y_hat: Rows,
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
    pub u: Rows,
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
        let all = |rows: &Rows| finite(rows.as_slice());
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
    pub w: Rows,
    pub w_hat: Rows,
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
/// `errors` as one column per balanced state (samples x 2n, balanced by
/// `scale`): [`ErrorSeries::of_columns`], then [`finish`].
pub fn assemble(lp: &Loop, spec: &SimulationSpec, t: Vec<f64>, errors: &DMatrix<f64>, scale: &[f64], q: Arc<Rows>, p: Arc<Rows>) -> (Simulation, bool) {
    finish(ErrorSeries::of_columns(lp, scale, errors, q, p), spec, t)
}

/// The simulation of the error's series (every sample extended): the
/// error measures, the observer's estimate, the outputs and the deflection
/// field; and whether every series it built (all but t, q and p) is
/// finite, checked as they were built.
pub fn finish(series: ErrorSeries, spec: &SimulationSpec, t: Vec<f64>) -> (Simulation, bool) {
    let ErrorSeries { lp, q, p, error_norm2, lyapunov, mut deflection_error2, mode_error_energy, q_hat, p_hat, mut y, y_hat, finite: built, done, .. } = series;
    debug_assert_eq!(done, t.len());
    let (mode_error_energy, q_hat, p_hat) = (mode_error_energy.rows(), q_hat.rows(), p_hat.rows());
    let (plant, modes, n) = (lp.plant, lp.modes, lp.n());
    // the plant's modes beyond the observer's
    for (j, row) in q.iter().enumerate().skip(n) {
        for (d, qk) in deflection_error2.iter_mut().zip(row) {
            *d += qk * qk;
        }
        for (s, ys) in y.iter_mut().enumerate() {
            let c = plant.c[(j, s)];
            for (yk, qk) in ys.iter_mut().zip(row) {
                *yk += c * qk;
            }
        }
    }
    let field = spec.field.as_ref().map(|fs| deflection_field(modes, fs.points, fs.every, &t, &q, &q_hat));
    let all_finite = built
        && (n == q.len() || (finite(&deflection_error2) && finite(y.as_slice())))
        && field.as_ref().is_none_or(|f| finite(f.w.as_slice()) && finite(f.w_hat.as_slice()));
    (Simulation { t, error_norm2, lyapunov, mode_error_energy, deflection_error2, q, p, q_hat, p_hat, y, y_hat, field, control: None }, all_finite)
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
                    s.lyapunov[k - 1],
                    s.lyapunov[k],
                    s.t[k]
                ),
            ));
        }
    }
    Ok(())
}

/// w = sum_j q_j W_j and w_hat = sum_{j<=N} q_hat_j W_j on `points` x values.
fn deflection_field(modes: &[Mode], points: usize, every: usize, t: &[f64], q: &Rows, q_hat: &Rows) -> DeflectionField {
    let l = modes.first().map_or(1.0, Mode::length);
    let x: Vec<f64> = (0..points).map(|i| l * i as f64 / (points - 1) as f64).collect();
    // W_j(x_i), column-major points x modes
    let shapes: Vec<f64> = modes.iter().take(q.len()).flat_map(|mode| x.iter().map(|&xi| mode.w(xi))).collect();
    let frames: Vec<usize> = (0..t.len()).step_by(every).collect();
    // every frame at once: [w(x_i, t_f)] = [W_j(x_i)] [q_j(t_f)], one product
    let field = |coords: &Rows| -> Rows {
        let frame_coords: Vec<f64> = frames.iter().flat_map(|&k| coords.iter().map(move |c| c[k])).collect();
        let mut w = vec![0.0; points * frames.len()];
        block_product(&shapes[..points * coords.len()], points, &frame_coords, &mut w);
        Rows::from_values(w, points)
    };
    DeflectionField { x, t: frames.iter().map(|&k| t[k]).collect(), w: field(q), w_hat: field(q_hat) }
}

/// The series of the observer's n modes, from the error e = (Delta_j,
/// delta_j) in balanced coordinates (omega_j Delta_j, delta_j) and the
/// plant's q_j, p_j, built chunk by chunk of samples in order
/// ([`ErrorSeries::extend`]: from a whole matrix, or from a propagation's
/// chunks while they are in cache), each written in place (the per-mode
/// ones without being zeroed first), then made a [`Simulation`] by
/// [`finish`].
pub struct ErrorSeries<'a> {
    lp: &'a Loop<'a>,
    scale: &'a [f64],
    q: Arc<Rows>,
    p: Arc<Rows>,
    error_norm2: Vec<f64>,
    lyapunov: Vec<f64>,
    /// sum_j Delta_j^2 (the plant's modes beyond n are added by `finish`)
    deflection_error2: Vec<f64>,
    mode_error_energy: Filling,
    q_hat: Filling,
    p_hat: Filling,
    /// per sensor, sum_{j<n} c_sj q_j (the plant's modes beyond n are added
    /// by `finish`), and y_hat = sum_{j<n} c_sj q_hat_j
    y: Rows,
    y_hat: Rows,
    /// every value above is finite (y: its sum over the first n modes)
    finite: bool,
    /// the samples written so far (the totals and outputs are zero beyond
    /// them, the per-mode rows end there)
    done: usize,
}

/// Samples per chunk of [`ErrorSeries::extend`]: the chunk's totals and
/// outputs stay in cache while every mode adds its share.
const SERIES_CHUNK: usize = 1024;

impl<'a> ErrorSeries<'a> {
    /// No samples yet, room for `samples`: the error balanced by `scale`
    /// (2n), the plant's q, p (all its modes, every sample).
    pub fn new(lp: &'a Loop<'a>, scale: &'a [f64], samples: usize, q: Arc<Rows>, p: Arc<Rows>) -> ErrorSeries<'a> {
        let (n, sensors) = (lp.n(), lp.plant.sensors());
        ErrorSeries {
            lp,
            scale,
            q,
            p,
            error_norm2: vec![0.0; samples],
            lyapunov: vec![0.0; samples],
            deflection_error2: vec![0.0; samples],
            mode_error_energy: Filling::new(n, samples),
            q_hat: Filling::new(n, samples),
            p_hat: Filling::new(n, samples),
            y: Rows::zeros(sensors, samples),
            y_hat: Rows::zeros(sensors, samples),
            finite: true,
            done: 0,
        }
    }

    /// The series of a whole error matrix (one column per balanced state,
    /// samples x 2n).
    pub fn of_columns(lp: &'a Loop<'a>, scale: &'a [f64], errors: &DMatrix<f64>, q: Arc<Rows>, p: Arc<Rows>) -> ErrorSeries<'a> {
        let samples = errors.nrows();
        debug_assert_eq!(errors.ncols(), 2 * lp.n());
        let mut s = ErrorSeries::new(lp, scale, samples, q, p);
        s.extend(0..samples, errors.as_slice(), samples, 0);
        s
    }

    /// Extends every series by the samples `range` (the next ones), state
    /// i's error at `rows[i * stride + offset..][..range.len()]`: chunk by
    /// chunk of SERIES_CHUNK, each mode's loops over contiguous samples (so
    /// that they vectorise), its series written in place, its shares of the
    /// totals and outputs added (from zero) in the order of the modes, each
    /// chunk checked finite while in cache.
    pub fn extend(&mut self, range: Range<usize>, rows: &[f64], stride: usize, offset: usize) {
        debug_assert_eq!(range.start, self.done);
        let (plant, kappa, m) = (self.lp.plant, self.lp.kappa, self.lp.m);
        let (lambda, c) = (&plant.lambda[..self.lp.n()], &plant.c);
        for start in range.clone().step_by(SERIES_CHUNK) {
            let samples = start..range.end.min(start + SERIES_CHUNK);
            let column = |i: usize| &rows[i * stride + offset + start - range.start..][..samples.len()];
            let (norm2, v, deflection) =
                (&mut self.error_norm2[samples.clone()], &mut self.lyapunov[samples.clone()], &mut self.deflection_error2[samples.clone()]);
            for (j, &lambda) in lambda.iter().enumerate() {
                let (dq, dp) = (column(2 * j), column(2 * j + 1));
                let (qj, pj) = (&self.q[j][samples.clone()], &self.p[j][samples.clone()]);
                let mode = ErrorMode { inverse_omega: 1.0 / self.scale[2 * j], lambda, kappa, m };
                mode.series(j, dq, dp, qj, pj, [&mut self.mode_error_energy, &mut self.q_hat, &mut self.p_hat], [norm2, v, deflection]);
                let (energy, q_hat, p_hat) =
                    (&self.mode_error_energy.written(j)[samples.clone()], &self.q_hat.written(j)[samples.clone()], &self.p_hat.written(j)[samples.clone()]);
                for (sensor, (y, y_hat)) in self.y.iter_mut().zip(self.y_hat.iter_mut()).enumerate() {
                    let c = c[(j, sensor)];
                    add_scaled(&mut y[samples.clone()], c, qj);
                    add_scaled(&mut y_hat[samples.clone()], c, q_hat);
                }
                self.finite &= finite(energy) && finite(q_hat) && finite(p_hat);
            }
            self.finite &=
                finite(&self.error_norm2[samples.clone()]) && finite(&self.lyapunov[samples.clone()]) && finite(&self.deflection_error2[samples.clone()]);
            for (y, y_hat) in self.y.iter().zip(self.y_hat.iter()) {
                self.finite &= finite(&y[samples.clone()]) && finite(&y_hat[samples.clone()]);
            }
        }
        self.done = range.end;
    }
}

/// y += c x elementwise (from zero, the sums of the outputs in the order of
/// the modes).
fn add_scaled(y: &mut [f64], c: f64, x: &[f64]) {
    for (y, x) in y.iter_mut().zip(x) {
        *y += c * x;
    }
}

/// One observer mode's constants in [`ErrorSeries::new`].
struct ErrorMode {
    inverse_omega: f64,
    lambda: f64,
    kappa: f64,
    m: f64,
}

impl ErrorMode {
    /// Mode `j`'s next chunk of samples (slices as arguments, so that the
    /// passes vectorise without checks of overlap): from the balanced error
    /// (omega Delta, delta) and the plant's q, p, the mode's error energy
    /// and estimate (q_hat, p_hat) appended to its rows of `out`, its
    /// shares added to the totals (error_norm2, V, the deflection error),
    /// each value the expression of the series' definition.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn series(&self, j: usize, dq: &[f64], dp: &[f64], q: &[f64], p: &[f64], out: [&mut Filling; 3], totals: [&mut [f64]; 3]) {
        let [energy, q_hat, p_hat] = out;
        let [norm2, v, deflection] = totals;
        let (n, io) = (dq.len(), self.inverse_omega);
        let (dp, q, p, norm2, v, deflection) = (&dp[..n], &q[..n], &p[..n], &mut norm2[..n], &mut v[..n], &mut deflection[..n]);
        Filling::extend_each([energy, q_hat, p_hat], j, n, |k| {
            let (dq, dp) = (dq[k] * io, dp[k]);
            let e = error_energy(self.kappa, self.m, dq, dp);
            norm2[k] += e;
            v[k] += 0.5 * (dp * dp + self.lambda * dq * dq);
            deflection[k] += dq * dq;
            [e, q[k] - dq, p[k] - dp]
        });
    }
}
