//! The reproducers of the audit of the core's edges, each a regression test:
//! degenerate beams that looped or crashed, accepted scenarios that ran for
//! minutes, numbers against the theory, refusals that were not true, and
//! inputs read inexactly.

mod common;
use beam_observer::analyze_text;
use common::invariants;

/// The outcome of a scenario, checked against the theory.
fn outcome(text: &str) -> Result<beam_observer::report::Analysis, beam_observer::error::InputError> {
    let outcome = analyze_text(text);
    if let Err(why) = invariants::check(text, &outcome) {
        panic!("{text}: {why}");
    }
    outcome
}

fn refused(text: &str) -> beam_observer::error::InputError {
    outcome(text).map(|_| ()).expect_err(text)
}

#[test]
fn l0_next_to_a_hinge_gives_its_modes_at_once() {
    for l0 in ["1.874999999999997", "1e-25", "1e-300", "1.8749999999999998"] {
        let a = outcome(&format!(r#"{{"beam": {{"l0": {l0}}}, "modes": 2}}"#)).expect(l0);
        assert_eq!(a.eigenvalues.len(), 2, "{l0}");
    }
    // a beam so long that l0 = 1.4 sits next to its end
    let text = r#"{"beam": {"l": 1e40}}"#;
    if let Err(e) = outcome(text) {
        assert!(e.field.starts_with("beam") || e.field == "observer.gamma", "{e}");
    }
}

#[test]
fn work_beyond_the_budget_is_refused_naming_its_field() {
    let sensors =
        |count: usize| (0..count).map(|i| format!(r#"{{"kind": "strain", "at": {}}}"#, 0.01 + 1.8 * i as f64 / count as f64)).collect::<Vec<_>>().join(",");
    for (text, field) in [
        (r#"{"modes": 200, "design": {"tuning": {"points": 2000, "from": 1e3, "to": 1e12}}, "simulation": false}"#.to_string(), "design.tuning.points"),
        (format!(r#"{{"sensors": [{}], "simulation": {{"samples": 200001, "plant_modes": 400}}}}"#, sensors(400)), "simulation.samples"),
    ] {
        let e = refused(&text);
        assert_eq!(e.field, field, "{e}");
        assert!(e.message.contains("limit"), "{e}");
    }
    // 100 step torques on a 400-mode plant: each step splits every group's propagation
    let patches =
        (0..100).map(|i| format!(r#"{{"kind": "piezo_patch", "from": {}, "to": {}}}"#, 0.01 * i as f64, 0.01 * i as f64 + 0.005)).collect::<Vec<_>>().join(",");
    let steps = (0..100).map(|i| format!(r#"{{"kind": "step", "amplitude": 1, "at": {}}}"#, 0.1 * i as f64)).collect::<Vec<_>>().join(",");
    let e = refused(&format!(r#"{{"actuators": [{patches}], "input": {{"torques": [{steps}]}}, "simulation": {{"plant_modes": 400}}}}"#));
    assert_eq!(e.field, "input", "{e}");
    // many sensors cost no more than modes: 2000 of them on 6 modes
    let a = outcome(&format!(r#"{{"sensors": [{}], "simulation": false}}"#, sensors(2000))).expect("2000 sensors");
    assert_eq!(a.modes[0].c.len(), 2000);
    // the dense fallback is not attempted beyond 200 modes: refused at once, or computed
    let _ = outcome(r#"{"modes": 543, "observer": {"gamma": 1e12}, "simulation": false, "output": {"galerkin": false}}"#);
}

#[test]
fn error_eigenvalues_keep_re_at_most_zero_and_their_digits_at_huge_gains() {
    for text in [
        r#"{"observer": {"gamma": 1e15}, "modes": 2, "simulation": false}"#,
        r#"{"observer": {"gamma": 1e15}, "simulation": false}"#,
        r#"{"observer": {"gamma": 1e100}, "simulation": false}"#,
        r#"{"beam": {"I": 1e-22}, "modes": 2, "sensors": [{"kind": "strain", "at": 1.4}], "simulation": false}"#,
    ] {
        // a result obeys Theorem 1 (checked by `outcome`), or it is refused naming the gain
        if let Err(e) = outcome(text) {
            assert_eq!(e.field, "observer.gamma", "{e}");
        }
    }
    // one mode, overdamped: s^2 + fc s + lambda = 0, the slow root -2 lambda /
    // (fc + sqrt(fc^2 - 4 lambda)) in closed form, without cancellation
    for gamma in [1e6, 1e9, 1e12, 1e15] {
        let a = outcome(&format!(r#"{{"modes": 1, "observer": {{"gamma": {gamma}}}, "simulation": false}}"#)).expect("analysis");
        let (lambda, c) = (a.eigenvalues[0], a.modes[0].c[0]);
        let fc = gamma * c * c / lambda;
        let slow = 2.0 * lambda / (fc + (fc * fc - 4.0 * lambda).sqrt());
        assert!((a.observer.slowest_decay_rate - slow).abs() <= 1e-12 * slow, "gamma {gamma}: {} vs {slow}", a.observer.slowest_decay_rate);
    }
    // two modes: every root satisfies its quartic (s^2 + w1^2)(s^2 + w2^2) + g1^2 s (s^2 + w2^2) + g2^2 s (s^2 + w1^2) = 0
    let a = outcome(r#"{"modes": 2, "observer": {"gamma": 1e15}, "simulation": false}"#).expect("analysis");
    let w: Vec<f64> = a.eigenvalues.iter().map(|l| l.sqrt()).collect();
    let g2: Vec<f64> = a.modes.iter().zip(&w).map(|(m, w)| 1e15 * m.c[0] * m.c[0] / (w * w)).collect();
    for &[re, im] in &a.observer.error_eigenvalues {
        let s = nalgebra::Complex::new(re, im);
        let terms = [(s * s + w[0] * w[0]) * (s * s + w[1] * w[1]), g2[0] * s * (s * s + w[1] * w[1]), g2[1] * s * (s * s + w[0] * w[0])];
        let residual = (terms[0] + terms[1] + terms[2]).norm() / terms.iter().map(|t| t.norm()).sum::<f64>();
        assert!(residual < 1e-12, "root {s}: relative residual {residual:e}");
    }
}

#[test]
fn v_never_increases_without_spillover_at_any_gain_or_spacing() {
    for text in [
        r#"{"modes": 2, "observer": {"gamma": 1e20}, "input": {"force": {"kind": "zero"}}}"#,
        r#"{"modes": 6, "observer": {"gamma": 1e-30}, "simulation": {"horizon": 1e9, "samples": 2001}}"#,
        r#"{"modes": 6, "observer": {"gamma": 1e12}, "simulation": {"horizon": 200, "samples": 101}}"#,
    ] {
        // `outcome` checks V(e) sample by sample; a refusal must name its cause
        if let Err(e) = outcome(text) {
            assert!(e.field.starts_with("simulation") || e.field == "observer.gamma", "{text}: {e}");
        }
    }
    let a = outcome(r#"{"modes": 2, "observer": {"gamma": 1e20}, "input": {"force": {"kind": "zero"}}}"#).expect("computed");
    let v = &a.simulation.expect("simulated").lyapunov;
    assert!(v[v.len() - 1] < v[0], "the error decays: {} -> {}", v[0], v[v.len() - 1]);
    // omega h = 1e16 between samples: refused naming the spacing or the horizon
    let e = refused(r#"{"modes": 6, "observer": {"gamma": 1e-30}, "simulation": {"horizon": 1e16, "samples": 101}}"#);
    assert!(e.field.starts_with("simulation."), "{e}");
}

#[test]
fn the_body_and_the_filter_beyond_double_precision_are_refused_by_name() {
    assert_eq!(refused(r#"{"beam": {"m": 1e-300, "kappa": 1e100}}"#).field, "beam.m");
    // a value beyond the core's range is refused as itself (issue 41, 4)
    for (text, field) in [
        (r#"{"beam": {"m": 1e308}}"#, "beam.m"),
        (r#"{"initial": {"q": 1e308}}"#, "initial.q"),
        (r#"{"initial": {"p_hat": 1e308}}"#, "initial.p_hat"),
        (r#"{"frequency": {"to": 1e308}}"#, "frequency.to"),
    ] {
        let e = refused(text);
        assert_eq!(e.field, field, "{e}");
        assert!(e.message.contains("(got 1e308)"), "{e}");
    }
    // numbers in short form, control characters escaped
    assert!(refused(r#"{"beam": {"E": -1e-300}}"#).message.contains("(got -1e-300)"));
    assert_eq!(refused("{\"a\\u0000b\": 1}").field, "a\\u{0}b");
    for process in ["1e30", "1e100"] {
        assert_eq!(refused(&format!(r#"{{"design": {{"kalman": {{"process": {process}}}}}}}"#)).field, "design.kalman");
    }
}

#[test]
fn numbers_are_read_exactly_and_null_means_the_default() {
    // the largest double below l = 1.875 is a valid l0; the smallest above it is not on the beam
    outcome(r#"{"beam": {"l0": 1.8749999999999998}, "modes": 2, "simulation": false}"#).expect("l0 just below l");
    let e = refused(r#"{"sensors": [{"kind": "strain", "at": 1.8750000000000002}]}"#);
    assert_eq!(e.field, "sensors[0].at", "{e}");
    assert!(e.message.contains("1.8750000000000002"), "the value as given: {e}");
    let with_null = outcome(r#"{"modes": null, "beam": {"l0": null}, "simulation": false}"#).expect("null fields");
    let default = outcome(r#"{"simulation": false}"#).expect("defaults");
    assert_eq!(with_null.eigenvalues, default.eigenvalues);
}

/// Issue 34, 5: a strain patch three ulps wide read c_1 = 0 and c_3 75 %
/// off, the difference of two nearly equal slopes. Its coefficient is the
/// integral of W'' over the patch: W''(mid) (to - from) to rounding, and a
/// wide patch's is the slopes' difference, which does not cancel there.
#[test]
fn a_narrow_patch_reads_the_integral_of_the_curvature_over_it() {
    let (from, to) = (0.19033363487103294_f64, 0.19033363487103297_f64);
    let text = format!(
        r#"{{"sensors": [{{"kind": "displacement"}}, {{"kind": "strain_patch", "from": {from}, "to": {to}}}], "actuators": [{{"kind": "piezo_patch", "from": {from}, "to": {to}}}], "simulation": false}}"#
    );
    let a = outcome(&text).expect("a narrow patch");
    let model = beam_observer::Model::new(&common::scenario(&text).beam, 6);
    for (j, mode) in model.modes.iter().enumerate() {
        let reference = mode.shape(0.5 * (from + to)).ddw * (to - from);
        assert!(common::relative(a.modes[j].c[1], reference) < 1e-12, "mode {}: c = {:e}, W'' d = {reference:e}", j + 1, a.modes[j].c[1]);
        assert!(common::relative(a.modes[j].b[1], reference) < 1e-12, "mode {}: b = {:e}", j + 1, a.modes[j].b[1]);
    }
    // wide patches, on one side of l0 and across it: the slopes' difference
    for (from, to) in [(0.2, 0.4), (1.0, 1.8), (0.0, 1.875), (1.3, 1.5)] {
        for mode in &model.modes {
            let direct = mode.shape(to).dw - mode.shape(from).dw;
            let scale = mode.amplitude * mode.wavenumber();
            assert!((mode.slope_difference(from, to) - direct).abs() < 1e-13 * scale, "[{from}, {to}], mode {}", mode.index);
        }
    }
}

/// Issues 34, 2 and 41, 1: l0 a hair off 2l/3, a node of modes 3, 6 and 9,
/// was refused from N = 10 at every gain as "beyond double precision (the
/// Schur iteration did not converge)": the root beside mode 9's pole was
/// found on the pole, twice (its regularised D vanishes there to working
/// precision, the residue being 1e-20), and the second's shape was 0/0.
/// Each interval (n pi, (n + 1) pi) holds one root: mode 10 lies in (9 pi,
/// 10 pi), and the scenario is analysed at any gain.
#[test]
fn a_hair_off_a_node_of_several_modes_each_interval_keeps_its_own_root() {
    let beam = r#""beam": {"l": 2.787785171962345, "E": 2471208201.7089252, "I": 1.792105891083297e-06, "rho": 22.292464925793386, "l0": 1.8585234498478487, "m": 123.54834878169889, "kappa": 26.968787061043923}"#;
    for gamma in ["1e-12", "1e-3", "1", "1e8"] {
        let text = format!(r#"{{"modes": 10, {beam}, "observer": {{"gamma": {gamma}}}, "simulation": false}}"#);
        let a = outcome(&text).unwrap_or_else(|e| panic!("gamma {gamma}: {e}"));
        let theta: Vec<f64> = beam_observer::Model::new(&common::scenario(&text).beam, 10).modes.iter().map(|m| m.theta).collect();
        let pi = std::f64::consts::PI;
        assert!(theta[9] > 9.0 * pi && theta[9] < 10.0 * pi, "mode 10 at theta = {}", theta[9]);
        assert!(a.eigenvalues.windows(2).all(|w| w[1] > w[0]));
        assert!(a.observer.slowest_decay_rate > 0.0, "gamma {gamma}: {}", a.observer.slowest_decay_rate);
    }
    // a beam whose modes double precision cannot hold is refused as the beam's
    let e = refused(r#"{"beam": {"l": 1e40}}"#);
    assert_eq!(e.field, "beam", "{e}");
}

/// Issue 34, 3: Rayleigh damping (alpha 0.5, beta 1e-5) was refused from
/// N = 60 at gamma 1e-3 and from N = 100 at gamma 1, although the contract
/// allows 200 damped observed modes: a weakly coupled high mode's root sat
/// within rounding of its damped pole, where s^2 + d s + omega^2 cancelled
/// to 0 and the refinement's step was NaN. Its factors (s - p1)(s - p2) do
/// not cancel: every N up to 200 is analysed, its slowest decay that of a
/// dense decomposition of the balanced A - FC (N = 60) and, at gamma 1e-3,
/// next to mode 1's own d_1 / 2.
#[test]
fn damped_models_of_up_to_200_modes_are_resolved() {
    for (modes, gamma) in [(60, "1e-3"), (60, "1"), (100, "1"), (200, "1e-3")] {
        let text =
            format!(r#"{{"beam": {{"damping": {{"alpha": 0.5, "beta": 1e-5}}}}, "modes": {modes}, "observer": {{"gamma": {gamma}}}, "simulation": false}}"#);
        let a = outcome(&text).unwrap_or_else(|e| panic!("N = {modes}, gamma {gamma}: {e}"));
        let rate = a.observer.slowest_decay_rate;
        if gamma == "1e-3" {
            let d1 = 0.5 + 1e-5 * a.eigenvalues[0];
            assert!(common::relative(rate, d1 / 2.0) < 1e-4, "N = {modes}: {rate} against d_1 / 2 = {}", d1 / 2.0);
        }
        if modes == 60 {
            let s = common::scenario(&text);
            let dense = common::balanced_error_matrix(&s).complex_eigenvalues().iter().map(|z| -z.re).fold(f64::INFINITY, f64::min);
            assert!(common::relative(rate, dense) < 1e-9, "N = 60, gamma {gamma}: {rate} against the dense {dense}");
        }
    }
}
