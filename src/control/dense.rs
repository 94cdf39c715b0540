//! The loop's eigenvalues where its structure's roots fail their checks
//! (structured.rs): the loop taken whole, within the work budget. A dense
//! Schur decomposition locates its roots, and each plant mode l beyond N,
//! whose open-loop eigenvalue i omega_l the feedback moves, is refined on
//! its own: with T(s) = sum_j c_j b_j^T / (s^2 + lambda_j) the plant's
//! transfer function and A_hat = J_N - B_N K_x - F_x C_N,
//!
//! ```text
//! det(sI - loop) = prod_j (s^2 + lambda_j) det(sI - A_hat + F_x T(s) K_x),
//! ```
//!
//! and the determinant lemma takes mode l's pole out: its root solves
//! tau (2 i omega_l + tau) + b_l^T K_x N_l(s)^-1 F_x c_l = 0, s = i omega_l +
//! tau, N_l = sI - A_hat + F_x T_(j != l)(s) K_x, by Newton's iteration in
//! tau, carried on its own: the spillover's shift of Re s keeps its digits
//! and its sign however small.

use crate::control::blocks::{Blocks, balanced_loop, resolvable, unsolved};
use crate::error::InputError;
use crate::model::balanced::Balanced;
use crate::model::galerkin::{Galerkin, row_products};
use crate::numeric::eigen::dense_eigenvalues;
use nalgebra::{Complex, DMatrix, DVector};

type C64 = Complex<f64>;

/// The loop's 2 plant_modes + 2N eigenvalues by the dense decomposition,
/// refined ([`refined`]) and checked as a set against the loop's trace;
/// refused where the decomposition is beyond the budget or cannot resolve
/// the loop (`given`: K was the user's). With the roots, the rounding of
/// their real parts ([`rounding`]).
pub(super) fn loop_roots(plant: &Galerkin, n: usize, blocks: &Blocks, given: bool) -> Result<(Vec<C64>, f64), InputError> {
    let total = plant.modes();
    let dimension = 2 * total + 2 * n;
    if !crate::scenario::work::dense_loop_fits(dimension) {
        return Err(InputError::new(
            "simulation.plant_modes",
            format!(
                "the loop's eigenvalues could not be found by its structure (a cluster of eigenvalues or one the iteration does not settle on), and a dense decomposition of its {dimension} x {dimension} matrix is beyond one analysis's work: lower simulation.plant_modes"
            ),
        ));
    }
    let whole = balanced_loop(plant, n, blocks);
    resolvable(&whole, plant, n, blocks, given)?;
    let size = whole.norm();
    let trace = whole.trace();
    let located = dense_eigenvalues(whole, 100 * dimension.max(10)).ok_or_else(unsolved)?;
    crate::progress::report(0.8);
    let eigenvalues = refined(plant, n, blocks, located, size);
    // the roots' sum is the loop's trace: a root counted twice, or lost,
    // shows here (they are located by one decomposition and refined each
    // from its own place, so this is a check, not a repair)
    let sum: f64 = eigenvalues.iter().map(|z| z.re).sum();
    if !((sum - trace).abs() <= 1e-8 * (size * dimension as f64).max(trace.abs())) {
        return Err(unsolved());
    }
    Ok((eigenvalues, rounding(size)))
}

/// What a real part of the decomposition's can hold: 64 eps ||M||_F, the
/// loop of Frobenius norm `size` (a real part within it of 0 is rounding).
fn rounding(size: f64) -> f64 {
    64.0 * f64::EPSILON * size
}

/// The loop's eigenvalues from the Schur values `located` (exact for a
/// matrix within about eps ||M||_F = eps `size` of the loop's): each one
/// near the imaginary axis, within half a gap of a plant pole i omega_l,
/// is refined where it was located, by Newton's iteration anchored at that
/// pole ([`refine_at`]: its offset from the pole carried on its own, so a
/// spillover shift of Re s keeps its digits and its sign however small),
/// and kept only where the iteration settles within the Schur value's own
/// uncertainty and on a root no other value settled on; the others, far
/// from every plant pole (damped by the feedback, or moved far), keep their
/// Schur values, whose real parts are then far above rounding (a real part
/// within 64 eps ||M||_F of zero is rounding: it is reported as 0). No root
/// is ever assigned to two places: each refinement starts from its own
/// located value, never from the open-loop pole (from i omega_l a strongly
/// coupled mode's Newton iteration could settle on another mode's root).
fn refined(plant: &Galerkin, n: usize, blocks: &Blocks, mut located: Vec<C64>, size: f64) -> Vec<C64> {
    let balanced = Balanced::of(plant);
    // the plant's poles in the upper half plane (i omega_l undamped); an
    // overdamped mode's are real and anchor nothing here
    let upper_poles: Vec<C64> = (0..plant.modes()).map(|l| balanced.poles(l)[0]).collect();
    let anchors: Vec<usize> = (0..upper_poles.len()).filter(|&l| upper_poles[l].im > 0.0).collect();
    let heights: Vec<f64> = anchors.iter().map(|&l| upper_poles[l].im).collect();
    let noise = rounding(size);
    // the upper values, each with its conjugate's index (Schur gives exact pairs)
    let mut partner = vec![usize::MAX; located.len()];
    for i in 0..located.len() {
        if located[i].im > 0.0 && partner[i] == usize::MAX {
            let target = located[i].conj();
            let j = (0..located.len())
                .filter(|&j| located[j].im < 0.0 && partner[j] == usize::MAX)
                .min_by(|&a, &b| (located[a] - target).norm().total_cmp(&(located[b] - target).norm()));
            if let Some(j) = j {
                partner[i] = j;
                partner[j] = i;
            }
        }
    }
    let upper: Vec<usize> = (0..located.len()).filter(|&i| located[i].im > 0.0 && partner[i] != usize::MAX).collect();
    let mut roots: Vec<(usize, C64)> = Vec::new();
    for (count, &i) in upper.iter().enumerate() {
        crate::progress::report(0.8 + 0.2 * count as f64 / upper.len() as f64);
        let z = located[i];
        // the nearest plant pole, and half the gap to its neighbours
        let Some(k) = (0..anchors.len()).min_by(|&a, &b| (z.im - heights[a]).abs().total_cmp(&(z.im - heights[b]).abs())) else { continue };
        let l = anchors[k];
        let gap = crate::numeric::aberth::anchor_gap(&heights, k, 2.0 * heights[k]);
        let start = z - upper_poles[l];
        if start.norm() >= 0.5 * gap {
            continue;
        }
        let Some(root) = refine_at(plant, n, blocks, l, start) else { continue };
        // settled where it started, to the Schur value's accuracy
        if (root - z).norm() <= 1e4 * noise + 1e-8 * z.norm() {
            roots.push((i, root));
        }
    }
    // two values that settled on one root: neither is trusted
    let mut keep = vec![true; roots.len()];
    for a in 0..roots.len() {
        for b in a + 1..roots.len() {
            if (roots[a].1 - roots[b].1).norm() <= 1e-12 * roots[a].1.norm() {
                keep[a] = false;
                keep[b] = false;
            }
        }
    }
    let mut exact = vec![false; located.len()];
    for ((i, root), _) in roots.into_iter().zip(keep).filter(|(_, k)| *k) {
        located[i] = root;
        located[partner[i]] = root.conj();
        exact[i] = true;
        exact[partner[i]] = true;
    }
    for (z, _) in located.iter_mut().zip(exact).filter(|(_, e)| !e) {
        if z.re.abs() <= noise {
            z.re = 0.0;
        }
    }
    located
}

/// The root s = i omega_l + tau of the loop's characteristic equation next
/// to plant mode l's pole (module doc), by Newton's iteration on h(tau)
/// from `start`; the identity holds for every plant mode (those of the
/// observer's model too). None where it does not settle.
fn refine_at(plant: &Galerkin, n: usize, blocks: &Blocks, l: usize, start: C64) -> Option<C64> {
    // the mode's pole in the upper half plane (i omega_l undamped)
    let pole = Balanced::of(plant).poles(l)[0];
    let (inputs, sensors) = (plant.inputs(), plant.sensors());
    let dimension = 2 * n;
    let bk = DVector::from_fn(dimension, |c, _| C64::new(blocks.bk[(l, c)], 0.0)).transpose();
    let fc = row_products(&blocks.f, &plant.c.rows(l, 1).into_owned()).map(|x| C64::new(x, 0.0));
    if bk.iter().all(|z| z.norm() == 0.0) || fc.iter().all(|z| z.norm() == 0.0) {
        // neither moved nor seen: the feedback leaves it where it was
        return Some(pole);
    }
    let f = blocks.f.map(|x| C64::new(x, 0.0));
    let k = blocks.k.map(|x| C64::new(x, 0.0));
    let a_hat = blocks.a_hat.map(|x| C64::new(x, 0.0));
    // k_l(s) and its derivative
    let drive = |s: C64| -> Option<(C64, C64)> {
        let mut t = DMatrix::<C64>::zeros(sensors, inputs);
        let mut t_prime = DMatrix::<C64>::zeros(sensors, inputs);
        for j in (0..plant.modes()).filter(|&j| j != l) {
            let d = plant.damping[j];
            let inverse = (s * s + d * s + plant.lambda[j]).inv();
            for a in 0..sensors {
                for b in 0..inputs {
                    let cb = plant.c[(j, a)] * plant.b[(j, b)];
                    t[(a, b)] += cb * inverse;
                    t_prime[(a, b)] -= cb * (2.0 * s + d) * inverse * inverse;
                }
            }
        }
        let mut nl = &f * &t * &k - &a_hat;
        for i in 0..dimension {
            nl[(i, i)] += s;
        }
        let mut nl_prime = &f * &t_prime * &k;
        for i in 0..dimension {
            nl_prime[(i, i)] += C64::new(1.0, 0.0);
        }
        let lu = nl.lu();
        let x = lu.solve(&fc)?;
        let value = (&bk * &x)[(0, 0)];
        let y = lu.solve(&(&nl_prime * &x))?;
        Some((value, -(&bk * &y)[(0, 0)]))
    };
    // (s - pole)(s - conj(pole)) = tau (tau + pole - conj(pole)): 2 i omega_l undamped
    let (i_omega, span) = (pole, pole - pole.conj());
    let mut tau = start;
    for _ in 0..crate::scenario::limits::REST_MODE_ITERATIONS {
        let (value, slope) = drive(i_omega + tau)?;
        let h = tau * (span + tau) + value;
        let h_prime = span + 2.0 * tau + slope;
        let step = h / h_prime;
        if !(step.re.is_finite() && step.im.is_finite()) {
            return None;
        }
        tau -= step;
        if step.norm() <= 4.0 * f64::EPSILON * tau.norm().max(f64::MIN_POSITIVE) {
            return Some(i_omega + tau);
        }
    }
    None
}
