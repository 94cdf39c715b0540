//! Observer design for a hinged Euler-Bernoulli beam carrying a shaker
//! (Zuyev & Kalosha, "Observer Design for a Flexible Structure with
//! Distributed and Point Sensors").
//!
//! The pipeline, one module per idea of the paper:
//!
//! scenario -> [`spectrum`] (`spectral`) -> [`modes`] -> [`galerkin`]
//! (`Galerkin3`, `outp`) -> [`observability`] (Lemma 3) -> [`observer`]
//! (Theorem 1) -> [`simulate`] -> [`analysis`] (the JSON of contract.md).
//!
//! [`analyze`] chains them; [`Model`] keeps the spectrum so that a change of
//! gains, inputs or horizon does not solve the eigenproblem again.

pub mod control;
pub mod design;
pub mod error;
pub mod estimate;
pub mod model;
pub mod numeric;
pub mod progress;
pub mod report;
pub mod scenario;
pub mod simulate;
#[cfg(feature = "ffi")]
pub mod ffi;
#[cfg(all(target_arch = "wasm32", not(feature = "ffi")))]
pub mod wasm;

use report::{Analysis, GalerkinReport, ModeReport, ObservabilityReport, ObserverReport, Shapes, kind_name};
use model::beam::Beam;
use error::InputError;
use model::galerkin::Galerkin;
use model::modes::Mode;
use scenario::limits::MAX_SIMULATED_MODES;
use scenario::Scenario;
use simulate::PlantResponse;
use std::cell::RefCell;

/// The solved spectral problem of one beam: eigenvalues and normalised modes,
/// and the last plant response simulated on it (reused while only sensors
/// or gains change).
#[derive(Clone, Debug)]
pub struct Model {
    pub beam: Beam,
    pub modes: Vec<Mode>,
    plant_cache: RefCell<Option<(PlantKey, PlantResponse)>>,
}

/// What the plant's response depends on besides the beam.
#[derive(Clone, Debug, PartialEq)]
struct PlantKey {
    actuators: Vec<scenario::Actuator>,
    input: scenario::Input,
    q: scenario::PerMode,
    p: scenario::PerMode,
    horizon: f64,
    samples: usize,
    plant_modes: usize,
}

impl Model {
    /// Solves the `spectral` problem for the `count` lowest modes.
    pub fn new(beam: &Beam, count: usize) -> Model {
        let eigenvalues = model::spectrum::eigenvalues(beam, count);
        Model { beam: beam.clone(), modes: model::modes::modes(beam, &eigenvalues), plant_cache: RefCell::new(None) }
    }

    /// The number of modes a scenario needs: the observer's, or the plant's
    /// when the simulation has more (spillover).
    pub fn modes_needed(scenario: &Scenario) -> usize {
        scenario.simulation.as_ref().map_or(scenario.modes, |s| s.plant_modes.max(scenario.modes))
    }

    /// True when this model already holds what `scenario` needs.
    pub fn covers(&self, scenario: &Scenario) -> bool {
        self.beam == scenario.beam && self.modes.len() >= Model::modes_needed(scenario)
    }

    /// The full analysis of `scenario` on this model; a model that does not
    /// cover the scenario (another beam, too few modes) is solved afresh.
    pub fn analyze(&self, scenario: &Scenario) -> Result<Analysis, InputError> {
        if !self.covers(scenario) {
            return Model::new(&scenario.beam, Model::modes_needed(scenario)).analyze(scenario);
        }
        let n = scenario.modes;
        let beam = &self.beam;
        let plant_modes = Model::modes_needed(scenario);
        let all = &self.modes[..plant_modes];
        let observed = &all[..n];
        let plant = Galerkin::new(all, beam.l0, &scenario.sensors, &scenario.actuators);
        let galerkin = plant.truncated(n);
        let amplitude = (2.0 / (beam.rho * beam.l)).sqrt();
        let observability = estimate::observability::observability(&galerkin, observed, &scenario.sensors, amplitude);
        let observer = estimate::observer::observer(&galerkin, &scenario.gamma)?;

        let mut notes = Vec::new();
        if scenario.simulation.is_none() && n > MAX_SIMULATED_MODES {
            notes.push(format!(
                "no simulation: {n} modes exceed the {MAX_SIMULATED_MODES} a simulation propagates"
            ));
        }
        let feedback = match &scenario.control {
            Some(control) => {
                // the loop's Schur decomposition is the longest stage with spillover
                progress::stage(0.0, 0.3);
                Some(control::feedback::feedback(&plant, n, &observer, control)?)
            }
            None => None,
        };
        if let Some(residual) = feedback.as_ref().and_then(|f| f.report.residual)
            && residual > scenario::limits::TRUSTED_RESIDUAL
        {
            notes.push(format!(
                "control: the Riccati residual is {residual:.1e} (above {:.0e}): weights this far apart make the regulator equation stiff, so K is only near the optimum; the loop's eigenvalues and simulation are those of this K",
                scenario::limits::TRUSTED_RESIDUAL
            ));
        }
        if let (Some(f), Some(spec)) = (&feedback, &scenario.simulation) {
            let growth = -f.report.slowest_decay_rate;
            if growth * spec.horizon > crate::scenario::limits::MAX_GROWTH_EXPONENT {
                return Err(InputError::new(
                    "control",
                    format!("the loop is unstable (it grows at {growth:.3e} 1/s): over {} s its state would grow by e^{:.0} and its energy by e^{:.0}, beyond double precision; lower simulation.horizon or change the feedback", spec.horizon, growth * spec.horizon, 2.0 * growth * spec.horizon),
                ));
            }
        }
        let simulation = match scenario.simulation.as_ref() {
            Some(spec) => {
                let (start, middle) = if feedback.is_some() { (0.3, 0.45) } else { (0.05, 0.6) };
                progress::stage(start, middle);
                let response = self.plant_response(&plant, scenario, spec);
                progress::stage(middle, 0.9);
                let mut s = match &feedback {
                    Some(f) => control::feedback::simulate(&plant, all, n, &observer, &f.gain, &response, &scenario.input, &scenario.initial, spec, beam.kappa, beam.m)?,
                    None => simulate::simulate(&plant, response, all, &galerkin, &observer, &scenario.input, &scenario.initial, spec, beam.kappa, beam.m)?,
                };
                if !scenario.output.modal_series {
                    s.q = Default::default();
                    s.p = Default::default();
                    s.q_hat.clear();
                    s.p_hat.clear();
                }
                Some(s)
            }
            None => None,
        };

        let kalman = match &scenario.design.kalman {
            Some(spec) => Some(design::kalman(&galerkin, &observer.f, scenario, spec)?),
            None => None,
        };
        if let Some(k) = &kalman
            && k.residual > scenario::limits::TRUSTED_RESIDUAL
        {
            notes.push(format!(
                "design.kalman: the Riccati residual is {:.1e} (above {:.0e}): noise intensities this far apart make the filter equation stiff, so its gain is approximate",
                k.residual,
                scenario::limits::TRUSTED_RESIDUAL
            ));
        }
        let tuning = match &scenario.design.tuning {
            Some(spec) => {
                progress::stage(0.9, 1.0);
                Some(design::tune(&galerkin, observed, &scenario.sensors, &scenario.gamma, amplitude, spec)?)
            }
            None => None,
        };
        let modes = observed
            .iter()
            .enumerate()
            .map(|(j, mode)| {
                let omega = mode.lambda.sqrt();
                ModeReport {
                    index: mode.index,
                    lambda: mode.lambda,
                    omega,
                    hz: omega / (2.0 * std::f64::consts::PI),
                    w_l0: galerkin.b[j][0],
                    c: galerkin.c[j].clone(),
                    b: galerkin.b[j].clone(),
                    kind: kind_name(mode.kind),
                    margin: observability.margin[j],
                    observed: !observability.unobservable_modes.contains(&(j + 1)),
                    decay_rate: observer.decay_rate[j],
                }
            })
            .collect();
        Ok(Analysis {
            eigenvalues: galerkin.lambda.clone(),
            pinned_eigenvalues: (1..=n).map(|k| beam.pinned_eigenvalue(k)).collect(),
            body_eigenvalue: (beam.m > 0.0).then(|| beam.kappa / beam.m),
            modes,
            galerkin: scenario.output.galerkin.then(|| GalerkinReport {
                A: galerkin.a_dense(),
                B: galerkin.b_dense(),
                C: galerkin.c_dense(),
            }),
            observability: ObservabilityReport::from(&observability),
            observer: ObserverReport::new(&observer, &scenario.gamma),
            simulation,
            shapes: scenario.output.shapes.map(|points| Shapes::sample(observed, beam.l, points)),
            tuning,
            placement: scenario.design.placement.as_ref().map(|spec| design::placement(observed, beam.l0, amplitude, spec)),
            kalman,
            control: feedback.map(|f| f.report),
            notes,
        })
    }
}

impl Model {
    /// The plant's response for `scenario`, from the cache when only sensors
    /// or gains changed since the last call.
    fn plant_response(&self, plant: &Galerkin, scenario: &Scenario, spec: &scenario::SimulationSpec) -> PlantResponse {
        let key = PlantKey {
            actuators: scenario.actuators.clone(),
            input: scenario.input.clone(),
            q: scenario.initial.q.clone(),
            p: scenario.initial.p.clone(),
            horizon: spec.horizon,
            samples: spec.samples,
            plant_modes: plant.modes(),
        };
        let mut cache = self.plant_cache.borrow_mut();
        if let Some((cached, response)) = cache.as_ref()
            && *cached == key
        {
            return response.clone();
        }
        let response = simulate::plant_response(plant, &scenario.input, &scenario.initial, spec);
        *cache = Some((key, response.clone()));
        response
    }
}

/// The whole pipeline: scenario -> analysis.
pub fn analyze(scenario: &Scenario) -> Result<Analysis, InputError> {
    Model::new(&scenario.beam, Model::modes_needed(scenario)).analyze(scenario)
}

/// Parses, validates and analyses scenario JSON text; the error names the
/// offending field.
pub fn analyze_text(text: &str) -> Result<Analysis, InputError> {
    analyze(&Scenario::from_text(text)?)
}
