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
