//! The exact propagation of plant and observer (issue 3) against an
//! independent adaptive Runge-Kutta integration of the same ODEs, sample
//! spacing independence, Theorem 1 over a long horizon, conservation laws.

mod common;
use beam_observer::estimate::observer::observer;
use beam_observer::model::galerkin::Galerkin;
use beam_observer::report::Analysis;
use beam_observer::{Model, analyze};
use common::*;

fn run(json: &str) -> Analysis {
    analyze(&scenario(json)).expect("analysis")
}

/// The full closed loop [z (plant modes); zbar (observer modes); s (exosystem
/// of F = a sin(w t))] as one linear ODE, built here from A, B, C, F:
/// z' = A z + B0 s_1, zbar' = (A - FC) zbar + B0 s_1 + F C_plant z.
fn closed_loop(json: &str, amplitude: f64, omega: f64) -> (Vec<Vec<f64>>, Vec<f64>, usize, usize) {
    let s = scenario(json);
    let sim = s.simulation.clone().expect("simulation");
    let plant_modes = sim.plant_modes;
    let n = s.modes;
    let model = Model::new(&s.beam, plant_modes);
    let plant = Galerkin::new(&model.modes, s.beam.l0, &s.sensors, &s.actuators);
    let observed = plant.truncated(n);
    let o = observer(&observed, &s.gamma).expect("observer");
    let (np, no) = (2 * plant_modes, 2 * n);
    let dim = np + no + 2;
    let mut m = vec![vec![0.0; dim]; dim];
    for j in 0..plant_modes {
        m[2 * j][2 * j + 1] = 1.0;
        m[2 * j + 1][2 * j] = -plant.lambda[j];
        m[2 * j + 1][np + no] = plant.b[(j, 0)];
    }
    for j in 0..n {
        let r = np + 2 * j;
        m[r][r + 1] = 1.0;
        m[r + 1][r] = -plant.lambda[j];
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
    m[np + no][np + no + 1] = omega;
    m[np + no + 1][np + no] = -omega;
    let mut x0 = vec![0.1; np];
    x0.extend(vec![0.0; no]);
    x0.extend([0.0, amplitude]);
    (m, x0, plant_modes, n)
}

/// `amplitude` is the scenario's force amplitude at omega = 4 (0 for a zero
/// force).
fn compare_with_runge_kutta(json: &str, amplitude: f64, tolerance: f64) {
    let a = run(json);
    let sim = a.simulation.as_ref().expect("simulation");
    let (m, x0, plant_modes, n) = closed_loop(json, amplitude, 4.0);
    let times: Vec<f64> = sim.t.iter().copied().step_by(10).collect();
    let reference = dopri(&m, &x0, &times, 1e-13);
    let kappa = 2630.0;
    let mass = 0.045;
    for (i, x) in reference.iter().enumerate() {
        let k = 10 * i;
        let mut norm2 = 0.0;
        for j in 0..n {
            let dq = x[2 * j] - x[2 * plant_modes + 2 * j];
            let dp = x[2 * j + 1] - x[2 * plant_modes + 2 * j + 1];
            norm2 += 0.5 * kappa * dq * dq + 0.5 * mass * dp * dp;
            assert!((sim.q_hat[j][k] - x[2 * plant_modes + 2 * j]).abs() < 1e-8 * (1.0 + x[2 * plant_modes + 2 * j].abs()));
        }
        for j in 0..plant_modes {
            assert!((sim.q[j][k] - x[2 * j]).abs() < 1e-9, "plant q_{} at t = {}", j + 1, sim.t[k]);
        }
        assert!(relative(sim.error_norm2[k], norm2) < tolerance, "t = {}: {} vs {}", sim.t[k], sim.error_norm2[k], norm2);
    }
}

#[test]
fn paper_preset_agrees_with_runge_kutta() {
    compare_with_runge_kutta("{}", 1.0, 1e-8);
}

#[test]
fn spillover_agrees_with_runge_kutta() {
    compare_with_runge_kutta(r#"{"simulation": {"plant_modes": 12, "horizon": 5, "samples": 501}}"#, 1.0, 1e-8);
    // no input: no exosystem states beside the known rest modes
    compare_with_runge_kutta(r#"{"simulation": {"plant_modes": 12, "horizon": 5, "samples": 501}, "input": {"force": {"kind": "zero"}}}"#, 0.0, 1e-8);
}

#[test]
fn the_error_does_not_depend_on_the_sample_spacing() {
    let coarse = run(r#"{"simulation": {"samples": 201}}"#);
    let fine = run(r#"{"simulation": {"samples": 20001}}"#);
    let (c, f) = (coarse.simulation.expect("sim"), fine.simulation.expect("sim"));
    for k in 0..201 {
        assert!((c.t[k] - f.t[100 * k]).abs() < 1e-12);
        assert!(relative(c.error_norm2[k], f.error_norm2[100 * k]) < 1e-10, "t = {}", c.t[k]);
        assert!(relative(c.q_hat[3][k] - f.q_hat[3][100 * k] + 1.0, 1.0) < 1e-10);
    }
}

#[test]
fn theorem_1_v_never_increases_over_200_s() {
    for json in [
        r#"{"simulation": {"horizon": 200, "samples": 20001}}"#,
        r#"{"modes": 20, "simulation": {"horizon": 200, "samples": 4001},
            "sensors": [{"kind": "displacement"}, {"kind": "strain", "at": 0.6}], "observer": {"gamma": [300, 1e-3]}}"#,
    ] {
        let a = run(json);
        let v = &a.simulation.expect("sim").lyapunov;
        for k in 1..v.len() {
            assert!(v[k] <= v[k - 1] * (1.0 + 1e-12), "V rose at sample {k}: {} -> {}", v[k - 1], v[k]);
        }
        assert!(v[v.len() - 1] < v[0]);
    }
}

#[test]
fn the_error_is_the_same_for_every_input() {
    let base = run(r#"{"input": {"force": {"kind": "zero"}}}"#).simulation.expect("sim");
    for input in [
        r#"{"force": {"kind": "sine", "amplitude": 5, "omega": 27.697, "phase": 0.3}}"#,
        r#"{"force": {"kind": "step", "amplitude": 2, "at": 3.3}}"#,
        r#"{"force": {"kind": "sine", "amplitude": 1, "omega": 4}, "torques": [{"kind": "step", "amplitude": 0.01, "at": 0}]}"#,
    ] {
        let json = format!(r#"{{"actuators": [{{"kind": "piezo_patch", "from": 0.3, "to": 0.5}}], "input": {input}}}"#);
        let other = run(&json).simulation.expect("sim");
        for k in 0..base.t.len() {
            assert!(relative(other.error_norm2[k], base.error_norm2[k]) < 1e-12);
        }
        // while the plant does feel the input
        assert!((other.q[0][1000] - base.q[0][1000]).abs() > 1e-6);
    }
}

#[test]
fn without_input_the_plant_energy_is_conserved() {
    let a = run(r#"{"modes": 10, "input": {"force": {"kind": "zero"}}, "simulation": {"horizon": 100, "samples": 1001}}"#);
    let sim = a.simulation.expect("sim");
    for j in 0..10 {
        let energy = |k: usize| sim.p[j][k].powi(2) + a.eigenvalues[j] * sim.q[j][k].powi(2);
        for k in 0..sim.t.len() {
            assert!(relative(energy(k), energy(0)) < 1e-12, "mode {j} t = {}: {}", sim.t[k], relative(energy(k), energy(0)));
        }
    }
}

#[test]
fn unseen_modes_keep_their_error_energy() {
    let a = run(r#"{"beam": {"l0": 0.9375}, "modes": 8, "simulation": {"horizon": 200, "samples": 2001}}"#);
    let sim = a.simulation.expect("sim");
    let unseen = &a.observability.unobservable_modes;
    assert_eq!(unseen.len(), 4);
    for &index in unseen {
        let j = index - 1;
        let energy = |k: usize| {
            let dq = sim.q[j][k] - sim.q_hat[j][k];
            let dp = sim.p[j][k] - sim.p_hat[j][k];
            dp * dp + a.eigenvalues[j] * dq * dq
        };
        for k in 0..sim.t.len() {
            assert!(relative(energy(k), energy(0)) < 1e-10, "mode {index} at t = {}", sim.t[k]);
        }
    }
}

#[test]
fn resonant_forcing_grows_linearly_as_the_closed_form_says() {
    // q'' + lambda q = b sin(omega_1 t) from rest: q = b (sin wt - wt cos wt) / (2 w^2)
    let w = PAPER_EIGENVALUES[0].sqrt();
    let json = format!(
        r#"{{"modes": 1, "initial": {{"q": 0, "p": 0}}, "input": {{"force": {{"kind": "sine", "amplitude": 1, "omega": {w}}}}},
             "simulation": {{"horizon": 10, "samples": 101}}}}"#
    );
    let a = run(&json);
    let sim = a.simulation.expect("sim");
    let lambda = a.eigenvalues[0];
    let omega = lambda.sqrt();
    let b = a.modes[0].b[0];
    for (k, &t) in sim.t.iter().enumerate() {
        // the input's omega differs from sqrt(lambda) by rounding only
        let exact = b * ((omega * t).sin() - omega * t * (omega * t).cos()) / (2.0 * omega * omega);
        assert!((sim.q[0][k] - exact).abs() < 1e-9 * (1.0 + t), "t = {t}: {} vs {exact}", sim.q[0][k]);
    }
}

#[test]
fn deflection_field_matches_the_modal_sum() {
    let a = run(
        r#"{"simulation": {"samples": 11, "horizon": 1, "field": {"points": 5, "every": 5}}, "initial": {"q_hat": [0, 0.02, 0, 0, 0, 0.01]}, "output": {"shapes": 5}}"#,
    );
    let sim = a.simulation.expect("sim");
    let field = sim.field.expect("field");
    assert_eq!(field.t, vec![0.0, 0.5, 1.0]);
    assert_eq!(field.x.len(), 5);
    // w(x_i, t) = sum_j q_j(t) W_j(x_i), the shapes sampled on the same grid
    let shapes = a.shapes.expect("shapes");
    for (f, k) in [0, 5, 10].into_iter().enumerate() {
        for i in 0..5 {
            let w: f64 = (0..6).map(|j| sim.q[j][k] * shapes.w[j][i]).sum();
            let w_hat: f64 = (0..6).map(|j| sim.q_hat[j][k] * shapes.w[j][i]).sum();
            assert!((field.w[f][i] - w).abs() < 1e-14 && (field.w_hat[f][i] - w_hat).abs() < 1e-14, "frame {f}, x_{i}");
        }
    }
    // the hinged ends do not move
    for frame in field.w.iter().chain(&field.w_hat) {
        assert!(frame[0].abs() < 1e-12 && frame[4].abs() < 1e-12);
    }
    // at t = 0 the estimate is its initial state: zero but for modes 2 and 6
    let w_hat0: Vec<f64> = (0..5).map(|i| 0.02 * shapes.w[1][i] + 0.01 * shapes.w[5][i]).collect();
    assert!(field.w_hat[0].iter().zip(&w_hat0).all(|(a, b)| (a - b).abs() < 1e-15));
}

#[test]
fn the_wasm_block_product_is_the_matrix_product() {
    // the tiled kernel that wasm builds use for a block of samples (and
    // every build for the deflection field), checked against nalgebra's
    // product for shapes with and without a row remainder, an odd number
    // of columns, and rectangular factors
    for (rows, inner, w) in [(12, 12, 32), (13, 13, 7), (3, 3, 5), (8, 8, 1), (81, 6, 334), (5, 30, 3), (1, 4, 2)] {
        let phi = nalgebra::DMatrix::from_fn(rows, inner, |i, j| ((i * 7 + j * 3) % 11) as f64 - 5.0 + 0.1 * i as f64);
        let x = nalgebra::DMatrix::from_fn(inner, w, |i, j| ((i * 5 + j * 13) % 17) as f64 * 0.25 - 2.0);
        let mut y = vec![f64::NAN; rows * w];
        beam_observer::numeric::kernel::block_product(phi.as_slice(), rows, x.as_slice(), &mut y);
        let expected = &phi * &x;
        for (got, want) in y.iter().zip(expected.as_slice()) {
            assert!((got - want).abs() <= 1e-12 * want.abs().max(1.0), "{rows} x {inner} times {inner} x {w}: {got} vs {want}");
        }
    }
}
