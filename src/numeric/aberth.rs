//! Aberth's simultaneous iteration for the roots of a secular equation that
//! sit next to known anchors (the poles of `observer` and `kalman`), each
//! root written as its anchor plus an offset carried on its own, so that a
//! root 1e-16 from its anchor keeps its digits. The roots come with their
//! conjugates, which repel like the others but need no update of their own.

use nalgebra::Complex;

type C64 = Complex<f64>;

/// Distance from the anchor `sorted[a]` of an ascending list to its
/// neighbours, and at most `edge` (the distance to a pole beyond the list):
/// how far root a may move before it meets another root's anchor.
pub fn anchor_gap(sorted: &[f64], a: usize, edge: f64) -> f64 {
    let mut gap = edge;
    if a > 0 {
        gap = gap.min(sorted[a] - sorted[a - 1]);
    }
    if a + 1 < sorted.len() {
        gap = gap.min(sorted[a + 1] - sorted[a]);
    }
    gap
}

/// Refines `offsets` (root k = anchors[k] + offsets[k]) until every Newton
/// correction is below rounding; `newton(k, offset)` returns p/p' at root k.
/// False when a correction is not finite or `max_iterations` do not settle.
pub fn refine_with_conjugates(anchors: &[C64], offsets: &mut [C64], max_iterations: usize, newton: impl FnMut(usize, C64) -> Option<C64>) -> bool {
    iterate(anchors, offsets, max_iterations, newton, true)
}

/// Refines `offsets` (root k = anchors[k] + offsets[k]) without assuming
/// conjugate pairs: every root is iterated on its own, so that a pair can
/// split into two real roots (an over-damped closed loop's); the anchors may
/// repeat (two roots next to one anchor). As [`refine_with_conjugates`]
/// otherwise.
pub fn refine(anchors: &[C64], offsets: &mut [C64], max_iterations: usize, newton: impl FnMut(usize, C64) -> Option<C64>) -> bool {
    iterate(anchors, offsets, max_iterations, newton, false)
}

/// Aberth's iteration, each root repelled by the others (and by their
/// conjugates and its own with `conjugates`).
fn iterate(anchors: &[C64], offsets: &mut [C64], max_iterations: usize, mut newton: impl FnMut(usize, C64) -> Option<C64>, conjugates: bool) -> bool {
    let n = anchors.len();
    let mut done = vec![false; n];
    for _ in 0..max_iterations {
        let mut all_done = true;
        for k in 0..n {
            if done[k] {
                continue;
            }
            let Some(correction) = newton(k, offsets[k]) else { return false };
            // r_k - r_l = (a_k - a_l) + (t_k - t_l), and the same with the
            // conjugates, the anchors' differences taken first (exact)
            let mut repulsion = if conjugates { ((anchors[k] - anchors[k].conj()) + (offsets[k] - offsets[k].conj())).inv() } else { C64::new(0.0, 0.0) };
            for l in (0..n).filter(|&l| l != k) {
                let other = ((anchors[k] - anchors[l]) + (offsets[k] - offsets[l])).inv();
                repulsion += if conjugates { other + ((anchors[k] - anchors[l].conj()) + (offsets[k] - offsets[l].conj())).inv() } else { other };
            }
            let step = correction / (C64::new(1.0, 0.0) - correction * repulsion);
            if !(step.re.is_finite() && step.im.is_finite()) {
                return false;
            }
            offsets[k] -= step;
            if step.norm() <= 4.0 * f64::EPSILON * offsets[k].norm() || step.norm() < f64::MIN_POSITIVE {
                done[k] = true;
            } else {
                all_done = false;
            }
        }
        if all_done {
            return true;
        }
    }
    false
}
