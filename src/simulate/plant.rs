//! The plant alone (`Galerkin3`), mode by mode: each mode an undamped
//! oscillator q'' + lambda q = b . u(t) with the inputs' exosystem,
//! propagated exactly.

use crate::model::balanced;
use crate::model::galerkin::Galerkin;
use crate::scenario::{Initial, Input, SimulationSpec};
use crate::simulate::Rows;
use crate::simulate::driven::{Oscillator, propagate_driven};
use crate::simulate::exosystem::Exosystem;
use crate::simulate::propagate::{System, balance, propagate_rows};
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;

/// The plant's modal coordinates q_j(t_k), p_j(t_k): independent of the
/// sensors and the observer, so a change of gains reuses them (shared, not
/// copied, with the simulations that report them).
#[derive(Clone, Debug, PartialEq)]
pub struct PlantResponse {
    pub q: Arc<Rows>,
    pub p: Arc<Rows>,
    /// every q_j(t_k) and p_j(t_k) is a finite number
    pub finite: bool,
}

/// The plant `Galerkin3`, mode by mode: the inputs' exosystem propagated
/// once, then each mode's [q_j, p_j] driven by it (two rows of its
/// [q_j, p_j, exosystem] propagator per sample), exactly on the grid of
/// `spec`.
pub fn plant_response(plant: &Galerkin, input: &Input, initial: &Initial, spec: &SimulationSpec) -> PlantResponse {
    let samples = spec.samples;
    let h = spec.horizon / (samples - 1) as f64;
    let exo = Exosystem::new(input);
    let plant_modes = plant.modes();
    let e = exo.dimension;
    // the exosystem alone (its scale is 1: its states are their own
    // balanced series), one series per state
    let mut me = DMatrix::zeros(e, e);
    exo.write(&mut me, 0);
    let rotations: Vec<_> = exo.rotations_at(0).collect();
    let unit = vec![1.0; e];
    let states = propagate_rows(
        &System { rotations: &rotations, onsets: &exo.onsets_at(0), ..System::new(&me, &unit) },
        &DVector::from_column_slice(&exo.initial),
        h,
        samples,
    );
    let known: Vec<&[f64]> = (0..e).map(|i| &states.as_slice()[i * samples..(i + 1) * samples]).collect();
    let d = 2 + e;
    let oscillators: Vec<Oscillator> = (0..plant_modes)
        .map(|j| {
            let mut mj = DMatrix::zeros(d, d);
            exo.write_mode(&mut mj, 0, plant, j, 2);
            let mut rotations = vec![(0, plant.lambda[j].sqrt(), plant.damping[j])];
            exo.write(&mut mj, 2);
            rotations.extend(exo.rotations_at(2));
            let scale = balanced::scale(&plant.lambda[j..j + 1], e);
            let m = balance(&mj, &scale);
            let z0 = [initial.q.value(j) * scale[0], initial.p.value(j) * scale[1]];
            // q times 1/scale as the error's series are read (ErrorSeries),
            // so that equal q and Delta give q_hat = 0 exactly
            Oscillator { m, rotations, z0, unscale: [1.0 / scale[0], 1.0] }
        })
        .collect();
    let (series, finite) = propagate_driven(&oscillators, h, samples, &exo.onsets_at(2), &known);
    let [q, p] = series;
    PlantResponse { q: Arc::new(q), p: Arc::new(p), finite }
}
