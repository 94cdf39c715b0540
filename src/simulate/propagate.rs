//! Exact propagation of the beam's linear systems on a time grid: the
//! inputs' exosystem (sines rotate, steps switch on at their time), and x'
//! = M x propagated by exp(M h) in balanced coordinates, blocked and
//! doubled so that a sample is few roundings from the last, free
//! oscillators kept exact rotations, known states (the plant's cached
//! response) not propagated again, and an error system's closed-form
//! propagator ([`Modal`]) used where one is given (model.md, "Time
//! propagation").

use crate::model::galerkin::Galerkin;
use crate::numeric::kernel::multiply_columns;
use crate::estimate::modal::Modal;
use crate::scenario::{Input, Signal};
use nalgebra::{DMatrix, DVector};

/// The exosystem of the inputs: two states per sine (A sin(nu t + phi),
/// A cos(nu t + phi)), one per step (0 before its onset, A after);
/// `input_state[i]` is the state that equals u_i (None for a zero input).
pub struct Exosystem {
    pub dimension: usize,
    input_state: Vec<Option<usize>>,
    onsets: Vec<Onset>,
    /// (sin state, omega) of each rotation
    pub rotations: Vec<(usize, f64)>,
    pub initial: Vec<f64>,
}

/// A state set to `amplitude` at time `at` (a step input switching on).
#[derive(Clone, Copy, Debug)]
pub struct Onset {
    at: f64,
    state: usize,
    amplitude: f64,
}

impl Exosystem {
    pub fn new(input: &Input) -> Exosystem {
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
    pub fn write(&self, m: &mut DMatrix<f64>, offset: usize) {
        for &(state, omega) in &self.rotations {
            let (s, c) = (offset + state, offset + state + 1);
            m[(s, c)] = omega;
            m[(c, s)] = -omega;
        }
    }

    /// Writes mode j of `plant` as the oscillator [q, p]' = [[0, 1], [-lambda,
    /// 0]] [q, p] plus [0, b_j . u] at rows/columns row, row + 1 of m, its
    /// inputs read from the exosystem at `offset`.
    pub fn write_mode(&self, m: &mut DMatrix<f64>, row: usize, plant: &Galerkin, j: usize, offset: usize) {
        m[(row, row + 1)] = 1.0;
        m[(row + 1, row)] = -plant.lambda[j];
        self.write_drive(m, row + 1, &plant.b[j], offset);
    }

    /// The rotation blocks (first state, omega) moved by `offset`.
    pub fn rotations_at(&self, offset: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.rotations.iter().map(move |&(state, omega)| (state + offset, omega))
    }

    /// The exosystem's state at t_k = k h, k < samples, in closed form (one
    /// series per state): A sin(nu t + phi), A cos(nu t + phi) per sine (its
    /// initial state rotated); a step's amplitude from the first sample at
    /// or after its onset, as [`propagate`] switches it on.
    pub fn states(&self, h: f64, samples: usize) -> Vec<Vec<f64>> {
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

    /// u_i(t_k) of every input (zero where the input is zero), from
    /// [`Exosystem::states`].
    pub fn inputs(&self, h: f64, samples: usize) -> Vec<Vec<f64>> {
        let states = self.states(h, samples);
        self.input_state.iter().map(|state| state.map_or_else(|| vec![0.0; samples], |s| states[s].clone())).collect()
    }

    /// Writes the inputs' drive b_j . u into the state `row` of m (a p row
    /// of a mode with input coefficients b), read from the exosystem at
    /// `offset`.
    pub fn write_drive(&self, m: &mut DMatrix<f64>, row: usize, b: &[f64], offset: usize) {
        for (i, state) in self.input_state.iter().enumerate() {
            if let Some(state) = state {
                m[(row, offset + state)] += b[i];
            }
        }
    }

    /// The onsets with their states moved by `offset`.
    pub fn onsets_at(&self, offset: usize) -> Vec<Onset> {
        self.onsets.iter().map(|o| Onset { state: o.state + offset, ..*o }).collect()
    }
}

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
pub fn propagate(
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
        None => exact_rotations(crate::numeric::expm::expm(&(m * t)), t),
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
            crate::progress::report(c as f64 / samples as f64);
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
