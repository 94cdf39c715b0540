//! Generated scenarios over the whole documented space (tests/common/
//! generator.rs, a fixed seed): every outcome is a refusal naming a field or
//! a result obeying the theory (tests/common/invariants.rs): eigenvalues
//! positive and in order, error eigenvalues with Re <= 0, V(e) non-increasing
//! without spillover, every number finite, and no run that hangs. The long
//! run with other seeds: `cargo bench --bench properties`.

mod common;
use common::{generator, invariants};
use std::time::{Duration, Instant};

/// The bounded run of `cargo test`.
const CASES: u64 = 400;
const SEED: u64 = 20261214;
/// A run this long is a hang, not a slow case (the work model bounds
/// accepted scenarios to about 10 s): the test fails.
const HANG: Duration = Duration::from_secs(60);

#[test]
fn every_generated_scenario_is_refused_by_name_or_obeys_the_theory() {
    run(CASES, generator::scenario, 10);
}

/// The feedback stream (issue 18): few observer modes, l0 on nodes or a
/// few ulps off them, symmetric patches, strongly coupled plants.
const FEEDBACK_CASES: u64 = 300;

#[test]
fn every_generated_feedback_loop_is_refused_by_name_or_agrees_with_a_dense_computation() {
    let methods = run(FEEDBACK_CASES, generator::feedback_scenario, 50);
    // the loop's spectrum by its structure for the spillover loops, the
    // dense fallback only where its checks fail (clusters, real core
    // eigenvalues that the coupling moves far or into a pair: 24 of 158 in
    // this adversarial stream, nodes and ulps off them, strong couplings)
    let count = |m: &str| methods.iter().filter(|x| x.as_str() == m).count();
    let (structure, dense) = (count("structure"), count("dense"));
    eprintln!("loop_method: {structure} structure, {dense} dense, {} separation, {} open", count("separation"), count("open"));
    assert!(structure >= 40 && structure >= 4 * dense, "{structure} by structure, {dense} dense");
}

/// Runs `cases` of a stream; at least one in `refusals` is refused. The
/// accepted feedback loops' `loop_method`s come back.
fn run(cases: u64, scenario: fn(u64, u64) -> String, refusals: u64) -> Vec<String> {
    let mut methods = Vec::new();
    let (mut accepted, mut refused) = (0, 0);
    let mut slowest = (Duration::ZERO, 0);
    let mut broken = Vec::new();
    for i in 0..cases {
        let text = scenario(SEED, i);
        let start = Instant::now();
        let Ok(outcome) = std::panic::catch_unwind(|| beam_observer::analyze_text(&text)) else {
            broken.push(format!("case {i}: the core panicked\n  {text}"));
            continue;
        };
        let elapsed = start.elapsed();
        if elapsed > slowest.0 {
            slowest = (elapsed, i);
        }
        assert!(elapsed < HANG, "case {i} ran {elapsed:?}: {text}");
        if std::env::var("SLOW").is_ok() && elapsed > Duration::from_secs(2) {
            eprintln!("case {i} took {elapsed:?}: {text}");
        }
        if let Err(why) = invariants::check(&text, &outcome) {
            broken.push(format!("case {i}: {why}\n  {text}"));
        }
        if let Ok(a) = &outcome
            && let Some(c) = &a.control
        {
            methods.push(c.loop_method.to_string());
        }
        if outcome.is_ok() { accepted += 1 } else { refused += 1 }
    }
    eprintln!("{accepted} accepted, {refused} refused; slowest case {} took {:?}", slowest.1, slowest.0);
    assert!(broken.is_empty(), "{} of {cases} cases broke an invariant:\n{}", broken.len(), broken.join("\n"));
    assert!(accepted > cases / 2 && refused > cases / refusals, "the stream covers both outcomes: {accepted} accepted, {refused} refused");
    methods
}
