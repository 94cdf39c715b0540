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

/// The dense A - LC of the analysis, built here from the reported lambda_j,
/// c_sj and L, in the coordinates (omega_j q_j, p_j), where A is skew and a
/// dense eigensolver's backward error is eps omega_N rather than eps lambda_N.
fn dense_filter_error_matrix(a: &beam_observer::report::Analysis, l: &[Vec<f64>]) -> nalgebra::DMatrix<f64> {
    let n = a.modes.len();
    let scale = |i: usize| if i.is_multiple_of(2) { a.eigenvalues[i / 2].sqrt() } else { 1.0 };
    nalgebra::DMatrix::from_fn(2 * n, 2 * n, |i, j| {
        let plant = if i / 2 != j / 2 {
            0.0
        } else if i % 2 == 0 && j % 2 == 1 {
            1.0
        } else if i % 2 == 1 && j % 2 == 0 {
            -a.eigenvalues[i / 2]
        } else {
            0.0
        };
        let lc: f64 = if j % 2 == 0 { l[i].iter().zip(&a.modes[j / 2].c).map(|(x, c)| x * c).sum() } else { 0.0 };
        (plant - lc) * scale(i) / scale(j)
    })
}

#[test]
fn secular_filter_matches_the_sign_function_and_a_dense_eigensolver() {
    for json in [
        r#"{"modes": 50, "simulation": false, "design": {"kalman": true}}"#,
        r#"{"modes": 20, "simulation": false, "design": {"kalman": {"process": 100, "measurement": 1e-10}}}"#,
        r#"{"modes": 30, "simulation": false, "sensors": [{"kind": "displacement"}, {"kind": "strain", "at": 0.3}, {"kind": "strain", "at": 1.1}],
            "observer": {"gamma": [3, 1e-3, 1e-3]}, "design": {"kalman": {"measurement": [1e-8, 1e-6, 1e-2]}}}"#,
    ] {
        let s = scenario(json);
        let a = analyze(&s).expect("analysis");
        let k = a.kalman.as_ref().expect("kalman");
        assert_eq!(k.method, "secular", "{json}");
        // the gain against the matrix sign function of the 4N x 4N Hamiltonian
        let model = beam_observer::Model::new(&s.beam, s.modes);
        let galerkin = beam_observer::model::galerkin::Galerkin::new(&model.modes, s.beam.l0, &s.sensors, &s.actuators);
        let spec = s.design.kalman.as_ref().expect("kalman spec");
        let sign = beam_observer::estimate::kalman::lqe_by_sign_function(&galerkin, spec.process, &spec.measurement).expect("sign function");
        assert_eq!(sign.method, "sign");
        let (mut difference, mut norm) = (0.0_f64, 0.0_f64);
        for (i, row) in k.L.iter().enumerate() {
            for (s, &l) in row.iter().enumerate() {
                difference += (l - sign.gain[(i, s)]).powi(2);
                norm += l * l;
            }
        }
        assert!((difference / norm).sqrt() < 1e-9, "{json}: L differs from the sign function's by {:e}", (difference / norm).sqrt());
        // each eigenvalue is one of the dense matrix's (to its backward error)
        let dense = nalgebra::linalg::Schur::new(dense_filter_error_matrix(&a, &k.L)).complex_eigenvalues();
        for &[re, im] in &k.error_eigenvalues {
            let z = nalgebra::Complex::new(re, im);
            let nearest = dense.iter().map(|w| (w - z).norm()).fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-10 * z.norm(), "{json}: {z} is {nearest:e} from the dense spectrum");
        }
    }
}

#[test]
fn weakly_observed_filter_modes_decay_at_the_first_order_rate() {
    // for q c^2 / r small beside the spectral gaps, the filter's mode a decays at
    // |c_a| sqrt(q / r) / (2 omega_a) (the 2 x 2 Riccati equation expanded);
    // the rates are ~1e-9 next to |Im| up to 1e4, below a dense eigensolver's
    // resolution
    let (q, r): (f64, f64) = (1e-6, 1e2);
    let json = format!(r#"{{"modes": 20, "simulation": false, "design": {{"kalman": {{"process": {q}, "measurement": {r}}}}}}}"#);
    let a = analyze(&scenario(&json)).expect("analysis");
    let k = a.kalman.expect("kalman");
    assert_eq!(k.error_eigenvalues.len(), 40);
    for (j, mode) in a.modes.iter().enumerate() {
        let expected = mode.c[0].abs() * (q / r).sqrt() / (2.0 * a.eigenvalues[j].sqrt());
        let pair = &k.error_eigenvalues[2 * j..2 * j + 2];
        for [re, im] in pair {
            assert!(relative(-re, expected) < 1e-6, "mode {}: rate {} vs {expected}", j + 1, -re);
            assert!(relative(im.abs(), a.eigenvalues[j].sqrt()) < 1e-9, "mode {}: frequency {im}", j + 1);
        }
    }
}

#[test]
fn a_mode_no_sensor_sees_is_refused_naming_the_kalman_section() {
    // l0 = l/2: the shaker sits on a node of every second mode
    let json = r#"{"beam": {"l0": 0.9375}, "modes": 4, "simulation": false}"#;
    let a = analyze(&scenario(json)).expect("analysis without the filter");
    let unseen = a.modes.iter().position(|m| m.c[0] == 0.0).expect("a mode with a node at l0");
    let with_kalman = json.replace(r#""simulation": false"#, r#""simulation": false, "design": {"kalman": true}"#);
    match analyze(&scenario(&with_kalman)) {
        Err(e) => {
            let text = e.to_string();
            assert!(text.starts_with("design.kalman"), "{text}");
            assert!(text.contains(&format!("mode {} ", unseen + 1)), "{text}");
        }
        Ok(a) => panic!("an unobservable mode got a filter: residual {}", a.kalman.expect("kalman").residual),
    }
}

#[test]
fn a_stiff_filter_equation_is_noted_exactly_when_its_residual_is_large() {
    // process / measurement from 1 (mild) to 1e28 (the filter's poles spread
    // over many decades): the note appears exactly when the residual passes
    // 1e-9, and the mild case is clean
    let mut flagged = 0;
    for (q, r) in [(1.0, 1.0), (1.0, 1e-8), (1e6, 1e-14), (1e12, 1e-16)] {
        let json = format!(r#"{{"modes": 40, "simulation": false, "design": {{"kalman": {{"process": {q:e}, "measurement": {r:e}}}}}}}"#);
        let a = analyze(&scenario(&json)).expect("analysis");
        let residual = a.kalman.expect("kalman").residual;
        assert!(residual.is_finite(), "{json}");
        let noted = a.notes.iter().any(|n| n.starts_with("design.kalman: the Riccati residual"));
        assert_eq!(noted, residual > 1e-9, "{json}: residual {residual:e}, notes {:?}", a.notes);
        if q / r < 1e10 {
            assert!(residual < 1e-12, "{json}: residual {residual:e}");
        }
        flagged += usize::from(noted);
    }
    // the ratio 1e28 is beyond what either solver reaches 1e-9 on today; should
    // that change, take a stiffer case so that the note stays exercised
    assert!(flagged >= 1, "no case was stiff enough to be noted");
}

/// A strongly weighted filter (a generated scenario, process noise 7.6e4,
/// measurement 5e-10) whose paired secular roots settle more than a gap
/// from their anchors: the paired iteration must not give them up there,
/// as the unpaired one leaves the Riccati residual at 8.7e-11 where the
/// paired reaches 6.8e-13.
#[test]
fn a_strong_filter_keeps_its_paired_roots_beyond_a_gap() {
    let json = r#"{"beam": {"kappa": 39.81790138697645, "l": 2.9398854711154594, "l0": 0.6924967922959111, "m": 0.0043455007073095785},
        "design": {"kalman": {"measurement": 5.042358363002816e-10, "process": 76438.80653613812}}, "modes": 10,
        "sensors": [{"from": 1.224952279631461, "kind": "strain_patch", "to": 1.430214553515611}, {"at": 1.7196929782723456, "kind": "displacement"}],
        "simulation": false}"#;
    let a = analyze(&scenario(json)).expect("analysis");
    let k = a.kalman.expect("kalman");
    assert_eq!(k.method, "secular");
    assert!(k.residual < 1e-11, "residual {:e}", k.residual);
    for [re, _] in &k.error_eigenvalues {
        assert!(*re < 0.0, "A - LC not stable ({re})");
    }
}
