//! `beam-observer analyze FILE|-`: the analysis JSON of contract.md for a
//! scenario file (or standard input). A refused scenario: the message on
//! standard error, exit status 2, nothing on standard output.

use beam_observer::analyze;
use beam_observer::scenario::Scenario;
use beam_observer::scenario::json::Json;
use std::io::{Read, Write};

/// The scenario with `key: value` added at the top level when it has no
/// `key` of its own.
fn with_top(json: Json, key: &str, value: Json) -> Json {
    match json {
        Json::Object(mut entries) if !entries.iter().any(|(k, _)| k == key) => {
            entries.push((key.into(), value));
            Json::Object(entries)
        }
        other => other,
    }
}

/// The scenario with `design.<aid>: true` added for each flag it does not
/// already set.
fn with_design(json: Json, aids: &[&str]) -> Json {
    let Json::Object(mut entries) = json else { return json };
    if aids.is_empty() {
        return Json::Object(entries);
    }
    let position = entries.iter().position(|(k, _)| k == "design");
    let mut design = match position.map(|i| entries.remove(i).1) {
        Some(Json::Object(d)) => d,
        Some(other) => {
            entries.push(("design".into(), other));
            return Json::Object(entries);
        }
        None => Vec::new(),
    };
    for aid in aids {
        if !design.iter().any(|(k, _)| k == aid) {
            design.push(((*aid).into(), Json::Bool(true)));
        }
    }
    entries.push(("design".into(), Json::Object(design)));
    Json::Object(entries)
}
use std::process::ExitCode;

const USAGE: &str = "usage: beam-observer analyze [--tuning] [--placement] [--kalman] [--control] [--frequency] FILE|-
  prints the analysis JSON (contract.md) of the scenario in FILE, or on standard input for -;
  exits 2 with a message naming the field when the scenario is refused
  --tuning     add the gain sweep (as \"design\": {\"tuning\": true} would)
  --placement  add the sensor placement map (\"design\": {\"placement\": true})
  --kalman     add the Kalman-Bucy filter for comparison (\"design\": {\"kalman\": true})
  --control    close the loop with the default LQR (\"control\": {\"kind\": \"lqr\"})
  --frequency  add the frequency response, 1 to 1e4 rad/s (\"frequency\": true)";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.iter().any(|a| a == "--help" || a == "-h") {
        println!("{USAGE}");
        return ExitCode::SUCCESS;
    }
    let (flags, rest): (Vec<&String>, Vec<&String>) = args.iter().skip(1).partition(|a| a.starts_with("--"));
    let path = match (args.first().map(String::as_str), rest.as_slice()) {
        (Some("analyze"), [path]) if flags.iter().all(|f| ["--tuning", "--placement", "--kalman", "--control", "--frequency"].contains(&f.as_str())) => {
            path.as_str()
        }
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
    let has = |flag: &str| flags.iter().any(|f| f.as_str() == flag);
    let (control, frequency) = (has("--control"), has("--frequency"));
    let design: Vec<&str> = flags.iter().map(|f| f.trim_start_matches('-')).filter(|f| !["control", "frequency"].contains(f)).collect();
    let text = if path == "-" {
        let mut text = String::new();
        std::io::stdin().read_to_string(&mut text).map(|_| text)
    } else {
        std::fs::read_to_string(path)
    };
    let text = match text {
        Ok(text) => text,
        Err(e) => {
            eprintln!("beam-observer: cannot read {path}: {e}");
            return ExitCode::from(2);
        }
    };
    let analysis = match Json::parse(&text)
        .map(|json| {
            let mut json = with_design(json, &design);
            if control {
                json = with_top(json, "control", Json::Object(vec![("kind".into(), Json::String("lqr".into()))]));
            }
            if frequency {
                json = with_top(json, "frequency", Json::Bool(true));
            }
            json
        })
        .and_then(|json| Scenario::from_json(&json))
        .and_then(|s| analyze(&s))
    {
        Ok(analysis) => analysis,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let json = match serde_json::to_string(&analysis) {
        Ok(json) => json,
        Err(e) => {
            eprintln!("beam-observer: cannot write the analysis: {e}");
            return ExitCode::FAILURE;
        }
    };
    let mut out = std::io::stdout().lock();
    if writeln!(out, "{json}").is_err() {
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
