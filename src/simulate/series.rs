//! Time response of the plant (`Galerkin3`) and of the observer (`observer`),
//! propagated exactly (model.md, "Time propagation").
//!
//! - The plant: every mode is an undamped oscillator q'' + lambda q = b . u(t);
//!   with the inputs' exosystem, a group of modes [q_j, p_j, ..., exosystem]
//!   is a small autonomous system, exact at resonance too.
//! - The error e = z_N - zbar: e' = (A - FC) e - F C_rest z_rest, where
//!   z_rest are the plant modes beyond the observer's N (spillover). Without
//!   spillover e_{k+1} = exp((A - FC) h) e_k. With it, [e; z_rest; exosystem]
//!   is one autonomous linear system (sines come from a rotating exosystem,
//!   steps from a constant state switched on at their time), propagated by
//!   its matrix exponential; a step switching between two samples splits that
//!   interval. Nothing depends on the sample spacing.

use crate::error::InputError;
use crate::model::galerkin::Galerkin;
use crate::numeric::kernel::{block_product, oscillator_scale};
use crate::simulate::propagate::{Exosystem, propagate};
use crate::model::modes::Mode;
use crate::estimate::modal::Modal;
use crate::estimate::observer::{Observer, error_matrix};
use crate::scenario::{Initial, Input, SimulationSpec};
use nalgebra::{DMatrix, DVector};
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

/// Plant modes propagated together (sharing the exosystem): enough for the
/// blocked products to pay, few enough that the block-diagonal work stays small.
const PLANT_GROUP: usize = 8;
/// The plant's modal coordinates q_j(t_k), p_j(t_k): independent of the
/// sensors and the observer, so a change of gains reuses them (shared, not
/// copied, with the simulations that report them).
#[derive(Clone, Debug, PartialEq)]
pub struct PlantResponse {
    pub q: Arc<Vec<Vec<f64>>>,
    pub p: Arc<Vec<Vec<f64>>>,
}

/// The plant `Galerkin3`, mode by mode: [q_j, p_j, exosystem] propagated
/// exactly on the grid of `spec`.
pub fn plant_response(plant: &Galerkin, input: &Input, initial: &Initial, spec: &SimulationSpec) -> PlantResponse {
    let samples = spec.samples;
    let h = spec.horizon / (samples - 1) as f64;
    let exo = Exosystem::new(input);
    let plant_modes = plant.modes();
    let mut q = Vec::with_capacity(plant_modes);
    let mut p = Vec::with_capacity(plant_modes);
    // modes in groups sharing one exosystem: [q_j, p_j, ..., exosystem]
    let groups = plant_modes.div_ceil(PLANT_GROUP);
    for first in (0..plant_modes).step_by(PLANT_GROUP) {
        let group = first..(first + PLANT_GROUP).min(plant_modes);
        let g = 2 * group.len();
        let d = g + exo.dimension;
        let mut mg = DMatrix::zeros(d, d);
        let mut x0 = DVector::zeros(d);
        let mut rotations = Vec::with_capacity(group.len() + exo.rotations.len());
        for (r, j) in group.clone().enumerate() {
            exo.write_mode(&mut mg, 2 * r, plant, j, g);
            x0[2 * r] = initial.q.value(j);
            x0[2 * r + 1] = initial.p.value(j);
            rotations.push((2 * r, plant.lambda[j].sqrt()));
        }
        exo.write(&mut mg, g);
        x0.rows_mut(g, exo.dimension).copy_from_slice(&exo.initial);
        rotations.extend(exo.rotations_at(g));
        let scale = oscillator_scale(&plant.lambda[group.clone()], exo.dimension);
        let states = crate::progress::part(first / PLANT_GROUP, groups, || propagate(&mg, &scale, &rotations, &x0, h, samples, &exo.onsets_at(g), None, None));
        for r in 0..group.len() {
            // times 1/scale as the error's series are read (ErrorSeries), so
            // that equal q and Delta give q_hat = 0 exactly
            let inverse_omega = 1.0 / scale[2 * r];
            q.push(states.row(2 * r).iter().map(|x| x * inverse_omega).collect::<Vec<f64>>());
            p.push(states.row(2 * r + 1).iter().copied().collect::<Vec<f64>>());
        }
    }

    PlantResponse { q: Arc::new(q), p: Arc::new(p) }
}

/// t_k = k h, k < samples (the last exactly the horizon), and h.
pub(crate) fn time_grid(spec: &SimulationSpec) -> (Vec<f64>, f64) {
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

/// Simulates the observer with gain f against the plant `plant` whose first
/// N modes are the observer's model `observer_model` and whose response is
/// `plant_response`, on the time grid of `spec`.
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    plant: &Galerkin,
    plant_response: PlantResponse,
    modes: &[Mode],
    observer_model: &Galerkin,
    observer: &Observer,
    input: &Input,
    initial: &Initial,
    spec: &SimulationSpec,
    kappa: f64,
    m: f64,
) -> Result<Simulation, InputError> {
    let n = observer_model.modes();
    let f = &observer.f;
    let plant_modes = plant.modes();
    let rest = plant_modes - n;
    let samples = spec.samples;
    let (t, h) = time_grid(spec);
    let exo = Exosystem::new(input);

    let PlantResponse { q, p } = plant_response;

    // the error: e' = (A - FC) e, or with spillover [e; z_rest; exosystem]
    let (ne, nr) = (2 * n, 2 * rest);
    let e0 = DVector::from_vec(initial_error(initial, n));
    // the balanced states and their scale, the error's 2n first
    let (errors, scale) = if rest == 0 {
        (error_response(observer_model, observer, &e0, h, samples), oscillator_scale(&plant.lambda[..n], 0))
    } else {
        let dimension = ne + nr + exo.dimension;
        let mut mx = DMatrix::zeros(dimension, dimension);
        mx.view_mut((0, 0), (ne, ne)).copy_from(&error_matrix(observer_model, f));
        for r in 0..rest {
            let j = n + r;
            // -F C_rest: q_i rows of e, q_j columns of z_rest
            for i in 0..n {
                let fc: f64 = f[i].iter().zip(&plant.c[j]).map(|(a, b)| a * b).sum();
                mx[(2 * i, ne + 2 * r)] = -fc;
            }
            exo.write_mode(&mut mx, ne + 2 * r, plant, j, ne + nr);
        }
        exo.write(&mut mx, ne + nr);
        let scale = oscillator_scale(&plant.lambda, exo.dimension);
        let mut rotations: Vec<(usize, f64)> = (0..rest).map(|r| (ne + 2 * r, plant.lambda[n + r].sqrt())).collect();
        rotations.extend(exo.rotations_at(ne + nr));
        // [z_rest; exosystem] is the plant's own response, already known:
        // only the error's rows are propagated
        let exo_states = exo.states(h, samples);
        let known: Vec<&[f64]> =
            (n..plant_modes).flat_map(|j| [q[j].as_slice(), p[j].as_slice()]).chain(exo_states.iter().map(Vec::as_slice)).collect();
        (propagate(&mx, &scale, &rotations, &e0, h, samples, &exo.onsets_at(ne + nr), Some((ne, &known)), None), scale)
    };

    let simulation = assemble(plant, modes, n, spec, t, errors.as_slice(), errors.nrows(), &scale, q, p, kappa, m);
    verify(&simulation, plant, observer, input, initial, n)?;
    Ok(simulation)
}

/// e(t_k) of the error e' = (A - FC) e without spillover, balanced (omega_j
/// Delta_j, delta_j), from e0 (unbalanced) on the grid t_k = k h: the
/// error's own modes give its propagator in closed form, exact for every
/// gain and sample spacing; the matrix exponential where they are too close
/// to parallel (near critical damping). `model` holds (at least) the
/// observer's modes.
pub(crate) fn error_response(model: &Galerkin, observer: &Observer, e0: &DVector<f64>, h: f64, samples: usize) -> DMatrix<f64> {
    let n = observer.f.len();
    let model = model.truncated(n);
    let scale = oscillator_scale(&model.lambda, 0);
    let modal = Modal::new(&observer.spectrum);
    propagate(&error_matrix(&model, &observer.f), &scale, &[], e0, h, samples, &[], None, modal.as_ref())
}

/// The simulated series from the plant's modal coordinates q, p (all its
/// modes) and the error e = z_N - z_hat of the observer's n modes, held in
/// `errors` as one column of `d` balanced states per sample (the error's 2n
/// first, balanced by `scale`): the error measures, the observer's
/// estimate, the outputs and the deflection field.
#[allow(clippy::too_many_arguments)]
pub(crate) fn assemble(
    plant: &Galerkin,
    modes: &[Mode],
    n: usize,
    spec: &SimulationSpec,
    t: Vec<f64>,
    errors: &[f64],
    d: usize,
    scale: &[f64],
    q: Arc<Vec<Vec<f64>>>,
    p: Arc<Vec<Vec<f64>>>,
    kappa: f64,
    m: f64,
) -> Simulation {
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
        for (qj, cj) in coords.iter().zip(&plant.c) {
            let c = cj[s];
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
pub(crate) fn lyapunov_holds(s: &Simulation) -> Result<(), InputError> {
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

/// What the theory guarantees of a simulation, checked before it is
/// reported; where double precision broke it, the scenario is refused.
///
/// - Energy bounds, a priori: a plant mode's balanced norm sqrt(2 E_j) =
///   |(omega_j q_j, p_j)| grows at most by |b_j . u| <= F_j = sum_i |b_ji|
///   |A_i| (dE/dt = p f), so |z_j(t)| <= |z_j(0)| + F_j t. An overflow within
///   these bounds is the propagation's failure, not the physics'.
/// - Without spillover, Theorem 1: V(e) never increases (to rounding).
/// - With it, the error's balanced norm grows at most by the spillover's
///   drive: d|e|/dt <= |X z_rest| (e^T (J - G G^T) e <= 0), so |e(t)| <=
///   |e(0)| + t ||X||_F max |z_rest|.
fn verify(s: &Simulation, plant: &Galerkin, observer: &Observer, input: &Input, initial: &Initial, n: usize) -> Result<(), InputError> {
    let horizon = s.t.last().copied().unwrap_or(0.0);
    let amplitudes: Vec<f64> = input.signals().map(|u| u.amplitude().abs()).collect();
    // per plant mode: |z_j(0)| and F_j
    let growth: Vec<(f64, f64)> = (0..plant.modes())
        .map(|j| {
            let omega = plant.lambda[j].sqrt();
            let start = (omega * initial.q.value(j)).hypot(initial.p.value(j));
            let drive: f64 = plant.b[j].iter().zip(&amplitudes).map(|(b, a)| b.abs() * a).sum();
            (start, drive)
        })
        .collect();
    let bound_at = |t: f64| growth.iter().map(|(z0, f)| z0 + f * t).fold(0.0, f64::max);
    if !s.is_finite() {
        let bound = bound_at(horizon);
        return Err(if bound > 1e300 {
            InputError::new("input", format!("the response exceeds double precision: its modes may reach {bound:.1e} by t = {horizon}; lower the input amplitudes or simulation.horizon"))
        } else {
            InputError::new(
                "simulation.samples",
                format!("the propagation lost its accuracy at this sample spacing (values beyond 1e308 where the response stays below {bound:.1e}); raise simulation.samples or lower simulation.horizon or observer.gamma"),
            )
        });
    }
    let broken = |k: usize, what: String| {
        InputError::new(
            "simulation",
            format!("the propagation cannot keep {what} in double precision at this gain and sample spacing (at t = {:.4e}); lower observer.gamma or simulation.horizon, or raise simulation.samples", s.t[k]),
        )
    };
    if plant.modes() == n {
        return lyapunov_holds(s);
    }
    // X in balanced coordinates: -f_i . c_j omega_i / omega_j, q rows of e by q columns of z_rest
    let omega: Vec<f64> = plant.lambda.iter().map(|l| l.sqrt()).collect();
    let mut x_norm2 = 0.0;
    for i in 0..n {
        for j in n..plant.modes() {
            let fc: f64 = observer.f[i].iter().zip(&plant.c[j]).map(|(a, b)| a * b).sum();
            x_norm2 += (fc * omega[i] / omega[j]).powi(2);
        }
    }
    let rest_at = |t: f64| growth[n..].iter().map(|(z0, f)| (z0 + f * t).powi(2)).sum::<f64>().sqrt();
    let e0 = (2.0 * s.lyapunov[0]).sqrt();
    for (k, (&v, &t)) in s.lyapunov.iter().zip(&s.t).enumerate() {
        let bound = e0 + t * x_norm2.sqrt() * rest_at(t);
        if (2.0 * v).sqrt() > bound * (1.0 + 1e-9) + f64::MIN_POSITIVE {
            return Err(broken(k, format!("the error below the bound of its spillover drive (|e| = {:.3e} > {bound:.3e})", (2.0 * v).sqrt())));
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
