//! Observer-based feedback (issue 14) against independent computations:
//! the LQR gain against scipy's Riccati solver (a checked-in fixture), the
//! separation principle and the whole loop's spectrum against dense
//! eigenvalues of loops built here from A, B, C, F and K, the loop's
//! simulation against an adaptive Runge-Kutta integration, Theorem 1 inside
//! the loop, and the refusals.

mod common;
use beam_observer::report::Analysis;
use beam_observer::{analyze, analyze_text};
use common::loops::{Loop, matrix};
use common::*;
use nalgebra::{Complex, DMatrix};
use serde_json::Value;

type C64 = Complex<f64>;

const PATCH: &str = r#"[{"kind": "piezo_patch", "from": 0.2, "to": 0.9}]"#;

fn run(json: &str) -> Analysis {
    analyze(&scenario(json)).expect("analysis")
}

/// The presets of the widget (www/state.js): the loop without spillover,
/// with spillover that stays stable, and with one observer mode pair
/// fewer, destabilised by it.
fn feedback() -> String {
    r#"{"observer": {"gamma": 3e5}, "control": {"kind": "lqr", "state_weight": 100, "input_weight": 0.01}}"#.to_string()
}
fn spillover(modes: usize) -> String {
    format!(
        r#"{{"modes": {modes}, "actuators": {PATCH}, "observer": {{"gamma": 3e5}},
            "control": {{"kind": "lqr", "state_weight": 1e4, "input_weight": 1e-4}}, "simulation": {{"plant_modes": 12}}}}"#
    )
}

/// Eigenvalues of a real matrix after the balancing x = D z (D =
/// diag(omega_j, 1) per mode pair, `omega` listing every pair's omega).
fn eigenvalues(m: &DMatrix<f64>, omega: &[f64]) -> Vec<C64> {
    let d: Vec<f64> = omega.iter().flat_map(|&w| [w, 1.0]).collect();
    let balanced = DMatrix::from_fn(m.nrows(), m.ncols(), |i, j| d[i] * m[(i, j)] / d[j]);
    balanced.complex_eigenvalues().iter().copied().collect()
}

/// Every value of `got` is within `tolerance` |z| of a distinct value of
/// `reference`.
fn same_spectrum(got: &[[f64; 2]], reference: &[C64], tolerance: f64) {
    assert_eq!(got.len(), reference.len());
    let mut free = vec![true; reference.len()];
    for z in got {
        let z = C64::new(z[0], z[1]);
        let (i, distance) = reference
            .iter()
            .enumerate()
            .filter(|(i, _)| free[*i])
            .map(|(i, r)| (i, (r - z).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("a free reference value");
        assert!(distance <= tolerance * z.norm().max(1.0), "{z} is {distance:e} from {}", reference[i]);
        free[i] = false;
    }
}

#[test]
fn the_lqr_gain_agrees_with_scipys_riccati_solver() {
    let fixture: Value = serde_json::from_str(include_str!("fixtures/lqr-reference.json")).expect("fixture");
    for case in fixture["cases"].as_array().expect("cases") {
        let mut scenario = case["scenario"].clone();
        scenario["simulation"] = Value::Bool(false);
        let text = scenario.to_string();
        let a = analyze_text(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
        let control = a.control.expect("control");
        let reference: Vec<Vec<f64>> = serde_json::from_value(case["K"].clone()).expect("K");
        let (got, want) = (matrix(&control.K), matrix(&reference));
        // scipy's own residual bounds how well K is determined
        let tolerance = (1e4 * case["residual"].as_f64().expect("residual")).max(1e-8);
        let error = (&got - &want).norm() / want.norm();
        assert!(error < tolerance, "{text}: K differs by {error:e} (tolerance {tolerance:e}, method {})", control.method);
        assert!(control.residual.expect("residual") < 1e-10, "{text}");
    }
}

#[test]
fn without_spillover_the_loop_separates_into_control_and_estimation() {
    for json in [feedback(), format!(r#"{{"actuators": {PATCH}, "modes": 10, "control": {{"kind": "lqr"}}}}"#)] {
        let a = run(&json);
        let l = Loop::of(&json, &a);
        let (an, bn, cn) = l.abc(l.n);
        let omega = l.omega();
        let mut separate = eigenvalues(&(&an - &bn * &l.k), &omega);
        separate.extend(eigenvalues(&(&an - &l.f * &cn), &omega));
        let control = a.control.expect("control");
        same_spectrum(&control.closed_loop_eigenvalues, &separate, 1e-8);
        // and the whole loop, taken as one matrix, has the same spectrum
        same_spectrum(&control.closed_loop_eigenvalues, &eigenvalues(&l.matrix(), &[omega.clone(), omega].concat()), 1e-7);
        assert!(control.stable && control.spillover_modes.is_empty());
    }
}

#[test]
fn the_whole_loop_with_spillover_is_exact_and_its_verdict_independent() {
    for (modes, stable) in [(4, true), (2, false)] {
        let json = spillover(modes);
        let a = run(&json);
        let l = Loop::of(&json, &a);
        let omega = l.omega();
        let reference = eigenvalues(&l.matrix(), &[omega.clone(), omega[..modes].to_vec()].concat());
        let control = a.control.as_ref().expect("control");
        assert_eq!(control.closed_loop_eigenvalues.len(), 2 * 12 + 2 * modes);
        same_spectrum(&control.closed_loop_eigenvalues, &reference, 1e-8);
        let rightmost = reference.iter().map(|z| z.re).fold(f64::NEG_INFINITY, f64::max);
        assert_eq!(control.stable, stable, "{json}");
        assert!(relative(-control.slowest_decay_rate, rightmost) < 1e-4, "{} vs {rightmost}", control.slowest_decay_rate);
        // the modes named: exactly the plant modes beyond N whose eigenvalue
        // near i omega_l has moved right, in the independent spectrum
        let named: Vec<usize> = control.spillover_modes.iter().map(|m| m.mode).collect();
        let expected: Vec<usize> = (modes..12)
            .filter(|&l| {
                let near = reference.iter().min_by(|a, b| (**a - C64::new(0.0, omega[l])).norm().total_cmp(&(**b - C64::new(0.0, omega[l])).norm()));
                near.expect("a value").re > 0.0
            })
            .map(|l| l + 1)
            .collect();
        assert_eq!(named, expected, "{json}");
        assert_eq!(named.is_empty(), stable);
        if !stable {
            let sim = a.simulation.as_ref().expect("an unstable loop is simulated, not refused");
            let energy = &sim.control.as_ref().expect("series").energy;
            assert!(energy[energy.len() - 1] > 10.0 * energy[0], "the unstable loop's energy grows");
        }
    }
}

/// The loop as one linear ODE built here: plant (P modes), observer (N), the
/// exosystem of the force a sin(omega t): z' = A z + B (u_ext - K z_hat),
/// z_hat' = A_N z_hat + B_N (u_ext - K z_hat) + F (C z - C_N z_hat).
fn loop_ode(l: &Loop, omega: f64) -> (Vec<Vec<f64>>, Vec<f64>) {
    let m = l.forced(Some(omega));
    let ode = (0..m.nrows()).map(|i| m.row(i).iter().copied().collect()).collect();
    let mut x0 = vec![0.1; 2 * l.plant.modes()];
    x0.extend(vec![0.0; 2 * l.n]);
    x0.extend([0.0, 1.0]);
    (ode, x0)
}

#[test]
fn the_loops_simulation_agrees_with_runge_kutta() {
    for json in [
        format!(r#"{{"actuators": {PATCH}, "control": {{"kind": "lqr"}}, "simulation": {{"horizon": 4, "samples": 401}}}}"#),
        format!(
            r#"{{"modes": 4, "actuators": {PATCH}, "observer": {{"gamma": 3e3}}, "control": {{"kind": "lqr", "state_weight": 10, "input_weight": 0.1}}, "simulation": {{"plant_modes": 8, "horizon": 2, "samples": 201}}}}"#
        ),
    ] {
        let a = run(&json);
        let l = Loop::of(&json, &a);
        let sim = a.simulation.as_ref().expect("simulation");
        let series = sim.control.as_ref().expect("series");
        let (ode, x0) = loop_ode(&l, 4.0);
        let times: Vec<f64> = sim.t.iter().copied().step_by(20).collect();
        let reference = dopri(&ode, &x0, &times, 1e-13);
        let total = l.plant.modes();
        for (i, x) in reference.iter().enumerate() {
            let k = 20 * i;
            let energy: f64 = (0..total).map(|j| l.plant.lambda[j] * x[2 * j] * x[2 * j] + x[2 * j + 1] * x[2 * j + 1]).sum();
            assert!(relative(series.energy[k], energy) < 1e-8, "{json}: energy at t = {}: {} vs {energy}", sim.t[k], series.energy[k]);
            for j in 0..l.n {
                let (q, q_hat) = (x[2 * j], x[2 * total + 2 * j]);
                assert!((sim.q[j][k] - q).abs() < 1e-8 * (1.0 + q.abs()), "q_{}", j + 1);
                assert!((sim.q_hat[j][k] - q_hat).abs() < 1e-8 * (1.0 + q_hat.abs()), "q_hat_{}", j + 1);
            }
            // u = u_ext - K z_hat, through every input
            for (input, u) in series.u.iter().enumerate() {
                let external = if input == 0 { (4.0 * sim.t[k]).sin() } else { 0.0 };
                let feedback: f64 = (0..2 * l.n).map(|c| l.k[(input, c)] * x[2 * total + c]).sum();
                let want = external - feedback;
                assert!((u[k] - want).abs() < 1e-8 * (1.0 + want.abs()), "u_{input} at t = {}: {} vs {want}", sim.t[k], u[k]);
            }
        }
    }
}

#[test]
fn a_zero_gain_leaves_the_plant_open_loop() {
    let k = vec![vec![0.0; 12]];
    let json = format!(r#"{{"control": {{"kind": "gain", "K": {}}}}}"#, serde_json::to_string(&k).expect("K"));
    let a = run(&json);
    let control = a.control.as_ref().expect("control");
    let mut expected: Vec<C64> = a.eigenvalues[..6].iter().flat_map(|l| [C64::new(0.0, l.sqrt()), C64::new(0.0, -l.sqrt())]).collect();
    expected.extend(a.observer.error_eigenvalues.iter().map(|z| C64::new(z[0], z[1])));
    same_spectrum(&control.closed_loop_eigenvalues, &expected, 1e-9);
    same_spectrum(&control.open_loop_eigenvalues, &expected, 1e-12);
    assert!(!control.stable, "an undamped plant is not asymptotically stable");
    assert_eq!(control.verdict, "marginal", "its modes stay on the imaginary axis");
    assert_eq!((control.residual, control.method), (None, "given"));
    let series = a.simulation.as_ref().and_then(|s| s.control.as_ref()).expect("series");
    for (e, o) in series.energy.iter().zip(&series.open_loop_energy) {
        assert!(relative(*e, *o) < 1e-9, "{e} vs {o}");
    }
}

#[test]
fn theorem_1_holds_inside_the_loop() {
    let a = run(&feedback());
    let v = &a.simulation.as_ref().expect("simulation").lyapunov;
    for k in 1..v.len() {
        assert!(v[k] <= v[k - 1] * (1.0 + 1e-12), "V rose at sample {k}");
    }
    // and the feedback calms the beam: its energy ends far below the open loop's
    let series = a.simulation.as_ref().and_then(|s| s.control.as_ref()).expect("series");
    assert!(series.energy[series.energy.len() - 1] < 0.2 * series.open_loop_energy[series.open_loop_energy.len() - 1]);
}

#[test]
fn an_unstable_loop_is_refused_only_where_its_simulation_would_overflow() {
    let json = spillover(2).replace(r#""plant_modes": 12"#, r#""plant_modes": 12, "horizon": 1e4, "samples": 2001"#);
    let e = analyze_text(&json).expect_err("overflow");
    assert_eq!(e.field, "control", "{e}");
    assert!(e.message.contains("unstable"), "{e}");
    // the energy is the state squared: a growth of e^400 in the state would
    // overflow it, so the refusal comes before computing, not from an
    // overflowed series; just inside, every number is finite
    let growth = 0.178_147;
    for (exponent, refused) in [(400.0, true), (290.0, false)] {
        let horizon = exponent / growth;
        let json = spillover(2).replace(r#""plant_modes": 12"#, &format!(r#""plant_modes": 12, "horizon": {horizon}, "samples": 4001"#));
        match analyze_text(&json) {
            Err(e) => {
                assert!(refused, "e^{exponent}: {e}");
                assert_eq!(e.field, "control");
                assert!(e.message.contains("unstable (it grows at"), "refused a priori, not after overflowing: {e}");
            }
            Ok(a) => {
                assert!(!refused, "e^{exponent} was simulated");
                let series = a.simulation.as_ref().and_then(|s| s.control.as_ref()).expect("series");
                assert!(series.energy.iter().all(|e| e.is_finite()));
                assert!(series.energy[series.energy.len() - 1] > 1e200, "it did grow");
            }
        }
    }
    // without the simulation it is a result
    let json = spillover(2).replace(r#""simulation": {"plant_modes": 12}"#, r#""simulation": false"#);
    let a = analyze_text(&json).expect("a result");
    assert_eq!(a.control.expect("control").closed_loop_eigenvalues.len(), 8, "without a simulation the plant is the model: 2 N + 2 N");
}

#[test]
fn a_mode_no_input_moves_is_left_undamped_and_reported() {
    // the shaker at l/2, every even mode's node, and no patches: the LQR
    // cannot touch them (here modes 1, 4, 6: the mass and spring move the
    // others' frequencies between them)
    let json = r#"{"beam": {"l0": 0.9375}, "simulation": false, "control": {"kind": "lqr"}}"#;
    let a = run(json);
    let control = a.control.as_ref().expect("control");
    let nodes: Vec<usize> = a.modes.iter().filter(|m| m.kind == "node").map(|m| m.index).collect();
    assert!(!nodes.is_empty());
    assert_eq!(control.uncontrollable_modes, nodes);
    for &j in &nodes {
        let omega = a.eigenvalues[j - 1].sqrt();
        assert!(control.closed_loop_eigenvalues.iter().any(|z| z[0] == 0.0 && relative(z[1].abs(), omega) < 1e-12));
        assert!(control.K.iter().all(|row| row[2 * j - 2] == 0.0 && row[2 * j - 1] == 0.0));
    }
    assert!(!control.stable);
}

#[test]
fn bad_feedback_is_refused_naming_the_field() {
    for (json, field) in [
        (r#"{"control": {"kind": "pid"}}"#, "control.kind"),
        (r#"{"control": {"kind": "lqr", "state_weight": 0}}"#, "control.state_weight"),
        (r#"{"control": {"kind": "lqr", "input_weight": [1, 2]}}"#, "control.input_weight"),
        (r#"{"control": {"kind": "lqr", "input_weight": -1}}"#, "control.input_weight[0]"),
        (r#"{"control": {"kind": "lqr", "K": [[0]]}}"#, "control.K"),
        (r#"{"control": {"kind": "gain"}}"#, "control.K"),
        (r#"{"control": {"kind": "gain", "K": [[0, 0]]}}"#, "control.K[0]"),
        (r#"{"control": {"kind": "gain", "K": [[0,0,0,0,0,0,0,0,0,0,0,"x"]]}}"#, "control.K[0][11]"),
        (r#"{"modes": 61, "control": {"kind": "lqr"}}"#, "control"),
        (r#"{"control": 3}"#, "control"),
    ] {
        let e = analyze_text(json).expect_err(json);
        assert_eq!(e.field, field, "{json}: {e}");
    }
}

/// A gain on q_1 alone through the shaker's force stiffens mode 1 and
/// leaves mode 2 alone: A - BK is block triangular, its eigenvalues +-sqrt(
/// -(lambda_1 + b_1 k)) and +-i omega_2 in closed form. Over gains from 1e-2
/// to 1e300 (both signs) the loop is that (with the observer's own
/// eigenvalues) or refused naming control.K where double precision cannot
/// resolve mode 2 beside the gain (a gain of 1e40 used to report mode 2 at
/// 0 instead of 80.8i).
#[test]
fn a_large_given_gain_gives_the_closed_form_loop_or_is_refused_naming_control_k() {
    let json = |k: f64| format!(r#"{{"modes": 2, "simulation": false, "control": {{"kind": "gain", "K": [[{k:e}, 0, 0, 0]]}}}}"#);
    let base = run(&json(0.0));
    let plant = Loop::of(&json(0.0), &base).plant;
    let (lambda, b1) = (&plant.lambda, plant.b[(0, 0)]);
    let (mut exact, mut refused) = (0, 0);
    for exponent in (-2..=300).step_by(3) {
        for sign in [1.0, -1.0] {
            let k = sign * 10f64.powi(exponent);
            match analyze_text(&json(k)) {
                Ok(a) => {
                    let stiff = C64::new(-(lambda[0] + b1 * k), 0.0).sqrt();
                    let omega_2 = C64::new(0.0, lambda[1].sqrt());
                    let mut reference = vec![stiff, -stiff, omega_2, -omega_2];
                    reference.extend(a.observer.error_eigenvalues.iter().map(|z| C64::new(z[0], z[1])));
                    same_spectrum(&a.control.as_ref().expect("control").closed_loop_eigenvalues, &reference, 1e-6);
                    exact += 1;
                }
                Err(e) => {
                    // beyond 1e100 an entry is refused where it is read
                    if k.abs() > beam_observer::scenario::limits::MAX_MAGNITUDE {
                        assert!(e.field.starts_with("control.K[") && e.message.contains("at most 1e100"), "k = {k:e}: {e}");
                    } else {
                        assert_eq!(e.field, "control.K", "k = {k:e}: {e}");
                        assert!(e.message.contains("slowest mode"), "{e}");
                    }
                    assert!(k.abs() > 1e11, "k = {k:e} is well within double precision: {e}");
                    refused += 1;
                }
            }
        }
    }
    assert!(exact >= 10 && refused >= 10, "{exact} exact, {refused} refused");
}

/// Weights 1e16 apart make the control Riccati equation too stiff for
/// double precision: residual 3e-3 at 1e8/1e-8 (K 0.3 % off the optimum)
/// and 0.34 at 1e9/1e-9, where K does not even stabilise the model; both
/// are refused naming control (as the Kalman filter's are beyond 1e-6),
/// not reported as the LQR's loop (at 1e9 it was reported as an unstable
/// one). Between 1e-9 and 1e-6 (1e6/1e-6: 1.2e-7) K is kept with a note,
/// and the loop's eigenvalues are those of the K reported: the test's own
/// eig(A - BK).
#[test]
fn an_lqr_gain_only_near_the_optimum_is_noted_and_one_further_off_is_refused() {
    let json = |weight: f64| {
        format!(
            r#"{{"modes": 4, "actuators": {PATCH}, "observer": {{"gamma": 3e5}}, "simulation": false,
                "control": {{"kind": "lqr", "state_weight": {weight:e}, "input_weight": {:e}}}}}"#,
            1.0 / weight
        )
    };
    for weight in [1e8, 1e9] {
        let e = analyze_text(&json(weight)).expect_err("no LQR gain to speak of");
        assert_eq!(e.field, "control", "{e}");
        assert!(e.message.contains("no solution to better than a residual"), "{e}");
    }
    let a = run(&json(1e6));
    let control = a.control.as_ref().expect("control");
    let residual = control.residual.expect("residual");
    assert!(residual > 1e-9 && residual <= 1e-6, "{residual:e}");
    assert!(a.notes.iter().any(|n| n.starts_with("control: the Riccati residual")), "{:?}", a.notes);
    let l = Loop::of(&json(1e6), &a);
    let (an, bn, cn) = l.abc(l.n);
    let omega = l.omega();
    let mut reference = eigenvalues(&(&an - &bn * &l.k), &omega);
    reference.extend(eigenvalues(&(&an - &l.f * &cn), &omega));
    same_spectrum(&control.closed_loop_eigenvalues, &reference, 1e-8);
    assert!(control.stable);
    // the default weights are solved to rounding: no note
    assert!(run(&json(1.0)).notes.is_empty());
}

/// With spillover the loop is one dense matrix, and an observer gain of
/// 1e20 makes it too large to resolve the plant's slowest mode: refused
/// naming observer.gamma, with the way out (no spillover: the loop
/// separates and both parts are exact).
#[test]
fn a_whole_loop_too_large_for_double_precision_is_refused_naming_the_larger_gain() {
    let json = spillover(4).replace(r#""gamma": 3e5"#, r#""gamma": 1e20"#);
    let e = analyze_text(&json).expect_err("unresolvable");
    assert_eq!(e.field, "observer.gamma", "{e}");
    assert!(e.message.contains("simulation.plant_modes = modes"), "{e}");
    // (without a simulation, whose propagation has its own limit at this gain)
    let separated = json.replace(r#""simulation": {"plant_modes": 12}"#, r#""simulation": false"#);
    assert_ne!(separated, json);
    let a = analyze_text(&separated).expect("the separated loop");
    let control = a.control.expect("control");
    assert!(control.stable, "the LQR and Theorem 1's observer each stabilise their part");
}

/// The loop's Schur decomposition and the rest modes' refinement report
/// their progress (the first 30 % of a feedback analysis), so that a page
/// shows percent while the longest stage runs (it sat at 0 % there); the
/// whole analysis's fractions rise.
#[test]
fn the_loops_analysis_reports_its_progress() {
    use std::cell::RefCell;
    use std::rc::Rc;
    let listen = |body: &mut dyn FnMut()| {
        let heard = Rc::new(RefCell::new(Vec::new()));
        let sink = heard.clone();
        beam_observer::progress::with_hook(move |f| sink.borrow_mut().push(f), body);
        let heard = heard.borrow().clone();
        assert!(heard.windows(2).all(|w| w[0] < w[1]), "{heard:?}");
        heard
    };
    let json = spillover(2);
    let s = scenario(&json);
    let a = run(&json);
    let l = Loop::of(&json, &a);
    let observer = beam_observer::estimate::observer::observer(&l.plant.truncated(l.n), &s.gamma).expect("observer");
    let control = s.control.clone().expect("control");
    let heard = listen(&mut || {
        beam_observer::control::feedback::feedback(&l.plant, l.n, &observer, &control).map(|_| ()).expect("feedback");
    });
    assert!(heard.first().is_some_and(|&f| f >= 0.8) && heard.last().is_some_and(|&f| f >= 0.95), "the Schur decomposition, then the refinement: {heard:?}");
    let heard = listen(&mut || {
        analyze(&s).map(|_| ()).expect("analysis");
    });
    assert!(heard.iter().any(|&f| (0.24..=0.3).contains(&f)), "{heard:?}");
}

// Issue 18: truth at the edges of the loop (each test failed before its fix).

#[test]
fn no_mode_any_input_moves_gives_k_zero_with_every_mode_listed() {
    // l0 = l/2, the node of the bare beam's mode 2, which is mode 1 of a
    // one-mode model; a patch symmetric about that node moves it no more
    // (the CLI exited 101 inside nalgebra, wasm threw "unreachable")
    for json in [
        r#"{"beam": {"l0": 0.9375}, "modes": 1, "simulation": false, "control": {"kind": "lqr"}}"#,
        r#"{"beam": {"l0": 0.9375}, "modes": 1, "simulation": {"plant_modes": 3, "samples": 11}, "control": {"kind": "lqr"}}"#,
        r#"{"beam": {"l0": 0.9375}, "modes": 1, "actuators": [{"kind": "piezo_patch", "from": 0.5, "to": 1.375}], "simulation": false, "control": {"kind": "lqr"}}"#,
    ] {
        let a = run(json);
        let control = a.control.as_ref().expect("control");
        assert!(control.K.iter().flatten().all(|&k| k == 0.0), "{json}: K = {:?}", control.K);
        assert_eq!(control.uncontrollable_modes, vec![1], "{json}");
        assert_eq!(control.method, "none");
        // the bare beam's (EI / rho) (2 pi / l)^4: the feedback leaves it undamped
        let omega = (7.1e10 * 1.6875e-10 / 0.5985f64).sqrt() * (2.0 * std::f64::consts::PI / 1.875f64).powi(2);
        let on_axis = control.closed_loop_eigenvalues.iter().filter(|z| z[0] == 0.0 && relative(z[1].abs(), omega) < 1e-12).count();
        assert!(on_axis >= 2, "{json}: {:?}", control.closed_loop_eigenvalues);
        assert!(!control.stable);
    }
}

#[test]
fn a_mode_whose_input_coefficient_is_rounding_is_not_controlled() {
    // l0 one ulp off 2 l / 5: modes 5 and 10 are node modes; their b was
    // W(l0) = 1.2e-15, and the gain on them 116652 (the 60-digit
    // Hamiltonian's 58698 for that b, and no meaning at all in doubles)
    let json = r#"{"beam": {"l0": 0.7500000000000001}, "modes": 10, "simulation": false, "control": {"kind": "lqr", "state_weight": 575.6849882064813, "input_weight": 0.15324350883491908}}"#;
    let a = run(json);
    let nodes: Vec<usize> = a.modes.iter().filter(|m| m.kind == "node").map(|m| m.index).collect();
    assert_eq!(nodes, vec![5, 10]);
    for &j in &nodes {
        let mode = &a.modes[j - 1];
        assert_eq!((mode.b[0], mode.w_l0), (0.0, 0.0), "a node mode's kind and its b agree");
    }
    let control = a.control.as_ref().expect("control");
    assert_eq!(control.uncontrollable_modes, nodes);
    for &j in &nodes {
        assert!(control.K.iter().all(|row| row[2 * j - 2] == 0.0 && row[2 * j - 1] == 0.0), "mode {j}'s columns of K are zero");
    }
    // and a patch whose coefficient is a rounding of zero counts the same:
    // symmetric about the node of mode 2 (l/2), margin of rounding size
    let a = run(
        r#"{"beam": {"l0": 0.9375}, "modes": 2, "actuators": [{"kind": "piezo_patch", "from": 0.5, "to": 1.375}], "simulation": false, "control": {"kind": "lqr"}}"#,
    );
    let control = a.control.as_ref().expect("control");
    assert!(a.modes[0].b.iter().all(|b| b.abs() < 1e-12), "{:?}", a.modes[0].b);
    assert_eq!(control.uncontrollable_modes, vec![1]);
}

#[test]
fn no_closed_loop_eigenvalue_is_counted_twice_or_lost() {
    // a strongly coupled loop: from the open-loop pole of plant mode 2 the
    // refinement settled on mode 3's root (41.74 + 87.12i), listed twice,
    // and -0.0640 + 80.70i was lost
    for json in [
        r#"{"modes": 1, "sensors": [{"kind": "strain", "at": 1.5}], "actuators": [{"kind": "piezo_patch", "from": 0.0, "to": 1.8}], "observer": {"gamma": 1000}, "simulation": {"samples": 2, "horizon": 0.01, "plant_modes": 4}, "control": {"kind": "lqr", "state_weight": 1e4}}"#,
        r#"{"modes": 2, "sensors": [{"kind": "strain", "at": 1.5}], "actuators": [{"kind": "piezo_patch", "from": 0.0, "to": 1.8}], "observer": {"gamma": 1e4}, "simulation": {"samples": 2, "horizon": 0.01, "plant_modes": 8}, "control": {"kind": "lqr", "state_weight": 1e6}}"#,
    ] {
        let a = run(json);
        let l = Loop::of(json, &a);
        let omega = l.omega();
        let reference = eigenvalues(&l.matrix(), &[omega.clone(), omega[..l.n].to_vec()].concat());
        let control = a.control.as_ref().expect("control");
        same_spectrum(&control.closed_loop_eigenvalues, &reference, 1e-8);
        // the audit's missing eigenvalue
        if l.n == 1 {
            assert!(control.closed_loop_eigenvalues.iter().any(|z| (C64::new(z[0], z[1]) - C64::new(-0.064047, 80.7011)).norm() < 1e-4));
        }
    }
}

#[test]
fn the_loops_eigenvalues_come_in_one_documented_order() {
    // ascending |Im|, the upper of a pair first, then ascending Re
    let a = run(&spillover(2));
    let c = a.control.expect("control").closed_loop_eigenvalues;
    for w in c.windows(2) {
        let (x, y) = (w[0], w[1]);
        let before = x[1].abs() < y[1].abs() - 1e-9 * y[1].abs().max(1.0)
            || ((x[1].abs() - y[1].abs()).abs() <= 1e-9 * y[1].abs().max(1.0) && (x[1] >= 0.0 || y[1] < 0.0));
        assert!(before, "{x:?} before {y:?}");
    }
}

#[test]
fn feedback_keeps_v_of_the_error_as_it_is_without_it() {
    // a beam of 1000 m with a body on a spring of 5e-10 N/m: V(e) stays at
    // 5e-3 (the observer's gain is tiny), and the loop's propagation of
    // plant and estimate made it "grow from 5.000000e-3 to 5.000000e-3"
    // (a refusal), where without feedback it is accepted
    let base = r#""beam": {"l": 1000, "I": 3e-12, "m": 15, "kappa": 5e-10, "l0": 500}, "modes": 1, "simulation": {"horizon": 14, "samples": 11}"#;
    let without = run(&format!("{{{base}}}"));
    let with = run(&format!(r#"{{{base}, "control": {{"kind": "lqr"}}}}"#));
    let (v0, v1) = (&without.simulation.expect("simulated").lyapunov, &with.simulation.expect("simulated").lyapunov);
    for (a, b) in v0.iter().zip(v1) {
        assert!((a - b).abs() <= 1e-14 * a.abs(), "the error does not depend on K: {a} vs {b}");
    }
}

/// The loop's spectrum by its structure (src/control/structured.rs) against
/// mpmath's 60-digit eigendecomposition of the loop matrix assembled in
/// Python from the model's numbers (tests/fixtures/loop_reference.py):
/// spillover stable and unstable, damped and over-damped residual modes,
/// two sensors, a given K, the paper's slow observer (the K each was built
/// with stored beside it). Each eigenvalue
/// within 2e-15 of the largest |s| (measured: at most 5e-16, each root from
/// its own anchored equation; the dense Schur decomposition of the same
/// loops, refined, is off by up to 3e-15), and its real part of the
/// reference's sign.
#[test]
fn the_loops_spectrum_by_its_structure_matches_a_60_digit_eigendecomposition() {
    let fixture: Value = serde_json::from_str(include_str!("fixtures/loop-reference.json")).expect("fixture");
    for case in fixture["cases"].as_array().expect("cases") {
        // the reference is the loop of the K stored with it; the LQR's K
        // agrees with it to the Riccati solution's conditioning (1e-8), and
        // a change of the solver's rounding, which moves K's last bits and
        // so the loop's eigenvalues by up to 1e-13, regenerates the fixture
        let k: Vec<Vec<f64>> = serde_json::from_value(case["K"].clone()).expect("K");
        let scenario = case["scenario"].clone();
        let given = analyze_text(&scenario.to_string()).unwrap_or_else(|e| panic!("{scenario}: {e}")).control.expect("control").K;
        let size = k.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
        for (row, stored) in given.iter().zip(&k) {
            for (a, b) in row.iter().zip(stored) {
                assert!((a - b).abs() <= 1e-8 * size, "{scenario}: K {a} against the reference's {b}");
            }
        }
        let text = scenario.to_string();
        let a = analyze_text(&text).unwrap_or_else(|e| panic!("{text}: {e}"));
        let control = a.control.expect("control");
        // by structure, but for the over-damped loop: two of its real core
        // eigenvalues are moved far by the coupling (27.7 -> 8.24 and 80.8
        // -> 59.3), and from their anchors the secant may take both to one
        // root (it does since the G_R and pole sums run in lanes): the
        // set's checks catch it and the dense fallback answers, held here
        // to the same tolerance
        let over_damped = scenario["beam"]["damping"]["beta"].as_f64() == Some(4e-3);
        assert!(control.loop_method == "structure" || (over_damped && control.loop_method == "dense"), "{text}: {}", control.loop_method);
        let reference: Vec<[f64; 2]> = serde_json::from_value(case["eigenvalues"].clone()).expect("eigenvalues");
        assert_eq!(control.closed_loop_eigenvalues.len(), reference.len(), "{text}");
        let largest = reference.iter().map(|z| z[0].hypot(z[1])).fold(0.0, f64::max);
        let mut free = vec![true; reference.len()];
        for z in &control.closed_loop_eigenvalues {
            let (i, distance) = reference
                .iter()
                .enumerate()
                .filter(|(i, _)| free[*i])
                .map(|(i, r)| (i, (r[0] - z[0]).hypot(r[1] - z[1])))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .expect("a free reference value");
            assert!(distance <= 2e-15 * largest, "{text}: {z:?} is {distance:e} from {:?}", reference[i]);
            // a spillover mode's sign of Re s is the reference's
            assert_eq!(z[0] > 0.0, reference[i][0] > 0.0, "{text}: {z:?} vs {:?}", reference[i]);
            free[i] = false;
        }
    }
}

/// The loop's verdict first (`Model::analyze_with`): with spillover the
/// early analysis is the final one without its simulation (the control
/// report, the frequency response, the design aids all the same), heard
/// once and before the simulation's progress; without spillover, feedback
/// or a simulation nothing is heard early.
#[test]
fn a_loop_with_spillover_is_heard_first_without_its_simulation() {
    use std::cell::RefCell;
    use std::rc::Rc;
    let with_aids = format!(
        r#"{{"modes": 6, "actuators": {PATCH}, "observer": {{"gamma": 3e5}}, "frequency": {{"points": 40}},
            "design": {{"tuning": {{"points": 5}}, "placement": {{"points": 9}}}},
            "control": {{"kind": "lqr", "state_weight": 1e4, "input_weight": 1e-4}}, "simulation": {{"plant_modes": 40, "samples": 201, "horizon": 0.5}}}}"#
    );
    let no_simulation = r#"{"modes": 6, "control": {"kind": "lqr"}, "simulation": false}"#.to_string();
    let no_feedback = r#"{"modes": 6, "simulation": {"plant_modes": 12}}"#.to_string();
    for (json, heard) in [(with_aids, true), (spillover(6), true), (feedback(), false), (no_simulation, false), (no_feedback, false)] {
        let s = scenario(&json);
        let model = beam_observer::Model::new(&s.beam, beam_observer::Model::modes_needed(&s));
        // the order of what is heard: progress fractions and the early analysis
        let events: Rc<RefCell<Vec<Option<f64>>>> = Rc::default();
        let mut early: Vec<Analysis> = Vec::new();
        let progress_events = events.clone();
        let full = beam_observer::progress::with_hook(
            move |x| progress_events.borrow_mut().push(Some(x)),
            || {
                model.analyze_with(
                    &s,
                    Some(&mut |a| {
                        events.borrow_mut().push(None);
                        early.push(a);
                    }),
                )
            },
        )
        .expect("analysis");
        assert_eq!(early.len(), usize::from(heard), "{json}");
        let Some(first) = early.pop() else { continue };
        let order = events.borrow();
        let at = order.iter().position(Option::is_none).expect("heard");
        assert!(order[at + 1..].iter().any(|x| x.is_some_and(|x| x > 0.5)), "the simulation's progress comes after the early analysis: {json}");
        assert!(first.simulation.is_none() && full.simulation.is_some(), "{json}");
        let mut rest = full.clone();
        rest.simulation = None;
        assert_eq!(first, rest, "the early analysis is the final one without its simulation: {json}");
        assert!(first.control.as_ref().is_some_and(|c| !c.spillover_modes.is_empty() || c.closed_loop_eigenvalues.len() > 12));
    }
}

/// Issue 40, 1: the verdict judges each real part against its rounding.
/// A mode no input moves keeps its pole -d/2 +- i omega, known to full
/// relative accuracy: a damping of beta = 1e-21 (Re = -3e-18 at |s| = 80)
/// is stable, none at all leaves it on the axis, marginal. The dense
/// decomposition reports real parts within 64 eps ||M||_F of 0 as 0: its
/// rounding is stated, and what it cannot tell apart is marginal.
#[test]
fn a_real_part_on_the_axis_or_within_rounding_of_it_is_marginal() {
    for (damping, verdict) in [(r#", "damping": {"beta": 1e-21}"#, "stable"), ("", "marginal")] {
        // the shaker on the node of mode 2, no patch: no input moves mode 2
        let json = format!(
            r#"{{"beam": {{"l0": 0.9375{damping}}}, "modes": 3, "sensors": [{{"kind": "displacement", "at": 0.5}}], "control": {{"kind": "lqr"}}, "simulation": false}}"#
        );
        let control = run(&json).control.expect("control");
        assert_eq!((control.verdict, control.stable, control.rounding), (verdict, verdict == "stable", 0.0), "{json}");
    }
    let a = run(&spillover(4).replace(r#""plant_modes": 12"#, r#""plant_modes": 12, "horizon": 1, "samples": 11"#));
    let control = a.control.expect("control");
    if control.loop_method == "dense" {
        assert!(control.rounding > 0.0);
    } else {
        assert_eq!(control.rounding, 0.0);
    }
}
