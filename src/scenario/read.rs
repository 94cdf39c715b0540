//! Reading each field of a scenario from JSON: the checks, the defaults and
//! the refusals naming the field, one reader per field of contract.md
//! ([`super::Scenario::from_json`] puts them together).

use super::*;
use crate::error::short;
use crate::model::beam::positive;
use crate::scenario::json::{Field, Json, get, index, join, printable};
use crate::scenario::limits::{MAX_ACTUATORS, MAX_DESIGN_POINTS, MAX_FIELD_POINTS, MAX_KALMAN_MODES, MAX_SENSORS};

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
            return Err(InputError::new(tp, format!("needs from < to (got {} and {})", short(spec.from), short(spec.to))));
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
                            return Err(
                                f.error(format!("needs one weight per input (the force, then each piezo patch): {inputs} value(s) (got {})", items.len()))
                            );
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
    let k = get(entries, "K")
        .ok_or_else(|| InputError::new(&kp, format!("is required: {inputs} row(s) (the force, then each piezo patch) of {} numbers", 2 * modes)))?;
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
        return Err(f.error(format!("must lie on the beam, 0 <= x <= l = {} (got {})", short(beam.l), short(x))));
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
        return Err(InputError::new(join(path, "to"), format!("must be greater than from = {} (got {})", short(ends[0]), short(ends[1]))));
    }
    Ok((ends[0], ends[1]))
}

/// An item's kind and its entries.
type Kind<'a> = (&'a str, &'a [(String, Json)]);

/// The `kind` of an item and its entries.
pub(super) fn kind_of<'a>(f: Field<'a>, known: &[&str], kinds: &[&str]) -> Result<Kind<'a>, InputError> {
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
        return Err(InputError::new(kp, format!("unknown kind \"{}\" (expected one of: {})", printable(kind), kinds.join(", "))));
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
        let (kind, entries) = kind_of(f, &["kind", "at", "from", "to"], &["displacement", "strain", "strain_patch"])?;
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
                if kind == "displacement" { Sensor::Displacement { at } } else { Sensor::Strain { at } }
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
            return Err(InputError::new(join(path, key), format!("is not a field of kind \"{kind}\" (expected: {})", allowed.join(", "))));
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
        return Err(InputError::new("frequency.to", format!("must be greater than from = {} (got {})", short(spec.from), short(spec.to))));
    }
    if let Some(v) = get(entries, "points") {
        let p = join("frequency", "points");
        spec.points = Field { path: &p, value: v }.integer(2, MAX_DESIGN_POINTS)?;
    }
    Ok(Some(spec))
}
