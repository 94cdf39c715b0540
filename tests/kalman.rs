//! The Kalman-Bucy filter: the Riccati residual, stability, the closed form
//! for one mode, and reproducible noise.

mod common;
use beam_observer::analyze;
use common::*;

#[test]
fn riccati_solution_satisfies_the_equation_and_stabilises_up_to_50_modes() {
    for json in [
        r#"{"modes": 6, "simulation": false, "design": {"kalman": true}}"#,
        r#"{"modes": 20, "simulation": false, "design": {"kalman": {"process": 100, "measurement": 1e-10}}}"#,
        r#"{"modes": 50, "simulation": false, "design": {"kalman": true}}"#,
        r#"{"modes": 12, "simulation": false, "sensors": [{"kind": "displacement"}, {"kind": "strain", "at": 0.6}],
            "observer": {"gamma": [3, 1e-3]}, "design": {"kalman": {"measurement": [1e-8, 1e-4]}}}"#,
    ] {
        let a = analyze(&scenario(json)).expect("analysis");
        let k = a.kalman.expect("kalman");
        assert!(k.residual < 1e-9, "{json}: residual {}", k.residual);
        assert_eq!(k.error_eigenvalues.len(), 2 * a.modes.len());
        for [re, _] in &k.error_eigenvalues {
            assert!(*re < 0.0, "{json}: A - LC not stable ({re})");
        }
        assert!(k.slowest_decay_rate > a.observer.slowest_decay_rate, "{json}: the filter is faster than the paper's gain");
    }
}

#[test]
fn one_mode_matches_the_closed_form_riccati_solution() {
    let (q, r) = (2.5, 1e-6);
    let json = format!(r#"{{"modes": 1, "simulation": false, "design": {{"kalman": {{"process": {q}, "measurement": {r}}}}}}}"#);
    let a = analyze(&scenario(&json)).expect("analysis");
    let lambda = a.eigenvalues[0];
    let c = a.modes[0].c[0];
    // A P + P A^T - P C^T C P / r + diag(0, q) = 0 with A = [[0, 1], [-lambda, 0]], C = [c, 0]
    let k = c * c / r;
    let p2 = (-lambda + (lambda * lambda + k * q).sqrt()) / k;
    let p1 = (2.0 * p2 / k).sqrt();
    let l = a.kalman.expect("kalman").L;
    assert!(relative(l[0][0], p1 * c / r) < 1e-9, "{} vs {}", l[0][0], p1 * c / r);
    assert!(relative(l[1][0], p2 * c / r) < 1e-9, "{} vs {}", l[1][0], p2 * c / r);
}

#[test]
fn noise_is_reproducible_from_its_seed() {
    let run = |seed: u64| {
        let json = format!(r#"{{"simulation": {{"samples": 501, "horizon": 5}}, "design": {{"kalman": {{"seed": {seed}}}}}}}"#);
        analyze(&scenario(&json)).expect("analysis").kalman.expect("kalman").simulation.expect("noisy simulation")
    };
    let (a, b, c) = (run(7), run(7), run(8));
    assert_eq!(a.noise, b.noise);
    assert_eq!(a.error_norm2, b.error_norm2);
    assert_eq!(a.paper_error_norm2, b.paper_error_norm2);
    assert_ne!(a.noise, c.noise);
    // the noise has the variance R / h it was drawn with
    let h = 0.01;
    let values = &a.noise[0];
    let variance = values.iter().map(|v| v * v).sum::<f64>() / values.len() as f64;
    assert!(relative(variance, 1e-8 / h) < 0.2, "variance {variance}");
    // both start from the same error
    assert_eq!(a.error_norm2[0], a.paper_error_norm2[0]);
}
