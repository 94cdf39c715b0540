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
//! the loop is taken whole (the fallback, within the work budget):
//! a dense Schur decomposition locates its roots, and each plant mode l
//! beyond N, whose open-loop eigenvalue i omega_l the feedback moves, is
//! refined on its own: with T(s) = sum_j c_j b_j^T / (s^2 + lambda_j) the
//! plant's transfer function and A_hat = J_N - B_N K_x - F_x C_N,
//!
//! ```text
//! det(sI - loop) = prod_j (s^2 + lambda_j) det(sI - A_hat + F_x T(s) K_x),
//! ```
//!
//! and the determinant lemma takes mode l's pole out: its root solves
//! tau (2 i omega_l + tau) + b_l^T K_x N_l(s)^-1 F_x c_l = 0, s = i omega_l +
//! tau, N_l = sI - A_hat + F_x T_(j != l)(s) K_x, by Newton's iteration in
//! tau, carried on its own: the spillover's shift of Re s keeps its digits
//! and its sign however small. The loop is simulated by the one simulator
//! (`simulate`), given K.

use crate::control::lqr;
use crate::control::structured;
use crate::error::InputError;
use crate::estimate::observer::Observer;
use crate::model::balanced::Balanced;
use crate::model::galerkin::Galerkin;
use crate::numeric::eigen::{dense_eigenvalues, slowest_decay_rate};
use crate::scenario::Control;
use nalgebra::{Complex, DMatrix, DVector};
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
    /// every closed-loop eigenvalue has re < 0
    pub stable: bool,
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
    let (eigenvalues, loop_method) = loop_spectrum(plant, n, observer, &blocks, regulated, given)?;
    let eigenvalues = in_order(eigenvalues);
    let slowest = slowest_decay_rate(&eigenvalues);
    let balanced = Balanced::of(plant);
    let spillover_modes = (n..plant.modes())
        .filter_map(|l| {
            let [open, _] = balanced.poles(l);
            let root = nearest(&eigenvalues, open);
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
        stable: eigenvalues.iter().all(|z| z.re < 0.0),
        spillover_modes,
        residual,
        method,
        uncontrollable_modes: uncontrollable,
        loop_method,
    };
    Ok(Feedback { gain, report })
}

/// The loop's eigenvalues in the documented order (docs/scenario.md), the
/// same wherever they are computed: ascending |Im| (on a grid of 1e-10 of
/// the largest |s|, so that values one rounding apart tie), the upper one
/// of a pair first, then ascending Re.
fn in_order(mut values: Vec<C64>) -> Vec<C64> {
    let grid = 1e-10 * values.iter().map(|z| z.norm()).fold(f64::MIN_POSITIVE, f64::max);
    values.sort_by(|a, b| (a.im.abs() / grid).round().total_cmp(&(b.im.abs() / grid).round()).then((a.im < 0.0).cmp(&(b.im < 0.0))).then(a.re.total_cmp(&b.re)));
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
                format!("the loop is unstable (it grows at {growth:.3e} 1/s): over {horizon} s its state would grow by e^{:.0} and its energy by e^{:.0}, beyond double precision; lower simulation.horizon or change the feedback", growth * horizon, 2.0 * growth * horizon),
            ));
        }
        Ok(())
    }
}

fn nearest(values: &[C64], target: C64) -> C64 {
    *values.iter().min_by(|a, b| (*a - target).norm_sqr().total_cmp(&(*b - target).norm_sqr())).expect("a spectrum")
}

/// The loop's blocks in balanced coordinates, each product formed once.
struct Blocks {
    /// K_x = K D_N^-1 (inputs x 2N)
    k: DMatrix<f64>,
    /// F_x = D_N F (2N x S)
    f: DMatrix<f64>,
    /// b_j . K_x, row j for every plant mode (plant_modes x 2N): the p row
    /// of mode j in B K_x
    bk: DMatrix<f64>,
    /// F_x c_j / omega_j, column j for every plant mode (2N x plant_modes,
    /// zero in the p rows): the x column of mode j in F_x C
    fc: DMatrix<f64>,
    /// A - BK = J_N - B_N K_x (2N x 2N)
    a_bk: DMatrix<f64>,
    /// A_hat = J_N - B_N K_x - F_x C_N (2N x 2N)
    a_hat: DMatrix<f64>,
}

impl Blocks {
    fn new(plant: &Galerkin, n: usize, observer: &Observer, gain: &DMatrix<f64>) -> Blocks {
        let omega: Vec<f64> = plant.lambda.iter().map(|l| l.sqrt()).collect();
        let (inputs, sensors) = (plant.inputs(), plant.sensors());
        let k = DMatrix::from_fn(inputs, 2 * n, |i, c| if c % 2 == 0 { gain[(i, c)] / omega[c / 2] } else { gain[(i, c)] });
        let f = DMatrix::from_fn(2 * n, sensors, |r, s| if r % 2 == 0 { omega[r / 2] * observer.f[(r / 2, s)] } else { 0.0 });
        let bk = DMatrix::from_fn(plant.modes(), 2 * n, |j, c| (0..inputs).map(|i| plant.b[(j, i)] * k[(i, c)]).sum::<f64>());
        let fc = DMatrix::from_fn(2 * n, plant.modes(), |r, j| if r % 2 == 0 { (0..sensors).map(|s| f[(r, s)] * plant.c[(j, s)] / omega[j]).sum::<f64>() } else { 0.0 });
        // J_N, then -B_N K_x in the p rows, then -F_x C_N in the x rows
        let mut a_bk = Balanced::of(&plant.truncated(n)).a();
        for j in 0..n {
            for c in 0..2 * n {
                a_bk[(2 * j + 1, c)] -= bk[(j, c)];
            }
        }
        let a_hat = DMatrix::from_fn(2 * n, 2 * n, |r, c| if c % 2 == 0 { a_bk[(r, c)] - fc[(r, c / 2)] } else { a_bk[(r, c)] });
        Blocks { k, f, bk, fc, a_bk, a_hat }
    }
}

/// Refuses a loop matrix `m` (balanced coordinates) whose eigenvalues a
/// dense Schur decomposition cannot tell from rounding: it is backward
/// stable, exact for a matrix within about eps ||m||_F, and that must stay
/// below [`crate::scenario::limits::LOOP_RESOLUTION`] of the plant's lowest
/// frequency. The field named is the larger part of ||m||: the gain's
/// (B K, `control`) or the observer's (F C, `observer.gamma`).
fn resolvable(m: &DMatrix<f64>, plant: &Galerkin, n: usize, blocks: &Blocks, given: bool) -> Result<(), InputError> {
    resolvable_size(m.norm(), plant, n, blocks, given, m.nrows() > 2 * n)
}

/// [`resolvable`] for a loop of Frobenius norm `size` (`whole`: the loop
/// with the plant's modes, which holds F C_P; A - BK alone holds none).
fn resolvable_size(size: f64, plant: &Galerkin, n: usize, blocks: &Blocks, given: bool, whole: bool) -> Result<(), InputError> {
    let omega_1 = plant.lambda[0].sqrt();
    let allowed = crate::scenario::limits::LOOP_RESOLUTION * omega_1 / f64::EPSILON;
    if size <= allowed {
        return Ok(());
    }
    let gain_part = blocks.bk.rows(0, n).norm();
    let observer_part = if whole { blocks.fc.norm() } else { 0.0 };
    let reason = format!(
        "its matrix (norm {size:.2e} in the balanced coordinates (omega q, p)) exceeds {allowed:.1e}, beyond which double precision no longer resolves the plant's slowest mode ({omega_1:.4} rad/s) and the eigenvalues would be rounding"
    );
    Err(if gain_part >= observer_part {
        if given {
            InputError::new("control.K", format!("is too large for the loop's eigenvalues to be computed: {reason}; lower K"))
        } else {
            InputError::new("control", format!("the LQR gain of these weights is too large for the loop's eigenvalues to be computed: {reason}; lower control.state_weight or raise control.input_weight"))
        }
    } else {
        InputError::new(
            "observer.gamma",
            format!("is too large for the feedback loop with unmodelled plant modes, which is solved whole: {reason}; lower observer.gamma, or set simulation.plant_modes = modes (the loop then separates and is exact)"),
        )
    })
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

fn unsolved() -> InputError {
    InputError::new("control", "the closed loop's eigenvalues could not be computed for this gain; lower the weights or the gain")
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
            format!("the control Riccati equation is solved only to a residual of {residual:.1e} for these weights in double precision, and the gain it gives does not stabilise the model (an eigenvalue of A - BK at Re = {worst:.3e}); bring control.state_weight and control.input_weight closer"),
        )),
    }
}

/// The loop's 2 plant_modes + 2N eigenvalues (module doc); `regulated`
/// eig(A - BK) where it is known (the Riccati roots, or the check of an
/// approximate LQR gain), else computed here from K.
fn loop_spectrum(plant: &Galerkin, n: usize, observer: &Observer, blocks: &Blocks, regulated: Option<Vec<C64>>, given: bool) -> Result<(Vec<C64>, &'static str), InputError> {
    let total = plant.modes();
    if total == n {
        // separation: eig(A - BK) and eig(A - FC)
        let regulated = match regulated {
            Some(e) => e,
            None => regulated_spectrum(plant, n, blocks, given)?,
        };
        return Ok((regulated.into_iter().chain(observer.error_eigenvalues.iter().copied()).collect(), "separation"));
    }
    if blocks.bk.iter().all(|&x| x == 0.0) {
        // no input moves the plant through K (K = 0, or b = 0): the loop is
        // block triangular, its spectrum the plant's +-i omega_j and the
        // observer's error spectrum, A_hat = A - FC (exact; a dense Schur
        // decomposition of it converged slowly on the uncoupled blocks)
        let balanced = Balanced::of(plant);
        let poles = (0..total).flat_map(|j| balanced.poles(j));
        return Ok((poles.chain(observer.error_eigenvalues.iter().copied()).collect(), "open"));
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
        return Ok((roots, "structure"));
    }
    // the fallback, within the budget
    let dimension = 2 * total + 2 * n;
    if !crate::scenario::limits::dense_loop_fits(dimension) {
        return Err(InputError::new(
            "simulation.plant_modes",
            format!("the loop's eigenvalues could not be found by its structure (a cluster of eigenvalues or one the iteration does not settle on), and a dense decomposition of its {dimension} x {dimension} matrix is beyond one analysis's work: lower simulation.plant_modes"),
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
    Ok((eigenvalues, "dense"))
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
    let noise = 64.0 * f64::EPSILON * size;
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
    structured::Structure {
        plant,
        n,
        core,
        p,
        q,
        core_eigenvalues: regulated.iter().chain(observer.error_eigenvalues.iter()).copied().collect(),
        trace,
        size,
    }
}

/// The whole loop in balanced coordinates (module doc).
fn balanced_loop(plant: &Galerkin, n: usize, blocks: &Blocks) -> DMatrix<f64> {
    let total = plant.modes();
    let d = 2 * total + 2 * n;
    let mut m = DMatrix::zeros(d, d);
    m.view_mut((0, 0), (2 * total, 2 * total)).copy_from(&Balanced::of(plant).a());
    for j in 0..total {
        for c in 0..2 * n {
            m[(2 * j + 1, 2 * total + c)] = -blocks.bk[(j, c)];
        }
    }
    for r in (0..2 * n).step_by(2) {
        for j in 0..total {
            m[(2 * total + r, 2 * j)] = blocks.fc[(r, j)];
        }
    }
    m.view_mut((2 * total, 2 * total), (2 * n, 2 * n)).copy_from(&blocks.a_hat);
    m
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
    let fc = DVector::from_fn(dimension, |r, _| C64::new((0..sensors).map(|s| blocks.f[(r, s)] * plant.c[(l, s)]).sum::<f64>(), 0.0));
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
