//! Rayleigh damping (issue 21) against independent computations: the
//! Galerkin blocks and zeta_j from their definitions, Theorem 1's identity
//! with damping (dV/dt = -sum gamma (C e)^2 - sum d_j delta_j^2) for random
//! errors, the error spectrum against a dense eigendecomposition of A - FC
//! built here, the simulation against an adaptive Runge-Kutta integration of
//! the damped ODEs built here, the LQR against scipy's Riccati solver (a
//! fixture), the loop against a dense eigendecomposition, and refusals.

mod common;
use beam_observer::estimate::observer::observer;
use beam_observer::model::galerkin::Galerkin;
use beam_observer::report::Analysis;
use beam_observer::{Model, analyze, analyze_text};
use common::*;
use nalgebra::{Complex, DMatrix};

type C64 = Complex<f64>;

const DAMPED: &str = r#""beam": {"damping": {"alpha": 0.5, "beta": 2e-5}}"#;

fn run(json: &str) -> Analysis {
    analyze(&scenario(json)).expect("analysis")
}

fn matrix(rows: &[Vec<f64>]) -> DMatrix<f64> {
    DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j])
}

#[test]
fn each_mode_gets_its_rayleigh_damping() {
    let a = run(&format!("{{{DAMPED}, \"simulation\": false}}"));
    let galerkin = a.galerkin.as_ref().expect("dense A");
    for (j, mode) in a.modes.iter().enumerate() {
        let d = 0.5 + 2e-5 * mode.lambda;
        assert_eq!(galerkin.A[2 * j + 1][2 * j], -mode.lambda);
        assert_eq!(galerkin.A[2 * j + 1][2 * j + 1], -d);
        assert!(relative(mode.zeta, d / (2.0 * mode.omega)) < 1e-14, "zeta_{}", j + 1);
    }
    // undamped: zeta 0 and the paper's A
    let undamped = run(r#"{"simulation": false}"#);
    assert!(undamped.modes.iter().all(|m| m.zeta == 0.0));
    assert!(undamped.galerkin.expect("A").A.iter().enumerate().all(|(r, row)| r % 2 == 0 || row[r] == 0.0));
}

#[test]
fn theorem_1_holds_with_damping_with_the_dissipation_of_each_mode() {
    let text = format!(
        r#"{{{DAMPED}, "sensors": [{{"kind": "displacement"}}, {{"kind": "strain", "at": 0.6}}], "observer": {{"gamma": [3e4, 1e-2]}}, "simulation": false}}"#
    );
    let a = run(&text);
    let g = a.galerkin.as_ref().expect("dense model");
    let (am, c, f) = (matrix(&g.A), matrix(&g.C), matrix(&a.observer.F));
    let error = &am - &f * &c;
    let n = a.modes.len();
    // P = diag(lambda_j, 1): V = e^T P e / 2
    let p = DMatrix::from_fn(2 * n, 2 * n, |i, j| {
        if i != j {
            0.0
        } else if i % 2 == 0 {
            a.modes[i / 2].lambda
        } else {
            1.0
        }
    });
    let mut rng = generator::Rng::new(5);
    for _ in 0..20 {
        let e = nalgebra::DVector::from_fn(2 * n, |_, _| rng.uniform(-1.0, 1.0));
        let v_dot = (e.transpose() * &p * &error * &e)[(0, 0)];
        let ce = &c * &e;
        let expected: f64 = -(0..2).map(|s| a.observer.gamma[s] * ce[s] * ce[s]).sum::<f64>()
            - (0..n).map(|j| (0.5 + 2e-5 * a.modes[j].lambda) * e[2 * j + 1] * e[2 * j + 1]).sum::<f64>();
        assert!((v_dot - expected).abs() <= 1e-9 * expected.abs(), "dV/dt {v_dot} vs {expected}");
    }
}

#[test]
fn the_damped_error_spectrum_is_that_of_a_minus_fc() {
    for text in [
        format!(r#"{{{DAMPED}, "simulation": false}}"#),
        format!(r#"{{{DAMPED}, "observer": {{"gamma": 3e5}}, "modes": 10, "simulation": false}}"#),
        r#"{"beam": {"damping": {"alpha": 3000}}, "modes": 3, "simulation": false}"#.to_string(),
        r#"{"beam": {"damping": {"beta": 1e-3}}, "modes": 8, "simulation": false}"#.to_string(),
    ] {
        let a = run(&text);
        let g = a.galerkin.as_ref().expect("dense model");
        let n = a.modes.len();
        // balanced, (omega_j q_j, p_j), so that the dense solver is accurate
        let d: Vec<f64> = a.modes.iter().flat_map(|m| [m.omega, 1.0]).collect();
        let error = matrix(&g.A) - matrix(&a.observer.F) * matrix(&g.C);
        let balanced = DMatrix::from_fn(2 * n, 2 * n, |i, j| d[i] * error[(i, j)] / d[j]);
        let reference: Vec<C64> = balanced.complex_eigenvalues().iter().copied().collect();
        let scale = reference.iter().map(|z| z.norm()).fold(0.0, f64::max);
        let mut free = vec![true; reference.len()];
        for z in &a.observer.error_eigenvalues {
            let z = C64::new(z[0], z[1]);
            let (i, distance) =
                (0..reference.len()).filter(|&i| free[i]).map(|i| (i, (reference[i] - z).norm())).min_by(|x, y| x.1.total_cmp(&y.1)).expect("a twin");
            assert!(distance <= 1e-11 * scale, "{text}: {z} is {distance:e} from {}", reference[i]);
            free[i] = false;
            assert!(z.re < 0.0, "damped: every error eigenvalue decays");
        }
    }
}

/// The damped plant and observer as one linear ODE built here from A, B, C,
/// F (with -d_j in each p row), driven by F = sin 4t.
fn damped_loop(json: &str) -> (Vec<Vec<f64>>, Vec<f64>, usize, usize) {
    let s = scenario(json);
    let sim = s.simulation.clone().expect("simulation");
    let (plant_modes, n) = (sim.plant_modes, s.modes);
    let model = Model::new(&s.beam, plant_modes);
    let plant = Galerkin::new(&model.modes, s.beam.l0, &s.sensors, &s.actuators).damped(&s.beam.damping);
    let o = observer(&plant.truncated(n), &s.gamma).expect("observer");
    let (np, no) = (2 * plant_modes, 2 * n);
    let dim = np + no + 2;
    let mut m = vec![vec![0.0; dim]; dim];
    let d = |j: usize| s.beam.damping.alpha + s.beam.damping.beta * plant.lambda[j];
    for j in 0..plant_modes {
        m[2 * j][2 * j + 1] = 1.0;
        m[2 * j + 1][2 * j] = -plant.lambda[j];
        m[2 * j + 1][2 * j + 1] = -d(j);
        m[2 * j + 1][np + no] = plant.b[(j, 0)];
    }
    for j in 0..n {
        let r = np + 2 * j;
        m[r][r + 1] = 1.0;
        m[r + 1][r] = -plant.lambda[j];
        m[r + 1][r + 1] = -d(j);
        m[r + 1][np + no] = plant.b[(j, 0)];
        for sensor in 0..s.sensors.len() {
            let f = o.f[(j, sensor)];
            for k in 0..n {
                m[r][np + 2 * k] -= f * plant.c[(k, sensor)];
            }
            for k in 0..plant_modes {
                m[r][2 * k] += f * plant.c[(k, sensor)];
            }
        }
    }
    m[np + no][np + no + 1] = 4.0;
    m[np + no + 1][np + no] = -4.0;
    let mut x0 = vec![0.1; np];
    x0.extend(vec![0.0; no]);
    x0.extend([0.0, 1.0]);
    (m, x0, plant_modes, n)
}

#[test]
fn the_damped_simulation_agrees_with_runge_kutta() {
    for extra in [r#""simulation": {"horizon": 2, "samples": 201}"#, r#""simulation": {"horizon": 2, "samples": 201, "plant_modes": 9}"#] {
        let json = format!(r#"{{{DAMPED}, "modes": 4, "observer": {{"gamma": 3e4}}, {extra}}}"#);
        let a = run(&json);
        let s = a.simulation.as_ref().expect("simulated");
        let (m, x0, plant_modes, n) = damped_loop(&json);
        let reference = dopri(&m, &x0, &s.t, 1e-13);
        let scale = reference.iter().flatten().fold(0.0f64, |a, v| a.max(v.abs()));
        for (k, x) in reference.iter().enumerate().step_by(20) {
            for j in 0..plant_modes {
                assert!((s.q[j][k] - x[2 * j]).abs() <= 1e-8 * scale, "{json}: q_{} at t = {}", j + 1, s.t[k]);
            }
            for j in 0..n {
                assert!((s.q_hat[j][k] - x[2 * plant_modes + 2 * j]).abs() <= 1e-8 * scale, "{json}: q_hat_{} at t = {}", j + 1, s.t[k]);
            }
        }
        if plant_modes == n {
            assert!(s.lyapunov.windows(2).all(|w| w[1] <= w[0] * (1.0 + 1e-12)), "V(e) never grows");
        }
    }
}

#[test]
fn the_damped_lqr_agrees_with_scipys_riccati_solver_and_the_loop_with_a_dense_one() {
    let fixture: serde_json::Value = serde_json::from_str(include_str!("fixtures/lqr-reference.json")).expect("fixture");
    let damped: Vec<_> = fixture["cases"].as_array().expect("cases").iter().filter(|c| c["scenario"]["beam"]["damping"].is_object()).collect();
    assert!(!damped.is_empty(), "the fixture has a damped case");
    for case in damped {
        let mut scenario = case["scenario"].clone();
        scenario["simulation"] = serde_json::Value::Bool(false);
        let a = analyze_text(&scenario.to_string()).expect("analysis");
        let control = a.control.as_ref().expect("control");
        let want: Vec<Vec<f64>> = serde_json::from_value(case["K"].clone()).expect("K");
        let error = (matrix(&control.K) - matrix(&want)).norm() / matrix(&want).norm();
        assert!(error < 1e-8, "K differs by {error:e}");
    }
    // the loop with spillover, damped, against its dense eigenvalues
    let json = format!(
        r#"{{{DAMPED}, "modes": 3, "actuators": [{{"kind": "piezo_patch", "from": 0.2, "to": 0.9}}], "observer": {{"gamma": 3e5}}, "control": {{"kind": "lqr", "state_weight": 1e4, "input_weight": 1e-4}}, "simulation": {{"samples": 11, "plant_modes": 10}}}}"#
    );
    let outcome = analyze_text(&json);
    invariants::check(&json, &outcome).expect("the loop's eigenvalues have their dense twins");
    assert!(outcome.expect("analysis").control.expect("control").stable);
}

#[test]
fn negative_damping_is_refused_by_name() {
    for (json, field) in [
        (r#"{"beam": {"damping": {"alpha": -1}}}"#, "beam.damping.alpha"),
        (r#"{"beam": {"damping": {"beta": -1e-9}}}"#, "beam.damping.beta"),
        (r#"{"beam": {"damping": {"gamma": 1}}}"#, "beam.damping.gamma"),
        (r#"{"beam": {"damping": 0.1}}"#, "beam.damping"),
    ] {
        let e = analyze_text(json).expect_err(json);
        assert_eq!(e.field, field, "{json}: {e}");
    }
}
