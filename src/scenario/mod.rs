//! The scenario of `contract.md`: what to compute. Every field is optional and
//! defaults to the paper's section 7 setup, so `{}` is the paper preset.
//! [`Scenario::from_json`] refuses bad input with a message naming the field;
//! a [`Scenario`] that exists is valid.

use crate::error::InputError;
use crate::model::beam::Beam;
pub use crate::model::galerkin::{Actuator, Sensor};
use json::{Field, Json, get};
use limits::{DENSE_GALERKIN_MODES, MAX_MODES};
use serde::Serialize;

mod costs;
pub mod json;
pub mod limits;
mod read;
mod read_run;
pub mod work;
use read::*;
use read_run::*;

/// An input signal u_i(t).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Signal {
    Zero,
    /// amplitude sin(omega t + phase)
    Sine {
        amplitude: f64,
        omega: f64,
        phase: f64,
    },
    /// amplitude for t >= at, 0 before
    Step {
        amplitude: f64,
        at: f64,
    },
}

impl Signal {
    /// The largest |u(t)| can be (sine and step: their amplitude).
    pub fn amplitude(&self) -> f64 {
        match *self {
            Signal::Zero => 0.0,
            Signal::Sine { amplitude, .. } | Signal::Step { amplitude, .. } => amplitude,
        }
    }

    /// u(t).
    pub fn value(&self, t: f64) -> f64 {
        match *self {
            Signal::Zero => 0.0,
            Signal::Sine { amplitude, omega, phase } => amplitude * (omega * t + phase).sin(),
            Signal::Step { amplitude, at } => {
                if t >= at {
                    amplitude
                } else {
                    0.0
                }
            }
        }
    }
}

/// The inputs u = (F, M_1, ..., M_k) of `Galerkin3`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Input {
    /// u0 = F, the shaker force
    pub force: Signal,
    /// u_i = M_i, one per piezo patch (missing ones are zero)
    pub torques: Vec<Signal>,
}

impl Input {
    /// All inputs in the order of B's columns.
    pub fn signals(&self) -> impl Iterator<Item = &Signal> {
        std::iter::once(&self.force).chain(self.torques.iter())
    }
}

/// One value for every mode, or one per mode.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum PerMode {
    Uniform(f64),
    List(Vec<f64>),
}

impl PerMode {
    /// The value for mode j (0-based); lists shorter than the plant's modes
    /// leave the extra modes at 0.
    pub fn value(&self, j: usize) -> f64 {
        match self {
            PerMode::Uniform(v) => *v,
            PerMode::List(values) => values.get(j).copied().unwrap_or(0.0),
        }
    }
}

/// Initial states: the plant's (q, p) and the observer's (q_hat, p_hat).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Initial {
    pub q: PerMode,
    pub p: PerMode,
    pub q_hat: PerMode,
    pub p_hat: PerMode,
}

/// Optional deflection fields w(x, t_k) and w_hat(x, t_k).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FieldSpec {
    /// number of equally spaced x points on [0, l]
    pub points: usize,
    /// keep every `every`-th time sample
    pub every: usize,
}

/// The time grid t_k = k horizon / (samples - 1) and the plant's size.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SimulationSpec {
    pub horizon: f64,
    pub samples: usize,
    /// modes of the simulated beam, >= the observer's (spillover when >)
    pub plant_modes: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<FieldSpec>,
}

/// What the analysis reports besides the required fields.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Output {
    /// include the dense A, B, C matrices (`galerkin`); they grow as N^2, so
    /// the default is to include them up to [`DENSE_GALERKIN_MODES`] modes
    pub galerkin: bool,
    /// sample W_j, W_j'' of every mode on this many points of [0, l] (`shapes`)
    pub shapes: Option<usize>,
    /// return the modal coordinates q, p, q_hat, p_hat of the simulation
    /// (`modal_series`, default true; a page may drop them for long runs)
    pub modal_series: bool,
}

/// A valid scenario, every default filled in.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scenario {
    pub beam: Beam,
    pub modes: usize,
    pub sensors: Vec<Sensor>,
    pub actuators: Vec<Actuator>,
    /// observer.gamma: gamma_s > 0, one per sensor
    pub gamma: Vec<f64>,
    pub input: Input,
    pub initial: Initial,
    /// None when the scenario says `"simulation": false`
    pub simulation: Option<SimulationSpec>,
    pub output: Output,
    /// the design aids asked for (`design`)
    pub design: Design,
    /// observer-based feedback (`control`), None without
    pub control: Option<Control>,
    /// the frequency response (`frequency`), None without
    pub frequency: Option<FrequencySpec>,
}

/// Log-spaced frequencies omega_k from `from` to `to` (rad/s), both ends
/// included (`frequency`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrequencySpec {
    pub from: f64,
    pub to: f64,
    pub points: usize,
}

impl Default for FrequencySpec {
    fn default() -> FrequencySpec {
        FrequencySpec { from: 1.0, to: 1e4, points: 400 }
    }
}

impl FrequencySpec {
    /// omega_k = from (to / from)^(k / (points - 1)), the last exactly `to`.
    pub fn omega(&self) -> Vec<f64> {
        let (a, b) = (self.from.ln(), self.to.ln());
        (0..self.points)
            .map(|k| {
                if k + 1 == self.points {
                    self.to
                } else if k == 0 {
                    self.from
                } else {
                    (a + (b - a) * k as f64 / (self.points - 1) as f64).exp()
                }
            })
            .collect()
    }
}

/// The feedback u = u_ext - K z_hat through every input (the shaker force,
/// then the patches), z_hat the observer's state (`control`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Control {
    /// K of the LQR of the observer's model for the cost integral of
    /// state_weight E(z) + u^T diag(input_weight) u
    Lqr { state_weight: f64, input_weight: Vec<f64> },
    /// K given (inputs x 2N, state order q_1, p_1, ...)
    Gain {
        #[serde(rename = "K")]
        k: Vec<Vec<f64>>,
    },
}

/// Design aids beyond the paper (`design`): each is computed only when asked.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Design {
    pub tuning: Option<TuningSpec>,
    pub placement: Option<PlacementSpec>,
    pub kalman: Option<KalmanSpec>,
}

/// The Kalman-Bucy filter's noise model and the simulation's noise seed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KalmanSpec {
    /// intensity of a white force on every mode (1/s^3 in modal units)
    pub process: f64,
    /// intensity of the white measurement noise of each sensor
    pub measurement: Vec<f64>,
    /// seed of the measurement noise added to y in the simulation
    pub seed: u64,
}

/// A log sweep of a common scale sigma of the gains, gamma_s = sigma gamma_s^0.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TuningSpec {
    pub from: f64,
    pub to: f64,
    pub points: usize,
}

/// Sensor positions x_i = i l / (points - 1) for the placement map.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlacementSpec {
    pub points: usize,
}

impl Default for TuningSpec {
    fn default() -> TuningSpec {
        TuningSpec { from: 1e-4, to: 1e8, points: 200 }
    }
}

impl Default for PlacementSpec {
    fn default() -> PlacementSpec {
        PlacementSpec { points: 200 }
    }
}

impl Default for Scenario {
    /// The paper preset (section 7).
    fn default() -> Scenario {
        Scenario::from_json(&Json::Object(Vec::new())).expect("the paper preset is valid")
    }
}

const SCENARIO_FIELDS: &[&str] =
    &["beam", "modes", "sensors", "actuators", "observer", "input", "initial", "simulation", "output", "design", "control", "frequency"];

impl Scenario {
    /// Parses JSON text (the command line's input).
    pub fn from_text(text: &str) -> Result<Scenario, InputError> {
        Scenario::from_json(&Json::parse(text)?)
    }

    /// Reads and validates a scenario; the error names the first bad field.
    pub fn from_json(value: &Json) -> Result<Scenario, InputError> {
        let top = Field { path: "", value };
        let entries = match value {
            Json::Object(_) => top.object(SCENARIO_FIELDS)?,
            _ => {
                return Err(InputError::new("scenario", format!("must be an object (got {})", value.type_name())));
            }
        };
        value.within_range("")?;
        let field = |key: &'static str| get(entries, key).map(|v| (key, v));

        let beam = read_beam(field("beam"))?;
        let modes = match field("modes") {
            Some((path, v)) => Field { path, value: v }.integer(1, MAX_MODES)?,
            None => 6,
        };
        let sensors = read_sensors(field("sensors"), &beam)?;
        let actuators = read_actuators(field("actuators"), &beam)?;
        let gamma = read_gamma(field("observer"), sensors.len())?;
        let input = read_input(field("input"), actuators.len())?;
        let simulation = read_simulation(field("simulation"), modes)?;
        if let Some(spec) = &simulation {
            resolvable_phases(&beam, spec, &input)?;
        }
        let plant_modes = simulation.as_ref().map_or(modes, |s| s.plant_modes);
        let initial = read_initial(field("initial"), modes, plant_modes)?;
        let output = read_output(field("output"), modes)?;
        let design = read_design(field("design"), modes, sensors.len())?;
        let control = read_control(field("control"), modes, 1 + actuators.len())?;
        let frequency = read_frequency(field("frequency"))?;
        let scenario = Scenario { beam, modes, sensors, actuators, gamma, input, initial, simulation, output, design, control, frequency };
        scenario.demand().check()?;
        Ok(scenario)
    }

    /// The sizes of what this scenario asks for, for the work model.
    pub fn demand(&self) -> work::Demand {
        let signals = || self.input.signals();
        work::Demand {
            modes: self.modes,
            sensors: self.sensors.len(),
            actuators: self.actuators.len(),
            sines: signals().filter(|s| matches!(s, Signal::Sine { .. })).count(),
            steps: signals().filter(|s| matches!(s, Signal::Step { .. })).count(),
            galerkin: self.output.galerkin,
            shapes: self.output.shapes,
            simulation: self.simulation.as_ref().map(|sim| work::SimulationDemand {
                plant_modes: sim.plant_modes,
                samples: sim.samples,
                modal_series: self.output.modal_series,
                field: sim.field.as_ref().map(|f| (sim.samples.div_ceil(f.every), f.points)),
            }),
            tuning_points: self.design.tuning.as_ref().map(|t| t.points),
            placement_points: self.design.placement.as_ref().map(|p| p.points),
            kalman: self.design.kalman.is_some(),
            control: self.control.is_some(),
            damped: !self.beam.damping.is_none(),
            frequency_points: self.frequency.as_ref().map(|f| f.points),
            frequency_intervals: self.frequency.as_ref().map_or(0, |f| {
                // theta = n pi at the bare beam's n-th mode: modes below `to`
                let modes = (self.beam.theta_of_lambda(f.to * f.to) / std::f64::consts::PI).ceil().min(MAX_MODES as f64);
                2 * modes as usize + 2
            }),
        }
    }
}
