//! The sizes every field of a scenario is bounded by, and the numerical
//! thresholds the wings share (what counts as resolved, trusted,
//! meaningful). Together with the work model (work.rs), which bounds the
//! time and memory of every accepted scenario, they are decided before
//! anything is computed (docs/scenario.md, "What a scenario may cost").

/// Largest number of modes the spectrum is computed for.
pub const MAX_MODES: usize = 2000;
/// Largest number of plant modes a simulation propagates.
pub const MAX_SIMULATED_MODES: usize = 400;
/// Largest number of time samples.
pub const MAX_SAMPLES: usize = 200_001;
/// Largest number of x points of the deflection field or the mode shapes.
pub const MAX_FIELD_POINTS: usize = 1001;
/// Largest number of points of a gain sweep or a placement map.
pub const MAX_DESIGN_POINTS: usize = 2000;
/// Largest number of sensors, and of piezo actuators.
pub const MAX_SENSORS: usize = 2000;
pub const MAX_ACTUATORS: usize = 200;
/// Largest number of step inputs (each splits the propagation at its onset).
pub const MAX_STEPS: usize = 200;
/// Up to this many modes the analysis includes the dense A, B, C by default.
pub const DENSE_GALERKIN_MODES: usize = 100;
/// Largest error matrix (2N) for the observer's dense Schur fallback: the
/// secular iteration handles every size; beyond this a scenario it cannot
/// handle is refused at once instead of after minutes of QR sweeps.
pub const DENSE_LIMIT: usize = 400;
/// Largest model the Riccati solver takes.
pub const MAX_KALMAN_MODES: usize = 60;

/// Iteration caps of the secular iterations (the observer's anchored one,
/// the dense fallback's unanchored refinement, which runs up to twice, and
/// the Riccati equations'): the numerical tools' own.
pub use crate::numeric::secular::{MAX_ITERATIONS as SECULAR_ITERATIONS, POLISH_ITERATIONS};
/// Newton's iteration cap for each plant mode beyond N in a feedback loop
/// (from the first-order guess it settles in one or two steps).
pub const REST_MODE_ITERATIONS: usize = 8;
/// The largest growth e^x an unstable feedback loop's state may show over
/// the horizon (its energy grows by e^2x, and a double ends near e^709;
/// what is left covers the initial energy and the stiff modes' lambda_j).
pub const MAX_GROWTH_EXPONENT: f64 = 300.0;

/// A feedback loop whose eigenvalues come from a dense Schur decomposition
/// (a given gain, or spillover) is taken only where that resolves the
/// plant's slowest mode: the decomposition is exact for a matrix within
/// about eps ||M||_F of the loop's, and eps ||M||_F must stay below this
/// fraction of the lowest frequency omega_1 (a gain of 1e40 would leave
/// the plant's second mode at 0 instead of i omega_2).
pub const LOOP_RESOLUTION: f64 = 1e-6;

/// Riccati residual (relative) beyond which there is no gain at all (the
/// Kalman filter's, the LQR's): refused.
pub const MEANINGFUL_RESIDUAL: f64 = 1e-6;
/// Riccati residual (relative) above which a gain counts as approximate:
/// the analysis notes it (the Kalman filter's, the LQR's), and a feedback
/// loop's eigenvalues then come from the gain itself, not from the
/// Riccati equation's roots (which belong to the exact optimum).
pub const TRUSTED_RESIDUAL: f64 = 1e-9;

/// The largest size of any number a scenario gives (a length, a stiffness,
/// a gain, an amplitude, an initial value): beyond it products of a few
/// such numbers overflow, and a value of 1e308 was refused in the terms of
/// whatever broke first (a gain, the inputs, the sample spacing). Refused
/// where it is read, naming its field.
pub const MAX_MAGNITUDE: f64 = 1e100;

/// The most items any array of a scenario may hold (the longest a field
/// takes is a per-mode initial state of plant_modes <= 2000 values, or
/// 2000 sensors): a host refuses a longer array by its length before it
/// reads it (a Float64Array of 5e7 values was read in full, 52 s and 1.75
/// GB, before its length was refused).
pub const MAX_ITEMS: usize = 10_000;
