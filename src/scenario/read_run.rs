//! Reading what is simulated from JSON: the inputs' signals, the initial
//! state, the simulation's settings and whether its phases are resolved
//! (the rest of the scenario is read.rs's, whose helpers these share).

use super::*;
use crate::model::beam::{non_negative, positive};
use crate::scenario::json::{Field, Json, get, index, join};
use crate::scenario::limits::{MAX_FIELD_POINTS, MAX_MODES, MAX_SAMPLES, MAX_SIMULATED_MODES, MAX_STEPS};
use crate::scenario::read::{kind_of, only};

pub(super) fn read_signal(path: &str, v: &Json) -> Result<Signal, InputError> {
    let (kind, entries) = kind_of(Field { path, value: v }, &["kind", "amplitude", "omega", "phase", "at"], &["zero", "sine", "step"])?;
    let number = |key: &str, default: f64| -> Result<f64, InputError> {
        let p = join(path, key);
        match get(entries, key) {
            Some(v) => Field { path: &p, value: v }.number(),
            None => Ok(default),
        }
    };
    match kind {
        "zero" => {
            only(path, entries, &["kind"], kind)?;
            Ok(Signal::Zero)
        }
        "sine" => {
            only(path, entries, &["kind", "amplitude", "omega", "phase"], kind)?;
            let omega = number("omega", 4.0)?;
            non_negative(&join(path, "omega"), omega)?;
            Ok(Signal::Sine { amplitude: number("amplitude", 1.0)?, omega, phase: number("phase", 0.0)? })
        }
        _ => {
            only(path, entries, &["kind", "amplitude", "at"], kind)?;
            let at = number("at", 0.0)?;
            non_negative(&join(path, "at"), at)?;
            Ok(Signal::Step { amplitude: number("amplitude", 1.0)?, at })
        }
    }
}

pub(super) fn read_input(value: Option<(&str, &Json)>, actuators: usize) -> Result<Input, InputError> {
    let paper_force = Signal::Sine { amplitude: 1.0, omega: 4.0, phase: 0.0 };
    let Some((path, v)) = value else {
        return Ok(Input { force: paper_force, torques: vec![Signal::Zero; actuators] });
    };
    let entries = Field { path, value: v }.object(&["force", "torques"])?;
    let force = match get(entries, "force") {
        Some(f) => read_signal(&join(path, "force"), f)?,
        None => paper_force,
    };
    let mut torques = Vec::with_capacity(actuators);
    if let Some(t) = get(entries, "torques") {
        let tp = join(path, "torques");
        let items = Field { path: &tp, value: t }.array()?;
        if items.len() > actuators {
            return Err(InputError::new(tp.clone(), format!("has {} signal(s) but there are {actuators} piezo actuator(s)", items.len())));
        }
        for (i, item) in items.iter().enumerate() {
            torques.push(read_signal(&index(&tp, i), item)?);
        }
    }
    torques.resize(actuators, Signal::Zero);
    let input = Input { force, torques };
    let steps = input.signals().filter(|s| matches!(s, Signal::Step { .. })).count();
    if steps > MAX_STEPS {
        return Err(InputError::new(path, format!("takes at most {MAX_STEPS} step inputs (got {steps})")));
    }
    Ok(input)
}

pub(super) fn read_per_mode(path: &str, v: &Json, lengths: &[usize]) -> Result<PerMode, InputError> {
    let f = Field { path, value: v };
    match v {
        Json::Number(_) => Ok(PerMode::Uniform(f.number()?)),
        Json::Array(items) => {
            if !lengths.contains(&items.len()) {
                let expected: Vec<String> = lengths.iter().map(|n| n.to_string()).collect();
                return Err(f.error(format!("needs one value per mode: {} value(s) (got {})", expected.join(" or "), items.len())));
            }
            let mut values = Vec::with_capacity(items.len());
            for (j, item) in items.iter().enumerate() {
                let p = index(path, j);
                values.push(Field { path: &p, value: item }.number()?);
            }
            Ok(PerMode::List(values))
        }
        _ => Err(f.error(format!("must be a number or an array (got {})", v.type_name()))),
    }
}

pub(super) fn read_initial(value: Option<(&str, &Json)>, modes: usize, plant_modes: usize) -> Result<Initial, InputError> {
    let mut initial = Initial { q: PerMode::Uniform(0.1), p: PerMode::Uniform(0.1), q_hat: PerMode::Uniform(0.0), p_hat: PerMode::Uniform(0.0) };
    let Some((path, v)) = value else { return Ok(initial) };
    let entries = Field { path, value: v }.object(&["q", "p", "q_hat", "p_hat"])?;
    let plant_lengths = [modes, plant_modes];
    for (key, slot, lengths) in [
        ("q", &mut initial.q, &plant_lengths[..]),
        ("p", &mut initial.p, &plant_lengths[..]),
        ("q_hat", &mut initial.q_hat, &plant_lengths[..1]),
        ("p_hat", &mut initial.p_hat, &plant_lengths[..1]),
    ] {
        if let Some(v) = get(entries, key) {
            *slot = read_per_mode(&join(path, key), v, lengths)?;
        }
    }
    Ok(initial)
}

/// The simulation: a plant with modes beyond the observer's (spillover, with
/// feedback or without) is simulated by the loop's eigenvectors
/// (simulate/spectral.rs) and takes plants up to MAX_MODES, within the work
/// model; any other simulation at most MAX_SIMULATED_MODES.
pub(super) fn read_simulation(value: Option<(&str, &Json)>, modes: usize) -> Result<Option<SimulationSpec>, InputError> {
    let mut spec = SimulationSpec { horizon: 20.0, samples: 2001, plant_modes: modes, field: None };
    let path = "simulation";
    let entries = match value {
        // a large model without a simulation section is analysed, not simulated
        None if modes > MAX_SIMULATED_MODES => return Ok(None),
        None => &[][..],
        Some((_, Json::Bool(false))) => return Ok(None),
        Some((_, Json::Bool(true))) => &[][..],
        Some((_, v)) => Field { path, value: v }.object(&["horizon", "samples", "plant_modes", "field"])?,
    };
    if let Some(v) = get(entries, "horizon") {
        let p = join(path, "horizon");
        spec.horizon = Field { path: &p, value: v }.number()?;
        positive(&p, spec.horizon)?;
    }
    if let Some(v) = get(entries, "samples") {
        let p = join(path, "samples");
        spec.samples = Field { path: &p, value: v }.integer(2, MAX_SAMPLES)?;
    }
    if let Some(v) = get(entries, "plant_modes") {
        let p = join(path, "plant_modes");
        spec.plant_modes = Field { path: &p, value: v }.integer(modes, MAX_MODES)?;
    }
    let by_eigenvectors = spec.plant_modes > modes && modes <= MAX_SIMULATED_MODES;
    if spec.plant_modes > MAX_SIMULATED_MODES && !by_eigenvectors {
        return Err(InputError::new(
            join(path, "plant_modes"),
            format!(
                "a simulation propagates at most {MAX_SIMULATED_MODES} modes (got {}); \
                 use \"simulation\": false to analyse more modes without simulating \
                 (a plant of up to {MAX_MODES} modes beyond an observer of at most {MAX_SIMULATED_MODES} is simulated by the loop's eigenvectors)",
                spec.plant_modes
            ),
        ));
    }
    if let Some(v) = get(entries, "field") {
        let p = join(path, "field");
        let fe = Field { path: &p, value: v }.object(&["points", "every"])?;
        let mut field = FieldSpec { points: 101, every: 1 };
        if let Some(v) = get(fe, "points") {
            let pp = join(&p, "points");
            field.points = Field { path: &pp, value: v }.integer(2, MAX_FIELD_POINTS)?;
        }
        if let Some(v) = get(fe, "every") {
            let pp = join(&p, "every");
            field.every = Field { path: &pp, value: v }.integer(1, spec.samples)?;
        }
        spec.field = Some(field);
    }
    Ok(Some(spec))
}

/// Largest phase the fastest simulated mode may turn over the horizon: a
/// double places omega t to 1e-4 rad there (beyond it the samples' phases
/// mean nothing).
pub const MAX_PHASE: f64 = 1e12;
/// Largest phase it may turn between samples: the exact propagation's
/// roundings grow with omega h (to 2e-10 of the state per sample here).
pub const MAX_PHASE_STEP: f64 = 1e6;

/// Refuses a simulation whose fastest mode turns more than double
/// precision can follow, over the horizon or between samples. Its frequency
/// is bounded by the poles of D (interlacing): omega_P <= sqrt(max(lambda_(P+1)^0, kappa/m)).
pub(super) fn resolvable_phases(beam: &Beam, spec: &SimulationSpec, input: &Input) -> Result<(), InputError> {
    let body = if beam.m > 0.0 { beam.kappa / beam.m } else { 0.0 };
    let modes = beam.pinned_eigenvalue(spec.plant_modes + 1).max(body).sqrt();
    // the fastest of the plant's modes and the inputs' sines, with the field
    // to lower for it
    let paths = std::iter::once("input.force".to_string()).chain((0..input.torques.len()).map(|i| format!("input.torques[{i}]")));
    let (omega, what, field) =
        input.signals().zip(paths).fold((modes, "the fastest simulated mode".to_string(), "simulation.horizon".to_string()), |fastest, (signal, path)| {
            match *signal {
                Signal::Sine { omega, .. } if omega > fastest.0 => (omega, format!("the sine of {path}"), format!("{path}.omega")),
                _ => fastest,
            }
        });
    let h = spec.horizon / (spec.samples - 1) as f64;
    if omega * spec.horizon > MAX_PHASE {
        return Err(InputError::new(
            field,
            format!(
                "over {:e} s {what} (omega up to {omega:.3e} rad/s) turns {:.1e} rad, beyond the {MAX_PHASE:.0e} rad a double can place to 1e-4 rad; lower simulation.horizon, or the frequency",
                spec.horizon,
                omega * spec.horizon
            ),
        ));
    }
    if omega * h > MAX_PHASE_STEP {
        return Err(InputError::new(
            "simulation.samples",
            format!(
                "with {} samples {what} (omega up to {omega:.3e} rad/s) turns {:.1e} rad between samples, beyond the {MAX_PHASE_STEP:.0e} rad the propagation keeps exact; raise simulation.samples or lower simulation.horizon or the frequency",
                spec.samples,
                omega * h
            ),
        ));
    }
    Ok(())
}
