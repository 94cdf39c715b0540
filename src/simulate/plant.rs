//! The plant alone (`Galerkin3`), mode by mode: each mode an undamped
//! oscillator q'' + lambda q = b . u(t) with the inputs' exosystem,
//! propagated exactly.

use crate::model::balanced;
use crate::model::galerkin::Galerkin;
use crate::scenario::{Initial, Input, SimulationSpec};
use crate::simulate::exosystem::Exosystem;
use crate::simulate::propagate::propagate;
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;

/// The plant's modal coordinates q_j(t_k), p_j(t_k): independent of the
/// sensors and the observer, so a change of gains reuses them (shared, not
/// copied, with the simulations that report them).
#[derive(Clone, Debug, PartialEq)]
pub struct PlantResponse {
    pub q: Arc<Vec<Vec<f64>>>,
    pub p: Arc<Vec<Vec<f64>>>,
}

/// The plant `Galerkin3`, mode by mode: [q_j, p_j, exosystem] propagated
/// exactly on the grid of `spec`.
pub fn plant_response(plant: &Galerkin, input: &Input, initial: &Initial, spec: &SimulationSpec) -> PlantResponse {
    let samples = spec.samples;
    let h = spec.horizon / (samples - 1) as f64;
    let exo = Exosystem::new(input);
    let plant_modes = plant.modes();
    let mut q = Vec::with_capacity(plant_modes);
    let mut p = Vec::with_capacity(plant_modes);
    // mode by mode, each [q_j, p_j, exosystem]: a sample costs (2 + exo)^2
    // per mode (groups of modes sharing the exosystem cost (2 g + exo)^2
    // per g modes: measured slower in wasm, BENCHMARKS.md)
    let d = 2 + exo.dimension;
    for j in 0..plant_modes {
        let mut mj = DMatrix::zeros(d, d);
        let mut x0 = DVector::zeros(d);
        exo.write_mode(&mut mj, 0, plant, j, 2);
        x0[0] = initial.q.value(j);
        x0[1] = initial.p.value(j);
        let mut rotations = vec![(0, plant.lambda[j].sqrt(), plant.damping[j])];
        exo.write(&mut mj, 2);
        x0.rows_mut(2, exo.dimension).copy_from_slice(&exo.initial);
        rotations.extend(exo.rotations_at(2));
        let scale = balanced::scale(&plant.lambda[j..j + 1], exo.dimension);
        let states = crate::progress::part(j, plant_modes, || propagate(&mj, &scale, &rotations, &x0, h, samples, &exo.onsets_at(2), None, None));
        // times 1/scale as the error's series are read (ErrorSeries), so
        // that equal q and Delta give q_hat = 0 exactly; read column by
        // column (the states are column-major)
        let inverse_omega = 1.0 / scale[0];
        let columns = states.as_slice().chunks_exact(d);
        q.push(columns.clone().map(|column| column[0] * inverse_omega).collect());
        p.push(columns.map(|column| column[1]).collect());
    }

    PlantResponse { q: Arc::new(q), p: Arc::new(p) }
}

