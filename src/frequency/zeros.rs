//! The real zeros of the undamped exact transfer function in [from, to]:
//! between the singular points of its formula (its poles, the beam's
//! eigen-frequencies; the bare beam's and the body's, where the Green's
//! function has poles that the body's correction cancels) H is real and
//! smooth, so each sign change on a sampling of each interval (Chebyshev
//! points, dense next to its ends) brackets a zero, refined by bisection to
//! rounding. For the collocated pair (the force and a displacement sensor at
//! l0) H = 1 / (1/G(a, a) + kc) vanishes where G(a, a) does, once between
//! consecutive poles: the frequencies of the beam pinned at l0. Two zeros
//! closer together than a sampling cell would be missed (never seen in the
//! tests' sweeps; the collocated pair's interlacing makes it impossible
//! there). The singular points come from the first 2000 modes at most (the
//! spectrum's limit): zeros above the 2000th mode's frequency are not
//! searched for.

use super::{Reading, exact_pair};
use crate::model::beam::Beam;
use crate::model::green::Continuum;
use crate::scenario::limits::MAX_MODES;
use nalgebra::Complex;
use std::f64::consts::PI;

/// Samples per interval between singular points.
const SAMPLES: usize = 32;

/// The undamped beam's eigen-frequencies sqrt(lambda_j) in (from, to), the
/// body's included, ascending (of its first 2000 modes).
pub(super) fn poles(beam: &Beam, from: f64, to: f64) -> Vec<f64> {
    let beam = beam.undamped();
    let mut poles: Vec<f64> = crate::model::spectrum::eigenvalues(&beam, modes_below(&beam, to)).iter().map(|e| e.lambda.sqrt()).collect();
    poles.retain(|&w| w > from && w < to);
    poles
}

/// How many modes reach omega = to: theta_n = n pi below theta(to^2), two
/// more for the body's, at most the spectrum's limit.
fn modes_below(beam: &Beam, to: f64) -> usize {
    ((beam.theta_of_lambda(to * to) / PI).ceil() as usize + 2).min(MAX_MODES)
}

/// The zeros (module doc) with the beam's poles in (from, to) given.
pub(super) fn zeros(beam: &Beam, poles: &[f64], readings: &[Reading], inputs: &[Reading], from: f64, to: f64) -> Vec<Vec<Vec<f64>>> {
    let beam = beam.undamped();
    let h = |w: f64, r: &Reading, i: &Reading| exact_pair(&Continuum::new(&beam, Complex::new(0.0, w)), r, i).re;
    let count = modes_below(&beam, to);
    let mut breaks = poles.to_vec();
    breaks.extend((1..=count).map(|n| beam.pinned_eigenvalue(n).sqrt()));
    if beam.m > 0.0 {
        breaks.push((beam.kappa / beam.m).sqrt());
    }
    breaks.retain(|&w| w > from && w < to);
    breaks.push(from);
    breaks.push(to);
    breaks.sort_by(f64::total_cmp);
    breaks.dedup_by(|a, b| (*a - *b).abs() <= 1e-14 * b.abs());
    let pairs: Vec<(usize, usize)> = (0..readings.len()).flat_map(|r| (0..inputs.len()).map(move |i| (r, i))).collect();
    let mut found: Vec<Vec<Vec<f64>>> = readings.iter().map(|_| inputs.iter().map(|_| Vec::new()).collect()).collect();
    for pair in breaks.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let points: Vec<f64> = (0..SAMPLES).map(|k| a + (b - a) * 0.5 * (1.0 - (PI * (k as f64 + 0.5) / SAMPLES as f64).cos())).collect();
        // every pair at each sample, from one continuum per frequency
        let values: Vec<Vec<f64>> = points
            .iter()
            .map(|&w| {
                let c = Continuum::new(&beam, Complex::new(0.0, w));
                pairs.iter().map(|&(r, i)| exact_pair(&c, &readings[r], &inputs[i]).re).collect()
            })
            .collect();
        for (p, &(r, i)) in pairs.iter().enumerate() {
            for k in 1..SAMPLES {
                let (before, after) = (values[k - 1][p], values[k][p]);
                if before == 0.0 {
                    found[r][i].push(points[k - 1]);
                } else if before * after < 0.0 {
                    let root = bisect(|w| h(w, &readings[r], &inputs[i]), points[k - 1], points[k], before);
                    // a sign change through a pole would leave |H| large there
                    if h(root, &readings[r], &inputs[i]).abs() <= 1e-6 * before.abs().max(after.abs()) {
                        found[r][i].push(root);
                    }
                }
            }
        }
    }
    found
}

fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, mut fa: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (a + b);
        if mid <= a || mid >= b {
            break;
        }
        let fm = f(mid);
        if fm == 0.0 {
            return mid;
        }
        if (fm < 0.0) == (fa < 0.0) {
            a = mid;
            fa = fm;
        } else {
            b = mid;
        }
    }
    0.5 * (a + b)
}
