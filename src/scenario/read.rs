//! Reading each field of a scenario from JSON: the checks, the defaults and
//! the refusals naming the field, one reader per field of contract.md
//! ([`super::Scenario::from_json`] puts them together).

use super::*;
use crate::model::beam::{non_negative, positive};
use crate::scenario::json::{Field, Json, get, index, join};
use crate::scenario::limits::{MAX_ACTUATORS, MAX_DESIGN_POINTS, MAX_FIELD_POINTS, MAX_KALMAN_MODES, MAX_MODES, MAX_SAMPLES, MAX_SENSORS, MAX_SIMULATED_MODES, MAX_STEPS};

/// `design.tuning` / `design.placement`: `true` or an object of settings.
pub(super) fn read_design(value: Option<(&str, &Json)>, modes: usize, sensors: usize) -> Result<Design, InputError> {
    let mut design = Design::default();
    let Some((path, v)) = value else { return Ok(design) };
    let entries = Field { path, value: v }.object(&["tuning", "placement", "kalman"])?;
    let settings = |key: &str, known: &[&str]| -> Result<Option<Vec<(String, Json)>>, InputError> {
        let p = join(path, key);
        match get(entries, key) {
            None | Some(Json::Bool(false)) => Ok(None),
            Some(Json::Bool(true)) => Ok(Some(Vec::new())),
            Some(v) => Ok(Some(Field { path: &p, value: v }.object(known)?.to_vec())),
        }
    };
    if let Some(entries) = settings("tuning", &["from", "to", "points"])? {
        let tp = join(path, "tuning");
        let mut spec = TuningSpec::default();
        for (key, slot) in [("from", &mut spec.from), ("to", &mut spec.to)] {
            if let Some(v) = get(&entries, key) {
                let p = join(&tp, key);
                *slot = Field { path: &p, value: v }.number()?;
                positive(&p, *slot)?;
            }
        }
        if spec.from >= spec.to {
            return Err(InputError::new(tp, format!("needs from < to (got {} and {})", spec.from, spec.to)));
        }
        if let Some(v) = get(&entries, "points") {
            let p = join(&tp, "points");
            spec.points = Field { path: &p, value: v }.integer(2, MAX_DESIGN_POINTS)?;
        }
        design.tuning = Some(spec);
    }
    if let Some(entries) = settings("placement", &["points"])? {
        let pp = join(path, "placement");
        let mut spec = PlacementSpec::default();
        if let Some(v) = get(&entries, "points") {
            let p = join(&pp, "points");
            spec.points = Field { path: &p, value: v }.integer(2, MAX_DESIGN_POINTS)?;
        }
        design.placement = Some(spec);
    }
    if let Some(entries) = settings("kalman", &["process", "measurement", "seed"])? {
        let kp = join(path, "kalman");
        let mut spec = KalmanSpec { process: 1.0, measurement: vec![1e-8; sensors], seed: 1 };
        if let Some(v) = get(&entries, "process") {
            let p = join(&kp, "process");
            spec.process = Field { path: &p, value: v }.number()?;
            positive(&p, spec.process)?;
        }
        if let Some(v) = get(&entries, "measurement") {
            spec.measurement = per_sensor(&join(&kp, "measurement"), v, sensors, "intensity")?;
        }
        if let Some(v) = get(&entries, "seed") {
            let p = join(&kp, "seed");
            spec.seed = Field { path: &p, value: v }.integer(0, u32::MAX as usize)? as u64;
        }
        if modes > MAX_KALMAN_MODES {
            return Err(InputError::new(kp, format!("solves the Riccati equation for at most {MAX_KALMAN_MODES} modes (got {modes})")));
        }
        design.kalman = Some(spec);
    }
    Ok(design)
}

/// `control`: absent, `{"kind": "lqr", "state_weight": 1, "input_weight": 1}`
/// (a number for every input, or one per input) or `{"kind": "gain", "K":
/// [[...]]}` (inputs x 2N, finite).
pub(super) fn read_control(value: Option<(&str, &Json)>, modes: usize, inputs: usize) -> Result<Option<Control>, InputError> {
    let Some((path, v)) = value else { return Ok(None) };
    let (kind, entries) = kind_of(Field { path, value: v }, &["kind", "state_weight", "input_weight", "K"], &["lqr", "gain"])?;
    if modes > MAX_KALMAN_MODES {
        return Err(InputError::new(path, format!("designs feedback for at most {MAX_KALMAN_MODES} observer modes (got {modes})")));
    }
    if kind == "lqr" {
        only(path, entries, &["kind", "state_weight", "input_weight"], kind)?;
        let mut state_weight = 1.0;
        if let Some(v) = get(entries, "state_weight") {
            let p = join(path, "state_weight");
            state_weight = Field { path: &p, value: v }.number()?;
            positive(&p, state_weight)?;
        }
        let input_weight = match get(entries, "input_weight") {
            None => vec![1.0; inputs],
            Some(v) => {
                let p = join(path, "input_weight");
                let f = Field { path: &p, value: v };
                let values = match v {
                    Json::Number(_) => vec![f.number()?; inputs],
                    _ => {
                        let items = f.array()?;
                        if items.len() != inputs {
                            return Err(f.error(format!("needs one weight per input (the force, then each piezo patch): {inputs} value(s) (got {})", items.len())));
                        }
                        items.iter().enumerate().map(|(i, item)| Field { path: &index(&p, i), value: item }.number()).collect::<Result<_, _>>()?
                    }
                };
                for (i, &w) in values.iter().enumerate() {
                    positive(&index(&p, i), w)?;
                }
                values
            }
        };
        return Ok(Some(Control::Lqr { state_weight, input_weight }));
    }
    only(path, entries, &["kind", "K"], kind)?;
    let kp = join(path, "K");
    let k = get(entries, "K").ok_or_else(|| InputError::new(&kp, format!("is required: {inputs} row(s) (the force, then each piezo patch) of {} numbers", 2 * modes)))?;
    let rows = Field { path: &kp, value: k }.array()?;
    if rows.len() != inputs {
        return Err(InputError::new(&kp, format!("needs one row per input (the force, then each piezo patch): {inputs} row(s) (got {})", rows.len())));
    }
    let mut gain = Vec::with_capacity(inputs);
    for (i, row) in rows.iter().enumerate() {
        let rp = index(&kp, i);
        let items = Field { path: &rp, value: row }.array()?;
        if items.len() != 2 * modes {
            return Err(InputError::new(&rp, format!("needs 2N = {} numbers, state order q_1, p_1, ... (got {})", 2 * modes, items.len())));
        }
        gain.push(items.iter().enumerate().map(|(j, item)| Field { path: &index(&rp, j), value: item }.number()).collect::<Result<Vec<f64>, _>>()?);
    }
    Ok(Some(Control::Gain { k: gain }))
}

pub(super) fn read_beam(value: Option<(&str, &Json)>) -> Result<Beam, InputError> {
    let mut beam = Beam::paper();
    if let Some((path, v)) = value {
        let entries = Field { path, value: v }.object(&["l", "l0", "E", "I", "rho", "m", "kappa", "damping"])?;
        for (key, v) in entries {
            if matches!(v, Json::Null) {
                continue;
            }
            let p = join(path, key);
            if key == "damping" {
                let entries = Field { path: &p, value: v }.object(&["alpha", "beta"])?;
                for (k, d) in entries {
                    if matches!(d, Json::Null) {
                        continue;
                    }
                    let x = Field { path: &join(&p, k), value: d }.number()?;
                    if k == "alpha" { beam.damping.alpha = x } else { beam.damping.beta = x }
                }
                continue;
            }
            let x = Field { path: &p, value: v }.number()?;
            match key.as_str() {
                "l" => beam.l = x,
                "l0" => beam.l0 = x,
                "E" => beam.e = x,
                "I" => beam.i = x,
                "rho" => beam.rho = x,
                "m" => beam.m = x,
                _ => beam.kappa = x,
            }
        }
    }
    Beam::new(beam)
}

/// A point on the beam, 0 <= x <= l.
pub(super) fn point_on_beam(f: Field, beam: &Beam) -> Result<f64, InputError> {
    let x = f.number()?;
    if !(0.0..=beam.l).contains(&x) {
        return Err(f.error(format!("must lie on the beam, 0 <= x <= l = {} (got {x})", beam.l)));
    }
    Ok(x)
}

/// `from` and `to` of a patch, 0 <= from < to <= l.
pub(super) fn patch(path: &str, entries: &[(String, Json)], beam: &Beam) -> Result<(f64, f64), InputError> {
    let mut ends = [0.0; 2];
    for (k, key) in ["from", "to"].iter().enumerate() {
        let p = join(path, key);
        let v = get(entries, key).ok_or_else(|| InputError::new(&p, "is required for a patch"))?;
        ends[k] = point_on_beam(Field { path: &p, value: v }, beam)?;
    }
    if ends[0] >= ends[1] {
        return Err(InputError::new(
            join(path, "to"),
            format!("must be greater than from = {} (got {})", ends[0], ends[1]),
        ));
    }
    Ok((ends[0], ends[1]))
}

/// The `kind` of an item and its entries.
pub(super) fn kind_of<'a>(
    f: Field<'a>,
    known: &[&str],
    kinds: &[&str],
) -> Result<(&'a str, &'a [(String, Json)]), InputError> {
    let entries = f.object(known)?;
    let kp = join(f.path, "kind");
    let kind = match get(entries, "kind") {
        Some(Json::String(s)) => s.as_str(),
        Some(other) => {
            return Err(InputError::new(kp, format!("must be a string (got {})", other.type_name())));
        }
        None => return Err(InputError::new(kp, format!("is required (one of: {})", kinds.join(", ")))),
    };
    if !kinds.contains(&kind) {
        return Err(InputError::new(
            kp,
            format!("unknown kind \"{kind}\" (expected one of: {})", kinds.join(", ")),
        ));
    }
    Ok((kind, entries))
}

pub(super) fn read_sensors(value: Option<(&str, &Json)>, beam: &Beam) -> Result<Vec<Sensor>, InputError> {
    let Some((path, v)) = value else {
        return Ok(vec![Sensor::Displacement { at: beam.l0 }]);
    };
    let items = Field { path, value: v }.array()?;
    if items.is_empty() {
        return Err(InputError::new(path, "needs at least one sensor for an observer"));
    }
    if items.len() > MAX_SENSORS {
        return Err(InputError::new(path, format!("takes at most {MAX_SENSORS} sensors (got {})", items.len())));
    }
    let mut sensors = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let p = index(path, i);
        let f = Field { path: &p, value: item };
        let (kind, entries) = kind_of(
            f,
            &["kind", "at", "from", "to"],
            &["displacement", "strain", "strain_patch"],
        )?;
        let sensor = match kind {
            "strain_patch" => {
                only(&p, entries, &["kind", "from", "to"], kind)?;
                let (from, to) = patch(&p, entries, beam)?;
                Sensor::StrainPatch { from, to }
            }
            _ => {
                only(&p, entries, &["kind", "at"], kind)?;
                let ap = join(&p, "at");
                let at = match get(entries, "at") {
                    Some(v) => point_on_beam(Field { path: &ap, value: v }, beam)?,
                    None if kind == "displacement" => beam.l0,
                    None => return Err(InputError::new(ap, "is required for a strain gauge")),
                };
                if kind == "displacement" {
                    Sensor::Displacement { at }
                } else {
                    Sensor::Strain { at }
                }
            }
        };
        sensors.push(sensor);
    }
    Ok(sensors)
}

/// Refuses fields that exist for other kinds but not for this one.
pub(super) fn only(path: &str, entries: &[(String, Json)], allowed: &[&str], kind: &str) -> Result<(), InputError> {
    for (key, _) in entries {
        if !allowed.contains(&key.as_str()) {
            return Err(InputError::new(
                join(path, key),
                format!("is not a field of kind \"{kind}\" (expected: {})", allowed.join(", ")),
            ));
        }
    }
    Ok(())
}

pub(super) fn read_actuators(value: Option<(&str, &Json)>, beam: &Beam) -> Result<Vec<Actuator>, InputError> {
    let Some((path, v)) = value else { return Ok(Vec::new()) };
    let items = Field { path, value: v }.array()?;
    if items.len() > MAX_ACTUATORS {
        return Err(InputError::new(path, format!("takes at most {MAX_ACTUATORS} piezo actuators (got {})", items.len())));
    }
    let mut actuators = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let p = index(path, i);
        let (_, entries) = kind_of(Field { path: &p, value: item }, &["kind", "from", "to"], &["piezo_patch"])?;
        let (from, to) = patch(&p, entries, beam)?;
        actuators.push(Actuator::PiezoPatch { from, to });
    }
    Ok(actuators)
}

pub(super) fn read_gamma(value: Option<(&str, &Json)>, sensors: usize) -> Result<Vec<f64>, InputError> {
    let Some((path, v)) = value else { return Ok(vec![3.0; sensors]) };
    let entries = Field { path, value: v }.object(&["gamma"])?;
    match get(entries, "gamma") {
        Some(g) => per_sensor(&join(path, "gamma"), g, sensors, "gamma"),
        None => Ok(vec![3.0; sensors]),
    }
}

/// A positive number for every sensor, or an array of one per sensor
/// (`observer.gamma`, `design.kalman.measurement`).
pub(super) fn per_sensor(path: &str, value: &Json, sensors: usize, what: &str) -> Result<Vec<f64>, InputError> {
    let f = Field { path, value };
    let values = match value {
        Json::Number(_) => vec![f.number()?; sensors],
        _ => {
            let items = f.array()?;
            if items.len() != sensors {
                return Err(f.error(format!("needs one {what} per sensor: {sensors} value(s) (got {})", items.len())));
            }
            let mut values = Vec::with_capacity(items.len());
            for (s, item) in items.iter().enumerate() {
                let p = index(path, s);
                values.push(Field { path: &p, value: item }.number()?);
            }
            values
        }
    };
    for (s, &v) in values.iter().enumerate() {
        positive(&index(path, s), v)?;
    }
    Ok(values)
}

pub(super) fn read_signal(path: &str, v: &Json) -> Result<Signal, InputError> {
    let (kind, entries) = kind_of(
        Field { path, value: v },
        &["kind", "amplitude", "omega", "phase", "at"],
        &["zero", "sine", "step"],
    )?;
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
            return Err(InputError::new(
                tp.clone(),
                format!("has {} signal(s) but there are {actuators} piezo actuator(s)", items.len()),
            ));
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
                return Err(f.error(format!(
                    "needs one value per mode: {} value(s) (got {})",
                    expected.join(" or "),
                    items.len()
                )));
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
    let mut initial = Initial {
        q: PerMode::Uniform(0.1),
        p: PerMode::Uniform(0.1),
        q_hat: PerMode::Uniform(0.0),
        p_hat: PerMode::Uniform(0.0),
    };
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
    let (omega, what, field) = input.signals().zip(paths).fold(
        (modes, "the fastest simulated mode".to_string(), "simulation.horizon".to_string()),
        |fastest, (signal, path)| match *signal {
            Signal::Sine { omega, .. } if omega > fastest.0 => (omega, format!("the sine of {path}"), format!("{path}.omega")),
            _ => fastest,
        },
    );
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

pub(super) fn read_output(value: Option<(&str, &Json)>, modes: usize) -> Result<Output, InputError> {
    let mut output = Output { galerkin: modes <= DENSE_GALERKIN_MODES, shapes: None, modal_series: true };
    let Some((path, v)) = value else { return Ok(output) };
    let entries = Field { path, value: v }.object(&["galerkin", "shapes", "modal_series"])?;
    for (key, slot) in [("galerkin", &mut output.galerkin), ("modal_series", &mut output.modal_series)] {
        if let Some(v) = get(entries, key) {
            *slot = match v {
                Json::Bool(b) => *b,
                other => {
                    return Err(InputError::new(join(path, key), format!("must be a boolean (got {})", other.type_name())));
                }
            };
        }
    }
    if let Some(v) = get(entries, "shapes") {
        let p = join(path, "shapes");
        output.shapes = Some(Field { path: &p, value: v }.integer(2, MAX_FIELD_POINTS)?);
    }
    Ok(output)
}

/// `frequency`: `true` (1 to 1e4 rad/s, 400 points), `false`, or
/// `{"from", "to", "points"}` (rad/s, 0 < from < to, 2 to 2000 points).
pub(super) fn read_frequency(value: Option<(&str, &Json)>) -> Result<Option<FrequencySpec>, InputError> {
    let mut spec = FrequencySpec::default();
    let entries = match value {
        None | Some((_, Json::Bool(false))) | Some((_, Json::Null)) => return Ok(None),
        Some((_, Json::Bool(true))) => return Ok(Some(spec)),
        Some((path, v)) => Field { path, value: v }.object(&["from", "to", "points"])?,
    };
    for (key, slot) in [("from", &mut spec.from), ("to", &mut spec.to)] {
        if let Some(v) = get(entries, key) {
            let p = join("frequency", key);
            *slot = Field { path: &p, value: v }.number()?;
            positive(&p, *slot)?;
        }
    }
    if spec.from >= spec.to {
        return Err(InputError::new("frequency.to", format!("must be greater than from = {} (got {})", spec.from, spec.to)));
    }
    if let Some(v) = get(entries, "points") {
        let p = join("frequency", "points");
        spec.points = Field { path: &p, value: v }.integer(2, MAX_DESIGN_POINTS)?;
    }
    Ok(Some(spec))
}
