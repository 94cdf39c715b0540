//! The plant and Theorem 1's observer in a feedback loop, u = u_ext - K
//! z_hat, simulated exactly in the plant's and the error's coordinates.

use crate::error::InputError;
use crate::model::balanced;
use crate::simulate::exosystem::Exosystem;
use crate::simulate::observed::error_response;
use crate::simulate::plant::PlantResponse;
use crate::simulate::propagate::{System, propagate};
use crate::simulate::series::{ControlSeries, Simulation, assemble, initial_error, lyapunov_holds, time_grid};
use crate::simulate::spectral::{self, States};
use crate::simulate::{Loop, Rows, Run};
use nalgebra::{DMatrix, DVector};
use std::sync::Arc;

/// The loop simulated exactly: with spillover by the loop's eigenvectors
/// where they are a trusted basis (spectral.rs), else, and without
/// spillover always, by the exponential of the loop's matrix
/// ([`by_exponential`]). The estimate is z_N - e, the inputs applied follow
/// from it, and the plant's energy is reported with and without feedback
/// (the latter from the open-loop response).
pub fn simulate(lp: &Loop, run: &Run, gain: &DMatrix<f64>, open_loop: &PlantResponse) -> Result<Simulation, InputError> {
    let (plant, n) = (lp.plant, lp.n());
    let spec = run.spec;
    let total = plant.modes();
    let samples = spec.samples;
    let (t, h) = time_grid(spec);
    let exo = Exosystem::new(run.input);
    let modal = if total > n { spectral::simulate(lp, run, gain, spectral::Wanted::All) } else { None };
    let propagation = if modal.is_some() { "eigenvectors" } else { "exponential" };
    let states = match modal {
        Some(states) => states,
        None => by_exponential(lp, run, gain, &exo, h)?,
    };
    let States { q, p, errors } = states;
    let error_scale = balanced::scale(&plant.lambda[..n], 0);
    let energy =
        |q: &Rows, p: &Rows| -> Vec<f64> { (0..samples).map(|k| (0..total).map(|j| plant.lambda[j] * q[j][k] * q[j][k] + p[j][k] * p[j][k]).sum()).collect() };
    let plant_energy = energy(&q, &p);
    // the loop's states are its own (not the cached plant response's):
    // the whole simulation is checked finite below
    let (mut simulation, _) = assemble(lp, spec, t, &errors, &error_scale, Arc::new(q), Arc::new(p));
    let (q_hat, p_hat) = (&simulation.q_hat, &simulation.p_hat);
    let applied: Vec<Vec<f64>> = exo
        .inputs(h, samples)
        .into_iter()
        .enumerate()
        .map(|(i, external)| {
            external
                .iter()
                .enumerate()
                .map(|(k, u)| u - (0..n).map(|j| gain[(i, 2 * j)] * q_hat[j][k] + gain[(i, 2 * j + 1)] * p_hat[j][k]).sum::<f64>())
                .collect()
        })
        .collect();
    simulation.control =
        Some(ControlSeries { u: Rows::from_rows(&applied), energy: plant_energy, open_loop_energy: energy(&open_loop.q, &open_loop.p), propagation });
    if !simulation.is_finite() {
        return Err(InputError::new("control", "the loop's simulation overflowed double precision; lower simulation.horizon or change the feedback"));
    }
    // the observer knows the u it applies: its error obeys Theorem 1 still
    if total == n {
        lyapunov_holds(&simulation)?;
    }
    Ok(simulation)
}

/// The loop by the exponential of its matrix, in the plant's and the
/// error's coordinates [z; e; exosystem], e = z_N - z_hat: u = u_ext - K
/// z_hat = u_ext - K (z_N - e), and the error obeys e' = (A - FC) e - F
/// C_rest z_rest whatever K (the observer knows the u it applies). Without
/// spillover the error is autonomous: it is propagated on its own in closed
/// form, exactly as without feedback (so Theorem 1's V(e) is measured the
/// same way with and without it), and the plant driven by it through the
/// exponential of the loop's matrix; with spillover [z; e; exosystem] is
/// propagated whole, refused beyond one analysis's work.
fn by_exponential(lp: &Loop, run: &Run, gain: &DMatrix<f64>, exo: &Exosystem, h: f64) -> Result<States, InputError> {
    let (plant, observer, n) = (lp.plant, lp.observer, lp.n());
    let initial = run.initial;
    let samples = run.spec.samples;
    let total = plant.modes();
    let (inputs, sensors) = (plant.inputs(), plant.sensors());
    let (np, nh) = (2 * total, 2 * n);
    let d = np + nh + exo.dimension;
    if total > n && !crate::scenario::work::dense_loop_fits(d) {
        return Err(InputError::new(
            "simulation.plant_modes",
            format!(
                "the loop's eigenvectors are too ill-conditioned to simulate it by its modes, and {total} plant modes are too many for its dense exponential; lower simulation.plant_modes"
            ),
        ));
    }
    let bk = |j: usize, c: usize| -> f64 { (0..inputs).map(|i| plant.b[(j, i)] * gain[(i, c)]).sum() };
    let fc = |j: usize, k: usize| -> f64 { (0..sensors).map(|s| observer.f[(j, s)] * plant.c[(k, s)]).sum() };
    // the loop in the model's coordinates (propagate balances it)
    let mut mz = DMatrix::zeros(d, d);
    for j in 0..total {
        exo.write_mode(&mut mz, 2 * j, plant, j, np + nh);
        for c in 0..nh {
            let v = bk(j, c);
            mz[(2 * j + 1, c)] -= v;
            mz[(2 * j + 1, np + c)] += v;
        }
    }
    for j in 0..n {
        let (qr, pr) = (np + 2 * j, np + 2 * j + 1);
        mz[(qr, pr)] = 1.0;
        mz[(pr, qr)] = -plant.lambda[j];
        if plant.damping[j] != 0.0 {
            mz[(pr, pr)] = -plant.damping[j];
        }
        for k in 0..n {
            mz[(qr, np + 2 * k)] -= fc(j, k);
        }
        for k in n..total {
            mz[(qr, 2 * k)] -= fc(j, k);
        }
    }
    exo.write(&mut mz, np + nh);
    let mut scale = balanced::scale(&plant.lambda, 0);
    scale.extend(balanced::scale(&plant.lambda[..n], exo.dimension));
    let error_scale = balanced::scale(&plant.lambda[..n], 0);
    let e0 = DVector::from_vec(initial_error(initial, n));
    let mut x0 = DVector::zeros(if total == n { np } else { d });
    for j in 0..total {
        x0[2 * j] = initial.q.value(j);
        x0[2 * j + 1] = initial.p.value(j);
    }
    let rotations: Vec<(usize, f64, f64)> = exo.rotations_at(np + nh).collect();
    let (states, errors) = if total == n {
        // the error alone in closed form, then the plant driven by it
        let errors = error_response(plant, observer, &e0, h, samples);
        let exo_states = exo.states(h, samples);
        let unbalanced: Vec<Vec<f64>> = (0..nh).map(|r| errors.column(r).iter().map(|x| x / error_scale[r]).collect()).collect();
        let known: Vec<&[f64]> = unbalanced.iter().map(Vec::as_slice).chain(exo_states.iter().map(Vec::as_slice)).collect();
        let states =
            propagate(&System { rotations: &rotations, onsets: &exo.onsets_at(np + nh), ..System::new(&mz, &scale) }, &x0, h, samples, Some((np, &known)));
        (states, errors)
    } else {
        x0.rows_mut(np, nh).copy_from(&e0);
        x0.rows_mut(np + nh, exo.dimension).copy_from_slice(&exo.initial);
        let states = propagate(&System { rotations: &rotations, onsets: &exo.onsets_at(np + nh), ..System::new(&mz, &scale) }, &x0, h, samples, None);
        let errors = states.rows(np, nh).transpose();
        (states, errors)
    };
    // unbalanced plant coordinates, one row per mode
    let rows = |first: usize| {
        let mut values = Vec::with_capacity(total * samples);
        for r in (first..2 * total).step_by(2) {
            values.extend(states.row(r).iter().map(|x| x / scale[r]));
        }
        Rows::from_values(values, samples)
    };
    let (q, p) = (rows(0), rows(1));
    Ok(States { q, p, errors })
}
