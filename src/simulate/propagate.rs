//! Exact propagation of the beam's linear systems on a time grid: the
//! inputs' exosystem (sines rotate, steps switch on at their time), and x'
//! = M x propagated by exp(M h) in balanced coordinates, blocked and
//! doubled so that a sample is few roundings from the last, free
//! oscillators kept exact rotations, known states (the plant's cached
//! response) not propagated again, and a system's closed-form propagator
//! (a [`Propagator`]: the observer's error in its own modes) used where one
//! is given (model.md, "Time propagation").

use crate::numeric::expm::Propagator;
use crate::numeric::kernel::{advance_rows, multiply_columns};
use crate::simulate::exosystem::Onset;
use nalgebra::{DMatrix, DVector};
use std::ops::Range;

/// Samples per block of the blocked propagation (a power of two).
pub(super) const BLOCK: usize = 32;

/// A system x' = M x to propagate: M (unbalanced), the scale that balances
/// it (scale_i x_i), its free oscillator blocks, its onsets (unbalanced
/// amplitudes), and its closed-form propagator where it has one (as
/// [`propagate`] describes them).
#[derive(Clone, Copy)]
pub struct System<'a> {
    pub m: &'a DMatrix<f64>,
    pub scale: &'a [f64],
    pub rotations: &'a [(usize, f64, f64)],
    pub onsets: &'a [Onset],
    pub exact: Option<&'a dyn Propagator>,
}

impl<'a> System<'a> {
    /// M with its scale, no free oscillators, onsets or closed form.
    pub fn new(m: &'a DMatrix<f64>, scale: &'a [f64]) -> System<'a> {
        System { m, scale, rotations: &[], onsets: &[], exact: None }
    }

    /// M and the onsets' amplitudes in the balanced coordinates scale_i x_i.
    fn balanced(&self) -> (DMatrix<f64>, Vec<Onset>) {
        (balance(self.m, self.scale), self.onsets.iter().map(|o| Onset { amplitude: o.amplitude * self.scale[o.state], ..*o }).collect())
    }
}

/// The [`System`] x' = M x on t_k = k h, k < samples, exactly: column k of the result is
/// x(t_k) in balanced coordinates, scale_i x_i (omega_j q_j beside p_j),
/// where an oscillator block is a rotation of norm omega_j instead of a
/// matrix of norm lambda_j, so exp(M h) keeps full accuracy for high modes;
/// the caller divides by the scale as it reads the states. Between onsets,
/// from x_{k-1}: the next 1, 2, 4, ... samples as exp(M 2^i h) times as many
/// before them, then BLOCK samples at a time, x_{k..k+B} = exp(M B h)
/// x_{k-B..k} (one matrix product each, few roundings per sample); an
/// interval holding onsets is split at them.
///
/// The system's `rotations` list the diagonal 2 x 2 blocks (first index, omega, d) of a
/// block upper triangular M that are free oscillators, [[0, omega],
/// [-omega, -d]] once balanced: their block of exp(M t) is set to its closed
/// form (the exact rotation undamped, the damped oscillator's block with
/// damping, over- and critically damped ones included), so that a free mode
/// keeps its energy, or loses it exactly as it should, over any number of
/// steps.
///
/// `known` = (r, rows): the states from row r on are already known at every
/// sample (one unbalanced series per state), as for a block upper
/// triangular M whose lower block is the plant's cached response: only the
/// first r rows are propagated, each product taking the first r rows of
/// exp(M t) times the whole state, and x0 holds those r rows' initial state
/// (all d rows without `known`).
pub fn propagate(system: &System, x0: &DVector<f64>, h: f64, samples: usize, known: Option<(usize, &[&[f64]])>) -> DMatrix<f64> {
    let System { scale, rotations, exact, .. } = *system;
    let d = system.m.nrows();
    let (m, onsets) = system.balanced();
    let m = &m;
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

/// exp(M t) of a balanced M: its closed-form propagator where given, else
/// the Padé exponential with the free oscillators' blocks set to their
/// closed form (`rotations`, as in [`propagate`]).
pub(super) struct Exponential<'a> {
    pub(super) m: &'a DMatrix<f64>,
    pub(super) rotations: &'a [(usize, f64, f64)],
    pub(super) exact: Option<&'a dyn Propagator>,
}

impl Exponential<'_> {
    fn with_rotations(&self, mut e: DMatrix<f64>, t: f64) -> DMatrix<f64> {
        for &(i, omega, d) in self.rotations {
            let block = oscillator(omega, d, t);
            e[(i, i)] = block[0][0];
            e[(i, i + 1)] = block[0][1];
            e[(i + 1, i)] = block[1][0];
            e[(i + 1, i + 1)] = block[1][1];
        }
        e
    }

    fn at(&self, t: f64) -> DMatrix<f64> {
        match self.exact {
            Some(modal) => modal.propagator(t),
            None => self.with_rotations(crate::numeric::expm::expm(&(self.m * t)), t),
        }
    }

    /// exp(M 2^i h), i = 0..=log2(BLOCK) when a grid of `samples` has
    /// blocks (by squaring, or directly in closed form), else exp(M h)
    /// alone.
    pub(super) fn powers(&self, h: f64, samples: usize) -> Vec<DMatrix<f64>> {
        let mut powers = vec![self.at(h)];
        if doubling(samples) {
            for i in 1..=BLOCK.trailing_zeros() {
                let t = (1usize << i) as f64 * h;
                if self.exact.is_some() {
                    powers.push(self.at(t));
                    continue;
                }
                let previous = &powers[powers.len() - 1];
                let mut square = DMatrix::zeros(previous.nrows(), previous.ncols());
                multiply_columns(previous, previous.as_slice(), square.as_mut_slice());
                powers.push(self.with_rotations(square, t));
            }
        }
        powers
    }

    /// x(t_k) from x(t_{k-1}) through the onsets in between (all of them in
    /// the interval (t_{k-1}, t_k], in order of time).
    pub(super) fn through(&self, mut x: DVector<f64>, k: usize, h: f64, onsets: &[Onset]) -> DVector<f64> {
        let mut now = (k - 1) as f64 * h;
        for onset in onsets {
            x = self.at(onset.at - now) * x;
            x[onset.state] = onset.amplitude;
            now = onset.at;
        }
        self.at(k as f64 * h - now) * x
    }
}

/// Whether a grid of `samples` is propagated in doubled blocks (else one
/// sample per step).
pub(super) fn doubling(samples: usize) -> bool {
    samples > 2 * BLOCK
}

/// One step of the propagation's [`schedule`].
pub(super) enum Step {
    /// samples c..c + width as exp(M level h) times the `width` samples
    /// from c - level on (known by then; `level` a power of two)
    Block { c: usize, level: usize, width: usize },
    /// sample k from k - 1 through the onsets in its interval (t_{k-1},
    /// t_k], in order of time
    Split { k: usize, onsets: Vec<Onset> },
}

/// The propagation's schedule over samples 1..samples of the grid t_k = k
/// h, in order of the samples it computes: between onsets, blocks of
/// `level` = 1, 2, 4, ... up to BLOCK samples with `doubling` (else 1), and
/// a split at each sample whose interval holds onsets.
pub(super) fn schedule(samples: usize, h: f64, onsets: &[Onset], doubling: bool) -> Vec<Step> {
    let last = (samples - 1) as f64 * h;
    // the sample k whose interval (t_{k-1}, t_k] holds each onset
    let mut splits: Vec<(usize, Onset)> = onsets.iter().filter(|o| o.at > 0.0 && o.at <= last).map(|o| (o.sample(h, samples), *o)).collect();
    splits.sort_by(|a, b| a.1.at.total_cmp(&b.1.at));
    let mut steps = Vec::new();
    let mut k = 1;
    let mut next_split = 0;
    while k < samples {
        let segment_end = splits.get(next_split).map_or(samples, |s| s.0);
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
            steps.push(Step::Block { c, level, width });
            c += width;
        }
        if segment_end == samples {
            break;
        }
        // the split sample: through each onset in its interval
        let first = next_split;
        while next_split < splits.len() && splits[next_split].0 == segment_end {
            next_split += 1;
        }
        steps.push(Step::Split { k: segment_end, onsets: splits[first..next_split].iter().map(|s| s.1).collect() });
        k = segment_end + 1;
    }
    steps
}

pub(super) use crate::model::balanced::balance;

/// [`propagate`] once the coordinates are balanced: column 0 of `out` holds
/// x0, and rows from `computed` on hold the known states.
fn propagate_balanced(
    m: &DMatrix<f64>,
    rotations: &[(usize, f64, f64)],
    out: &mut DMatrix<f64>,
    computed: usize,
    h: f64,
    onsets: &[Onset],
    exact: Option<&dyn Propagator>,
) {
    let samples = out.ncols();
    let d = out.nrows();
    let exponential = Exponential { m, rotations, exact };
    let powers = exponential.powers(h, samples);
    // the rows that are propagated, and a scratch block of them when the
    // rest is known
    let partial = computed < d;
    let top_powers: Vec<DMatrix<f64>> = if partial { powers.iter().map(|p| p.rows(0, computed).clone_owned()).collect() } else { Vec::new() };
    let mut scratch = vec![0.0; if partial { computed * BLOCK } else { 0 }];
    for step in schedule(samples, h, onsets, doubling(samples)) {
        match step {
            Step::Block { c, level, width } => {
                crate::progress::report(c as f64 / samples as f64);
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
            }
            Step::Split { k, onsets } => {
                let x = exponential.through(out.column(k - 1).clone_owned(), k, h, &onsets);
                out.view_mut((0, k), (computed, 1)).copy_from(&x.rows(0, computed));
            }
        }
    }
}

/// [`propagate`] without known states, stored state-major: the result
/// holds x(t_k) in balanced coordinates as one column per state (samples
/// x d: each state's series contiguous, as the series are read), each step
/// of the same schedule and the same sums as [`propagate`]'s
/// ([`advance_rows`]); [`propagate_chunks`] into one matrix.
pub fn propagate_rows(system: &System, x0: &DVector<f64>, h: f64, samples: usize) -> DMatrix<f64> {
    let d = system.m.nrows();
    let mut out = DMatrix::zeros(samples, d);
    let all = out.as_mut_slice();
    propagate_chunks(system, x0, h, samples, |range, window, stride, offset| {
        for i in 0..d {
            all[i * samples + range.start..i * samples + range.end].copy_from_slice(&window[i * stride + offset..][..range.len()]);
        }
    });
    out
}

/// Samples per chunk of [`propagate_chunks`] (at most, less than
/// [`CHUNK_TARGET`] + BLOCK).
const CHUNK_TARGET: usize = 960;

/// Steps of a [`schedule`] in groups of at least `target` samples (the last
/// group shorter): (the group's steps, its samples), in order.
pub(super) fn groups(steps: &[Step], first_sample: usize, target: usize) -> Vec<(Range<usize>, Range<usize>)> {
    let mut out = Vec::new();
    let (mut first, mut base) = (0, first_sample);
    while first < steps.len() {
        let (mut last, mut end) = (first, base);
        while last < steps.len() && end < base + target {
            end = match &steps[last] {
                Step::Block { c, width, .. } => c + width,
                Step::Split { k, .. } => k + 1,
            };
            last += 1;
        }
        out.push((first..last, base..end));
        first = last;
        base = end;
    }
    out
}

/// [`propagate_rows`] chunk by chunk, without the whole matrix: the states
/// advance in a window of d rows (its last BLOCK samples, then a chunk of
/// fewer than [`CHUNK_TARGET`] + BLOCK), and `consume(range, window,
/// stride, offset)` reads each chunk's samples `range` as they are done:
/// state i's at `window[i * stride + offset..][..range.len()]` (sample 0
/// alone first), while they are in cache.
pub fn propagate_chunks(system: &System, x0: &DVector<f64>, h: f64, samples: usize, mut consume: impl FnMut(Range<usize>, &[f64], usize, usize)) {
    let System { scale, rotations, exact, .. } = *system;
    let d = system.m.nrows();
    let (m, onsets) = system.balanced();
    // off a power of two (1024 doubles), so that one column of the rows
    // falls in different cache sets
    let stride = BLOCK + CHUNK_TARGET + BLOCK + 8;
    let mut window = vec![0.0; d * stride];
    // sample s at column s + BLOCK - base of the window, base the chunk's
    // first sample (1 to begin with: sample 0 in the last history column)
    for i in 0..d {
        window[i * stride + BLOCK - 1] = x0[i] * scale[i];
    }
    consume(0..1, &window, stride, BLOCK - 1);
    if samples < 2 || d == 0 {
        return;
    }
    let exponential = Exponential { m: &m, rotations, exact };
    let powers = exponential.powers(h, samples);
    let steps = schedule(samples, h, &onsets, doubling(samples));
    for (group, range) in groups(&steps, 1, CHUNK_TARGET) {
        crate::progress::report(range.start as f64 / samples as f64);
        let at = |s: usize| s + BLOCK - range.start;
        for step in &steps[group] {
            match *step {
                Step::Block { c, level, width } => {
                    advance_rows(powers[level.trailing_zeros() as usize].as_slice(), d, &mut window, stride, at(c - level), at(c), width)
                }
                Step::Split { k, ref onsets } => {
                    let x = DVector::from_fn(d, |i, _| window[i * stride + at(k - 1)]);
                    let x = exponential.through(x, k, h, onsets);
                    for (i, x) in x.iter().enumerate() {
                        window[i * stride + at(k)] = *x;
                    }
                }
            }
        }
        consume(range.clone(), &window, stride, at(range.start));
        // the chunk's last BLOCK samples become the next one's history
        let last = at(range.end);
        for row in window.chunks_exact_mut(stride) {
            row.copy_within(last - BLOCK..last, 0);
        }
    }
}

/// exp(t [[0, omega], [-omega, -d]]) in closed form: the rotation by omega t
/// undamped; with damping e^(-d t/2) (C I + S N), N = [[d/2, omega], [-omega,
/// -d/2]], N^2 = -nu^2 I with nu^2 = omega^2 - d^2/4, C = cos(nu t) and S =
/// sin(nu t)/nu underdamped (their limits 1 and t at critical damping,
/// cosh and sinh overdamped, written with the decaying exponentials of the
/// two real roots so that nothing overflows).
pub fn oscillator(omega: f64, d: f64, t: f64) -> [[f64; 2]; 2] {
    if d == 0.0 {
        let (sin, cos) = (omega * t).sin_cos();
        return [[cos, sin], [-sin, cos]];
    }
    let half = 0.5 * d;
    let nu2 = (omega - half) * (omega + half);
    let (c, s) = if nu2 >= 0.0 {
        let nu = nu2.sqrt();
        let x = nu * t;
        let decay = (-half * t).exp();
        // sin(x) / nu = t sinc(x), its series where x is small
        let sinc = if x.abs() < 1e-4 { 1.0 - x * x / 6.0 } else { x.sin() / x };
        (decay * x.cos(), decay * t * sinc)
    } else {
        // the roots -d/2 +- kappa: the slow one without cancellation
        let kappa = (-nu2).sqrt();
        let slow = -omega * omega / (half + kappa);
        let fast = -(half + kappa);
        let (es, ef) = ((slow * t).exp(), (fast * t).exp());
        // (e^(slow t) - e^(fast t)) / (2 kappa) = e^(slow t) (1 - e^(-2 kappa t)) / (2 kappa)
        let sinh = es * (-(-2.0 * kappa * t).exp_m1()) / (2.0 * kappa);
        (0.5 * (es + ef), sinh)
    };
    [[c + s * half, s * omega], [-s * omega, c - s * half]]
}

#[cfg(test)]
pub(crate) mod tests {
    use super::{System, oscillator, propagate, propagate_rows};
    use crate::simulate::exosystem::Onset;
    use nalgebra::{DMatrix, DVector};

    /// An unbalanced M, its scale, its free rotations and its onsets.
    type Parts = (DMatrix<f64>, Vec<f64>, Vec<(usize, f64, f64)>, Vec<Onset>);

    /// A driven, damped oscillator [q, p] (omega 30, d 0.4) with the
    /// exosystem of a sine (nu 7) and a step switching on mid-grid (and one
    /// between two samples' onsets).
    pub(crate) fn driven_system() -> Parts {
        let (omega, d, nu) = (30.0f64, 0.4, 7.0);
        let mut m = DMatrix::zeros(5, 5);
        m[(0, 1)] = 1.0;
        m[(1, 0)] = -omega * omega;
        m[(1, 1)] = -d;
        m[(1, 2)] = 0.8;
        m[(1, 4)] = -1.5;
        m[(2, 3)] = nu;
        m[(3, 2)] = -nu;
        let scale = vec![omega, 1.0, 1.0, 1.0, 1.0];
        let onsets = vec![Onset { at: 0.4137, state: 4, amplitude: 2.0 }, Onset { at: 0.4139, state: 4, amplitude: -0.5 }];
        (m, scale, vec![(0, omega, d), (2, nu, 0.0)], onsets)
    }

    /// The state-major propagation holds the same states as the
    /// column-major one (the same schedule and sums: to rounding, natively
    /// the column-major products are matrixmultiply's).
    #[test]
    fn the_state_major_propagation_is_the_column_major_one() {
        let (m, scale, rotations, onsets) = driven_system();
        let x0 = DVector::from_vec(vec![0.01, -0.3, 0.0, 1.0, 0.0]);
        let (h, samples) = (1e-3, 1000);
        let system = System { rotations: &rotations, onsets: &onsets, ..System::new(&m, &scale) };
        let columns = propagate(&system, &x0, h, samples, None);
        let rows = propagate_rows(&system, &x0, h, samples);
        let size = columns.amax();
        for k in 0..samples {
            for i in 0..5 {
                assert!((rows[(k, i)] - columns[(i, k)]).abs() <= 1e-13 * size, "sample {k}, state {i}: {} vs {}", rows[(k, i)], columns[(i, k)]);
            }
        }
    }

    /// The closed-form block against the Pade exponential of its 2 x 2
    /// matrix, under-, critically and overdamped, for short and long t.
    #[test]
    fn a_damped_oscillators_block_is_its_exponential() {
        for (omega, d) in [(3.0, 0.0), (3.0, 0.01), (3.0, 2.0), (3.0, 6.0), (3.0, 6.0 + 1e-9), (3.0, 6.0 - 1e-9), (3.0, 40.0), (1e3, 1e-4)] {
            for t in [1e-6, 0.01, 0.3, 2.0, 7.5] {
                let a = DMatrix::from_row_slice(2, 2, &[0.0, omega, -omega, -d]) * t;
                let exact = crate::numeric::expm::expm(&a);
                let block = oscillator(omega, d, t);
                let scale = exact.amax().max(1e-300);
                for i in 0..2 {
                    for j in 0..2 {
                        assert!(
                            (block[i][j] - exact[(i, j)]).abs() <= 1e-12 * scale,
                            "omega {omega}, d {d}, t {t}: [{i}][{j}] {} vs {}",
                            block[i][j],
                            exact[(i, j)]
                        );
                    }
                }
            }
        }
        // heavily overdamped over a long time: the slow root's decay, no overflow
        let block = oscillator(1.0, 1e6, 1e3);
        assert!(block.iter().flatten().all(|v| v.is_finite()));
        assert!((block[0][0] - (-1e-6 * 1e3f64).exp()).abs() < 1e-9, "{block:?}");
    }
}
