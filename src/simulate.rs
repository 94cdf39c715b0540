//! Time response of the plant (`Galerkin3`) and of the observer (`observer`),
//! propagated exactly (model.md, "Time propagation").
//!
//! - The plant: every mode is an undamped oscillator q'' + lambda q = b . u(t)
//!   with a closed-form solution for zero, sine and step inputs, written with
//!   sinc so that it stays exact at and near resonance.
//! - The error e = z_N - zbar: e' = (A - FC) e - F C_rest z_rest, where
//!   z_rest are the plant modes beyond the observer's N (spillover). Without
//!   spillover e_{k+1} = exp((A - FC) h) e_k. With it, [e; z_rest; exosystem]
//!   is one autonomous linear system (sines come from a rotating exosystem,
//!   steps from a constant state switched on at their time), propagated by
//!   its matrix exponential; a step switching between two samples splits that
//!   interval. Nothing depends on the sample spacing.

use crate::galerkin::Galerkin;
use crate::modes::Mode;
use crate::observer::error_matrix;
use crate::scenario::{Initial, Input, Signal, SimulationSpec};
use nalgebra::{DMatrix, DVector};
use serde::Serialize;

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
    /// the plant's modal coordinates (plant_modes of them)
    pub q: Vec<Vec<f64>>,
    pub p: Vec<Vec<f64>>,
    /// the observer's (N of them)
    pub q_hat: Vec<Vec<f64>>,
    pub p_hat: Vec<Vec<f64>>,
    /// measured outputs y_s = sum_j c_sj q_j over the plant's modes
    pub y: Vec<Vec<f64>>,
    /// the estimate's outputs sum_{j<=N} c_sj q_hat_j
    pub y_hat: Vec<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<DeflectionField>,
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

/// sin(x)/x, exact near 0.
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-4 { 1.0 - x * x / 6.0 } else { x.sin() / x }
}

/// (r(t), r'(t)) for r'' + omega^2 r = u(t), r(0) = r'(0) = 0.
pub fn forced_response(signal: &Signal, omega: f64, t: f64) -> (f64, f64) {
    match *signal {
        Signal::Zero => (0.0, 0.0),
        Signal::Step { amplitude, at } => {
            let tau = t - at.max(0.0);
            if t < at || tau < 0.0 {
                return (0.0, 0.0);
            }
            let half = (0.5 * omega * tau).sin();
            (2.0 * amplitude * half * half / (omega * omega), amplitude * (omega * tau).sin() / omega)
        }
        Signal::Sine { amplitude, omega: nu, phase } => {
            // A sin(nu t + phi) with nu < 0 is -A sin(|nu| t - phi)
            let (a, nu, phi) = if nu < 0.0 { (-amplitude, -nu, -phase) } else { (amplitude, nu, phase) };
            let sum = omega + nu;
            let s = t * sinc(0.5 * (omega - nu) * t) / sum;
            let (sh, ch) = (0.5 * sum * t).sin_cos();
            let (sp, cp) = phi.sin_cos();
            let r = a * (sp * sh * s + cp * (-ch * s + (omega * t).sin() / (omega * sum)));
            let dr = a * (nu * cp * sh * s + sp * (omega * ch * s + (nu * t).sin() / sum));
            (r, dr)
        }
    }
}

/// The plant's (q_j(t), p_j(t)) for mode j from its initial state.
fn plant_mode(lambda: f64, b: &[f64], input: &Input, q0: f64, p0: f64, t: f64) -> (f64, f64) {
    let omega = lambda.sqrt();
    let (s, c) = (omega * t).sin_cos();
    let mut q = q0 * c + p0 * s / omega;
    let mut p = -q0 * omega * s + p0 * c;
    for (signal, &bi) in input.signals().zip(b) {
        if bi != 0.0 {
            let (r, dr) = forced_response(signal, omega, t);
            q += bi * r;
            p += bi * dr;
        }
    }
    (q, p)
}

/// The exosystem of the inputs: two states per sine (A sin(nu t + phi),
/// A cos(nu t + phi)), one per step; `input_rows[i]` is the exosystem state
/// that equals u_i.
struct Exosystem {
    dimension: usize,
    input_state: Vec<Option<usize>>,
    /// (state, onset time, amplitude) of each step
    steps: Vec<(usize, f64, f64)>,
    /// rotations (sin state, omega)
    rotations: Vec<(usize, f64)>,
    initial: Vec<f64>,
}

impl Exosystem {
    fn new(input: &Input) -> Exosystem {
        let mut exo = Exosystem { dimension: 0, input_state: Vec::new(), steps: Vec::new(), rotations: Vec::new(), initial: Vec::new() };
        for signal in input.signals() {
            match *signal {
                Signal::Zero => exo.input_state.push(None),
                Signal::Sine { amplitude, omega, phase } => {
                    exo.input_state.push(Some(exo.dimension));
                    exo.rotations.push((exo.dimension, omega));
                    exo.initial.push(amplitude * phase.sin());
                    exo.initial.push(amplitude * phase.cos());
                    exo.dimension += 2;
                }
                Signal::Step { amplitude, at } => {
                    exo.input_state.push(Some(exo.dimension));
                    exo.steps.push((exo.dimension, at, amplitude));
                    exo.initial.push(if at <= 0.0 { amplitude } else { 0.0 });
                    exo.dimension += 1;
                }
            }
        }
        exo
    }
}

/// Simulates the plant of `plant` (its first N modes are the observer's
/// model `observer_model`) and the observer with gain f on the time grid of
/// `spec`.
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    plant: &Galerkin,
    modes: &[Mode],
    observer_modes: usize,
    f: &[Vec<f64>],
    input: &Input,
    initial: &Initial,
    spec: &SimulationSpec,
    kappa: f64,
    m: f64,
) -> Simulation {
    let n = observer_modes;
    let plant_modes = plant.modes();
    let rest = plant_modes - n;
    let sensors = plant.sensors();
    let samples = spec.samples;
    let h = spec.horizon / (samples - 1) as f64;
    let t: Vec<f64> = (0..samples).map(|k| if k + 1 == samples { spec.horizon } else { k as f64 * h }).collect();

    // the plant, mode by mode, in closed form
    let mut q = vec![vec![0.0; samples]; plant_modes];
    let mut p = vec![vec![0.0; samples]; plant_modes];
    for j in 0..plant_modes {
        let (q0, p0) = (initial.q.value(j), initial.p.value(j));
        for (k, &tk) in t.iter().enumerate() {
            let (qj, pj) = plant_mode(plant.lambda[j], &plant.b[j], input, q0, p0, tk);
            q[j][k] = qj;
            p[j][k] = pj;
        }
    }

    // the error, exactly
    let observer_model = Galerkin {
        lambda: plant.lambda[..n].to_vec(),
        b: plant.b[..n].to_vec(),
        c: plant.c[..n].to_vec(),
    };
    let mut e0 = Vec::with_capacity(2 * n);
    for j in 0..n {
        e0.push(initial.q.value(j) - initial.q_hat.value(j));
        e0.push(initial.p.value(j) - initial.p_hat.value(j));
    }
    let errors = if rest == 0 {
        propagate_autonomous(&error_matrix(&observer_model, f), &e0, h, samples)
    } else {
        propagate_spillover(plant, n, f, input, initial, &e0, &t)
    };

    let mut error_norm2 = vec![0.0; samples];
    let mut lyapunov = vec![0.0; samples];
    let mut deflection_error2 = vec![0.0; samples];
    let mut mode_error_energy = vec![vec![0.0; samples]; n];
    let mut q_hat = vec![vec![0.0; samples]; n];
    let mut p_hat = vec![vec![0.0; samples]; n];
    for (k, e) in errors.iter().enumerate() {
        for j in 0..n {
            let (delta_q, delta_p) = (e[2 * j], e[2 * j + 1]);
            let energy = 0.5 * kappa * delta_q * delta_q + 0.5 * m * delta_p * delta_p;
            mode_error_energy[j][k] = energy;
            error_norm2[k] += energy;
            lyapunov[k] += 0.5 * (delta_p * delta_p + plant.lambda[j] * delta_q * delta_q);
            deflection_error2[k] += delta_q * delta_q;
            q_hat[j][k] = q[j][k] - delta_q;
            p_hat[j][k] = p[j][k] - delta_p;
        }
        for row in &q[n..] {
            deflection_error2[k] += row[k] * row[k];
        }
    }
    let mut y = vec![vec![0.0; samples]; sensors];
    let mut y_hat = vec![vec![0.0; samples]; sensors];
    for s in 0..sensors {
        for k in 0..samples {
            y[s][k] = (0..plant_modes).map(|j| plant.c[j][s] * q[j][k]).sum();
            y_hat[s][k] = (0..n).map(|j| plant.c[j][s] * q_hat[j][k]).sum();
        }
    }
    let field = spec.field.as_ref().map(|fs| deflection_field(modes, fs.points, fs.every, &t, &q, &q_hat));
    Simulation { t, error_norm2, lyapunov, mode_error_energy, deflection_error2, q, p, q_hat, p_hat, y, y_hat, field }
}

/// e_k = exp(E h)^k e_0.
fn propagate_autonomous(error_matrix: &DMatrix<f64>, e0: &[f64], h: f64, samples: usize) -> Vec<Vec<f64>> {
    let step = (error_matrix * h).exp();
    let mut e = DVector::from_column_slice(e0);
    let mut next = e.clone();
    let mut out = Vec::with_capacity(samples);
    out.push(e0.to_vec());
    for _ in 1..samples {
        next.gemv(1.0, &step, &e, 0.0);
        std::mem::swap(&mut e, &mut next);
        out.push(e.as_slice().to_vec());
    }
    out
}

/// The error with spillover: X = [e; z_rest; exosystem] propagated by
/// exp(M h), M = [[A - FC, -F C_rest, 0], [0, A_rest, B_rest U], [0, 0, S]].
fn propagate_spillover(
    plant: &Galerkin,
    n: usize,
    f: &[Vec<f64>],
    input: &Input,
    initial: &Initial,
    e0: &[f64],
    t: &[f64],
) -> Vec<Vec<f64>> {
    let plant_modes = plant.modes();
    let rest = plant_modes - n;
    let exo = Exosystem::new(input);
    let (ne, nr) = (2 * n, 2 * rest);
    let dimension = ne + nr + exo.dimension;
    let observer_model = Galerkin { lambda: plant.lambda[..n].to_vec(), b: plant.b[..n].to_vec(), c: plant.c[..n].to_vec() };
    let mut m = DMatrix::zeros(dimension, dimension);
    m.view_mut((0, 0), (ne, ne)).copy_from(&error_matrix(&observer_model, f));
    for r in 0..rest {
        let j = n + r;
        // -F C_rest: q_i rows of e, q_j columns of z_rest
        for i in 0..n {
            let fc: f64 = f[i].iter().zip(&plant.c[j]).map(|(a, b)| a * b).sum();
            m[(2 * i, ne + 2 * r)] = -fc;
        }
        m[(ne + 2 * r, ne + 2 * r + 1)] = 1.0;
        m[(ne + 2 * r + 1, ne + 2 * r)] = -plant.lambda[j];
        for (i, state) in exo.input_state.iter().enumerate() {
            if let Some(state) = state {
                m[(ne + 2 * r + 1, ne + nr + state)] += plant.b[j][i];
            }
        }
    }
    for &(state, omega) in &exo.rotations {
        let (s, c) = (ne + nr + state, ne + nr + state + 1);
        m[(s, c)] = omega;
        m[(c, s)] = -omega;
    }
    let mut x = DVector::zeros(dimension);
    x.rows_mut(0, ne).copy_from_slice(e0);
    for r in 0..rest {
        x[ne + 2 * r] = initial.q.value(n + r);
        x[ne + 2 * r + 1] = initial.p.value(n + r);
    }
    for (i, v) in exo.initial.iter().enumerate() {
        x[ne + nr + i] = *v;
    }
    let h = if t.len() > 1 { t[1] - t[0] } else { 0.0 };
    let step = (&m * h).exp();
    let mut out = Vec::with_capacity(t.len());
    out.push(x.rows(0, ne).iter().copied().collect());
    let mut next = x.clone();
    for k in 1..t.len() {
        let (t0, t1) = (t[k - 1], t[k]);
        let mut onsets: Vec<(f64, usize, f64)> =
            exo.steps.iter().filter(|(_, at, _)| *at > t0 && *at <= t1).map(|&(s, at, a)| (at, s, a)).collect();
        if onsets.is_empty() && (t1 - t0 - h).abs() <= 1e-12 * t1.abs().max(h) {
            next.gemv(1.0, &step, &x, 0.0);
            std::mem::swap(&mut x, &mut next);
        } else {
            onsets.sort_by(|a, b| a.0.total_cmp(&b.0));
            let mut now = t0;
            for (at, state, amplitude) in onsets {
                x = (&m * (at - now)).exp() * &x;
                x[ne + nr + state] = amplitude;
                now = at;
            }
            x = (&m * (t1 - now)).exp() * &x;
        }
        out.push(x.rows(0, ne).iter().copied().collect());
    }
    out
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
    let shapes: Vec<Vec<f64>> = modes.iter().take(q.len()).map(|mode| x.iter().map(|&xi| mode.w(xi)).collect()).collect();
    let frames: Vec<usize> = (0..t.len()).step_by(every).collect();
    let sum = |coords: &[Vec<f64>], k: usize| -> Vec<f64> {
        (0..points).map(|i| coords.iter().zip(&shapes).map(|(c, w)| c[k] * w[i]).sum()).collect()
    };
    DeflectionField {
        x,
        t: frames.iter().map(|&k| t[k]).collect(),
        w: frames.iter().map(|&k| sum(q, k)).collect(),
        w_hat: frames.iter().map(|&k| sum(q_hat, k)).collect(),
    }
}
