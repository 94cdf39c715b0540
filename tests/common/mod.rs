//! Helpers shared by the integration tests: scenarios from JSON, the paper's
//! reference numbers, and independent numerics (quadrature, Runge-Kutta).
#![allow(dead_code)]

use beam_observer::scenario::Scenario;

/// The paper preset's first eigenvalues from an independent 50-digit
/// computation (model.md), from tests/fixtures/paper.json, the one copy
/// every suite reads.
pub static PAPER_EIGENVALUES: std::sync::LazyLock<[f64; 6]> = std::sync::LazyLock::new(|| {
    let fixture: serde_json::Value = serde_json::from_str(include_str!("../fixtures/paper.json")).expect("tests/fixtures/paper.json");
    serde_json::from_value(fixture["eigenvalues"].clone()).expect("six eigenvalues")
});

/// Theorem 1's error matrix A - FC of a scenario's N modes, damped as the
/// scenario says, in the balanced coordinates (omega_j e_q, e_p): what a
/// dense decomposition in a test resolves the error spectrum from.
pub fn balanced_error_matrix(s: &Scenario) -> nalgebra::DMatrix<f64> {
    use beam_observer::estimate::observer::{error_matrix, gain};
    use beam_observer::model::balanced::{balance, scale};
    let model = beam_observer::Model::new(&s.beam, s.modes);
    let galerkin = beam_observer::model::galerkin::Galerkin::new(&model.modes, s.beam.l0, &s.sensors, &s.actuators).damped(&s.beam.damping);
    balance(&error_matrix(&galerkin, &gain(&galerkin, &s.gamma)), &scale(&galerkin.lambda, 0))
}

pub fn scenario(json: &str) -> Scenario {
    match Scenario::from_text(json) {
        Ok(s) => s,
        Err(e) => panic!("test scenario refused: {e}"),
    }
}

pub fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Composite Simpson rule with `intervals` (even) intervals on [a, b].
pub fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, intervals: usize) -> f64 {
    let h = (b - a) / intervals as f64;
    let mut sum = f(a) + f(b);
    for i in 1..intervals {
        let w = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * f(a + i as f64 * h);
    }
    sum * h / 3.0
}

/// Dormand-Prince 5(4) with adaptive steps for x' = M x, reporting x at the
/// requested times. Independent of the matrix-exponential propagation.
pub fn dopri(m: &[Vec<f64>], x0: &[f64], times: &[f64], tolerance: f64) -> Vec<Vec<f64>> {
    let n = x0.len();
    let apply = |x: &[f64]| -> Vec<f64> { (0..n).map(|i| m[i].iter().zip(x).map(|(a, b)| a * b).sum()).collect() };
    let a: [&[f64]; 7] = [
        &[],
        &[1.0 / 5.0],
        &[3.0 / 40.0, 9.0 / 40.0],
        &[44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
        &[19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0],
        &[9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0],
        &[35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
    ];
    let b5 = [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0];
    let b4 = [5179.0 / 57600.0, 0.0, 7571.0 / 16695.0, 393.0 / 640.0, -92097.0 / 339200.0, 187.0 / 2100.0, 1.0 / 40.0];
    let mut x = x0.to_vec();
    let mut t = 0.0;
    let mut h: f64 = 1e-4;
    let mut out = Vec::with_capacity(times.len());
    for &target in times {
        while t < target {
            let step = h.min(target - t);
            let mut k: Vec<Vec<f64>> = Vec::with_capacity(7);
            for row in a.iter() {
                let mut xs = x.clone();
                for (s, &coef) in row.iter().enumerate() {
                    for i in 0..n {
                        xs[i] += step * coef * k[s][i];
                    }
                }
                k.push(apply(&xs));
            }
            let mut x5 = x.clone();
            let mut err = 0.0f64;
            for i in 0..n {
                let mut d5 = 0.0;
                let mut d4 = 0.0;
                for s in 0..7 {
                    d5 += b5[s] * k[s][i];
                    d4 += b4[s] * k[s][i];
                }
                x5[i] += step * d5;
                let scale = tolerance * (1.0 + x[i].abs().max(x5[i].abs()));
                err = err.max((step * (d5 - d4)).abs() / scale);
            }
            if err <= 1.0 {
                t += step;
                x = x5;
            }
            let factor = if err == 0.0 { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
            if step == h || err > 1.0 {
                h = step * factor;
            }
        }
        out.push(x.clone());
    }
    out
}

pub mod generator;
pub mod invariants;
pub mod loops;
