//! The simulation wing: one simulator for every system the tool composes,
//! the plant with Theorem 1's observer of its first N modes, without
//! feedback or with u = u_ext - K z_hat, propagated exactly on a time grid
//! (model.md, "Time propagation"); and the noisy error of an observer driven
//! by sampled measurement noise (`noise`).
//!
//! - `plant`: the plant alone, mode by mode (cached by the caller: a change
//!   of gains reuses it);
//! - `observed`: the observer's error against it (no feedback);
//! - `closed`: the loop with K;
//! - `exosystem`, `propagate`: the inputs as states, the exact propagation;
//! - `series`: the simulated series and what Theorem 1 guarantees of them,
//!   each kind of per-mode or per-sensor series in one buffer (`rows`).

pub mod closed;
pub mod driven;
pub mod exosystem;
pub mod noise;
pub mod observed;
pub mod plant;
pub mod propagate;
pub mod rows;
pub mod series;
pub mod spectral;

use crate::error::InputError;
use crate::estimate::observer::Observer;
use crate::model::galerkin::Galerkin;
use crate::model::modes::Mode;
use crate::scenario::{Initial, Input, SimulationSpec};
use nalgebra::{Complex, DMatrix};

pub use plant::{PlantResponse, plant_response};
pub use rows::{Filling, Rows};
pub use series::{ControlSeries, DeflectionField, Simulation};

/// The system simulated: a plant of `plant.modes()` modes, Theorem 1's
/// observer of its first N, and the feedback K when there is one.
pub struct Loop<'a> {
    pub plant: &'a Galerkin,
    /// the plant's modes (the deflection field's shapes)
    pub modes: &'a [Mode],
    pub observer: &'a Observer,
    /// K (inputs x 2N): u = u_ext - K z_hat; None without feedback
    pub gain: Option<&'a DMatrix<f64>>,
    /// the loop's eigenvalues with the gain (2 plant_modes + 2N; empty
    /// without it), which its simulation by eigenvectors starts from
    pub eigenvalues: &'a [Complex<f64>],
    /// the body's kappa and m, which weigh the error measures of Figs. 1-3
    pub kappa: f64,
    pub m: f64,
}

impl Loop<'_> {
    /// The observer's N modes.
    pub fn n(&self) -> usize {
        self.observer.f.nrows()
    }
}

/// How it is run: the inputs, the initial states and the time grid.
pub struct Run<'a> {
    pub input: &'a Input,
    pub initial: &'a Initial,
    pub spec: &'a SimulationSpec,
}

/// The loop simulated on the run's grid; `open_loop` is the plant's own
/// response to the run (its state without feedback, and the reference the
/// feedback's energy is compared with).
pub fn simulate(lp: &Loop, run: &Run, open_loop: &PlantResponse) -> Result<Simulation, InputError> {
    match lp.gain {
        None => observed::simulate(lp, run, open_loop.clone()),
        Some(gain) => closed::simulate(lp, run, gain, open_loop),
    }
}
