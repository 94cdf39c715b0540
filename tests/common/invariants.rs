//! What every outcome of a scenario must satisfy (issue: truth at the
//! edges): a refusal names a field of the scenario; a result obeys the
//! theory. Shared by tests/properties.rs (a bounded run in `cargo test`) and
//! benches/properties.rs (the long run).
#![allow(dead_code)]

use beam_observer::error::InputError;
use beam_observer::report::Analysis;
use serde_json::Value;

const FIELDS: &[&str] =
    &["scenario", "beam", "modes", "sensors", "actuators", "observer", "input", "initial", "simulation", "output", "design", "control", "frequency"];

/// Checks one outcome of the scenario `text`; the error says which
/// invariant broke.
pub fn check(text: &str, outcome: &Result<Analysis, InputError>) -> Result<(), String> {
    // a number beyond the core's range (issue 41, 4) is refused naming its
    // own field, and a message prints numbers in short form
    let mut huge = Vec::new();
    if let Ok(value) = serde_json::from_str::<Value>(text) {
        too_large("", &value, &mut huge);
    }
    if !huge.is_empty() {
        match outcome {
            Err(e) if huge.contains(&e.field) => {}
            Err(e) => return Err(format!("{} beyond the range, refused as {e}", huge.join(", "))),
            Ok(_) => return Err(format!("{} beyond the range, analysed", huge.join(", "))),
        }
    }
    if let Err(e) = outcome {
        let longest = e.message.split(|c: char| !c.is_ascii_digit()).map(str::len).max().unwrap_or(0);
        if longest > 20 {
            return Err(format!("a number of {longest} digits in the message: {e}"));
        }
    }
    let a = match outcome {
        Err(e) => {
            let head = e.field.split(['.', '[']).next().unwrap_or("");
            // a field of the scenario, or the unknown key it holds
            let given = serde_json::from_str::<Value>(text)
                .ok()
                .and_then(|v| v.as_object().map(|o| o.keys().any(|k| beam_observer::scenario::json::printable(k) == head)))
                .unwrap_or(false);
            if !(FIELDS.contains(&head) || given) || e.message.is_empty() {
                return Err(format!("a refusal that names no field of the scenario: {e}"));
            }
            if e.field != "beam" {
                spectrum_is_sound(text)?;
            }
            observer_refusal_is_true(text, e)?;
            return same_refusal_without_feedback(text, e);
        }
        Ok(a) => a,
    };
    let n = a.eigenvalues.len();
    if a.modes.len() != n || n == 0 {
        return Err(format!("{} modes reported for {n} eigenvalues", a.modes.len()));
    }
    // strictly: D(theta) increases between its poles, one root in each
    // interval, and a node mode sits on a pole no root can reach
    for (j, w) in a.eigenvalues.windows(2).enumerate() {
        if !(w[1] > w[0]) {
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
    if let Some(k) = &a.kalman
        && (!(k.residual <= 1e-6) || k.error_eigenvalues.iter().any(|[re, _]| !(*re < 0.0)))
    {
        return Err(format!("a Kalman filter reported with residual {} or an unstable eigenvalue", k.residual));
    }
    for m in &a.modes {
        if m.kind == "node" && m.b[0] != 0.0 {
            return Err(format!("node mode {} with b = {:?}: the shaker sits on its node", m.index, m.b));
        }
    }
    if let Some(c) = &a.control {
        // a mode no input moves gets no gain, and is listed
        for m in &a.modes {
            let listed = c.uncontrollable_modes.contains(&m.index);
            if m.b.iter().all(|&b| b == 0.0) && !listed {
                return Err(format!("mode {} has b = 0 but is not listed as uncontrollable", m.index));
            }
            let j = m.index - 1;
            if listed && c.method != "given" && c.K.iter().any(|row| row[2 * j] != 0.0 || row[2 * j + 1] != 0.0) {
                return Err(format!("mode {} is uncontrollable but has a gain", m.index));
            }
        }
        loop_against_dense(text, a)?;
        let model = a.observer.error_eigenvalues.len() / 2;
        let plant = a.simulation.as_ref().map_or(model, |s| s.q.len().max(model));
        if c.closed_loop_eigenvalues.len() != 2 * plant + 2 * model && !(a.simulation.as_ref().is_some_and(|s| s.q.is_empty())) {
            return Err(format!("{} closed-loop eigenvalues for {plant} plant and {model} observer modes", c.closed_loop_eigenvalues.len()));
        }
        let rightmost = c.closed_loop_eigenvalues.iter().map(|z| z[0]).fold(f64::NEG_INFINITY, f64::max);
        // the verdict judges each real part against its rounding (issue 40,
        // 1): stable only left of the axis, unstable only right of it, and
        // marginal within rounding of it
        let consistent = c.rounding >= 0.0
            && match c.verdict {
                "stable" => c.stable && rightmost < -c.rounding,
                "unstable" => !c.stable && rightmost > c.rounding,
                "marginal" => !c.stable && rightmost.abs() <= c.rounding,
                _ => false,
            };
        if !consistent || c.slowest_decay_rate != -rightmost {
            return Err(format!(
                "the verdict {} (stable = {}, rounding {:e}) with rate {} for a rightmost eigenvalue at {rightmost}",
                c.verdict, c.stable, c.rounding, c.slowest_decay_rate
            ));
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
    if let Some(f) = &a.frequency {
        for z in f.zeros.iter().flatten() {
            if !z.windows(2).all(|w| w[0] < w[1]) || z.iter().any(|w| !(*w >= f.omega[0] && *w <= f.omega[f.omega.len() - 1])) {
                return Err(format!("zeros {z:?} not ascending inside [{}, {}]", f.omega[0], f.omega[f.omega.len() - 1]));
            }
        }
        if f.closed_loop.is_some() != a.control.is_some() {
            return Err("a closed-loop response without feedback, or none with it".into());
        }
    }
    patches_against_quadrature(text, a)?;
    // every number finite: serde writes a NaN or an infinity as null, and
    // null is legitimate only where the documentation says so
    let value = serde_json::to_value(a).map_err(|e| e.to_string())?;
    nulls("analysis", &value)
}

/// The observer knows the u it applies, so its error obeys the same
/// equation with and without feedback: a refusal of Theorem 1's V(e) with
/// feedback is a refusal without it too (issue 18, D: V(e) = 5e-3 was
/// refused as growing with an LQR only).
fn same_refusal_without_feedback(text: &str, e: &InputError) -> Result<(), String> {
    if !e.message.contains("V(e) non-increasing") {
        return Ok(());
    }
    let Ok(Value::Object(mut scenario)) = serde_json::from_str::<Value>(text) else { return Ok(()) };
    if scenario.remove("control").is_none() {
        return Ok(());
    }
    match beam_observer::analyze_text(&Value::Object(scenario).to_string()) {
        Err(without) if without.message.contains("V(e) non-increasing") => Ok(()),
        _ => Err(format!("V(e) refused with feedback but not without it: {e}")),
    }
}

/// The loop's eigenvalues against an independent dense computation (small
/// loops): the loop matrix [[A_P, -B_P K], [F C_P, A_N - B_N K - F C_N]]
/// built here from the reported F and K and the plant's model, balanced,
/// and its eigenvalues by nalgebra's Schur decomposition, matched one to
/// one within 1e-7 of its norm (none counted twice, none lost).
fn loop_against_dense(text: &str, a: &Analysis) -> Result<(), String> {
    use nalgebra::{Complex, DMatrix};
    let c = a.control.as_ref().expect("control");
    let scenario = beam_observer::scenario::Scenario::from_text(text).map_err(|e| e.to_string())?;
    let n = scenario.modes;
    let total = scenario.simulation.as_ref().map_or(n, |s| s.plant_modes);
    let d = 2 * total + 2 * n;
    if d > 120 {
        return Ok(());
    }
    let model = beam_observer::Model::new(&scenario.beam, total);
    let plant = beam_observer::model::galerkin::Galerkin::new(&model.modes, scenario.beam.l0, &scenario.sensors, &scenario.actuators);
    let damping = |j: usize| scenario.beam.damping.alpha + scenario.beam.damping.beta * plant.lambda[j];
    let omega: Vec<f64> = plant.lambda.iter().map(|l| l.sqrt()).collect();
    let scale: Vec<f64> = omega.iter().chain(&omega[..n]).flat_map(|&w| [w, 1.0]).collect();
    let (inputs, sensors) = (plant.inputs(), plant.sensors());
    let f = |row: usize, s: usize| a.observer.F[row][s];
    let mut m = DMatrix::<f64>::zeros(d, d);
    let np = 2 * total;
    for j in 0..total {
        m[(2 * j, 2 * j + 1)] = 1.0;
        m[(2 * j + 1, 2 * j)] = -plant.lambda[j];
        m[(2 * j + 1, 2 * j + 1)] = -damping(j);
        for col in 0..2 * n {
            m[(2 * j + 1, np + col)] = -(0..inputs).map(|i| plant.b[(j, i)] * c.K[i][col]).sum::<f64>();
        }
    }
    for row in 0..2 * n {
        for k in 0..total {
            m[(np + row, 2 * k)] += (0..sensors).map(|s| f(row, s) * plant.c[(k, s)]).sum::<f64>();
        }
        for k in 0..n {
            m[(np + row, np + 2 * k)] -= (0..sensors).map(|s| f(row, s) * plant.c[(k, s)]).sum::<f64>();
        }
        if row % 2 == 0 {
            m[(np + row, np + row + 1)] += 1.0;
        } else {
            m[(np + row, np + row - 1)] -= plant.lambda[row / 2];
            m[(np + row, np + row)] -= damping(row / 2);
            for col in 0..2 * n {
                m[(np + row, np + col)] -= (0..inputs).map(|i| plant.b[(row / 2, i)] * c.K[i][col]).sum::<f64>();
            }
        }
    }
    let balanced = DMatrix::from_fn(d, d, |i, j| scale[i] * m[(i, j)] / scale[j]);
    let size = balanced.norm();
    let Some(schur) = nalgebra::linalg::Schur::try_new(balanced, f64::EPSILON, 100_000) else { return Ok(()) };
    let reference: Vec<Complex<f64>> = schur.complex_eigenvalues().iter().copied().collect();
    if c.closed_loop_eigenvalues.len() != reference.len() {
        return Err(format!("{} loop eigenvalues for a loop of dimension {d}", c.closed_loop_eigenvalues.len()));
    }
    let mut free = vec![true; reference.len()];
    for z in &c.closed_loop_eigenvalues {
        let z = Complex::new(z[0], z[1]);
        let best = (0..reference.len()).filter(|&i| free[i]).min_by(|&x, &y| (reference[x] - z).norm().total_cmp(&(reference[y] - z).norm()));
        match best {
            Some(i) if (reference[i] - z).norm() <= 1e-7 * size => free[i] = false,
            _ => return Err(format!("the loop eigenvalue {z} has no dense twin within {:.1e} (counted twice, or not an eigenvalue)", 1e-7 * size)),
        }
    }
    Ok(())
}

/// Behind a refusal of a readable scenario (but the beam's own, for modes
/// beyond double precision), the spectrum itself is sound:
/// strictly increasing eigenvalues, every mode's shape finite at l0 (issue
/// 41, 1: with l0 a hair off a node of modes 3, 6, 9 the root beside mode
/// 9's pole was found on the pole itself, twice, its shape 0/0, and the
/// observer refused as beyond double precision at any gain).
fn spectrum_is_sound(text: &str) -> Result<(), String> {
    let Ok(scenario) = beam_observer::scenario::Scenario::from_text(text) else { return Ok(()) };
    let count = beam_observer::Model::modes_needed(&scenario);
    if count > 400 {
        return Ok(());
    }
    let model = beam_observer::Model::new(&scenario.beam, count);
    for pair in model.modes.windows(2) {
        if !(pair[1].lambda > pair[0].lambda) {
            return Err(format!("eigenvalues {} and {} out of order: {} then {}", pair[0].index, pair[1].index, pair[0].lambda, pair[1].lambda));
        }
    }
    for mode in &model.modes {
        let shape = mode.shape(scenario.beam.l0);
        if !(shape.w.is_finite() && shape.dw.is_finite() && shape.ddw.is_finite()) {
            return Err(format!("mode {}'s shape at l0 is not finite", mode.index));
        }
    }
    Ok(())
}

/// A refusal of the observer's error spectrum as beyond double precision
/// is true (issue 34, 3; 41, 1): for a damped model of at most 100 modes,
/// whose spectrum a dense decomposition of the balanced A - FC resolves
/// (every eigenvalue's real part beyond 1e6 eps ||A - FC|| of 0: the
/// slowest decay is then resolved with margin), the refusal is false
/// (damped models from N = 60 were refused: a weakly coupled high mode's
/// root sat within rounding of its pole, where s^2 + d s + omega^2 cancelled
/// to 0).
fn observer_refusal_is_true(text: &str, e: &InputError) -> Result<(), String> {
    if !(e.field == "observer.gamma" && e.message.contains("error eigenvalues of A - FC cannot be resolved")) {
        return Ok(());
    }
    let Ok(scenario) = beam_observer::scenario::Scenario::from_text(text) else { return Ok(()) };
    if scenario.beam.damping.is_none() || scenario.modes > 100 {
        return Ok(());
    }
    let balanced = super::balanced_error_matrix(&scenario);
    let d = balanced.nrows();
    let size = balanced.norm();
    let Some(values) = beam_observer::numeric::eigen::dense_eigenvalues(balanced, 100 * d) else { return Ok(()) };
    let resolved = values.iter().all(|z| z.re < -1e6 * f64::EPSILON * size);
    if resolved {
        let slowest = values.iter().map(|z| -z.re).fold(f64::INFINITY, f64::min);
        return Err(format!(
            "refused as unresolvable, but a dense decomposition resolves the error spectrum (slowest decay {slowest:e}, ||A - FC|| = {size:e}): {e}"
        ));
    }
    Ok(())
}

/// A patch's coefficient W_j'(to) - W_j'(from) is the integral of W_j''
/// over the patch: for the narrow patches (k d < 1e-2, where two nearly equal
/// slopes cancel) against Simpson's rule on W'' (split at l0, where W'''
/// jumps), to 1e-9 of the coefficient's scale W'' d (issue 34, 5: a patch
/// 3 ulps wide had c_1 = 0 and c_3 75 % off).
fn patches_against_quadrature(text: &str, a: &Analysis) -> Result<(), String> {
    use beam_observer::model::galerkin::{Actuator, Sensor};
    let scenario = beam_observer::scenario::Scenario::from_text(text).map_err(|e| e.to_string())?;
    let mut patches: Vec<(String, usize, f64, f64)> = Vec::new();
    for (s, sensor) in scenario.sensors.iter().enumerate() {
        if let Sensor::StrainPatch { from, to } = *sensor {
            patches.push((format!("c[{s}]"), s, from, to));
        }
    }
    for (i, Actuator::PiezoPatch { from, to }) in scenario.actuators.iter().enumerate() {
        patches.push((format!("b[{}]", i + 1), i + 1, *from, *to));
    }
    let count = a.modes.len().min(12);
    if patches.is_empty() || count == 0 {
        return Ok(());
    }
    let model = beam_observer::Model::new(&scenario.beam, count);
    let l0 = scenario.beam.l0;
    for (name, index, from, to) in patches {
        for (j, mode) in model.modes.iter().enumerate() {
            let k = mode.wavenumber();
            let d = to - from;
            if !(k * d < 1e-2) {
                continue;
            }
            let ddw = |x: f64| mode.shape(x).ddw;
            let integral = |a: f64, b: f64| if b > a { super::simpson(ddw, a, b, 8) } else { 0.0 };
            let reference = if from < l0 && l0 < to { integral(from, l0) + integral(l0, to) } else { integral(from, to) };
            let reported = if name.starts_with('c') { a.modes[j].c[index] } else { a.modes[j].b[index] };
            let scale = mode.amplitude * k * k * d;
            if !((reported - reference).abs() <= 1e-9 * scale) {
                return Err(format!("mode {}: {name} = {reported:e} for a patch [{from}, {to}], its integral of W'' {reference:e}", j + 1));
            }
        }
    }
    Ok(())
}

/// The paths (as the reader names them: `a.b`, `a[1]`) of the numbers
/// larger in size than the core's range.
fn too_large(path: &str, value: &Value, out: &mut Vec<String>) {
    match value {
        Value::Number(x) if x.as_f64().is_some_and(|x| x.abs() > beam_observer::scenario::limits::MAX_MAGNITUDE) => out.push(path.to_owned()),
        Value::Array(items) => items.iter().enumerate().for_each(|(i, v)| too_large(&format!("{path}[{i}]"), v, out)),
        Value::Object(entries) => entries.iter().for_each(|(k, v)| too_large(&if path.is_empty() { k.clone() } else { format!("{path}.{k}") }, v, out)),
        _ => {}
    }
}

fn nulls(path: &str, value: &Value) -> Result<(), String> {
    match value {
        Value::Null => {
            let allowed = path == "analysis.body_eigenvalue"
                || path == "analysis.control.residual"
                || path.starts_with("analysis.tuning.slowest_decay_rate[")
                || path.starts_with("analysis.tuning.why.nearest_node[");
            if allowed { Ok(()) } else { Err(format!("{path} is null (a NaN or an infinity)")) }
        }
        Value::Array(items) => items.iter().enumerate().try_for_each(|(i, v)| nulls(&format!("{path}[{i}]"), v)),
        Value::Object(entries) => entries.iter().try_for_each(|(k, v)| nulls(&format!("{path}.{k}"), v)),
        _ => Ok(()),
    }
}
