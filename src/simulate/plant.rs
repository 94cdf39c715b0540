//! The plant alone (`Galerkin3`), mode by mode: each mode an undamped
//! oscillator q'' + lambda q = b . u(t) with the inputs' exosystem,
//! propagated exactly in small groups sharing one exosystem.

use crate::model::balanced;
use crate::model::galerkin::Galerkin;
use crate::scenario::{Initial, Input, SimulationSpec};
use crate::simulate::exosystem::Exosystem;
use crate::simulate::propagate::propagate;
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;

/// Plant modes propagated together (sharing the exosystem): one, so that
/// each sample costs (2 + exo)^2 per mode, not (2 g + exo)^2 per g modes
/// (measured in wasm: the paper preset and N = 20 over 20001 samples a few
/// per cent faster than groups of 8, BENCHMARKS.md).
const PLANT_GROUP: usize = 1;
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
    // modes in groups sharing one exosystem: [q_j, p_j, ..., exosystem]
    let groups = plant_modes.div_ceil(PLANT_GROUP);
    for first in (0..plant_modes).step_by(PLANT_GROUP) {
        let group = first..(first + PLANT_GROUP).min(plant_modes);
        let g = 2 * group.len();
        let d = g + exo.dimension;
        let mut mg = DMatrix::zeros(d, d);
        let mut x0 = DVector::zeros(d);
        let mut rotations = Vec::with_capacity(group.len() + exo.rotations.len());
        for (r, j) in group.clone().enumerate() {
            exo.write_mode(&mut mg, 2 * r, plant, j, g);
            x0[2 * r] = initial.q.value(j);
            x0[2 * r + 1] = initial.p.value(j);
            rotations.push((2 * r, plant.lambda[j].sqrt(), plant.damping[j]));
        }
        exo.write(&mut mg, g);
        x0.rows_mut(g, exo.dimension).copy_from_slice(&exo.initial);
        rotations.extend(exo.rotations_at(g));
        let scale = balanced::scale(&plant.lambda[group.clone()], exo.dimension);
        let states = crate::progress::part(first / PLANT_GROUP, groups, || propagate(&mg, &scale, &rotations, &x0, h, samples, &exo.onsets_at(g), None, None));
        // times 1/scale as the error's series are read (ErrorSeries), so
        // that equal q and Delta give q_hat = 0 exactly; read column by
        // column (the states are column-major)
        let inverse_omega: Vec<f64> = (0..group.len()).map(|r| 1.0 / scale[2 * r]).collect();
        let (mut gq, mut gp): (Vec<Vec<f64>>, Vec<Vec<f64>>) = (0..group.len()).map(|_| (Vec::with_capacity(samples), Vec::with_capacity(samples))).unzip();
        for column in states.as_slice().chunks_exact(d) {
            for (r, ((qr, pr), w)) in gq.iter_mut().zip(&mut gp).zip(&inverse_omega).enumerate() {
                qr.push(column[2 * r] * w);
                pr.push(column[2 * r + 1]);
            }
        }
        q.extend(gq);
        p.extend(gp);
    }

    PlantResponse { q: Arc::new(q), p: Arc::new(p) }
}

