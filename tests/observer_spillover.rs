//! Theorem 1's observer against a plant with modes beyond its N, without
//! feedback (issue 23: the error read off the loop's eigenvectors at K = 0,
//! plants up to 2000 modes), against the error's closed form built here:
//! with no input the plant's modes move freely, q_j(s) = sum over its two
//! poles mu of c_mu e^(mu s), and the error e' = A_e e - F C_R q_R(s)
//! (model coordinates, A_e = A_N - F C_N) is
//!
//!   e(t) = e^(A_e t) (e(0) - sum X_mu) + sum X_mu e^(mu t),
//!   X_mu = (mu I - A_e)^-1 (-F c_j) c_mu,
//!
//! one small solve per residual pole: exact at any plant size. On generated
//! plants (fixed seed: damped and undamped, one to three sensors, small
//! and large gains) and on plants of 1000 and 2000 modes.

mod common;
use beam_observer::analyze;
use common::generator::Rng;
use common::loops::Loop;
use common::*;
use nalgebra::{Complex, DMatrix, DVector};

type C64 = Complex<f64>;

/// The error (Delta_1, delta_1, ...) of the scenario's observer at the
/// times `t`, by the closed form above.
fn error_closed_form(json: &str, t: &[f64]) -> Vec<DVector<f64>> {
    let s = scenario(json);
    let a = analyze(&s).expect("analysis");
    let l = Loop::of(json, &a);
    let (total, n) = (l.plant.modes(), l.n);
    let (an, _, cn) = l.abc(n);
    // F (2N x sensors, the report's) injects y - y_hat into the observer
    let f = &l.f;
    let ae = &an - f * &cn;
    let aec = ae.map(|v| C64::new(v, 0.0));
    let e0 = DVector::from_fn(2 * n, |r, _| {
        if r % 2 == 0 { s.initial.q.value(r / 2) - s.initial.q_hat.value(r / 2) } else { s.initial.p.value(r / 2) - s.initial.p_hat.value(r / 2) }
    });
    // the particular parts: one per residual pole
    let mut parts: Vec<(C64, DVector<C64>)> = Vec::new();
    for j in n..total {
        let (lambda, d) = (l.plant.lambda[j], l.plant.damping[j]);
        let root = C64::new(d * d - 4.0 * lambda, 0.0).sqrt();
        let (up, down) = ((-d + root) / 2.0, (-d - root) / 2.0);
        let (q0, p0) = (C64::new(s.initial.q.value(j), 0.0), C64::new(s.initial.p.value(j), 0.0));
        let drive = -(f * DVector::from_fn(l.plant.sensors(), |k, _| l.plant.c[(j, k)])).map(|v| C64::new(v, 0.0));
        for (mu, c) in [(up, (p0 - down * q0) / (up - down)), (down, (up * q0 - p0) / (up - down))] {
            let shifted = DMatrix::<C64>::identity(2 * n, 2 * n) * mu - &aec;
            let x = shifted.lu().solve(&(&drive * c)).expect("mu is not an error eigenvalue");
            parts.push((mu, x));
        }
    }
    let start: DVector<C64> = parts.iter().fold(e0.map(|v| C64::new(v, 0.0)), |acc, (_, x)| acc - x);
    t.iter()
        .map(|&t| {
            let mut e = (&aec * C64::new(t, 0.0)).exp() * &start;
            for (mu, x) in &parts {
                e += x * (mu * t).exp();
            }
            e.map(|z| z.re)
        })
        .collect()
}

/// The simulated error against the closed form at every tenth sample, to
/// 1e-8 of its size; None where the scenario was refused.
fn check(json: &str, label: &str) -> Option<()> {
    let a = match analyze(&scenario(json)) {
        Ok(a) => a,
        Err(e) if e.field == "simulation.plant_modes" => return None,
        Err(e) => panic!("{label}: {json}: {e}"),
    };
    let sim = a.simulation.as_ref().expect("simulation");
    let ks: Vec<usize> = (0..sim.t.len()).step_by(10).collect();
    let times: Vec<f64> = ks.iter().map(|&k| sim.t[k]).collect();
    let exact = error_closed_form(json, &times);
    let n = sim.q_hat.len();
    // in balanced coordinates (omega_i Delta_i, delta_i), as the simulation holds the error
    let omega: Vec<f64> = a.modes[..n].iter().map(|m| m.omega).collect();
    let size = exact.iter().map(|e| (0..n).map(|i| (omega[i] * e[2 * i]).abs().max(e[2 * i + 1].abs())).fold(0.0, f64::max)).fold(0.0, f64::max);
    for (e, &k) in exact.iter().zip(&ks) {
        for i in 0..n {
            let (delta, small_delta) = (sim.q[i][k] - sim.q_hat[i][k], sim.p[i][k] - sim.p_hat[i][k]);
            assert!(omega[i] * (delta - e[2 * i]).abs() <= 1e-8 * size, "{label}: Delta_{} at t = {}: {delta} vs {}\n{json}", i + 1, sim.t[k], e[2 * i]);
            assert!(
                (small_delta - e[2 * i + 1]).abs() <= 1e-8 * size,
                "{label}: delta_{} at t = {}: {small_delta} vs {}\n{json}",
                i + 1,
                sim.t[k],
                e[2 * i + 1]
            );
        }
    }
    Some(())
}

#[test]
fn the_error_with_spillover_is_its_closed_form() {
    let mut rng = Rng::new(1215);
    let cases = 80;
    let mut refused = 0;
    for case in 0..cases {
        let n = 1 + rng.int(0, 3);
        let plant = n + 1 + rng.int(0, 11);
        let sensors: Vec<String> = (0..1 + rng.int(0, 2))
            .map(|i| if i == 0 { r#"{"kind": "displacement"}"#.to_string() } else { format!(r#"{{"kind": "strain", "at": {}}}"#, 0.1 + 1.6 * rng.unit()) })
            .collect();
        let damping =
            if rng.unit() < 0.4 { format!(r#", "damping": {{"alpha": {}, "beta": {}}}"#, rng.log(1e-3, 0.5), rng.log(1e-7, 1e-4)) } else { String::new() };
        let json = format!(
            r#"{{"beam": {{"l0": {l0}{damping}}}, "modes": {n}, "sensors": [{sensors}], "actuators": [],
                "observer": {{"gamma": {gamma}}}, "input": {{"force": {{"kind": "zero"}}, "torques": []}},
                "initial": {{"q": {q}, "p": {p}, "q_hat": 0, "p_hat": 0}},
                "simulation": {{"horizon": {horizon}, "samples": 101, "plant_modes": {plant}}}}}"#,
            l0 = 0.3 + 1.3 * rng.unit(),
            sensors = sensors.join(", "),
            gamma = rng.log(1.0, 1e5),
            q = 0.2 * rng.unit() - 0.1,
            p = 0.2 * rng.unit() - 0.1,
            horizon = 0.5 + 2.5 * rng.unit(),
        );
        if check(&json, &format!("case {case}")).is_none() {
            refused += 1;
        }
    }
    assert_eq!(refused, 0, "{refused} of {cases} refused");
}

/// Plants of 1000 and 2000 modes beyond observers of 2, 6 and 20 modes (the
/// dense exponential of the error with spillover does not fit the work
/// model there: what is simulated is by eigenvectors). At the paper's gain
/// and N = 20 the shaker's sensor barely sees mode 20: its error eigenvalue
/// sits next to the plant's own pole, which the expansion keeps out (it
/// was refused as an untrusted basis before).
#[test]
fn the_error_with_2000_plant_modes_is_its_closed_form() {
    for (n, plant, gamma, samples) in [(2, 1000, 3e5, 101), (6, 2000, 30.0, 101), (20, 2000, 3.0, 401)] {
        let json = format!(
            r#"{{"modes": {n}, "observer": {{"gamma": {gamma}}}, "input": {{"force": {{"kind": "zero"}}, "torques": []}},
                "initial": {{"q": 0.01, "p": 0.01, "q_hat": 0, "p_hat": 0}},
                "simulation": {{"horizon": 0.5, "samples": {samples}, "plant_modes": {plant}}}}}"#
        );
        check(&json, &format!("N = {n}, plant {plant}")).expect("simulated");
    }
}
