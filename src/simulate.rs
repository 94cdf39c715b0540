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

use crate::galerkin::Galerkin;
use crate::kernel::{block_product, multiply_columns, oscillator_scale};
use crate::modes::Mode;
use crate::modal::Modal;
use crate::observer::{Observer, error_matrix};
use crate::scenario::{Initial, Input, Signal, SimulationSpec};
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

/// The exosystem of the inputs: two states per sine (A sin(nu t + phi),
/// A cos(nu t + phi)), one per step (0 before its onset, A after);
/// `input_state[i]` is the state that equals u_i (None for a zero input).
struct Exosystem {
    dimension: usize,
    input_state: Vec<Option<usize>>,
    onsets: Vec<Onset>,
    /// (sin state, omega) of each rotation
    rotations: Vec<(usize, f64)>,
    initial: Vec<f64>,
}

/// A state set to `amplitude` at time `at` (a step input switching on).
#[derive(Clone, Copy, Debug)]
struct Onset {
    at: f64,
    state: usize,
    amplitude: f64,
}

impl Exosystem {
    fn new(input: &Input) -> Exosystem {
        let mut exo = Exosystem { dimension: 0, input_state: Vec::new(), onsets: Vec::new(), rotations: Vec::new(), initial: Vec::new() };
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
                    exo.onsets.push(Onset { at, state: exo.dimension, amplitude });
                    exo.initial.push(if at <= 0.0 { amplitude } else { 0.0 });
                    exo.dimension += 1;
                }
            }
        }
        exo
    }

    /// Writes s' = S s into m at rows/columns offset..offset + dimension.
    fn write(&self, m: &mut DMatrix<f64>, offset: usize) {
        for &(state, omega) in &self.rotations {
            let (s, c) = (offset + state, offset + state + 1);
            m[(s, c)] = omega;
            m[(c, s)] = -omega;
        }
    }

    /// Writes mode j of `plant` as the oscillator [q, p]' = [[0, 1], [-lambda,
    /// 0]] [q, p] plus [0, b_j . u] at rows/columns row, row + 1 of m, its
    /// inputs read from the exosystem at `offset`.
    fn write_mode(&self, m: &mut DMatrix<f64>, row: usize, plant: &Galerkin, j: usize, offset: usize) {
        m[(row, row + 1)] = 1.0;
        m[(row + 1, row)] = -plant.lambda[j];
        for (i, state) in self.input_state.iter().enumerate() {
            if let Some(state) = state {
                m[(row + 1, offset + state)] += plant.b[j][i];
            }
        }
    }

    /// The rotation blocks (first state, omega) moved by `offset`.
    fn rotations_at(&self, offset: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.rotations.iter().map(move |&(state, omega)| (state + offset, omega))
    }

    /// The exosystem's state at t_k = k h, k < samples, in closed form (one
    /// series per state): A sin(nu t + phi), A cos(nu t + phi) per sine (its
    /// initial state rotated); a step's amplitude from the first sample at
    /// or after its onset, as [`propagate`] switches it on.
    fn states(&self, h: f64, samples: usize) -> Vec<Vec<f64>> {
        let mut s: Vec<Vec<f64>> = self.initial.iter().map(|&x0| vec![x0; samples]).collect();
        for &(state, omega) in &self.rotations {
            // the initial (A sin phi, A cos phi) rotated by nu t
            let (s0, c0) = (self.initial[state], self.initial[state + 1]);
            let (sines, cosines) = s[state..state + 2].split_at_mut(1);
            for (k, (sine, cosine)) in sines[0].iter_mut().zip(cosines[0].iter_mut()).enumerate() {
                let (sin, cos) = (omega * (k as f64 * h)).sin_cos();
                *sine = s0 * cos + c0 * sin;
                *cosine = c0 * cos - s0 * sin;
            }
        }
        let last = (samples - 1) as f64 * h;
        for o in self.onsets.iter().filter(|o| o.at > 0.0 && o.at <= last) {
            let first = ((o.at / h).ceil() as usize).clamp(1, samples - 1);
            s[o.state][first..].fill(o.amplitude);
        }
        s
    }

    /// The onsets with their states moved by `offset`.
    fn onsets_at(&self, offset: usize) -> Vec<Onset> {
        self.onsets.iter().map(|o| Onset { state: o.state + offset, ..*o }).collect()
    }
}

/// Plant modes propagated together (sharing the exosystem): enough for the
/// blocked products to pay, few enough that the block-diagonal work stays small.
const PLANT_GROUP: usize = 8;
/// Samples per block of the blocked propagation (a power of two).
const BLOCK: usize = 32;

/// x' = M x on t_k = k h, k < samples, exactly: column k of the result is
/// x(t_k) in balanced coordinates, scale_i x_i (omega_j q_j beside p_j),
/// where an oscillator block is a rotation of norm omega_j instead of a
/// matrix of norm lambda_j, so exp(M h) keeps full accuracy for high modes;
/// the caller divides by the scale as it reads the states. Between onsets,
/// from x_{k-1}: the next 1, 2, 4, ... samples as exp(M 2^i h) times as many
/// before them, then BLOCK samples at a time, x_{k..k+B} = exp(M B h)
/// x_{k-B..k} (one matrix product each, few roundings per sample); an
/// interval holding onsets is split at them.
///
/// `rotations` lists the diagonal 2 x 2 blocks (first index, omega) of a
/// block upper triangular M that are free oscillators, [[0, omega],
/// [-omega, 0]] once balanced: their block of exp(M t) is set to the exact
/// rotation, so that a free mode keeps its energy to rounding over any
/// number of steps.
///
/// `known` = (r, rows): the states from row r on are already known at every
/// sample (one unbalanced series per state), as for a block upper
/// triangular M whose lower block is the plant's cached response: only the
/// first r rows are propagated, each product taking the first r rows of
/// exp(M t) times the whole state, and x0 holds those r rows' initial state
/// (all d rows without `known`).
#[allow(clippy::too_many_arguments)]
fn propagate(
    m: &DMatrix<f64>,
    scale: &[f64],
    rotations: &[(usize, f64)],
    x0: &DVector<f64>,
    h: f64,
    samples: usize,
    onsets: &[Onset],
    known: Option<(usize, &[&[f64]])>,
    exact: Option<&Modal>,
) -> DMatrix<f64> {
    let d = m.nrows();
    let m = DMatrix::from_fn(d, d, |i, j| m[(i, j)] * scale[i] / scale[j]);
    let m = &m;
    let onsets: Vec<Onset> = onsets.iter().map(|o| Onset { amplitude: o.amplitude * scale[o.state], ..*o }).collect();
    let mut out = DMatrix::zeros(d, samples);
    let computed = match known {
        Some((first, rows)) => {
            for (i, row) in rows.iter().enumerate() {
                let (state, s) = (first + i, scale[first + i]);
                for (column, &x) in out.as_mut_slice().chunks_exact_mut(d).zip(row.iter()) {
                    column[state] = x * s;
                }
            }
            first
        }
        None => d,
    };
    debug_assert_eq!(x0.len(), computed);
    out.view_mut((0, 0), (computed, 1)).copy_from(&x0.component_mul(&DVector::from_column_slice(&scale[..computed])));
    if samples >= 2 {
        propagate_balanced(m, rotations, &mut out, computed, h, &onsets, exact);
    }
    out
}

/// [`propagate`] once the coordinates are balanced: column 0 of `out` holds
/// x0, and rows from `computed` on hold the known states.
fn propagate_balanced(m: &DMatrix<f64>, rotations: &[(usize, f64)], out: &mut DMatrix<f64>, computed: usize, h: f64, onsets: &[Onset], exact: Option<&Modal>) {
    let samples = out.ncols();
    let d = out.nrows();
    let exact_rotations = |mut e: DMatrix<f64>, t: f64| -> DMatrix<f64> {
        for &(i, omega) in rotations {
            let (sin, cos) = (omega * t).sin_cos();
            e[(i, i)] = cos;
            e[(i, i + 1)] = sin;
            e[(i + 1, i)] = -sin;
            e[(i + 1, i + 1)] = cos;
        }
        e
    };
    let exp = |t: f64| match exact {
        Some(modal) => modal.propagator(t),
        None => exact_rotations(crate::expm::expm(&(m * t)), t),
    };
    // exp(M 2^i h), i = 0..=log2(BLOCK), by squaring (or directly in closed
    // form), when there are blocks
    let mut powers = vec![exp(h)];
    if samples > 2 * BLOCK {
        for i in 1..=BLOCK.trailing_zeros() {
            let t = (1usize << i) as f64 * h;
            if exact.is_some() {
                powers.push(exp(t));
                continue;
            }
            let previous = &powers[powers.len() - 1];
            let mut square = DMatrix::zeros(d, d);
            multiply_columns(previous, previous.as_slice(), square.as_mut_slice());
            powers.push(exact_rotations(square, t));
        }
    }
    let doubling = powers.len() > 1;
    // the rows that are propagated, and a scratch block of them when the
    // rest is known
    let partial = computed < d;
    let top_powers: Vec<DMatrix<f64>> = if partial { powers.iter().map(|p| p.rows(0, computed).clone_owned()).collect() } else { Vec::new() };
    let mut scratch = vec![0.0; if partial { computed * BLOCK } else { 0 }];
    let last = (samples - 1) as f64 * h;
    // the sample k whose interval (t_{k-1}, t_k] holds each onset
    let mut split: Vec<(usize, Onset)> = onsets
        .iter()
        .filter(|o| o.at > 0.0 && o.at <= last)
        .map(|o| (((o.at / h).ceil() as usize).clamp(1, samples - 1), *o))
        .collect();
    split.sort_by(|a, b| a.1.at.total_cmp(&b.1.at));
    let mut k = 1;
    let mut next_split = 0;
    while k < samples {
        let segment_end = split.get(next_split).map_or(samples, |s| s.0);
        // regular samples k..segment_end from x_{k-1}: with `known` samples
        // since x_{k-1}, the next `level` = min(known, BLOCK) (a power of two)
        // are exp(M level h) times the `level` before them, one product each
        // (x_k from x_{k-1}, then x_{k+1..k+3} from x_{k-1..k+1}, ...); no
        // sample is more than log2(BLOCK) + (its blocks) products from x_{k-1}
        let mut c = k;
        while c < segment_end {
            let known = c + 1 - k;
            let level = if doubling { known.min(BLOCK) } else { 1 };
            let width = level.min(segment_end - c);
            let (head, tail) = out.as_mut_slice().split_at_mut(c * d);
            let source = &head[(c - level) * d..(c - level + width) * d];
            let power = level.trailing_zeros() as usize;
            if partial {
                let block = &mut scratch[..computed * width];
                multiply_columns(&top_powers[power], source, block);
                for (column, part) in tail.chunks_exact_mut(d).zip(block.chunks_exact(computed)) {
                    column[..computed].copy_from_slice(part);
                }
            } else {
                multiply_columns(&powers[power], source, &mut tail[..width * d]);
            }
            c += width;
        }
        if segment_end == samples {
            break;
        }
        // the split sample: through each onset in its interval
        let mut x: DVector<f64> = out.column(segment_end - 1).clone_owned();
        let mut now = (segment_end - 1) as f64 * h;
        while next_split < split.len() && split[next_split].0 == segment_end {
            let onset = split[next_split].1;
            x = exp(onset.at - now) * x;
            x[onset.state] = onset.amplitude;
            now = onset.at;
            next_split += 1;
        }
        x = exp(segment_end as f64 * h - now) * x;
        out.view_mut((0, segment_end), (computed, 1)).copy_from(&x.rows(0, computed));
        k = segment_end + 1;
    }
}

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
        let states = propagate(&mg, &scale, &rotations, &x0, h, samples, &exo.onsets_at(g), None, None);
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
) -> Simulation {
    let n = observer_model.modes();
    let f = &observer.f;
    let plant_modes = plant.modes();
    let rest = plant_modes - n;
    let sensors = plant.sensors();
    let samples = spec.samples;
    let h = spec.horizon / (samples - 1) as f64;
    let t: Vec<f64> = (0..samples).map(|k| if k + 1 == samples { spec.horizon } else { k as f64 * h }).collect();
    let exo = Exosystem::new(input);

    let PlantResponse { q, p } = plant_response;

    // the error: e' = (A - FC) e, or with spillover [e; z_rest; exosystem]
    let (ne, nr) = (2 * n, 2 * rest);
    let e0 = DVector::from_vec(initial_error(initial, n));
    // the balanced states and their scale, the error's 2n first
    let (errors, scale) = if rest == 0 {
        let scale = oscillator_scale(&plant.lambda[..n], 0);
        // the error's own modes give its propagator in closed form, exact
        // for every gain and sample spacing; the matrix exponential where
        // they are too close to parallel (near critical damping)
        let modal = Modal::new(&observer.spectrum);
        (propagate(&error_matrix(observer_model, f), &scale, &[], &e0, h, samples, &[], None, modal.as_ref()), scale)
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

    let ErrorSeries { error_norm2, lyapunov, mut deflection_error2, mode_error_energy, q_hat, p_hat } =
        ErrorSeries::new(errors.as_slice(), errors.nrows(), &scale, &plant.lambda[..n], &q, &p, kappa, m);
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
    Simulation { t, error_norm2, lyapunov, mode_error_energy, deflection_error2, q, p, q_hat, p_hat, y, y_hat, field }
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
