//! What one analysis may cost, decided before anything is computed: one
//! work model that bounds the time and memory of every accepted scenario
//! (the sizes each field is bounded by are limits.rs's) (docs/scenario.md, "What
//! a scenario may cost"). A scenario over a limit is refused, naming the
//! field whose share of the work is largest and the limit.
//!
//! The model counts, for each stage, the operations (multiply-adds and their
//! like) its algorithm performs at worst, and the numbers the analysis
//! holds. [`MAX_OPERATIONS`] keeps every accepted scenario under 10 s natively
//! on the project's 2-core machine (measured at the limits: BENCHMARKS.md),
//! [`MAX_VALUES`] keeps the analysis under 320 MB of doubles (its JSON text
//! under 1 GB; the wasm heap and its JS copy under 2 GB).

use crate::error::InputError;
use crate::scenario::costs::{FREQUENCY_EVALUATION, STRUCTURED_ITERATIONS, by_eigenvectors, expm, loop_expm, observer, schur, secular};
use crate::scenario::limits::{DENSE_LIMIT, POLISH_ITERATIONS, SECULAR_ITERATIONS};

/// The work budget: estimated operations of one analysis.
pub const MAX_OPERATIONS: f64 = 2.0e10;
/// The memory budget: numbers one analysis holds.
pub const MAX_VALUES: f64 = 4.0e7;

/// What a scenario asks for, in the sizes the work model needs.
#[derive(Clone, Debug, Default)]
pub struct Demand {
    pub modes: usize,
    pub sensors: usize,
    pub actuators: usize,
    /// sinusoidal inputs and step inputs (the exosystem's states: 2 per sine, 1 per step)
    pub sines: usize,
    pub steps: usize,
    /// the dense A, B, C in the analysis
    pub galerkin: bool,
    pub shapes: Option<usize>,
    pub simulation: Option<SimulationDemand>,
    pub tuning_points: Option<usize>,
    pub placement_points: Option<usize>,
    pub kalman: bool,
    /// observer-based feedback (`control`)
    pub control: bool,
    /// Rayleigh damping: the error spectrum by the dense fallback, always
    pub damped: bool,
    /// the frequency response's points
    pub frequency_points: Option<usize>,
    /// the intervals between the singular points the zeros are searched in
    /// (about two per mode below the highest frequency)
    pub frequency_intervals: usize,
}

#[derive(Clone, Debug, Default)]
pub struct SimulationDemand {
    pub plant_modes: usize,
    pub samples: usize,
    pub modal_series: bool,
    /// (frames, points) of the deflection field
    pub field: Option<(usize, usize)>,
}

/// One stage's share: the field that drives it, what it costs, and a
/// sentence for the refusal.
struct Share {
    field: &'static str,
    operations: f64,
    values: f64,
    what: String,
}

/// Whether a dense Schur decomposition of a d x d feedback loop (the
/// structured spectrum's fallback) fits in one analysis's budget.
pub fn dense_loop_fits(d: usize) -> bool {
    schur(d as f64) <= MAX_OPERATIONS
}

impl Demand {
    /// The shares of every stage asked for.
    fn shares(&self) -> Vec<Share> {
        let n = self.modes as f64;
        let s = self.sensors as f64;
        let inputs = 1.0 + self.actuators as f64;
        // the observer only sees C through C C^T: min(S, N) effective sensors
        let r = s.min(n);
        let observer =
            if self.damped { schur(2.0 * n) + 2.0 * secular(POLISH_ITERATIONS, 2.0 * n, n, r) } else { observer(n, r, 2 * self.modes <= DENSE_LIMIT) }
                + s * n * r;
        let mut shares = vec![
            Share {
                field: "modes",
                operations: 2e3 * n + observer,
                values: n * (12.0 + s + inputs),
                what: format!("the spectrum, {} modes and the observer's error spectrum", self.modes),
            },
            Share { field: "sensors", operations: 200.0 * s * n, values: s * n, what: format!("{} sensors read on {} modes", self.sensors, self.modes) },
        ];
        if self.galerkin {
            shares.push(Share {
                field: "output.galerkin",
                operations: 4.0 * n * n,
                values: 4.0 * n * n + 2.0 * n * (s + inputs),
                what: format!("the dense A, B, C of {} modes", self.modes),
            });
        }
        if let Some(points) = self.shapes {
            let p = points as f64;
            shares.push(Share {
                field: "output.shapes",
                operations: 200.0 * p * n,
                values: 2.0 * p * n,
                what: format!("{points} points of {} mode shapes", self.modes),
            });
        }
        if let Some(points) = self.tuning_points {
            let p = points as f64 + 40.0;
            shares.push(Share {
                field: "design.tuning.points",
                operations: p * observer,
                values: 2.0 * p,
                what: format!("a gain sweep of {points} points over a {}-mode observer", self.modes),
            });
        }
        if let Some(points) = self.placement_points {
            let p = points as f64;
            shares.push(Share {
                field: "design.placement.points",
                operations: 400.0 * p * n,
                values: 2.0 * p * n,
                what: format!("a placement map of {points} positions for {} modes", self.modes),
            });
        }
        if self.kalman {
            let d = 2.0 * n;
            shares.push(Share {
                field: "design.kalman",
                operations: secular(SECULAR_ITERATIONS, d, n, s) + 100.0 * (2.0 * d).powi(3),
                values: d * s + d,
                what: format!("the Kalman filter of {} modes and {} sensors", self.modes, self.sensors),
            });
        }
        if self.control {
            shares.push(self.control_share());
        }
        if let Some(points) = self.frequency_points {
            // per point: the continuum's Green's function for every sensor
            // and input reading (a patch has two ends) and every pair, each
            // at most FREQUENCY_EVALUATION; the N-mode model's sum; with
            // feedback the plant's sum and a shifted Hessenberg solve of the
            // observer's 2N x 2N matrix (reduced once)
            let p = points as f64;
            let (readings, inputs) = (2.0 * s, 2.0 * inputs);
            let exact = p * (readings + inputs + readings * inputs) * FREQUENCY_EVALUATION;
            let galerkin = p * n * s * inputs * 8.0;
            let plant = self.simulation.as_ref().map_or(n, |sim| sim.plant_modes as f64);
            let closed = if self.control { 10.0 * (2.0 * n).powi(3) + p * (8.0 * (2.0 * n).powi(2) * (inputs + 1.0) + plant * s * inputs * 8.0) } else { 0.0 };
            // the zeros: 32 samples of every pair in each interval
            let zeros = self.frequency_intervals as f64 * 32.0 * (readings + inputs + readings * inputs) * FREQUENCY_EVALUATION;
            shares.push(Share {
                field: "frequency.points",
                operations: exact + galerkin + closed + zeros,
                values: p * s * inputs * 6.0,
                what: format!("a frequency response of {points} points for {} sensors and {} inputs", self.sensors, 1 + self.actuators),
            });
        }
        if let Some(sim) = &self.simulation {
            shares.extend(self.simulation_shares(sim, r));
        }
        shares
    }

    /// The feedback: the LQR (secular iteration, then the sign function's
    /// fallback on the 4N Hamiltonian), the loop's Schur decomposition with
    /// the plant's modes, each mode beyond N refined by Newton's iteration
    /// on a complex 2N determinant, and the loop's simulation.
    fn control_share(&self) -> Share {
        let n = self.modes as f64;
        let (s, inputs) = (self.sensors as f64, 1.0 + self.actuators as f64);
        let plant = self.simulation.as_ref().map_or(self.modes, |sim| sim.plant_modes.max(self.modes)) as f64;
        let lqr = secular(SECULAR_ITERATIONS, n, n, inputs) + 100.0 * (4.0 * n).powi(3);
        let rest = plant - n;
        // by the loop's structure (control/structured.rs): the core (4N)
        // reduced to Hessenberg form once, then per eigenvalue in the upper
        // half plane (one per residual mode, about 2N of the core) each
        // secant step sums the residual modes' transfer function and solves
        // the core once per sensor, at worst by a shifted Hessenberg solve
        // (where the pole sum cannot stand in for it: measured natively at
        // N = 60 with a 2000-mode plant with the pole sum switched off,
        // 1.9 s, about 4 budget operations per entry of the core; 0.35 s
        // with it)
        let core = 4.0 * n;
        let refinement = if rest > 0.0 {
            10.0 * core.powi(3) + (rest + 2.0 * n) * STRUCTURED_ITERATIONS * (8.0 * rest * s * inputs + 4.0 * core * core * s + 8.0 * s.powi(3))
        } else {
            0.0
        };
        let simulation = self.simulation.as_ref().map_or(0.0, |sim| {
            let exo = 2.0 * self.sines as f64 + self.steps as f64;
            let d = 2.0 * plant + 2.0 * n;
            let samples = sim.samples as f64;
            let dense = (1.0 + 2.0 * self.steps as f64) * loop_expm(d + exo) + samples * ((d + exo).powi(2) + 4.0 * plant + 2.0 * n * inputs);
            if rest == 0.0 {
                return dense;
            }
            // by the loop's eigenvectors, all d rows of V read per sample;
            // where the basis is not trusted, the dense exponential (only
            // where it fits)
            let fallback = if dense_loop_fits((d + exo) as usize) { dense } else { 0.0 };
            by_eigenvectors(core, d, d, rest, s, inputs, exo, samples) + fallback
        });
        let samples = self.simulation.as_ref().map_or(0.0, |sim| sim.samples as f64);
        Share {
            field: "control",
            operations: lqr + refinement + simulation,
            values: (2.0 * plant + 2.0 * n).powi(2) + samples * (inputs + 2.0 + 2.0 * plant + 2.0 * n),
            what: format!("feedback through a loop of a {}-mode plant and a {}-mode observer", plant, self.modes),
        }
    }

    fn simulation_shares(&self, sim: &SimulationDemand, _r: f64) -> Vec<Share> {
        let (n, s) = (self.modes as f64, self.sensors as f64);
        let p = sim.plant_modes as f64;
        let k = sim.samples as f64;
        let exo = 2.0 * self.sines as f64 + self.steps as f64;
        let onsets = self.steps as f64;
        // the plant mode by mode, each with the exosystem
        let groups = p;
        let dg = 2.0 + exo;
        let plant = groups * (expm(dg) + k * dg * dg);
        // the error: [e] alone, or with spillover by the loop's eigenvectors
        // at K = 0 (as the control share's: per eigenvalue, right and left,
        // solves of the 4N core and the residual blocks' sums; then 2N rows
        // of V per sample), and where they are not trusted [e; z_rest;
        // exosystem] with 2N rows propagated (only where its exponential
        // fits); with feedback the loop's propagation replaces it (the
        // control share)
        let spillover = sim.plant_modes > self.modes;
        let d = if spillover { 2.0 * p + exo } else { 2.0 * n };
        let error = if self.control {
            0.0
        } else if spillover {
            let (core, inputs, rest) = (4.0 * n, 1.0 + self.actuators as f64, p - n);
            let fallback = if dense_loop_fits(d as usize) { expm(d) + k * 2.0 * n * d } else { 0.0 };
            by_eigenvectors(core, 2.0 * p + 2.0 * n, 2.0 * n, rest, s, inputs, exo, k) + fallback
        } else {
            expm(d) + k * 2.0 * n * d
        };
        let series = k * (12.0 * n + 2.0 * s * (p + n));
        let modal = if sim.modal_series { 2.0 * p + 2.0 * n } else { 0.0 };
        let kept = k * (5.0 + n + modal + 2.0 * s);
        let mut shares = vec![Share {
            field: "simulation.samples",
            operations: plant + error + series,
            values: kept + k * d,
            what: format!("{} samples of a {}-mode plant and a {}-mode observer with {} sensors", sim.samples, sim.plant_modes, self.modes, self.sensors),
        }];
        if onsets > 0.0 {
            shares.push(Share {
                field: "input",
                operations: onsets * (groups * expm(dg) + if self.control { 0.0 } else { expm(d) }),
                values: 0.0,
                what: format!("{} step inputs, each splitting the propagation of a {}-mode plant", self.steps, sim.plant_modes),
            });
        }
        if let Some((frames, points)) = sim.field {
            let (f, x) = (frames as f64, points as f64);
            shares.push(Share {
                field: "simulation.field",
                operations: f * x * (p + n) * 2.0 + x * p * 200.0,
                values: 2.0 * f * x,
                what: format!("a deflection field of {frames} frames on {points} points"),
            });
        }
        if self.kalman {
            let d = 2.0 * n;
            shares.push(Share {
                field: "design.kalman",
                operations: 2.0 * (expm(d) + k * d * (d + s)),
                values: k * (2.0 + s),
                what: format!("the noisy simulation of two {}-mode observers over {} samples", self.modes, sim.samples),
            });
        }
        shares
    }

    /// The estimated operations and values of all shares.
    fn totals(&self) -> (f64, f64) {
        let shares = self.shares();
        (shares.iter().map(|s| s.operations).sum(), shares.iter().map(|s| s.values).sum())
    }

    fn within_budget(&self) -> bool {
        let (operations, values) = self.totals();
        operations <= MAX_OPERATIONS && values <= MAX_VALUES
    }

    /// Refuses a scenario whose estimated work or memory is over budget,
    /// naming the field of the largest share and only the changes that,
    /// each on its own, bring it within budget ([`REMEDIES`]).
    pub fn check(&self) -> Result<(), InputError> {
        let shares = self.shares();
        let (operations, values) = self.totals();
        let (top, what) = if operations > MAX_OPERATIONS {
            let top = shares.iter().max_by(|a, b| a.operations.total_cmp(&b.operations)).expect("shares");
            (top, format!("{} is too much work for one analysis (about {operations:.1e} operations; the limit is {MAX_OPERATIONS:.0e}, about 10 s)", top.what))
        } else if values > MAX_VALUES {
            let top = shares.iter().max_by(|a, b| a.values.total_cmp(&b.values)).expect("shares");
            (top, format!("{} give too many numbers for one analysis (about {values:.1e}; the limit is {MAX_VALUES:.0e}, 320 MB)", top.what))
        } else {
            return Ok(());
        };
        Err(InputError::new(top.field, format!("{what}: {}", self.advice(top.field))))
    }

    /// The changes, among those that fit the share's field, that bring the
    /// scenario within budget each on its own; where none does, the words
    /// say that several must change.
    fn advice(&self, field: &str) -> String {
        let candidates = REMEDIES.iter().find(|(f, _)| *f == field).map_or(REMEDIES[REMEDIES.len() - 1].1, |(_, r)| *r);
        let working: Vec<&str> = candidates
            .iter()
            .filter(|remedy| {
                let mut d = self.clone();
                (remedy.apply)(&mut d);
                d.within_budget()
            })
            .map(|remedy| remedy.words)
            .collect();
        match working.as_slice() {
            [] => format!("no one change is enough; change several of: {}", candidates.iter().map(|r| r.words).collect::<Vec<_>>().join("; ")),
            [one] => one.to_string(),
            [rest @ .., last] => format!("{}, or {last}", rest.join(", ")),
        }
    }
}

/// A change a user can make to a scenario, in the words of a refusal, and
/// the most of it (applied to the demand, to see whether it is enough).
#[derive(Clone, Copy)]
struct Remedy {
    words: &'static str,
    apply: fn(&mut Demand),
}

const MODES: Remedy = Remedy { words: "lower modes", apply: |d| d.modes = 1 };
const SENSORS: Remedy = Remedy { words: "use fewer sensors", apply: |d| d.sensors = 1 };
const SAMPLES: Remedy = Remedy {
    words: "lower simulation.samples",
    apply: |d| {
        if let Some(s) = d.simulation.as_mut() {
            s.samples = 2;
            s.field = s.field.map(|(_, points)| (1, points));
        }
    },
};
const PLANT: Remedy = Remedy {
    words: "lower simulation.plant_modes",
    apply: |d| {
        let n = d.modes;
        if let Some(s) = d.simulation.as_mut() {
            s.plant_modes = n;
        }
    },
};
const NO_SIMULATION: Remedy = Remedy { words: "set \"simulation\": false", apply: |d| d.simulation = None };
const NO_CONTROL: Remedy = Remedy { words: "remove control", apply: |d| d.control = false };
const STEPS: Remedy = Remedy { words: "use fewer step inputs", apply: |d| d.steps = 0 };
const NO_GALERKIN: Remedy = Remedy { words: "set output.galerkin to false", apply: |d| d.galerkin = false };
const SHAPES: Remedy = Remedy { words: "lower output.shapes", apply: |d| d.shapes = d.shapes.map(|_| 2) };
const TUNING: Remedy = Remedy { words: "lower design.tuning.points", apply: |d| d.tuning_points = d.tuning_points.map(|_| 2) };
const PLACEMENT: Remedy = Remedy { words: "lower design.placement.points", apply: |d| d.placement_points = d.placement_points.map(|_| 2) };
const NO_KALMAN: Remedy = Remedy { words: "remove design.kalman", apply: |d| d.kalman = false };
const FIELD: Remedy = Remedy {
    words: "lower simulation.field.points or raise simulation.field.every",
    apply: |d| {
        if let Some(s) = d.simulation.as_mut() {
            s.field = s.field.map(|_| (1, 2));
        }
    },
};

const FREQUENCY: Remedy = Remedy { words: "lower frequency.points", apply: |d| d.frequency_points = d.frequency_points.map(|_| 2) };
const FREQUENCY_TO: Remedy = Remedy { words: "lower frequency.to", apply: |d| d.frequency_intervals = 1 };

/// The changes that fit each share's field, in the order a refusal names
/// them; the last entry serves the simulation's other shares.
const REMEDIES: &[(&str, &[Remedy])] = &[
    ("modes", &[MODES]),
    ("sensors", &[SENSORS, MODES]),
    ("output.galerkin", &[NO_GALERKIN, MODES]),
    ("output.shapes", &[SHAPES, MODES]),
    ("design.tuning.points", &[TUNING, MODES]),
    ("design.placement.points", &[PLACEMENT, MODES]),
    ("design.kalman", &[MODES, SENSORS, SAMPLES, NO_KALMAN]),
    ("input", &[STEPS, PLANT, NO_SIMULATION]),
    ("simulation.field", &[FIELD]),
    ("frequency.points", &[FREQUENCY, FREQUENCY_TO, SENSORS, MODES]),
    ("control", &[PLANT, MODES, SAMPLES, STEPS, NO_SIMULATION, NO_CONTROL]),
    ("simulation.samples", &[SAMPLES, PLANT, SENSORS, NO_SIMULATION]),
];

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> Demand {
        Demand {
            modes: 6,
            sensors: 1,
            sines: 1,
            galerkin: true,
            simulation: Some(SimulationDemand { plant_modes: 6, samples: 2001, modal_series: true, field: None }),
            ..Demand::default()
        }
    }

    #[test]
    fn the_paper_preset_is_far_inside_the_budget() {
        let shares = paper().shares();
        let operations: f64 = shares.iter().map(|s| s.operations).sum();
        assert!(operations < 1e-3 * MAX_OPERATIONS, "{operations:e}");
        paper().check().unwrap();
    }

    /// Issue 18: a refusal's advice names only changes that are enough on
    /// their own (lowering the samples could not help a loop whose Schur
    /// decomposition alone is over budget).
    #[test]
    fn a_refusal_advises_only_what_brings_it_within_budget() {
        let demand = |modes: usize, samples: usize, steps: usize| Demand {
            modes,
            sensors: 1,
            actuators: 1,
            sines: 0,
            steps,
            control: true,
            simulation: Some(SimulationDemand { plant_modes: 400, samples, modal_series: true, field: None }),
            ..Demand::default()
        };
        let mut seen = 0;
        for d in [demand(60, 51, 0), demand(4, 2001, 1), demand(40, 20001, 3), demand(60, 200_001, 0), demand(60, 20001, 2), demand(30, 100_001, 1)] {
            let Err(e) = d.check() else { continue };
            seen += 1;
            let candidates = REMEDIES.iter().find(|(f, _)| *f == e.field).map_or(REMEDIES[REMEDIES.len() - 1].1, |(_, r)| *r);
            for remedy in candidates {
                let mut changed = d.clone();
                (remedy.apply)(&mut changed);
                let named = e.message.contains(remedy.words);
                assert_eq!(named, changed.within_budget(), "{e}: '{}' named {named}", remedy.words);
            }
        }
        assert!(seen >= 3, "the cases reach the budget");
        // the loop's spectrum by its structure: a 60-mode observer with a
        // 400-mode plant is within budget (its dense Schur decomposition of
        // 920 x 920 was not), with few samples
        demand(60, 51, 0).check().expect("the loop's spectrum by its structure");
    }

    /// Issue 23: an observer of 60 modes with feedback on a 2000-mode plant
    /// (the shaker and a patch, one sensor) is within budget with a short
    /// simulation (measured natively: 4.7 s with 2 samples, 4.9 s with
    /// 101; BENCHMARKS.md), and a long one is refused naming what helps.
    #[test]
    fn sixty_observer_modes_with_a_2000_mode_plant_fit_with_a_short_simulation() {
        let demand = |samples: usize| Demand {
            modes: 60,
            sensors: 1,
            actuators: 1,
            sines: 1,
            control: true,
            simulation: Some(SimulationDemand { plant_modes: 2000, samples, modal_series: true, field: None }),
            ..Demand::default()
        };
        for samples in [2, 51, 101] {
            demand(samples).check().unwrap_or_else(|e| panic!("{samples} samples: {e}"));
        }
        let e = demand(2001).check().expect_err("2001 samples of a 4120-state loop");
        assert_eq!(e.field, "control", "{e}");
        assert!(e.message.contains("lower simulation.samples"), "{e}");
    }

    #[test]
    fn a_refusal_names_the_largest_share() {
        let mut d = paper();
        d.modes = 200;
        d.simulation = None;
        d.tuning_points = Some(2000);
        let e = d.check().unwrap_err();
        assert_eq!(e.field, "design.tuning.points", "{e}");
        assert!(e.message.contains("limit"), "{e}");
        let mut d = paper();
        d.sensors = 400;
        d.simulation = Some(SimulationDemand { plant_modes: 400, samples: 200_001, modal_series: true, field: None });
        let e = d.check().unwrap_err();
        assert_eq!(e.field, "simulation.samples", "{e}");
    }
}
