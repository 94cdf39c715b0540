//! Observer design for a hinged Euler-Bernoulli beam carrying a shaker
//! (Zuyev & Kalosha, "Observer Design for a Flexible Structure with
//! Distributed and Point Sensors").
//!
//! The house, from the ground up (docs/architecture.md):
//!
//! - `numeric`: the numerical tools (kernels, the exponential, dense and
//!   secular eigenvalues, Aberth, Riccati), which know nothing of the beam;
//! - `model`: the beam, its exact spectrum, the modes, the Galerkin model
//!   with its sensors and actuators, its balanced coordinates;
//! - `scenario`: what to compute (contract.md), its reading and its limits;
//! - the wings, each a design over the model: `estimate` (Lemma 3, Theorem
//!   1's observer, the Kalman filter), `control` (the LQR, the loop and its
//!   spillover), `simulate` (one simulator for every loop), `design` (the
//!   gain sweep, the placement map, the filter beside the observer),
//!   `frequency` (the transfer functions of the continuum, the model and
//!   the loop);
//! - `report`: the analysis JSON and its notes;
//! - this file: [`Model`], which keeps the solved spectrum, and
//!   [`analyze`], the pipeline scenario -> model -> designs -> loop ->
//!   simulation -> report;
//! - the hosts: `wasm` (the page), `ffi` (Python), the CLI.

pub mod control;
pub mod design;
pub mod error;
pub mod estimate;
#[cfg(feature = "ffi")]
pub mod ffi;
pub mod frequency;
mod memo;
pub mod model;
pub mod numeric;
pub mod progress;
pub mod report;
pub mod scenario;
pub mod simulate;
#[cfg(all(target_arch = "wasm32", not(feature = "ffi")))]
pub mod wasm;

use error::InputError;
use memo::Memo;
use model::beam::Beam;
use model::galerkin::Galerkin;
use model::modes::Mode;
use report::{Analysis, Parts};
use scenario::Scenario;
use simulate::{Loop, PlantResponse, Run};

/// The solved spectral problem of one beam: eigenvalues and normalised modes,
/// and the last plant response simulated on it (reused while only sensors
/// or gains change).
#[derive(Clone, Debug)]
pub struct Model {
    pub beam: Beam,
    pub modes: Vec<Mode>,
    plant_cache: Memo<PlantKey, PlantResponse>,
    continuum_cache: Memo<ContinuumKey, frequency::ContinuumResponse>,
    tuning_cache: Memo<TuningKey, design::Tuning>,
    placement_cache: Memo<(usize, scenario::PlacementSpec), design::Placement>,
}

/// What the gain sweep depends on besides the beam.
#[derive(Clone, Debug, PartialEq)]
struct TuningKey {
    modes: usize,
    sensors: Vec<scenario::Sensor>,
    gamma: Vec<f64>,
    damping: model::beam::Damping,
    spec: scenario::TuningSpec,
}

/// What the continuum's frequency response depends on besides the beam's
/// undamped part (the model's).
#[derive(Clone, Debug, PartialEq)]
struct ContinuumKey {
    sensors: Vec<scenario::Sensor>,
    actuators: Vec<scenario::Actuator>,
    spec: scenario::FrequencySpec,
    damping: model::beam::Damping,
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
    damping: model::beam::Damping,
}

impl Model {
    /// Solves the `spectral` problem for the `count` lowest modes.
    pub fn new(beam: &Beam, count: usize) -> Model {
        let eigenvalues = model::spectrum::eigenvalues(beam, count);
        Model {
            beam: beam.clone(),
            modes: model::modes::modes(beam, &eigenvalues),
            plant_cache: Memo::default(),
            continuum_cache: Memo::default(),
            tuning_cache: Memo::default(),
            placement_cache: Memo::default(),
        }
    }

    /// The number of modes a scenario needs: the observer's, or the plant's
    /// when the simulation has more (spillover).
    pub fn modes_needed(scenario: &Scenario) -> usize {
        scenario.simulation.as_ref().map_or(scenario.modes, |s| s.plant_modes.max(scenario.modes))
    }

    /// True when this model already holds what `scenario` needs.
    pub fn covers(&self, scenario: &Scenario) -> bool {
        self.beam.undamped() == scenario.beam.undamped() && self.modes.len() >= Model::modes_needed(scenario)
    }

    /// The full analysis of `scenario` on this model (a model that does not
    /// cover the scenario is solved afresh): the Galerkin model of the plant
    /// and of the observer's N modes, the designs (Lemma 3, Theorem 1, the
    /// feedback), the design aids, the simulation of the loop they make.
    pub fn analyze(&self, scenario: &Scenario) -> Result<Analysis, InputError> {
        self.analyze_with(scenario, None)
    }

    /// [`Model::analyze`], with the loop's verdict heard first: where the
    /// loop has spillover (`control` with `simulation.plant_modes` above
    /// `modes`), its simulation by the loop's eigenvectors is the long
    /// stage (seconds at 2000 plant modes) while its spectrum, and so the
    /// answer to "does the controller destabilise a plant mode", is known
    /// after a fraction of that. There `early` hears the analysis without
    /// the simulation and the Kalman comparison (which simulates too)
    /// before the simulation starts; elsewhere it hears nothing. A refusal
    /// by the simulation still refuses the whole analysis.
    pub fn analyze_with(&self, scenario: &Scenario, early: Option<&mut dyn FnMut(Analysis)>) -> Result<Analysis, InputError> {
        if !self.covers(scenario) {
            return Model::new(&scenario.beam, Model::modes_needed(scenario)).analyze_with(scenario, early);
        }
        // the scenario's beam: the model's but for its damping, which the modes do not depend on
        let (n, beam) = (scenario.modes, &scenario.beam);
        let all = &self.modes[..Model::modes_needed(scenario)];
        let observed = &all[..n];
        let plant = Galerkin::new(all, beam.l0, &scenario.sensors, &scenario.actuators).damped(&beam.damping);
        plant.computable()?;
        let galerkin = plant.truncated(n);
        let amplitude = (2.0 / (beam.rho * beam.l)).sqrt();
        let observability = estimate::observability::observability(&galerkin, observed, &scenario.sensors, amplitude);
        let observer = estimate::observer::observer(&galerkin, &scenario.gamma)?;
        // the shares of the progress: the loop's spectrum (the longest stage
        // but the simulation's with spillover), the gain sweep, the plant's
        // response, the loop's simulation
        let controlled = scenario.control.is_some();
        let (tuned, simulated) = if controlled { (0.3, 0.35) } else { (0.0, 0.05) };
        let feedback = match &scenario.control {
            Some(control) => {
                progress::stage(0.0, tuned);
                Some(control::feedback::feedback(&plant, n, &observer, control)?)
            }
            None => None,
        };
        if let Some(f) = &feedback
            && let Some(spec) = &scenario.simulation
        {
            f.simulable(spec.horizon)?;
        }
        let tuning = match &scenario.design.tuning {
            Some(spec) => {
                progress::stage(tuned, simulated);
                let key = TuningKey { modes: n, sensors: scenario.sensors.clone(), gamma: scenario.gamma.clone(), damping: beam.damping, spec: spec.clone() };
                Some(self.tuning_cache.get(key, || design::tune(&galerkin, observed, &scenario.sensors, &scenario.gamma, amplitude, spec))?)
            }
            None => None,
        };
        let placement = scenario
            .design
            .placement
            .as_ref()
            .map(|spec| self.placement_cache.value((n, spec.clone()), || design::placement(observed, beam.l0, amplitude, spec)));
        let frequency = match &scenario.frequency {
            Some(spec) => {
                let parts = feedback.as_ref().map(|f| frequency::LoopParts { plant: &plant, observer: &observer, gain: &f.gain });
                Some(frequency::response(self.continuum_response(scenario, spec)?, &galerkin, parts)?)
            }
            None => None,
        };
        if let Some(early) = early
            && controlled
            && scenario.simulation.is_some()
            && plant.modes() > n
        {
            early(report::analysis(Parts {
                scenario,
                modes: observed,
                galerkin: &galerkin,
                observability: observability.clone(),
                observer: &observer,
                feedback: feedback.clone(),
                simulation: None,
                kalman: None,
                tuning: tuning.clone(),
                placement: placement.clone(),
                frequency: frequency.clone(),
            }));
        }
        let simulation = match scenario.simulation.as_ref() {
            Some(spec) => {
                let middle = simulated + if controlled { 0.1 } else { 0.55 };
                progress::stage(simulated, middle);
                let response = self.plant_response(&plant, scenario, spec);
                progress::stage(middle, 1.0);
                let eigenvalues: Vec<nalgebra::Complex<f64>> =
                    feedback.as_ref().map_or_else(Vec::new, |f| f.report.closed_loop_eigenvalues.iter().map(|z| nalgebra::Complex::new(z[0], z[1])).collect());
                let lp = Loop {
                    plant: &plant,
                    modes: all,
                    observer: &observer,
                    gain: feedback.as_ref().map(|f| &f.gain),
                    eigenvalues: &eigenvalues,
                    kappa: beam.kappa,
                    m: beam.m,
                };
                let run = Run { input: &scenario.input, initial: &scenario.initial, spec };
                Some(simulate::simulate(&lp, &run, &response)?)
            }
            None => None,
        };
        let kalman = match &scenario.design.kalman {
            Some(spec) => Some(design::kalman(&galerkin, &observer.f, scenario, spec)?),
            None => None,
        };
        Ok(report::analysis(Parts {
            scenario,
            modes: observed,
            galerkin: &galerkin,
            observability,
            observer: &observer,
            feedback,
            simulation,
            kalman,
            tuning,
            placement,
            frequency,
        }))
    }

    /// The continuum's frequency response for `scenario`, from the cache
    /// when only what it does not depend on changed (gains, N, feedback).
    fn continuum_response(&self, scenario: &Scenario, spec: &scenario::FrequencySpec) -> Result<frequency::ContinuumResponse, InputError> {
        let key = ContinuumKey { sensors: scenario.sensors.clone(), actuators: scenario.actuators.clone(), spec: spec.clone(), damping: scenario.beam.damping };
        self.continuum_cache.get(key, || frequency::continuum(&scenario.beam, &scenario.sensors, &scenario.actuators, spec))
    }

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
            damping: scenario.beam.damping,
        };
        self.plant_cache.value(key, || simulate::plant_response(plant, &scenario.input, &scenario.initial, spec))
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
