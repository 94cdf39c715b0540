//! Theorem 1's observer against the plant without feedback: the error
//! e = z_N - z_hat obeys e' = (A - FC) e - F C_rest z_rest, where z_rest are
//! the plant modes beyond the observer's N (spillover). Without spillover
//! e_{k+1} = exp((A - FC) h) e_k in closed form; with it the error is read
//! off the loop's eigenvectors at K = 0 (simulate/spectral.rs: its
//! eigenvalues are the plant's poles and the error's, known; 2N rows of V
//! per sample), or where they are not a trusted basis, [e; z_rest;
//! exosystem] is propagated as one autonomous linear system whose lower
//! part is the plant's own (known) response (the dense exponential, within
//! the work model).

use crate::error::InputError;
use crate::estimate::modal::Modal;
use crate::estimate::observer::{Observer, error_matrix};
use crate::model::balanced;
use crate::model::galerkin::{Galerkin, row_products};
use crate::numeric::expm::Propagator;
use crate::scenario::{Initial, Input};
use crate::simulate::exosystem::Exosystem;
use crate::simulate::plant::PlantResponse;
use crate::simulate::propagate::{System, propagate, propagate_chunks, propagate_rows};
use crate::simulate::series::{ErrorSeries, Simulation, assemble, finish, initial_error, lyapunov_holds, time_grid};
use crate::simulate::{Loop, Run, spectral};
use nalgebra::{DMatrix, DVector};
use std::ops::Range;

/// Theorem 1's observer of the first N modes against the plant without
/// feedback: the plant's response is the open-loop one (`plant_response`,
/// cached by the caller), the error e = z_N - z_hat is propagated on its own
/// in closed form, or with spillover as [e; z_rest; exosystem], the plant's
/// part known.
pub fn simulate(lp: &Loop, run: &Run, plant_response: PlantResponse) -> Result<Simulation, InputError> {
    let (plant, observer) = (lp.plant, lp.observer);
    let n = lp.n();
    let observer_model = plant.truncated(n);
    let observer_model = &observer_model;
    let f = &observer.f;
    let (input, initial, spec) = (run.input, run.initial, run.spec);
    let plant_modes = plant.modes();
    let rest = plant_modes - n;
    let samples = spec.samples;
    let (t, h) = time_grid(spec);
    let exo = Exosystem::new(input);

    let PlantResponse { q, p, finite: plant_finite } = plant_response;

    // the error: e' = (A - FC) e, or with spillover [e; z_rest; exosystem]
    let (ne, nr) = (2 * n, 2 * rest);
    let e0 = DVector::from_vec(initial_error(initial, n));
    // the balanced states and their scale, the error's 2n first
    let scale = balanced::scale(&plant.lambda[..n], 0);
    let (simulation, built_finite) = if rest == 0 {
        // without spillover, the error's series are read off its
        // propagation chunk by chunk, while in cache
        let mut series = ErrorSeries::new(lp, &scale, samples, q, p);
        error_chunks(observer_model, observer, &e0, h, samples, |range, rows, stride, offset| series.extend(range, rows, stride, offset));
        finish(series, spec, t)
    } else if let Some(errors) = error_by_eigenvectors(lp, run) {
        assemble(lp, spec, t, &errors, &scale, q, p)
    } else {
        let dimension = ne + nr + exo.dimension;
        if !crate::scenario::work::dense_loop_fits(dimension) {
            return Err(InputError::new(
                "simulation.plant_modes",
                format!(
                    "the plant's and the error's eigenvectors are not a trusted basis for this simulation (near-parallel eigenvectors, or rounding amplified beyond 1e6), and a dense exponential of its {dimension} states is beyond one analysis's work: lower simulation.plant_modes"
                ),
            ));
        }
        let mut mx = DMatrix::zeros(dimension, dimension);
        mx.view_mut((0, 0), (ne, ne)).copy_from(&error_matrix(observer_model, f));
        // -F C_rest: q_i rows of e, q_j columns of z_rest
        let fc = row_products(f, &plant.c);
        for r in 0..rest {
            let j = n + r;
            for i in 0..n {
                mx[(2 * i, ne + 2 * r)] = -fc[(i, j)];
            }
            exo.write_mode(&mut mx, ne + 2 * r, plant, j, ne + nr);
        }
        exo.write(&mut mx, ne + nr);
        let scale = balanced::scale(&plant.lambda, exo.dimension);
        let mut rotations: Vec<(usize, f64, f64)> = (0..rest).map(|r| (ne + 2 * r, plant.lambda[n + r].sqrt(), plant.damping[n + r])).collect();
        rotations.extend(exo.rotations_at(ne + nr));
        // [z_rest; exosystem] is the plant's own response, already known:
        // only the error's rows are propagated
        let exo_states = exo.states(h, samples);
        let known: Vec<&[f64]> = (n..plant_modes).flat_map(|j| [&q[j], &p[j]]).chain(exo_states.iter().map(Vec::as_slice)).collect();
        let states =
            propagate(&System { rotations: &rotations, onsets: &exo.onsets_at(ne + nr), ..System::new(&mx, &scale) }, &e0, h, samples, Some((ne, &known)));
        assemble(lp, spec, t, &states.rows(0, ne).transpose(), &scale, q, p)
    };
    verify(&simulation, plant_finite && built_finite, plant, observer, input, initial, n)?;
    Ok(simulation)
}

/// The error e(t_k) with spillover (balanced, one column per state) from
/// the loop's eigenvectors at K = 0, or None where they are not trusted.
fn error_by_eigenvectors(lp: &Loop, run: &Run) -> Option<DMatrix<f64>> {
    let plant = lp.plant;
    let zero = DMatrix::zeros(plant.inputs(), 2 * lp.n());
    let poles = balanced::Balanced::of(plant);
    // the residual modes' poles and the error's (z_N stays out: Wanted::Error)
    let eigenvalues: Vec<_> = (lp.n()..plant.modes()).flat_map(|j| poles.poles(j)).chain(lp.observer.error_eigenvalues.iter().copied()).collect();
    let open = Loop { gain: Some(&zero), eigenvalues: &eigenvalues, ..*lp };
    spectral::simulate(&open, run, &zero, spectral::Wanted::Error).map(|states| states.errors)
}

/// e(t_k) of the error e' = (A - FC) e without spillover, balanced (omega_j
/// Delta_j, delta_j; samples x 2N, one column per state), from e0
/// (unbalanced) on the grid t_k = k h: the
/// error's own modes give its propagator in closed form, exact for every
/// gain and sample spacing; the matrix exponential where they are too close
/// to parallel (near critical damping). `model` holds (at least) the
/// observer's modes.
pub fn error_response(model: &Galerkin, observer: &Observer, e0: &DVector<f64>, h: f64, samples: usize) -> DMatrix<f64> {
    with_error_system(model, observer, |system| propagate_rows(system, e0, h, samples))
}

/// [`error_response`] chunk by chunk ([`propagate_chunks`]'s `consume`),
/// without the whole matrix.
fn error_chunks(model: &Galerkin, observer: &Observer, e0: &DVector<f64>, h: f64, samples: usize, consume: impl FnMut(Range<usize>, &[f64], usize, usize)) {
    with_error_system(model, observer, |system| propagate_chunks(system, e0, h, samples, consume));
}

/// `propagate` run on the error's system: A - FC of the observer's n
/// modes, its balance, and its closed-form propagator (none where the
/// error's modes are too close to parallel).
fn with_error_system<R>(model: &Galerkin, observer: &Observer, propagate: impl FnOnce(&System) -> R) -> R {
    let n = observer.f.nrows();
    let model = model.truncated(n);
    let (matrix, scale, modal) = (error_matrix(&model, &observer.f), balanced::scale(&model.lambda, 0), Modal::new(&observer.spectrum));
    propagate(&System { exact: modal.as_ref().map(|m| m as &dyn Propagator), ..System::new(&matrix, &scale) })
}

/// What the theory guarantees of a simulation, checked before it is
/// reported (`finite`: whether every value of it is a finite number, as
/// checked while it was built); where double precision broke it, the
/// scenario is refused.
///
/// - Energy bounds, a priori: a plant mode's balanced norm sqrt(2 E_j) =
///   |(omega_j q_j, p_j)| grows at most by |b_j . u| <= F_j = sum_i |b_ji|
///   |A_i| (dE/dt = p f), so |z_j(t)| <= |z_j(0)| + F_j t. An overflow within
///   these bounds is the propagation's failure, not the physics'.
/// - Without spillover, Theorem 1: V(e) never increases (to rounding).
/// - With it, the error's balanced norm grows at most by the spillover's
///   drive: d|e|/dt <= |X z_rest| (e^T (J - G G^T) e <= 0), so |e(t)| <=
///   |e(0)| + t ||X||_F max |z_rest|.
fn verify(s: &Simulation, finite: bool, plant: &Galerkin, observer: &Observer, input: &Input, initial: &Initial, n: usize) -> Result<(), InputError> {
    let horizon = s.t.last().copied().unwrap_or(0.0);
    let amplitudes: Vec<f64> = input.signals().map(|u| u.amplitude().abs()).collect();
    // per plant mode: |z_j(0)| and F_j
    let growth: Vec<(f64, f64)> = (0..plant.modes())
        .map(|j| {
            let omega = plant.lambda[j].sqrt();
            let start = (omega * initial.q.value(j)).hypot(initial.p.value(j));
            let drive: f64 = plant.b.row(j).iter().zip(&amplitudes).map(|(b, a)| b.abs() * a).sum();
            (start, drive)
        })
        .collect();
    let bound_at = |t: f64| growth.iter().map(|(z0, f)| z0 + f * t).fold(0.0, f64::max);
    if !finite {
        let bound = bound_at(horizon);
        return Err(if bound > 1e300 {
            InputError::new(
                "input",
                format!(
                    "the response exceeds double precision: its modes may reach {bound:.1e} by t = {horizon}; lower the input amplitudes or simulation.horizon"
                ),
            )
        } else {
            InputError::new(
                "simulation.samples",
                format!(
                    "the propagation lost its accuracy at this sample spacing (values beyond 1e308 where the response stays below {bound:.1e}); raise simulation.samples or lower simulation.horizon or observer.gamma"
                ),
            )
        });
    }
    let broken = |k: usize, what: String| {
        InputError::new(
            "simulation",
            format!(
                "the propagation cannot keep {what} in double precision at this gain and sample spacing (at t = {:.4e}); lower observer.gamma or simulation.horizon, or raise simulation.samples",
                s.t[k]
            ),
        )
    };
    if plant.modes() == n {
        return lyapunov_holds(s);
    }
    // X in balanced coordinates: -f_i . c_j omega_i / omega_j, q rows of e by q columns of z_rest
    let omega = balanced::Balanced::of(plant).omega;
    let fc = row_products(&observer.f, &plant.c);
    let mut x_norm2 = 0.0;
    for i in 0..n {
        for j in n..plant.modes() {
            x_norm2 += (fc[(i, j)] * omega[i] / omega[j]).powi(2);
        }
    }
    let rest_at = |t: f64| growth[n..].iter().map(|(z0, f)| (z0 + f * t).powi(2)).sum::<f64>().sqrt();
    let e0 = (2.0 * s.lyapunov[0]).sqrt();
    for (k, (&v, &t)) in s.lyapunov.iter().zip(&s.t).enumerate() {
        let bound = e0 + t * x_norm2.sqrt() * rest_at(t);
        if (2.0 * v).sqrt() > bound * (1.0 + 1e-9) + f64::MIN_POSITIVE {
            return Err(broken(k, format!("the error below the bound of its spillover drive (|e| = {:.3e} > {bound:.3e})", (2.0 * v).sqrt())));
        }
    }
    Ok(())
}
