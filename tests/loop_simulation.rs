//! The feedback loop with spillover simulated by its eigenvectors (issue
//! 23), against the dense matrix exponential of the loop built here from
//! A, B, C, F and K (nalgebra's Pade exponential, in balanced coordinates)
//! on generated loops (fixed seed): damped and undamped, sines and steps
//! switching on between samples, one to three sensors and inputs, stable
//! and destabilised by spillover; and at scale (plant 400) against the
//! adaptive Dormand-Prince integration.

mod common;
use beam_observer::analyze;
use beam_observer::report::Analysis;
use common::generator::Rng;
use common::loops::Loop;
use common::*;
use nalgebra::{DMatrix, DVector};

/// The loop's ODE in balanced coordinates, [z (plant); z_hat; exosystem of
/// the force], as the paper writes it (common::loops): z' = A z + B
/// (u_ext - K z_hat), z_hat' = A_N z_hat + B_N (u_ext - K z_hat) + F
/// (C z - C_N z_hat). The force's exosystem: two states (sin, cos) of a sine, one of a
/// step.
struct Ode {
    m: DMatrix<f64>,
    scale: Vec<f64>,
    plant_modes: usize,
    n: usize,
}

fn ode(json: &str, a: &Analysis, force: &serde_json::Value) -> Ode {
    let l = Loop::of(json, a);
    let (total, n) = (l.plant.modes(), l.n);
    let sine = force["kind"] == "sine";
    let m = l.forced(sine.then(|| force["omega"].as_f64().expect("omega")));
    let (d, exo) = (m.nrows(), if sine { 2 } else { 1 });
    let omega = l.omega();
    let mut scale: Vec<f64> = (0..total).flat_map(|j| [omega[j], 1.0]).collect();
    scale.extend((0..n).flat_map(|j| [omega[j], 1.0]));
    scale.extend(vec![1.0; exo]);
    let balanced = DMatrix::from_fn(d, d, |i, j| m[(i, j)] * scale[i] / scale[j]);
    Ode { m: balanced, scale, plant_modes: total, n }
}

/// The loop's state at t (balanced), by the dense exponential, the step's
/// state switched on at its onset.
fn exact(o: &Ode, x0: &DVector<f64>, t: f64, force: &serde_json::Value) -> DVector<f64> {
    if force["kind"] == "step" {
        let at = force["at"].as_f64().expect("at");
        let amplitude = force["amplitude"].as_f64().expect("amplitude");
        if at > 0.0 && t >= at {
            let mut x = (&o.m * at).exp() * x0;
            let last = x.len() - 1;
            x[last] = amplitude;
            return (&o.m * (t - at)).exp() * x;
        }
    }
    (&o.m * t).exp() * x0
}

#[test]
fn the_loop_by_its_eigenvectors_is_the_dense_exponential() {
    let mut rng = Rng::new(20261215);
    let (mut by_eigenvectors, mut refused) = (0, 0);
    let cases = 150;
    for case in 0..cases {
        let n = 1 + rng.int(0, 3);
        let plant = n + 1 + rng.int(0, 9);
        let sensors: Vec<String> = (0..1 + rng.int(0, 2))
            .map(|i| if i == 0 { r#"{"kind": "displacement"}"#.to_string() } else { format!(r#"{{"kind": "strain", "at": {}}}"#, 0.1 + 1.6 * rng.unit()) })
            .collect();
        let from = 0.05 + 1.2 * rng.unit();
        let actuators =
            if rng.unit() < 0.7 { format!(r#"[{{"kind": "piezo_patch", "from": {from}, "to": {}}}]"#, from + 0.1 + 0.5 * rng.unit()) } else { "[]".into() };
        let torques = if actuators == "[]" { "[]" } else { r#"[{"kind": "zero"}]"# };
        let damping =
            if rng.unit() < 0.4 { format!(r#", "damping": {{"alpha": {}, "beta": {}}}"#, rng.log(1e-3, 0.5), rng.log(1e-7, 1e-4)) } else { String::new() };
        let horizon = 0.5 + 2.5 * rng.unit();
        let force = if rng.unit() < 0.6 {
            serde_json::json!({"kind": "sine", "amplitude": rng.log(0.1, 3.0), "omega": rng.log(1.0, 60.0), "phase": 6.0 * rng.unit()})
        } else {
            serde_json::json!({"kind": "step", "amplitude": rng.log(0.1, 3.0), "at": if rng.unit() < 0.3 { 0.0 } else { horizon * rng.unit() }})
        };
        let json = format!(
            r#"{{"beam": {{"l0": {l0}{damping}}}, "modes": {n}, "sensors": [{sensors}], "actuators": {actuators},
                "observer": {{"gamma": {gamma}}}, "input": {{"force": {force}, "torques": {torques}}},
                "initial": {{"q": {q}, "p": {p}, "q_hat": 0, "p_hat": 0}},
                "control": {{"kind": "lqr", "state_weight": {qw}, "input_weight": {rw}}},
                "simulation": {{"horizon": {horizon}, "samples": 101, "plant_modes": {plant}}}}}"#,
            l0 = 0.3 + 1.3 * rng.unit(),
            sensors = sensors.join(", "),
            gamma = rng.log(1.0, 1e4),
            q = 0.2 * rng.unit() - 0.1,
            p = 0.2 * rng.unit() - 0.1,
            qw = rng.log(1.0, 1e4),
            rw = rng.log(1e-4, 1.0),
        );
        let a = match analyze(&scenario(&json)) {
            Ok(a) => a,
            // a loop destabilised beyond double precision over the horizon
            Err(e) if e.field == "control" && e.message.contains("beyond double precision") => {
                refused += 1;
                continue;
            }
            Err(e) => panic!("case {case}: {json}: {e}"),
        };
        let sim = a.simulation.as_ref().expect("simulation");
        let series = sim.control.as_ref().expect("series");
        if series.propagation == "eigenvectors" {
            by_eigenvectors += 1;
        }
        let o = ode(&json, &a, &force);
        let s = scenario(&json);
        let mut x0 = DVector::zeros(o.m.nrows());
        for j in 0..o.plant_modes {
            x0[2 * j] = s.initial.q.value(j) * o.scale[2 * j];
            x0[2 * j + 1] = s.initial.p.value(j);
        }
        let last = x0.len() - 1;
        match force["kind"].as_str() {
            Some("sine") => {
                let (amplitude, phase) = (force["amplitude"].as_f64().unwrap(), force["phase"].as_f64().unwrap());
                x0[last - 1] = amplitude * phase.sin();
                x0[last] = amplitude * phase.cos();
            }
            _ => {
                if force["at"].as_f64().unwrap() <= 0.0 {
                    x0[last] = force["amplitude"].as_f64().unwrap();
                }
            }
        }
        let times: Vec<usize> = vec![1, 7, 33, 50, 77, 100];
        let states: Vec<DVector<f64>> = times.iter().map(|&k| exact(&o, &x0, sim.t[k], &force)).collect();
        let size = states.iter().map(|x| x.rows(0, 2 * o.plant_modes + 2 * o.n).amax()).fold(0.0, f64::max);
        for (x, &k) in states.iter().zip(&times) {
            for j in 0..o.plant_modes {
                let (q, p) = (sim.q[j][k] * o.scale[2 * j], sim.p[j][k]);
                assert!(
                    (q - x[2 * j]).abs() <= 1e-8 * size,
                    "case {case} ({}), q_{} at t = {}: {q} vs {}\n{json}",
                    series.propagation,
                    j + 1,
                    sim.t[k],
                    x[2 * j]
                );
                assert!(
                    (p - x[2 * j + 1]).abs() <= 1e-8 * size,
                    "case {case} ({}), p_{} at t = {}: {p} vs {}\n{json}",
                    series.propagation,
                    j + 1,
                    sim.t[k],
                    x[2 * j + 1]
                );
            }
            let np = 2 * o.plant_modes;
            for j in 0..o.n {
                let q_hat = sim.q_hat[j][k] * o.scale[2 * j];
                assert!((q_hat - x[np + 2 * j]).abs() <= 1e-8 * size, "case {case}, q_hat_{} at t = {}: {q_hat} vs {}\n{json}", j + 1, sim.t[k], x[np + 2 * j]);
                assert!((sim.p_hat[j][k] - x[np + 2 * j + 1]).abs() <= 1e-8 * size, "case {case}, p_hat_{}", j + 1);
            }
        }
    }
    // the eigenvectors carry nearly all of them; the rest the exponential
    assert!(refused <= cases / 5, "{refused} of {cases} refused");
    assert!(by_eigenvectors >= (cases - refused) * 3 / 4, "{by_eigenvectors} of {} by eigenvectors", cases - refused);
}

/// The paper's gain (gamma 3e5) with a plant of 20 modes, high modes at
/// 5e3 rad/s: the eigenvectors' simulation against the adaptive
/// Dormand-Prince integration of the loop's ODE (and so is the dense
/// exponential, to show what the integration itself holds).
#[test]
fn the_loop_by_its_eigenvectors_agrees_with_runge_kutta() {
    let force = serde_json::json!({"kind": "sine", "amplitude": 1.0, "omega": 4.0, "phase": 0.0});
    let json = r#"{"modes": 4, "actuators": [{"kind": "piezo_patch", "from": 0.2, "to": 0.9}], "input": {"torques": [{"kind": "zero"}]}, "observer": {"gamma": 3e5}, "control": {"kind": "lqr", "state_weight": 1e4, "input_weight": 1e-4}, "simulation": {"plant_modes": 20, "horizon": 0.5, "samples": 101}}"#;
    let a = analyze(&scenario(json)).expect("analysis");
    let sim = a.simulation.as_ref().expect("simulation");
    assert_eq!(sim.control.as_ref().expect("series").propagation, "eigenvectors");
    let o = ode(json, &a, &force);
    let mut x0 = DVector::zeros(o.m.nrows());
    for j in 0..o.plant_modes {
        x0[2 * j] = 0.1 * o.scale[2 * j];
        x0[2 * j + 1] = 0.1;
    }
    let last = x0.len() - 1;
    x0[last] = 1.0;
    let samples = [25usize, 50, 100];
    let times: Vec<f64> = samples.iter().map(|&k| sim.t[k]).collect();
    let rows: Vec<Vec<f64>> = (0..o.m.nrows()).map(|i| o.m.row(i).iter().copied().collect()).collect();
    let rk = dopri(&rows, x0.as_slice(), &times, 1e-14);
    for (x, &k) in rk.iter().zip(&samples) {
        let size = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for j in 0..o.plant_modes {
            let (q, p) = (sim.q[j][k] * o.scale[2 * j], sim.p[j][k]);
            assert!((q - x[2 * j]).abs() <= 1e-8 * size && (p - x[2 * j + 1]).abs() <= 1e-8 * size, "mode {} at t = {}", j + 1, sim.t[k]);
        }
        let np = 2 * o.plant_modes;
        for j in 0..o.n {
            assert!((sim.q_hat[j][k] * o.scale[2 * j] - x[np + 2 * j]).abs() <= 1e-8 * size, "q_hat_{}", j + 1);
        }
    }
}
