//! `beam-observer analyze FILE|-`: the analysis JSON of contract.md for a
//! scenario file (or standard input). A refused scenario: the message on
//! standard error, exit status 2, nothing on standard output.

use std::io::{Read, Write};
use std::process::ExitCode;

const USAGE: &str = "usage: beam-observer analyze FILE|-
  prints the analysis JSON (contract.md) of the scenario in FILE, or on standard input for -;
  exits 2 with a message naming the field when the scenario is refused";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let path = match args.as_slice() {
        [command, path] if command == "analyze" => path,
        [flag] if flag == "--help" || flag == "-h" => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        _ => {
            eprintln!("{USAGE}");
            return ExitCode::from(2);
        }
    };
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
    let analysis = match beam_observer::analyze_text(&text) {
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
