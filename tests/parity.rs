//! The native half of the wasm parity test: tests/fixtures/parity-analysis.json
//! must be what the native build computes for parity-scenario.json today, so
//! that tests/node.rs compares wasm against the current native numbers.
//! Regenerate with
//! `cargo run --release -- analyze tests/fixtures/parity-scenario.json > tests/fixtures/parity-analysis.json`.

use serde_json::Value;

fn close(path: &str, a: &Value, b: &Value) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap_or(f64::NAN), y.as_f64().unwrap_or(f64::NAN));
            assert!((x - y).abs() <= 1e-13 * x.abs().max(1e-9), "{path}: {x} vs fixture {y}");
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                close(&format!("{path}[{i}]"), p, q);
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.keys().collect::<Vec<_>>(), y.keys().collect::<Vec<_>>(), "{path}: keys");
            for (k, p) in x {
                close(&format!("{path}.{k}"), p, &y[k]);
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

#[test]
fn parity_fixture_is_current() {
    let scenario = include_str!("fixtures/parity-scenario.json");
    let fixture: Value = serde_json::from_str(include_str!("fixtures/parity-analysis.json")).expect("fixture JSON");
    let analysis = beam_observer::analyze_text(scenario).expect("analysis");
    let current = serde_json::to_value(&analysis).expect("serialise");
    close("analysis", &current, &fixture);
}

mod common;

/// The native outcome of a generated scenario, reduced to what the wasm
/// parity test compares: the refusal's message, or the eigenvalues, the
/// error spectrum, the structural rank, the last V(e) and the feedback
/// loop's spectrum.
fn reduced(text: &str) -> Value {
    match beam_observer::analyze_text(text) {
        Err(e) => serde_json::json!({ "error": e.to_string() }),
        Ok(a) => serde_json::json!({
            "eigenvalues": a.eigenvalues,
            "error_eigenvalues": a.observer.error_eigenvalues,
            "rank": a.observability.rank,
            "lyapunov_last": a.simulation.as_ref().and_then(|s| s.lyapunov.last().copied()),
            "closed_loop": a.control.as_ref().map(|c| c.closed_loop_eigenvalues.clone()),
            "loop_method": a.control.as_ref().map(|c| c.loop_method),
            "stable": a.control.as_ref().map(|c| c.stable),
        }),
    }
}

/// The audit's loop whose verdict depended on the platform (issue 40, 1):
/// the native build took the dense path (two unmoved copies of one damped
/// mode, A - BK's and A - FC's, one ulp apart, counted as one root found
/// twice) and said not stable, wasm the structured one and stable.
const PLATFORM_VERDICT: &str = r#"{"modes": 35, "beam": {"l": 9.532728408150122, "E": 4792405824.942929, "I": 7.177152771929842e-12, "rho": 5.5683527901342025, "l0": 8.666116734670254, "m": 283.87451404311486, "kappa": 7.777439285125967e-06, "damping": {"alpha": 0.0, "beta": 4.354374984607176e-07}}, "actuators": [{"kind": "piezo_patch", "from": 0.6061542895032592, "to": 0.6061542895032594}], "observer": {"gamma": [73738.31342329292]}, "input": {"force": {"kind": "step", "amplitude": 1.0, "at": 0.0}, "torques": []}, "simulation": {"samples": 501, "plant_modes": 45}, "output": {"galerkin": false, "modal_series": true}, "frequency": true, "control": {"kind": "lqr"}}"#;

/// tests/fixtures/generated-parity.json: 24 generated scenarios (seed 7,
/// at most 60 modes and 5001 samples, so that the wasm test stays quick),
/// 24 of the feedback stream (the loop's verdict and its method, issue
/// 40, 1) and the audit's platform-dependent verdict, with their native
/// outcomes, for tests/node.rs. Regenerate with
/// `REGENERATE_PARITY=1 cargo test --release --test parity`.
#[test]
fn generated_parity_fixture_is_current() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/generated-parity.json");
    if std::env::var("REGENERATE_PARITY").is_ok() {
        let mut cases = Vec::new();
        let mut i = 0;
        while cases.len() < 24 {
            let text = common::generator::scenario(7, i);
            i += 1;
            let value: Value = serde_json::from_str(&text).expect("generated JSON");
            let small = value["modes"].as_u64().is_some_and(|n| n <= 60) && value["simulation"]["samples"].as_u64().is_none_or(|k| k <= 5001);
            if small {
                cases.push(serde_json::json!({ "scenario": text, "native": reduced(&text) }));
            }
        }
        for i in 0..24 {
            let text = common::generator::feedback_scenario(7, i);
            cases.push(serde_json::json!({ "scenario": text, "native": reduced(&text) }));
        }
        cases.push(serde_json::json!({ "scenario": PLATFORM_VERDICT, "native": reduced(PLATFORM_VERDICT) }));
        std::fs::write(path, serde_json::to_string_pretty(&cases).expect("JSON") + "\n").expect("write the fixture");
    }
    let fixture: Value = serde_json::from_str(&std::fs::read_to_string(path).expect("the fixture")).expect("fixture JSON");
    for case in fixture.as_array().expect("cases") {
        let text = case["scenario"].as_str().expect("scenario text");
        close("generated", &reduced(text), &case["native"]);
    }
}
