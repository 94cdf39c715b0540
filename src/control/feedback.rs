//! Observer-based feedback (the paper's future work): u = u_ext - K z_hat
//! through every input, z_hat the state of Theorem 1's observer, which knows
//! the u it applies. The loop holds the whole plant (plant_modes modes) and
//! the observer (N modes): in balanced coordinates x = (omega_j q_j, p_j),
//!
//! ```text
//! [x_plant]'   [ J_P           -B_P K_x              ] [x_plant]   [B_P]
//! [x_hat  ]  = [ F_x C_P   J_N - B_N K_x - F_x C_N  ] [x_hat  ] + [B_N] u_ext.
//! ```
//!
//! Without spillover (plant_modes = N) its spectrum is eig(A - BK) ∪
//! eig(A - FC) (separation), both known to full relative accuracy (the LQR's
//! secular roots, the observer's). With spillover its structure gives every
//! eigenvalue from a scalar equation anchored at its open-loop value
//! (structured.rs: the core of the first N plant modes and the observer,
//! the residual modes through the inputs and sensors), at a cost linear in
//! the plant's modes per eigenvalue. Where those roots fail their checks,
//! the loop is taken whole (dense.rs: the fallback, within the work
//! budget). The loop's blocks are formed once (blocks.rs). The loop is
//! simulated by the one simulator (`simulate`), given K.
//! (`simulate`), given K.

use crate::control::blocks::{Blocks, balanced_loop, resolvable, resolvable_size, unsolved};
use crate::control::dense;
use crate::control::lqr;
use crate::control::structured;
use crate::error::InputError;
use crate::estimate::observer::Observer;
use crate::model::balanced::Balanced;
use crate::model::galerkin::Galerkin;
use crate::numeric::eigen::{dense_eigenvalues, slowest_decay_rate};
use crate::numeric::nearest::Nearest;
use crate::scenario::Control;
use nalgebra::{Complex, DMatrix};
use serde::Serialize;

type C64 = Complex<f64>;

/// The feedback's report (contract.md, "Feedback control").
#[derive(Clone, Debug, PartialEq, Serialize)]
#[allow(non_snake_case)]
pub struct ControlReport {
    /// K (inputs x 2N), state order (q_1, p_1, ...)
    pub K: Vec<Vec<f64>>,
    /// [re, im] of the whole loop: 2 plant_modes + 2N
    pub closed_loop_eigenvalues: Vec<[f64; 2]>,
    /// [re, im] of the same loop without feedback (K = 0): the plant's +-i
    /// omega_j, two per plant mode, then the observer's error eigenvalues
    pub open_loop_eigenvalues: Vec<[f64; 2]>,
    /// -max re
    pub slowest_decay_rate: f64,
    /// every closed-loop eigenvalue has re < 0, beyond its rounding
    pub stable: bool,
    /// "stable", "unstable" (an eigenvalue right of the axis beyond its
    /// rounding) or "marginal" (none right of it, but one on the axis or
    /// within rounding of it: which side rounding would decide)
    pub verdict: &'static str,
    /// the rounding of the real parts the verdict judged (1/s): 0 where
    /// each has full relative accuracy (separation, structure, open: only
    /// a real part on the axis is marginal), 64 eps ||M||_F for the dense
    /// decomposition (its real parts within it of 0 are reported as 0)
    pub rounding: f64,
    /// the plant modes beyond N whose closed-loop eigenvalue moved right of
    /// the open-loop one (re > 0: the open-loop modes are undamped)
    pub spillover_modes: Vec<SpilloverMode>,
    /// the control Riccati equation's relative residual (null for a given K)
    pub residual: Option<f64>,
    /// "secular" or "sign" (the LQR's solver), "none" (no mode any input
    /// moves: K = 0), "given"
    pub method: &'static str,
    /// 1-based observer modes no input moves (controllability margin at most
    /// 1e-9: the LQR leaves them undamped, and no gain reaches them)
    pub uncontrollable_modes: Vec<usize>,
    /// how the loop's eigenvalues were found: "separation" (no spillover:
    /// eig(A - BK) and eig(A - FC)), "open" (no input moves the plant: the
    /// open loop's), "structure" (the residual modes' and the core's scalar
    /// equations, structured.rs) or "dense" (a Schur decomposition of the
    /// whole loop, refined: where the structured roots fail their checks)
    pub loop_method: &'static str,
}

/// A plant mode the spillover destabilises.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SpilloverMode {
    /// 1-based mode number
    pub mode: usize,
    pub open_loop: [f64; 2],
    pub closed_loop: [f64; 2],
    /// how far right it moved (re of the closed-loop eigenvalue)
    pub shift: f64,
}

/// The feedback of a scenario, designed and analysed.
#[derive(Clone)]
pub struct Feedback {
    /// K in the model's coordinates (inputs x 2N)
    pub gain: DMatrix<f64>,
    pub report: ControlReport,
}

/// Designs K (`control`) for the observer's model and analyses the whole
/// loop with the plant's `plant_modes` modes.
pub fn feedback(plant: &Galerkin, n: usize, observer: &Observer, control: &Control) -> Result<Feedback, InputError> {
    let model = plant.truncated(n);
    let (gain, residual, method, regulated, uncontrollable) = match control {
        Control::Lqr { state_weight, input_weight } => {
            let r = lqr::lqr(&model, *state_weight, input_weight)?;
            // the Riccati roots are eig(A - BK) of the exact optimum: only
            // where K is that to rounding (else the loop's from K itself)
            let regulated = (r.residual <= crate::scenario::limits::TRUSTED_RESIDUAL).then_some(r.eigenvalues);
            (r.gain, Some(r.residual), r.method, regulated, r.uncontrollable)
        }
        Control::Gain { k } => {
            let unmoved = (0..n).filter(|&j| !model.controllable(j)).map(|j| j + 1).collect();
            (DMatrix::from_fn(k.len(), 2 * n, |i, j| k[i][j]), None, "given", None, unmoved)
        }
    };
    let given = matches!(control, Control::Gain { .. });
    let blocks = Blocks::new(plant, n, observer, &gain);
    // an LQR only near the optimum: eig(A - BK) from K, checked once and
    // used as the loop's regulated part
    let regulated = match (regulated, residual) {
        (None, Some(residual)) => {
            let from_gain = regulated_spectrum(plant, n, &blocks, false)?;
            stabilises(&Balanced::of(&model), &from_gain, &uncontrollable, residual)?;
            Some(from_gain)
        }
        (regulated, _) => regulated,
    };
    let (eigenvalues, loop_method, rounding) = loop_spectrum(plant, n, observer, &blocks, regulated, given)?;
    let eigenvalues = in_order(eigenvalues);
    let verdict = verdict(&eigenvalues, rounding);
    let slowest = slowest_decay_rate(&eigenvalues);
    let balanced = Balanced::of(plant);
    let nearest = Nearest::new(&eigenvalues);
    let spillover_modes = (n..plant.modes())
        .filter_map(|l| {
            let [open, _] = balanced.poles(l);
            let root = eigenvalues[nearest.index(open).expect("a spectrum")];
            (root.re > 0.0).then(|| SpilloverMode { mode: l + 1, open_loop: [open.re, open.im], closed_loop: [root.re, root.im], shift: root.re - open.re })
        })
        .collect();
    let report = ControlReport {
        K: (0..gain.nrows()).map(|i| gain.row(i).iter().copied().collect()).collect(),
        closed_loop_eigenvalues: eigenvalues.iter().map(|z| [z.re, z.im]).collect(),
        open_loop_eigenvalues: (0..plant.modes())
            .flat_map(|j| balanced.poles(j).map(|z| [z.re, z.im]))
            .chain(observer.error_eigenvalues.iter().map(|z| [z.re, z.im]))
            .collect(),
        slowest_decay_rate: slowest,
        stable: verdict == "stable",
        verdict,
        rounding,
        spillover_modes,
        residual,
        method,
        uncontrollable_modes: uncontrollable,
        loop_method,
    };
    Ok(Feedback { gain, report })
}

/// The loop's verdict from its eigenvalues, their real parts judged
/// against their rounding (issue 40, 1: a verdict that rounding decided
/// flipped between platforms): "unstable" where one lies right of the axis
/// beyond it, "marginal" where none does but one lies within it of the
/// axis (on it: a mode no input moves, undamped), else "stable".
fn verdict(eigenvalues: &[C64], rounding: f64) -> &'static str {
    let rightmost = eigenvalues.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
    if rightmost > rounding {
        "unstable"
    } else if rightmost >= -rounding {
        "marginal"
    } else {
        "stable"
    }
}

/// The loop's eigenvalues in the documented order (docs/scenario.md), the
/// same wherever they are computed: ascending |Im| (on a grid of 1e-10 of
/// the largest |s|, so that values one rounding apart tie), the upper one
/// of a pair first, then ascending Re.
fn in_order(mut values: Vec<C64>) -> Vec<C64> {
    let grid = 1e-10 * values.iter().map(|z| z.norm()).fold(f64::MIN_POSITIVE, f64::max);
    values
        .sort_by(|a, b| (a.im.abs() / grid).round().total_cmp(&(b.im.abs() / grid).round()).then((a.im < 0.0).cmp(&(b.im < 0.0))).then(a.re.total_cmp(&b.re)));
    values
}

impl Feedback {
    /// Refuses an unstable loop before it is simulated where its state
    /// would grow beyond double precision over `horizon` (e^x, x above
    /// [`crate::scenario::limits::MAX_GROWTH_EXPONENT`]).
    pub fn simulable(&self, horizon: f64) -> Result<(), InputError> {
        let growth = -self.report.slowest_decay_rate;
        if growth * horizon > crate::scenario::limits::MAX_GROWTH_EXPONENT {
            return Err(InputError::new(
                "control",
                format!(
                    "the loop is unstable (it grows at {growth:.3e} 1/s): over {horizon} s its state would grow by e^{:.0} and its energy by e^{:.0}, beyond double precision; lower simulation.horizon or change the feedback",
                    growth * horizon,
                    2.0 * growth * horizon
                ),
            ));
        }
        Ok(())
    }
}

/// eig(A - BK) of the observer's model from K itself (dense Schur), in
/// balanced coordinates.
fn regulated_spectrum(plant: &Galerkin, n: usize, blocks: &Blocks, given: bool) -> Result<Vec<C64>, InputError> {
    resolvable(&blocks.a_bk, plant, n, blocks, given)?;
    let noise = 64.0 * f64::EPSILON * blocks.a_bk.norm();
    let mut values = dense_eigenvalues(blocks.a_bk.clone(), 100 * (2 * n).max(10)).ok_or_else(unsolved)?;
    // a real part of rounding size is none (a mode no input moves)
    for z in values.iter_mut().filter(|z| z.re.abs() <= noise) {
        z.re = 0.0;
    }
    Ok(values)
}

/// Refuses an LQR gain that is only near the optimum (its Riccati residual
/// above [`crate::scenario::limits::TRUSTED_RESIDUAL`]) and does not stabilise the
/// model it was designed for: an eigenvalue of A - BK with Re >= 0 other
/// than the +-i omega_j of the modes no input moves.
fn stabilises(model: &Balanced, regulated: &[C64], uncontrollable: &[usize], residual: f64) -> Result<(), InputError> {
    let mut left: Vec<C64> = regulated.to_vec();
    for &mode in uncontrollable {
        for target in model.poles(mode - 1) {
            if let Some((i, _)) = left.iter().enumerate().min_by(|a, b| (*a.1 - target).norm().total_cmp(&(*b.1 - target).norm())) {
                left.swap_remove(i);
            }
        }
    }
    match left.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max) {
        worst if worst < 0.0 => Ok(()),
        worst => Err(InputError::new(
            "control",
            format!(
                "the control Riccati equation is solved only to a residual of {residual:.1e} for these weights in double precision, and the gain it gives does not stabilise the model (an eigenvalue of A - BK at Re = {worst:.3e}); bring control.state_weight and control.input_weight closer"
            ),
        )),
    }
}

/// The loop's 2 plant_modes + 2N eigenvalues (module doc); `regulated`
/// eig(A - BK) where it is known (the Riccati roots, or the check of an
/// approximate LQR gain), else computed here from K; with the method and
/// the rounding of the real parts (0 but for the dense decomposition: each
/// of the others has full relative accuracy).
fn loop_spectrum(
    plant: &Galerkin,
    n: usize,
    observer: &Observer,
    blocks: &Blocks,
    regulated: Option<Vec<C64>>,
    given: bool,
) -> Result<(Vec<C64>, &'static str, f64), InputError> {
    let total = plant.modes();
    if total == n {
        // separation: eig(A - BK) and eig(A - FC)
        let regulated = match regulated {
            Some(e) => e,
            None => regulated_spectrum(plant, n, blocks, given)?,
        };
        return Ok((regulated.into_iter().chain(observer.error_eigenvalues.iter().copied()).collect(), "separation", 0.0));
    }
    if blocks.bk.iter().all(|&x| x == 0.0) {
        // no input moves the plant through K (K = 0, or b = 0): the loop is
        // block triangular, its spectrum the plant's +-i omega_j and the
        // observer's error spectrum, A_hat = A - FC (exact; a dense Schur
        // decomposition of it converged slowly on the uncoupled blocks)
        let balanced = Balanced::of(plant);
        let poles = (0..total).flat_map(|j| balanced.poles(j));
        return Ok((poles.chain(observer.error_eigenvalues.iter().copied()).collect(), "open", 0.0));
    }
    // by the loop's structure first (structured.rs): the core's spectrum is
    // the separation's, the residual modes meet it through the inputs and
    // sensors only; the dense decomposition where its checks fail
    let regulated = match regulated {
        Some(e) => e,
        None => regulated_spectrum(plant, n, blocks, given)?,
    };
    let structure = structure(plant, n, observer, blocks, &regulated);
    resolvable_size(structure.size, plant, n, blocks, given, true)?;
    if let Some(roots) = structured::loop_roots(&structure) {
        return Ok((roots, "structure", 0.0));
    }
    // the fallback, within the budget (dense.rs)
    let (roots, rounding) = dense::loop_roots(plant, n, blocks, given)?;
    Ok((roots, "dense", rounding))
}

/// The loop's structure (structured.rs): the core loop of the plant's
/// first N modes and the observer (4N x 4N, balanced coordinates), with
/// its spectrum by separation (`regulated` eig(A - BK), then the observer's
/// error eigenvalues), P and Q, and the whole loop's trace and Frobenius
/// norm from its blocks.
fn structure<'a>(plant: &'a Galerkin, n: usize, observer: &Observer, blocks: &Blocks, regulated: &[C64]) -> structured::Structure<'a> {
    let core = balanced_loop(&plant.truncated(n), n, blocks);
    let (sensors, inputs) = (plant.sensors(), plant.inputs());
    let p = DMatrix::from_fn(4 * n, sensors, |r, a| if r >= 2 * n { blocks.f[(r - 2 * n, a)] } else { 0.0 });
    let q = DMatrix::from_fn(inputs, 4 * n, |b, c| if c >= 2 * n { blocks.k[(b, c - 2 * n)] } else { 0.0 });
    let balanced = Balanced::of(plant);
    let trace = -balanced.damping.iter().sum::<f64>() + blocks.a_hat.trace();
    let plant_part: f64 = (0..plant.modes()).map(|j| 2.0 * plant.lambda[j] + balanced.damping[j] * balanced.damping[j]).sum();
    let size = (plant_part + blocks.bk.norm_squared() + blocks.fc.norm_squared() + blocks.a_hat.norm_squared()).sqrt();
    structured::Structure { plant, n, core, p, q, core_eigenvalues: regulated.iter().chain(observer.error_eigenvalues.iter()).copied().collect(), trace, size }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check on an approximate LQR gain: the +-i omega_j of a mode no
    /// input moves are set aside (even a hair off the axis), every other
    /// eigenvalue must lie left of it.
    #[test]
    fn an_approximate_gain_must_stabilise_all_but_the_modes_no_input_moves() {
        let lambda = Balanced::new(&[4.0, 100.0]);
        let damped = [C64::new(-1.0, 2.0), C64::new(-1.0, -2.0)];
        let undamped = [C64::new(1e-15, 10.0), C64::new(1e-15, -10.0)];
        let both = [damped, undamped].concat();
        assert!(stabilises(&lambda, &both, &[2], 1e-7).is_ok());
        let e = stabilises(&lambda, &both, &[], 1e-7).expect_err("mode 2 is not damped");
        assert_eq!(e.field, "control");
        assert!(e.message.contains("does not stabilise") && e.message.contains("1.0e-7"), "{e}");
        let unstable = [C64::new(0.5, 2.0), C64::new(0.5, -2.0), undamped[0], undamped[1]];
        assert!(stabilises(&lambda, &unstable, &[2], 1e-7).is_err(), "mode 1 grows");
    }
}
