//! What every outcome of a scenario must satisfy (issue: truth at the
//! edges): a refusal names a field of the scenario; a result obeys the
//! theory. Shared by tests/properties.rs (a bounded run in `cargo test`) and
//! benches/properties.rs (the long run).
#![allow(dead_code)]

use beam_observer::analysis::Analysis;
use beam_observer::error::InputError;
use serde_json::Value;

const FIELDS: &[&str] = &["scenario", "beam", "modes", "sensors", "actuators", "observer", "input", "initial", "simulation", "output", "design", "control"];

/// Checks one outcome of the scenario `text`; the error says which
/// invariant broke.
pub fn check(text: &str, outcome: &Result<Analysis, InputError>) -> Result<(), String> {
    let a = match outcome {
        Err(e) => {
            let head = e.field.split(['.', '[']).next().unwrap_or("");
            // a field of the scenario, or the unknown key it holds
            let given = serde_json::from_str::<Value>(text).ok().and_then(|v| v.as_object().map(|o| o.contains_key(head))).unwrap_or(false);
            if !(FIELDS.contains(&head) || given) || e.message.is_empty() {
                return Err(format!("a refusal that names no field of the scenario: {e}"));
            }
            return Ok(());
        }
        Ok(a) => a,
    };
    let n = a.eigenvalues.len();
    if a.modes.len() != n || n == 0 {
        return Err(format!("{} modes reported for {n} eigenvalues", a.modes.len()));
    }
    for (j, w) in a.eigenvalues.windows(2).enumerate() {
        if !(w[1] >= w[0]) {
            return Err(format!("eigenvalues out of order at {}: {} then {}", j + 1, w[0], w[1]));
        }
    }
    if !a.eigenvalues.iter().all(|l| l.is_finite() && *l > 0.0) {
        return Err("an eigenvalue that is not a positive number".into());
    }
    for [re, im] in &a.observer.error_eigenvalues {
        if !(re.is_finite() && im.is_finite() && *re <= 0.0) {
            return Err(format!("an error eigenvalue [{re}, {im}] against Theorem 1 (Re <= 0)"));
        }
    }
    if !(a.observer.slowest_decay_rate >= 0.0) {
        return Err(format!("slowest decay rate {}", a.observer.slowest_decay_rate));
    }
    if let Some(s) = &a.simulation {
        if !s.is_finite() {
            return Err("a simulated value that is not finite".into());
        }
        let spillover = s.q.len() > n;
        if !spillover {
            for k in 1..s.lyapunov.len() {
                if s.lyapunov[k] > s.lyapunov[k - 1] * (1.0 + 1e-12) + f64::MIN_POSITIVE {
                    return Err(format!("V(e) increases at sample {k}: {} -> {}", s.lyapunov[k - 1], s.lyapunov[k]));
                }
            }
        }
    }
    if let Some(k) = &a.kalman {
        if !(k.residual <= 1e-6) || k.error_eigenvalues.iter().any(|[re, _]| !(*re < 0.0)) {
            return Err(format!("a Kalman filter reported with residual {} or an unstable eigenvalue", k.residual));
        }
    }
    if let Some(c) = &a.control {
        let model = a.observer.error_eigenvalues.len() / 2;
        let plant = a.simulation.as_ref().map_or(model, |s| s.q.len().max(model));
        if c.closed_loop_eigenvalues.len() != 2 * plant + 2 * model && !(a.simulation.as_ref().is_some_and(|s| s.q.is_empty())) {
            return Err(format!("{} closed-loop eigenvalues for {plant} plant and {model} observer modes", c.closed_loop_eigenvalues.len()));
        }
        let rightmost = c.closed_loop_eigenvalues.iter().map(|z| z[0]).fold(f64::NEG_INFINITY, f64::max);
        if c.stable != (rightmost < 0.0) || c.slowest_decay_rate != -rightmost {
            return Err(format!("the verdict stable = {} with rate {} for a rightmost eigenvalue at {rightmost}", c.stable, c.slowest_decay_rate));
        }
        // docs/scenario.md: refused beyond 1e-6, noted beyond 1e-9
        if c.residual.is_some_and(|r| !(r <= 1e-6)) {
            return Err(format!("an LQR reported with residual {:?}", c.residual));
        }
        if c.residual.is_some_and(|r| r > 1e-9) && !a.notes.iter().any(|n| n.starts_with("control: the Riccati residual")) {
            return Err(format!("an LQR of residual {:?} without its note", c.residual));
        }
        // separation: without spillover the error spectrum is in the loop's
        if plant == model {
            for e in &a.observer.error_eigenvalues {
                if !c.closed_loop_eigenvalues.iter().any(|z| (z[0] - e[0]).abs() + (z[1] - e[1]).abs() <= 1e-9 * (e[0].hypot(e[1]))) {
                    return Err(format!("the error eigenvalue {e:?} is missing from the loop without spillover"));
                }
            }
        }
    }
    // every number finite: serde writes a NaN or an infinity as null, and
    // null is legitimate only where the documentation says so
    let value = serde_json::to_value(a).map_err(|e| e.to_string())?;
    nulls("analysis", &value)
}

fn nulls(path: &str, value: &Value) -> Result<(), String> {
    match value {
        Value::Null => {
            let allowed = path == "analysis.body_eigenvalue" || path == "analysis.control.residual" || path.starts_with("analysis.tuning.slowest_decay_rate[") || path.starts_with("analysis.tuning.why.nearest_node[");
            if allowed { Ok(()) } else { Err(format!("{path} is null (a NaN or an infinity)")) }
        }
        Value::Array(items) => items.iter().enumerate().try_for_each(|(i, v)| nulls(&format!("{path}[{i}]"), v)),
        Value::Object(entries) => entries.iter().try_for_each(|(k, v)| nulls(&format!("{path}.{k}"), v)),
        _ => Ok(()),
    }
}
