//! The scenario JSON of contract.md: defaults, refusals naming the field, and
//! the command line's contract (stdout, stderr, exit status).

mod common;
use beam_observer::scenario::Scenario;
use common::*;
use std::io::Write;
use std::process::{Command, Stdio};

fn refused(json: &str) -> String {
    match Scenario::from_text(json) {
        Ok(_) => panic!("accepted: {json}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn empty_object_is_the_paper_preset() {
    let s = scenario("{}");
    assert_eq!(s.beam, beam_observer::model::beam::Beam::paper());
    assert_eq!(s.modes, 6);
    assert_eq!(s.gamma, vec![3.0]);
    let sim = s.simulation.expect("simulated by default");
    assert_eq!((sim.horizon, sim.samples, sim.plant_modes), (20.0, 2001, 6));
}

#[test]
fn every_kind_of_bad_input_is_refused_with_the_field_name() {
    let cases = [
        (r#"{"beam": {"l0": 2.1}}"#, "beam.l0: must lie strictly between 0 and l (got 2.1"),
        (r#"{"beam": {"l0": 0}}"#, "beam.l0"),
        (r#"{"beam": {"l0": "1.4"}}"#, "beam.l0"),
        (r#"{"beam": {"kappa": -1}}"#, "beam.kappa"),
        (r#"{"beam": {"m": -0.1}}"#, "beam.m"),
        (r#"{"beam": {"E": 0}}"#, "beam.E"),
        (r#"{"beam": {"I": -1}}"#, "beam.I"),
        (r#"{"beam": {"rho": null, "l": -1}}"#, "beam.l"),
        (r#"{"beam": {"mass": 1}}"#, "beam.mass"),
        (r#"{"modes": 0}"#, "modes"),
        (r#"{"modes": 2.5}"#, "modes"),
        (r#"{"modes": 100000}"#, "modes"),
        (r#"{"observer": {"gamma": 0}}"#, "observer.gamma"),
        (r#"{"observer": {"gamma": [-3]}}"#, "observer.gamma[0]"),
        (r#"{"observer": {"gamma": [1, 2]}}"#, "observer.gamma"),
        (r#"{"sensors": [{"kind": "displacement", "at": 2.0}]}"#, "sensors[0].at"),
        (r#"{"sensors": [{"kind": "strain"}]}"#, "sensors[0].at"),
        (r#"{"sensors": [{"kind": "thermometer", "at": 1}]}"#, "sensors[0].kind"),
        (r#"{"sensors": [{"kind": "strain_patch", "from": 0.4, "to": 0.2}]}"#, "sensors[0]"),
        (r#"{"sensors": []}"#, "sensors"),
        (r#"{"actuators": [{"kind": "piezo_patch", "from": 0.5, "to": 0.5}]}"#, "actuators[0]"),
        (r#"{"input": {"force": {"kind": "sine", "omega": "fast"}}}"#, "input.force.omega"),
        (r#"{"input": {"force": {"kind": "ramp"}}}"#, "input.force.kind"),
        (r#"{"input": {"torques": [{"kind": "zero"}]}}"#, "input.torques"),
        (r#"{"initial": {"q": [1, 2]}}"#, "initial.q"),
        (r#"{"simulation": {"samples": 1}}"#, "simulation.samples"),
        (r#"{"simulation": {"horizon": -20}}"#, "simulation.horizon"),
        (r#"{"simulation": {"plant_modes": 3}}"#, "simulation.plant_modes"),
        (r#"{"simulation": {"samples": 200001, "plant_modes": 300}}"#, "simulation.samples"),
        (r#"{"colour": "red"}"#, "colour"),
        (r#"[1, 2]"#, "scenario"),
        (r#"{"beam": "#, "scenario"),
    ];
    for (json, expected) in cases {
        let message = refused(json);
        assert!(message.starts_with(expected), "{json}: {message:?} does not start with {expected:?}");
    }
}

#[test]
fn nan_from_a_non_json_source_is_refused() {
    use beam_observer::scenario::json::Json;
    let value = Json::Object(vec![("beam".into(), Json::Object(vec![("l0".into(), Json::Number(f64::NAN))]))]);
    let message = Scenario::from_json(&value).map(|_| ()).expect_err("NaN refused").to_string();
    assert!(message.starts_with("beam.l0"), "{message}");
}

fn cli(stdin: &str, args: &[&str]) -> (i32, String, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_beam-observer"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the CLI starts");
    // a CLI that refuses its arguments exits without reading: a broken pipe here is fine
    let _ = child.stdin.take().expect("stdin").write_all(stdin.as_bytes());
    let out = child.wait_with_output().expect("the CLI ends");
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

#[test]
fn cli_prints_the_analysis_of_the_paper_preset() {
    let (code, stdout, stderr) = cli("{}", &["analyze", "-"]);
    assert_eq!(code, 0, "{stderr}");
    let analysis: serde_json::Value = serde_json::from_str(&stdout).expect("JSON on stdout");
    let eigenvalues = analysis["eigenvalues"].as_array().expect("eigenvalues");
    for (e, r) in eigenvalues.iter().zip(*PAPER_EIGENVALUES) {
        assert!(relative(e.as_f64().expect("number"), r) < 1e-12);
    }
    for key in ["pinned_eigenvalues", "modes", "galerkin", "observability", "observer", "simulation"] {
        assert!(!analysis[key].is_null(), "{key} missing");
    }
    assert_eq!(analysis["galerkin"]["A"][1][0].as_f64(), Some(-eigenvalues[0].as_f64().unwrap_or(0.0)));
    assert_eq!(analysis["observability"]["rank"], 12);
}

#[test]
fn cli_reads_a_file() {
    let path = std::env::temp_dir().join("beam-observer-cli-test.json");
    std::fs::write(&path, r#"{"modes": 3, "simulation": false}"#).expect("write");
    let (code, stdout, _) = cli("", &["analyze", path.to_str().expect("utf-8 path")]);
    assert_eq!(code, 0);
    let analysis: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    assert_eq!(analysis["eigenvalues"].as_array().map(Vec::len), Some(3));
    assert!(analysis["simulation"].is_null());
}

#[test]
fn cli_refuses_bad_input_on_stderr_with_exit_2() {
    let (code, stdout, stderr) = cli(r#"{"beam": {"l0": 2.1}}"#, &["analyze", "-"]);
    assert_eq!(code, 2);
    assert!(stdout.is_empty());
    assert!(stderr.starts_with("beam.l0: must lie strictly between 0 and l (got 2.1"), "{stderr}");
    let (code, stdout, _) = cli("", &["frobnicate"]);
    assert_eq!(code, 2);
    assert!(stdout.is_empty());
}

#[test]
fn cli_flags_add_the_design_aids() {
    let (code, stdout, stderr) = cli(r#"{"simulation": false}"#, &["analyze", "--tuning", "--placement", "--kalman", "-"]);
    assert_eq!(code, 0, "{stderr}");
    let analysis: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    assert!(analysis["tuning"]["best_rate"].as_f64().expect("best_rate") > analysis["observer"]["slowest_decay_rate"].as_f64().expect("rate"));
    assert_eq!(analysis["placement"]["x"].as_array().map(Vec::len), Some(200));
    assert!(analysis["kalman"]["residual"].as_f64().expect("residual") < 1e-9);
    // --control and --frequency: the loop's response beside the open loop's
    let (code, stdout, stderr) = cli(r#"{"simulation": false}"#, &["analyze", "--control", "--frequency", "-"]);
    assert_eq!(code, 0, "{stderr}");
    let analysis: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    assert_eq!(analysis["frequency"]["omega"].as_array().map(Vec::len), Some(400));
    assert_eq!(analysis["frequency"]["omega"][0].as_f64(), Some(1.0));
    assert_eq!(analysis["frequency"]["closed_loop"][0][0]["re"].as_array().map(Vec::len), Some(400));
    assert_eq!(analysis["control"]["method"].as_str(), Some("secular"));
    // a scenario's own frequency is kept
    let (code, stdout, _) = cli(r#"{"simulation": false, "frequency": {"points": 3}}"#, &["analyze", "--frequency", "-"]);
    assert_eq!(code, 0);
    let analysis: serde_json::Value = serde_json::from_str(&stdout).expect("JSON");
    assert_eq!(analysis["frequency"]["omega"].as_array().map(Vec::len), Some(3));
    let (code, stdout, _) = cli("{}", &["analyze", "--frobnicate", "-"]);
    assert_eq!(code, 2);
    assert!(stdout.is_empty());
}

#[test]
fn an_overflowing_simulation_is_refused_not_returned_as_nan() {
    // each refusal names its cause: phases beyond double precision, or a
    // response that really overflows
    for (json, start) in [
        (r#"{"simulation": {"horizon": 1e300}}"#, "simulation.horizon: "),
        (r#"{"input": {"force": {"kind": "sine", "amplitude": 1e80, "omega": 1e80}}}"#, "input.force.omega: "),
        // beyond the core's range the value itself is refused (issue 41, 4)
        (
            r#"{"input": {"force": {"kind": "sine", "amplitude": 1e308, "omega": 27.697158224616203}}, "simulation": {"horizon": 1e6, "samples": 200001}, "output": {"modal_series": false}}"#,
            "input.force.amplitude: must be at most 1e100",
        ),
    ] {
        let message = beam_observer::analyze_text(json).map(|_| ()).expect_err(json).to_string();
        assert!(message.starts_with(start), "{json}: {message}");
    }
}

/// Issue 18: `simulation: true` is the simulation with every default, as
/// `{}` is (docs/scenario.md), and `simulation.field.every` is bounded by
/// the samples: beyond them it is refused naming the field.
#[test]
fn simulation_true_is_every_default_and_field_every_is_bounded_by_the_samples() {
    let spec = |json: &str| scenario(json).simulation.map(|s| (s.horizon, s.samples, s.plant_modes));
    assert_eq!(spec(r#"{"simulation": true}"#), Some((20.0, 2001, 6)));
    assert_eq!(spec(r#"{"simulation": true}"#), spec(r#"{"simulation": {}}"#));
    assert_eq!(spec(r#"{"simulation": false}"#), None);
    let within = scenario(r#"{"simulation": {"samples": 11, "field": {"every": 11}}}"#);
    assert_eq!(within.simulation.and_then(|s| s.field).map(|f| f.every), Some(11));
    let e = refused(r#"{"simulation": {"samples": 11, "field": {"every": 12}}}"#);
    assert!(e.starts_with("simulation.field.every:"), "{e}");
}
