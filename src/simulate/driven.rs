//! Oscillators driven by known states (the plant's modes by the inputs'
//! exosystem), propagated exactly on [`propagate`]'s schedule but swept
//! along their series: two rows of each oscillator's propagator per
//! sample over contiguous runs of samples, instead of the product of its
//! whole state per sample.
//!
//! [`propagate`]: crate::simulate::propagate::propagate

use crate::numeric::kernel::finite;
use crate::simulate::exosystem::Onset;
use crate::simulate::propagate::{BLOCK, Exponential, Step, doubling, groups, schedule};
use crate::simulate::{Filling, Rows};
use nalgebra::{DMatrix, DVector};

/// An oscillator of [`propagate_driven`]: x = [z; w], x' = M x with `m`
/// balanced, z its two balanced states (omega q, p) from `z0`, its free
/// oscillator blocks `rotations` (as in [`propagate`]); its series are
/// reported as z_i times `unscale[i]` (the inverse scale: q and p).
pub struct Oscillator {
    pub m: DMatrix<f64>,
    pub rotations: Vec<(usize, f64, f64)>,
    pub z0: [f64; 2],
    pub unscale: [f64; 2],
}

/// Samples per group of [`propagate_driven`]: every oscillator advances a
/// group at a time, so that the known states' stretch and each
/// oscillator's window stay in cache.
const GROUP: usize = 512;

/// Oscillators driven by known states, as [`propagate`] with `known` but
/// swept along the series instead of column by column: for each
/// [`Oscillator`], z(t_k) on [`propagate`]'s schedule, each step two rows of
/// exp(M level h) times [z; w] `level` samples before, over runs of
/// contiguous samples (so that it vectorises: a sample costs 2 (2 + w)
/// multiply-adds, not the product of a (2 + w)-column state), w = x[2..]
/// known at every sample (one balanced series per state, the inputs'
/// exosystem). All oscillators advance by groups of samples, each in a
/// window of its latest balanced samples; the onsets hold balanced
/// amplitudes. The two series of the oscillators, unscaled (one row per
/// oscillator of each), and whether every value of them is finite (checked
/// group by group, in cache).
pub fn propagate_driven(oscillators: &[Oscillator], h: f64, samples: usize, onsets: &[Onset], known: &[&[f64]]) -> ([Rows; 2], bool) {
    let d = 2 + known.len();
    // each row written sample 0 first, then group by group
    let mut out = [Filling::new(oscillators.len(), samples), Filling::new(oscillators.len(), samples)];
    let mut all_finite = true;
    for (i, series) in out.iter_mut().enumerate() {
        for (j, o) in oscillators.iter().enumerate() {
            series.extend(j, samples.min(1), |_| o.z0[i] * o.unscale[i]);
            all_finite &= finite(series.written(j));
        }
    }
    if samples < 2 {
        return (out.map(Filling::rows), all_finite);
    }
    let exponentials: Vec<Exponential> = oscillators.iter().map(|o| Exponential { m: &o.m, rotations: &o.rotations, exact: None }).collect();
    // the two rows of each power, row-major
    let powers: Vec<Vec<[Vec<f64>; 2]>> = exponentials
        .iter()
        .map(|e| e.powers(h, samples).iter().map(|p| [p.row(0).iter().copied().collect(), p.row(1).iter().copied().collect()]).collect())
        .collect();
    let steps = schedule(samples, h, onsets, doubling(samples));
    // each oscillator's last BLOCK balanced samples before the group (a
    // step reads at most BLOCK back), and the window of one group: those
    // BLOCK, then the group's samples (a group ends at the first step
    // boundary GROUP samples on: less than GROUP + BLOCK)
    let mut tails: Vec<[[f64; BLOCK]; 2]> = oscillators
        .iter()
        .map(|o| {
            let mut tail = [[0.0; BLOCK]; 2];
            tail[0][BLOCK - 1] = o.z0[0];
            tail[1][BLOCK - 1] = o.z0[1];
            tail
        })
        .collect();
    let mut window = [vec![0.0; BLOCK + GROUP + BLOCK], vec![0.0; BLOCK + GROUP + BLOCK]];
    for (group, range) in groups(&steps, 1, GROUP) {
        let (base, end) = (range.start, range.end);
        crate::progress::report(base as f64 / samples as f64);
        // sample s at window[s + BLOCK - base]
        let at = |s: usize| s + BLOCK - base;
        for (j, oscillator) in oscillators.iter().enumerate() {
            let [wq, wp] = &mut window;
            wq[..BLOCK].copy_from_slice(&tails[j][0]);
            wp[..BLOCK].copy_from_slice(&tails[j][1]);
            for step in &steps[group.clone()] {
                match *step {
                    Step::Block { c, level, width } => {
                        let rows = &powers[j][level.trailing_zeros() as usize];
                        let from = c - level;
                        let (sq, tq) = wq.split_at_mut(at(c));
                        let (sp, tp) = wp.split_at_mut(at(c));
                        let (yq, yp) = (&mut tq[..width], &mut tp[..width]);
                        let (a, b) = (&sq[at(from)..at(from) + width], &sp[at(from)..at(from) + width]);
                        driven_step([yq, yp], rows, a, b, known, from);
                    }
                    Step::Split { k, ref onsets } => {
                        let x = DVector::from_iterator(d, [wq[at(k - 1)], wp[at(k - 1)]].into_iter().chain(known.iter().map(|w| w[k - 1])));
                        let x = exponentials[j].through(x, k, h, onsets);
                        wq[at(k)] = x[0];
                        wp[at(k)] = x[1];
                    }
                }
            }
            for (i, (series, w)) in out.iter_mut().zip([&*wq, &*wp]).enumerate() {
                let (unscale, z) = (oscillator.unscale[i], &w[at(base)..at(end)]);
                series.extend(j, z.len(), |k| z[k] * unscale);
                all_finite &= finite(&series.written(j)[base..end]);
                tails[j][i].copy_from_slice(&w[at(end) - BLOCK..at(end)]);
            }
        }
    }
    (out.map(Filling::rows), all_finite)
}

/// One step of a driven oscillator: y_i = rows[i] . [a; b; w] for both of
/// its states, over a run of samples (`known[s][from..]` the known states'
/// stretch), each sum in the order of the columns from zero, as the
/// products of [`propagate`] accumulate it: both states, the oscillator's
/// two columns and up to two known states in one pass, further known states
/// one pass each.
///
/// [`propagate`]: crate::simulate::propagate::propagate
fn driven_step(y: [&mut [f64]; 2], rows: &[Vec<f64>; 2], a: &[f64], b: &[f64], known: &[&[f64]], from: usize) {
    let width = a.len();
    let w = |s: usize| &known[s][from..from + width];
    let [yq, yp] = y;
    let (rq, rp) = (&rows[0], &rows[1]);
    match known.len() {
        0 => both_rows([yq, yp], [[rq[0], rq[1]], [rp[0], rp[1]]], [a, b]),
        1 => both_rows([yq, yp], [[rq[0], rq[1], rq[2]], [rp[0], rp[1], rp[2]]], [a, b, w(0)]),
        _ => both_rows([yq, yp], [[rq[0], rq[1], rq[2], rq[3]], [rp[0], rp[1], rp[2], rp[3]]], [a, b, w(0), w(1)]),
    }
    for (y, row) in [yq, yp].into_iter().zip(rows) {
        for s in 2..known.len() {
            for (y, w) in y.iter_mut().zip(w(s)) {
                *y += row[2 + s] * w;
            }
        }
    }
}

/// y_i = (((0 + c_i0 x_0) + c_i1 x_1) + ...) elementwise for both outputs
/// in one pass over the columns x (slices as arguments, so that the loop
/// vectorises without checks of overlap).
#[inline]
fn both_rows<const C: usize>(y: [&mut [f64]; 2], c: [[f64; C]; 2], x: [&[f64]; C]) {
    let [y0, y1] = y;
    let n = y0.len();
    let (y1, x) = (&mut y1[..n], x.map(|x| &x[..n]));
    for k in 0..n {
        let (mut s0, mut s1) = (0.0, 0.0);
        for i in 0..C {
            s0 += c[0][i] * x[i][k];
            s1 += c[1][i] * x[i][k];
        }
        y0[k] = s0;
        y1[k] = s1;
    }
}

#[cfg(test)]
mod tests {
    use super::{Oscillator, propagate_driven};
    use crate::simulate::exosystem::Onset;
    use crate::simulate::propagate::tests::driven_system;
    use crate::simulate::propagate::{System, balance, propagate, propagate_rows};
    use nalgebra::DVector;

    /// The oscillator driven by its known exosystem, swept along the series
    /// group by group, is the whole system propagated as one, onsets and all.
    #[test]
    fn a_driven_oscillator_is_the_whole_system_propagated() {
        let (m, scale, rotations, onsets) = driven_system();
        let x0 = DVector::from_vec(vec![0.01, -0.3, 0.0, 1.0, 0.0]);
        for samples in [2, 50, 1000, 1500] {
            let h = 1.0 / samples as f64;
            let whole = propagate(&System { rotations: &rotations, onsets: &onsets, ..System::new(&m, &scale) }, &x0, h, samples, None);
            // the exosystem alone, then the oscillator driven by it
            let exo = m.view((2, 2), (3, 3)).clone_owned();
            let exo_onsets: Vec<Onset> = onsets.iter().map(|o| Onset { state: o.state - 2, ..*o }).collect();
            let known = propagate_rows(
                &System { rotations: &[(0, 7.0, 0.0)], onsets: &exo_onsets, ..System::new(&exo, &[1.0; 3]) },
                &x0.rows(2, 3).clone_owned(),
                h,
                samples,
            );
            let known: Vec<&[f64]> = (0..3).map(|i| &known.as_slice()[i * samples..(i + 1) * samples]).collect();
            let balanced = balance(&m, &scale);
            let oscillator = Oscillator { m: balanced, rotations: rotations.clone(), z0: [x0[0] * scale[0], x0[1]], unscale: [1.0 / scale[0], 1.0] };
            let (series, finite) = propagate_driven(&[oscillator], h, samples, &onsets, &known);
            assert!(finite);
            let (q, p) = (&series[0][0], &series[1][0]);
            let size = whole.rows(0, 2).amax();
            for k in 0..samples {
                assert!((q[k] * scale[0] - whole[(0, k)]).abs() <= 1e-13 * size, "{samples} samples, q at {k}: {} vs {}", q[k] * scale[0], whole[(0, k)]);
                assert!((p[k] - whole[(1, k)]).abs() <= 1e-13 * size, "{samples} samples, p at {k}");
            }
        }
    }
}
