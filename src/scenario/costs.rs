//! What each algorithm of the analysis costs at worst, in operations
//! (multiply-adds and their like), as the work model (work.rs) counts
//! them: the formulas and the measured constants, knowing nothing of a
//! scenario.

use crate::scenario::limits::{POLISH_ITERATIONS, SECULAR_ITERATIONS};

/// The structured loop spectrum's secant iterations per eigenvalue, as the
/// work model counts them (measured: 3 to 8; the cap is
/// [`crate::control::structured::SECANT_ITERATIONS`], and where the roots
/// fail their checks the dense fallback is refused beyond the budget).
pub(super) const STRUCTURED_ITERATIONS: f64 = 10.0;

/// Operations of one evaluation of the continuum's Green's function: a few
/// complex sines and exponentials (the modal series below |mu l| = 0.05,
/// up to 3e5, is rare enough not to be counted).
pub(super) const FREQUENCY_EVALUATION: f64 = 400.0;

/// Operations of `iterations` sweeps of a secular iteration over `roots`
/// roots with `anchors` poles and an r x r complex matrix per evaluation.
pub(super) fn secular(iterations: usize, roots: f64, anchors: f64, r: f64) -> f64 {
    2.0 * iterations as f64 * roots * (anchors * (r * r + 4.0) + r * r * r)
}

/// Operations of a dense real Schur decomposition of an n x n matrix
/// (measured: about 4 ns (2N)^3 for the error matrices, BENCHMARKS.md).
pub(super) fn schur(n: f64) -> f64 {
    12.0 * n * n * n
}

/// A loop of dimension d (a 4N core and `rest` residual modes) simulated
/// by its eigenvectors (simulate/spectral.rs): the core reduced once, per
/// eigenvalue, right and left, (S + 3) complex solves of the core in
/// Hessenberg form and two products with the loop, the residual blocks'
/// sums for each, the inputs' particular solutions alike; then per sample
/// one real product of `rows` rows of V (d + exosystem columns), by the
/// packed kernel (numeric/kernel.rs), which runs at several times the
/// budget's rate of operations: measured natively at N = 60 with a
/// 2000-mode plant (d = 4120), 199 samples more took 0.45 s, half a
/// budget operation per multiply-add (BENCHMARKS.md, 2026-12-21).
#[allow(clippy::too_many_arguments)]
pub(super) fn by_eigenvectors(core: f64, d: f64, rows: f64, rest: f64, s: f64, inputs: f64, exo: f64, samples: f64) -> f64 {
    let eigenvectors = d * (8.0 * core * core * (s + 5.0) + 40.0 * rest * s * inputs);
    let particular = exo * (8.0 * core * core * (s + 1.0) + 40.0 * rest * s * inputs);
    let products = samples * (0.5 * rows * (d + exo) + 12.0 * d);
    10.0 * core.powi(3) + eigenvectors + particular + products
}

/// The observer's error spectrum at worst: the anchored secular iteration
/// to its cap, then the dense fallback (Schur, and the unanchored
/// refinement twice to its cap) where it applies.
pub(super) fn observer(n: f64, r: f64, dense: bool) -> f64 {
    let fallback = if dense { schur(2.0 * n) + 2.0 * secular(POLISH_ITERATIONS, 2.0 * n, n, r) } else { 0.0 };
    secular(SECULAR_ITERATIONS, n, n, r) + fallback
}

/// Operations of Pade scaling and squaring for exp of a d x d matrix.
pub(super) fn expm(d: f64) -> f64 {
    30.0 * d * d * d
}

/// One exponential of the feedback loop's matrix (d x d), Pade scaling and
/// squaring: measured 0.8 s natively at d = 809 (a plant of 400 modes, 17
/// squarings; BENCHMARKS.md), 3 d^3 operations at the budget's rate; its
/// squarings are bounded, the plant's omega h by the simulation's phase
/// limit and the gains' part by the loop's resolution limit, to 55 at worst
/// (about 8 d^3). A step input takes two more (to its onset and on to the
/// next sample, [`crate::simulate::propagate`]).
pub(super) fn loop_expm(d: f64) -> f64 {
    8.0 * d * d * d
}
