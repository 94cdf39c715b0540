//! The real zeros of the undamped exact transfer function in [from, to]:
//! between the singular points of its formula (its poles, the beam's
//! eigen-frequencies; the bare beam's and the body's, where the Green's
//! function has poles that the body's correction cancels) H is real and
//! smooth, so each sign change on a sampling of each interval (Chebyshev
//! points, dense next to its ends) brackets a zero, refined by regula falsi (Illinois) to
//! rounding. For the collocated pair (the force and a displacement sensor at
//! l0) H = 1 / (1/G(a, a) + kc) vanishes where G(a, a) does, once between
//! consecutive poles: the frequencies of the beam pinned at l0. Two zeros
//! closer together than a sampling cell would be missed (never seen in the
//! tests' sweeps; the collocated pair's interlacing makes it impossible
//! there). Signs below the rounding of H's terms (a pair whose reading
//! cancels, such as a patch a few ulps wide) bracket nothing. The singular
//! points come from the first 2000 modes at most (the spectrum's limit):
//! above the 2000th mode's frequency neither poles nor zeros are searched
//! for (the analysis's notes say so).

use super::{Reading, exact_pair, exact_pair_scaled};
use crate::model::beam::Beam;
use crate::model::green::Continuum;
use crate::scenario::limits::MAX_MODES;
use nalgebra::Complex;
use std::f64::consts::PI;

/// Samples per interval between singular points (Chebyshev), and the
/// decades 1e-4 ... 1e-NEAR_ENDS of the interval from each end.
const SAMPLES: usize = 32;
const NEAR_ENDS: usize = 12;

/// A sample's sign counts where |H| is above this fraction of the sum of
/// its terms' sizes (a strain patch's two ends, a patch torque's, G and the
/// body's correction), a little above the closed form's verified accuracy
/// (1e-10 relative, tests/frequency.rs): a pair whose H cancels below it (a
/// patch a few ulps wide) has no zeros to report, only noise, and next to
/// the bare beam's frequencies the noise would give one zero several times.
const RESOLVED: f64 = 1e-9;

/// The undamped beam's eigen-frequencies sqrt(lambda_j) in (from, to), the
/// body's included, ascending, and how far up they are all known: `to`, or
/// where the spectrum's first 2000 modes end (the lower of the 2000th
/// mode's frequency and the bare beam's 2000th).
pub(super) fn poles(beam: &Beam, from: f64, to: f64) -> (Vec<f64>, f64) {
    let beam = beam.undamped();
    let wanted = (beam.theta_of_lambda(to * to) / PI).ceil() as usize + 2;
    let count = wanted.min(MAX_MODES);
    let mut poles: Vec<f64> = crate::model::spectrum::eigenvalues(&beam, count).iter().map(|e| e.lambda.sqrt()).collect();
    let known = if wanted <= MAX_MODES { to } else { poles.last().map_or(to, |&w| w.min(beam.pinned_eigenvalue(count).sqrt())).min(to) };
    poles.retain(|&w| w > from && w < known);
    (poles, known)
}

/// The zeros (module doc) in (from, to) with the beam's poles there given
/// (`to`: as far as the poles are known, [`poles`]).
pub(super) fn zeros(beam: &Beam, poles: &[f64], readings: &[Reading], inputs: &[Reading], from: f64, to: f64) -> Vec<Vec<Vec<f64>>> {
    let beam = beam.undamped();
    let h = |w: f64, r: &Reading, i: &Reading| exact_pair(&Continuum::new(&beam, Complex::new(0.0, w)), r, i).re;
    let count = ((beam.theta_of_lambda(to * to) / PI).ceil() as usize + 2).min(MAX_MODES);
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
    // per interval between singular points, Chebyshev points, and
    // geometrically closer to either end (a mode nearly at a node of l0 has
    // its zero within a hair of its pole)
    let mut points: Vec<f64> = Vec::new();
    for pair in breaks.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        points.extend((0..SAMPLES).map(|k| a + (b - a) * 0.5 * (1.0 - (PI * (k as f64 + 0.5) / SAMPLES as f64).cos())));
        for k in 4..=NEAR_ENDS {
            let d = (b - a) * 10f64.powi(-(k as i32));
            points.extend([a + d, b - d]);
        }
    }
    points.sort_by(f64::total_cmp);
    points.dedup();
    // every pair at each sample, from one continuum per frequency: H, and
    // whether its sign is above the rounding of its terms
    let values: Vec<Vec<(f64, bool)>> = points
        .iter()
        .map(|&w| {
            let c = Continuum::new(&beam, Complex::new(0.0, w));
            pairs
                .iter()
                .map(|&(r, i)| {
                    let (h, scale) = exact_pair_scaled(&c, &readings[r], &inputs[i]);
                    (h.re, h.re.abs() > RESOLVED * scale)
                })
                .collect()
        })
        .collect();
    for (p, &(r, i)) in pairs.iter().enumerate() {
        // each sign change between consecutive samples whose signs are sure,
        // over any unsure ones between (one zero, not the noise's) and over a
        // singular point where H has none (the bare beam's frequencies); one
        // through a pole of H is no zero
        let mut last: Option<(f64, f64)> = None;
        for (k, &(value, sure)) in values.iter().map(|v| &v[p]).enumerate() {
            if !sure {
                continue;
            }
            if let Some((w0, before)) = last
                && before * value < 0.0
            {
                let root = refine(|w| h(w, &readings[r], &inputs[i]), w0, points[k], before);
                if h(root, &readings[r], &inputs[i]).abs() <= 1e-6 * before.abs().max(value.abs()) {
                    found[r][i].push(root);
                }
            }
            last = Some((points[k], value));
        }
    }
    found
}

/// The root of f in [a, b] (f(a) = fa and f(b) of opposite signs) to
/// rounding: the Illinois variant of regula falsi (superlinear, both ends
/// of the bracket converge; about ten evaluations where bisection takes
/// fifty), a bisection step where the secant point falls outside.
fn refine(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, mut fa: f64) -> f64 {
    let mut fb = f(b);
    let mut side = 0;
    for _ in 0..200 {
        if b - a <= 4.0 * f64::EPSILON * a.abs().max(b.abs()) {
            break;
        }
        let secant = (a * fb - b * fa) / (fb - fa);
        let c = if secant > a && secant < b { secant } else { 0.5 * (a + b) };
        if c <= a || c >= b {
            break;
        }
        let fc = f(c);
        if fc == 0.0 {
            return c;
        }
        if (fc < 0.0) == (fa < 0.0) {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        } else {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        }
    }
    0.5 * (a + b)
}
