//! Exact propagation of the beam's linear systems on a time grid: the
//! inputs' exosystem (sines rotate, steps switch on at their time), and x'
//! = M x propagated by exp(M h) in balanced coordinates, blocked and
//! doubled so that a sample is few roundings from the last, free
//! oscillators kept exact rotations, known states (the plant's cached
//! response) not propagated again, and a system's closed-form propagator
//! (a [`Propagator`]: the observer's error in its own modes) used where one
//! is given (model.md, "Time propagation").

use crate::numeric::expm::Propagator;
use crate::numeric::kernel::multiply_columns;
use crate::simulate::exosystem::Onset;
use nalgebra::{DMatrix, DVector};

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
/// `rotations` lists the diagonal 2 x 2 blocks (first index, omega, d) of a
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
#[allow(clippy::too_many_arguments)]
pub fn propagate(
    m: &DMatrix<f64>,
    scale: &[f64],
    rotations: &[(usize, f64, f64)],
    x0: &DVector<f64>,
    h: f64,
    samples: usize,
    onsets: &[Onset],
    known: Option<(usize, &[&[f64]])>,
    exact: Option<&dyn Propagator>,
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
fn propagate_balanced(m: &DMatrix<f64>, rotations: &[(usize, f64, f64)], out: &mut DMatrix<f64>, computed: usize, h: f64, onsets: &[Onset], exact: Option<&dyn Propagator>) {
    let samples = out.ncols();
    let d = out.nrows();
    let exact_rotations = |mut e: DMatrix<f64>, t: f64| -> DMatrix<f64> {
        for &(i, omega, d) in rotations {
            let block = oscillator(omega, d, t);
            e[(i, i)] = block[0][0];
            e[(i, i + 1)] = block[0][1];
            e[(i + 1, i)] = block[1][0];
            e[(i + 1, i + 1)] = block[1][1];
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
        .map(|o| (o.sample(h, samples), *o))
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
mod tests {
    use super::oscillator;
    use nalgebra::DMatrix;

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
                        assert!((block[i][j] - exact[(i, j)]).abs() <= 1e-12 * scale, "omega {omega}, d {d}, t {t}: [{i}][{j}] {} vs {}", block[i][j], exact[(i, j)]);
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
