//! The long run of tests/properties.rs: many generated scenarios over the
//! whole documented space, each outcome checked against the theory
//! (tests/common/invariants.rs), with the time of the slowest cases.
//! Usage: `cargo bench --bench properties [-- CASES [SEED]]` (default
//! 5000 cases, seed 1), then as many of the feedback stream (issue 18).

#[path = "../tests/common/mod.rs"]
mod common;
use common::{generator, invariants};

use std::time::{Duration, Instant};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let cases: u64 = args.first().and_then(|a| a.parse().ok()).unwrap_or(5000);
    let seed: u64 = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(1);
    let mut failed = false;
    for (name, stream) in [("scenario", generator::scenario as fn(u64, u64) -> String), ("feedback", generator::feedback_scenario)] {
        failed |= run(name, stream, cases, seed);
    }
    if failed {
        std::process::exit(1);
    }
}

/// One stream's run; true when a case broke an invariant.
fn run(name: &str, stream: fn(u64, u64) -> String, cases: u64, seed: u64) -> bool {
    let (mut accepted, mut refused, mut broken) = (0u64, 0u64, 0u64);
    let mut times: Vec<(Duration, u64)> = Vec::with_capacity(cases as usize);
    let start = Instant::now();
    for i in 0..cases {
        let text = stream(seed, i);
        let t = Instant::now();
        let outcome = std::panic::catch_unwind(|| beam_observer::analyze_text(&text));
        times.push((t.elapsed(), i));
        match outcome {
            Err(_) => {
                broken += 1;
                println!("case {i}: the core panicked\n  {text}");
            }
            Ok(outcome) => {
                if let Err(why) = invariants::check(&text, &outcome) {
                    broken += 1;
                    println!("case {i}: {why}\n  {text}");
                }
                if outcome.is_ok() { accepted += 1 } else { refused += 1 }
            }
        }
    }
    times.sort();
    let median = times[times.len() / 2].0;
    println!(
        "{name} stream, seed {seed}: {cases} cases in {:.1} s: {accepted} accepted, {refused} refused, {broken} broke an invariant; median {median:?}, slowest: {}",
        start.elapsed().as_secs_f64(),
        times.iter().rev().take(5).map(|(d, i)| format!("case {i} {d:?}")).collect::<Vec<_>>().join(", ")
    );
    broken > 0
}
