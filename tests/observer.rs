//! Lemma 3 (observability) and Theorem 1 (the observer): structural rank,
//! node modes, the Lyapunov identity, and the error spectrum against the
//! trace of A - FC and a dense eigensolver.

mod common;
use beam_observer::Model;
use beam_observer::analyze;
use beam_observer::estimate::observability::observability;
use beam_observer::estimate::observer::{error_matrix, observer};
use beam_observer::model::beam::Beam;
use beam_observer::model::galerkin::Galerkin;
use beam_observer::scenario::Sensor;
use common::*;

fn amplitude(beam: &Beam) -> f64 {
    (2.0 / (beam.rho * beam.l)).sqrt()
}

#[test]
fn paper_preset_is_observable_up_to_74_modes_and_not_from_75() {
    let beam = Beam::paper();
    let model = Model::new(&beam, 80);
    let sensors = [Sensor::Displacement { at: beam.l0 }];
    for n in 1..=80 {
        let modes = &model.modes[..n];
        let g = Galerkin::new(modes, beam.l0, &sensors, &[]);
        let o = observability(&g, modes, &sensors, amplitude(&beam));
        if n <= 74 {
            assert!(o.observable && o.rank == 2 * n, "N = {n}: rank {}", o.rank);
            assert!(o.unobservable_modes.is_empty());
        } else {
            assert!(!o.observable, "N = {n}");
            assert_eq!(o.unobservable_modes, vec![75]);
            assert_eq!(o.rank, 2 * n - 2);
        }
        assert!(o.distinct_eigenvalues);
    }
}

#[test]
fn half_length_even_modes_unobservable_until_a_strain_gauge_is_added() {
    let shaker_only = scenario(r#"{"beam": {"l0": 0.9375}, "modes": 12, "simulation": false}"#);
    let a = analyze(&shaker_only).expect("analysis");
    // the node modes are lambda_n^0 for even n; the body moves the coupled
    // ones, so their place in the ordering is not j = n
    let node_modes: Vec<usize> = a.modes.iter().filter(|m| m.kind == "node").map(|m| m.index).collect();
    assert_eq!(node_modes.len(), 6);
    assert_eq!(a.observability.unobservable_modes, node_modes);
    assert!(!a.observability.observable);
    assert_eq!(a.observability.rank, 12);
    let pinned = &a.pinned_eigenvalues;
    for m in &a.modes {
        if m.kind == "node" {
            assert!(!m.observed);
            assert_eq!(m.w_l0, 0.0);
            assert_eq!(m.decay_rate, 0.0, "an unseen mode's error does not decay");
            let n = (1..=12).find(|&n| relative(m.lambda, pinned[n - 1]) < 1e-13).expect("a bare eigenvalue");
            assert_eq!(n % 2, 0);
        } else {
            assert!(m.observed && m.decay_rate > 0.0);
        }
    }
    assert_eq!(a.observer.slowest_decay_rate, 0.0);

    let with_gauge = scenario(
        r#"{"beam": {"l0": 0.9375}, "modes": 12, "simulation": false,
            "sensors": [{"kind": "displacement"}, {"kind": "strain", "at": 0.4444}],
            "observer": {"gamma": [3, 3]}}"#,
    );
    let a = analyze(&with_gauge).expect("analysis");
    assert!(a.observability.observable);
    assert_eq!(a.observability.rank, 24);
    assert!(a.observer.slowest_decay_rate > 0.0);
}

#[test]
fn a_patch_across_a_node_pair_sees_nothing_of_that_mode() {
    // bare beam, patch symmetric about the middle: W'(l - c) = (-1)^n W'(c),
    // so W'(d) - W'(c) = 0 for even n
    let s = scenario(
        r#"{"beam": {"m": 0, "kappa": 0}, "modes": 6, "simulation": false,
            "sensors": [{"kind": "strain_patch", "from": 0.5375, "to": 1.3375}]}"#,
    );
    let a = analyze(&s).expect("analysis");
    assert_eq!(a.observability.unobservable_modes, vec![2, 4, 6]);
}

/// d/dt V along (A - FC) e, with V = 1/2 sum (delta^2 + lambda Delta^2).
#[test]
fn theorem_1_lyapunov_identity() {
    let beam = Beam::paper();
    let model = Model::new(&beam, 12);
    let sensors = [Sensor::Displacement { at: beam.l0 }, Sensor::Strain { at: 0.6 }, Sensor::StrainPatch { from: 0.2, to: 0.4 }];
    let gamma = [3.0, 1e-4, 0.5];
    let g = Galerkin::new(&model.modes, beam.l0, &sensors, &[]);
    let o = observer(&g, &gamma).expect("observer");
    let e_matrix = error_matrix(&g, &o.f);
    let mut seed = 12345u64;
    let mut random = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for _ in 0..20 {
        let e: Vec<f64> = (0..24).map(|_| random()).collect();
        let de: Vec<f64> = (0..24).map(|i| (0..24).map(|k| e_matrix[(i, k)] * e[k]).sum()).collect();
        let dv: f64 = (0..12).map(|j| g.lambda[j] * e[2 * j] * de[2 * j] + e[2 * j + 1] * de[2 * j + 1]).sum();
        let expected: f64 = -(0..3)
            .map(|s| {
                let y: f64 = (0..12).map(|j| g.c[(j, s)] * e[2 * j]).sum();
                gamma[s] * y * y
            })
            .sum::<f64>();
        let scale: f64 = (0..12).map(|j| g.lambda[j] * e[2 * j].abs() * de[2 * j].abs() + (e[2 * j + 1] * de[2 * j + 1]).abs()).sum();
        assert!((dv - expected).abs() <= 1e-13 * scale, "{dv} vs {expected}");
    }
}

#[test]
fn paper_observer_matches_the_contract_numbers() {
    let a = analyze(&scenario(r#"{"simulation": false}"#)).expect("analysis");
    assert!(relative(a.observer.F[0][0], 0.000864) < 1e-3);
    assert_eq!(a.observer.F[1][0], 0.0);
    let [re, im] = a.observer.error_eigenvalues[0];
    assert!(relative(re, -9.55e-5) < 1e-3 && relative(im, 27.697) < 1e-4);
    assert!(relative(a.observer.slowest_decay_rate, 1.3e-7) < 0.01);
    assert_eq!(a.observer.slowest_mode, 4, "mode 4 sits near a node at l0");
    assert!(relative(a.modes[0].w_l0, 0.221) < 1e-3);
}

/// The sum of the eigenvalues of A - FC is its trace, -sum_j sum_s gamma_s c_sj^2 / lambda_j,
/// and each eigenvalue makes A - FC - sI singular; the dense Schur values agree.
fn check_error_spectrum(json: &str) {
    let s = scenario(json);
    let model = Model::new(&s.beam, s.modes);
    let g = Galerkin::new(&model.modes, s.beam.l0, &s.sensors, &s.actuators);
    let o = observer(&g, &s.gamma).expect("observer");
    assert_eq!(o.method, "secular", "{json}");
    let n = g.modes();
    assert_eq!(o.error_eigenvalues.len(), 2 * n);
    let trace: f64 = -(0..n).map(|j| (0..s.gamma.len()).map(|k| s.gamma[k] * g.c[(j, k)] * g.c[(j, k)] / g.lambda[j]).sum::<f64>()).sum::<f64>();
    let sum: f64 = o.error_eigenvalues.iter().map(|z| z.re).sum();
    assert!((sum - trace).abs() <= 1e-9 * trace.abs(), "{json}: sum {sum} vs trace {trace}");
    for z in &o.error_eigenvalues {
        assert!(z.re <= 0.0, "Theorem 1: Re <= 0");
    }
    if n <= 40 {
        let dense = error_matrix(&g, &o.f).complex_eigenvalues();
        let scale = g.lambda[n - 1].sqrt();
        for z in &o.error_eigenvalues {
            let nearest = dense.iter().map(|d| (d - z).norm()).fold(f64::INFINITY, f64::min);
            assert!(nearest < 1e-9 * scale, "{json}: {z} has no dense partner ({nearest})");
        }
    }
}

#[test]
fn error_spectrum_by_the_secular_equation() {
    check_error_spectrum(r#"{"simulation": false}"#);
    check_error_spectrum(r#"{"modes": 30, "simulation": false, "observer": {"gamma": 3000}}"#);
    check_error_spectrum(
        r#"{"modes": 20, "simulation": false,
            "sensors": [{"kind": "displacement"}, {"kind": "strain", "at": 0.6}, {"kind": "strain_patch", "from": 0.2, "to": 0.4}],
            "observer": {"gamma": [30, 1e-5, 1]}}"#,
    );
    // large gains carry the low modes' roots beyond half a gap from their
    // anchors (mode 2: 35 of a 43 rad/s gap): accepted as a set (in the
    // anchors' order, their sum the trace), not the dense fallback's
    check_error_spectrum(r#"{"modes": 20, "simulation": false, "observer": {"gamma": 3e5}}"#);
    check_error_spectrum(r#"{"modes": 500, "simulation": false}"#);
    check_error_spectrum(r#"{"modes": 2000, "simulation": false, "output": {"galerkin": false}}"#);
}

#[test]
fn large_gains_fall_back_to_a_dense_solver_and_stay_stable() {
    let a = analyze(&scenario(r#"{"simulation": false, "observer": {"gamma": 1e9}}"#)).expect("analysis");
    for [re, _] in &a.observer.error_eigenvalues {
        assert!(re.is_finite() && *re <= 1e-9);
    }
    assert!(a.observer.slowest_decay_rate > 0.0);
}

#[test]
fn across_a_gain_sweep_every_error_spectrum_is_the_dense_one() {
    // the paper's sensor and the half-length beam with a strain gauge, gains
    // from 1e-4 to 1e8 times the preset's: the secular equation where its
    // roots stay near their anchors (all small gains), the dense fallback
    // where modes become overdamped, and either way the eigenvalues of A - FC
    for json in [
        r#"{"simulation": false}"#,
        r#"{"simulation": false, "beam": {"l0": 0.9375}, "sensors": [{"kind": "displacement"}, {"kind": "strain", "at": 0.6}], "observer": {"gamma": [3, 0.001]}}"#,
    ] {
        let s = scenario(json);
        let model = Model::new(&s.beam, s.modes);
        let g = Galerkin::new(&model.modes, s.beam.l0, &s.sensors, &s.actuators);
        let scale = g.lambda[g.modes() - 1].sqrt();
        for i in 0..=48 {
            let sigma = 10f64.powf(-4.0 + 0.25 * i as f64);
            let gamma: Vec<f64> = s.gamma.iter().map(|x| x * sigma).collect();
            let o = observer(&g, &gamma).expect("observer");
            if sigma <= 1.0 {
                assert_eq!(o.method, "secular", "{json}: sigma = {sigma}");
            }
            let dense = error_matrix(&g, &o.f).complex_eigenvalues();
            for z in &o.error_eigenvalues {
                let nearest = dense.iter().map(|d| (d - z).norm()).fold(f64::INFINITY, f64::min);
                assert!(nearest < 1e-9 * scale, "{json}: sigma = {sigma}: {z} ({}) has no dense partner ({nearest})", o.method);
            }
        }
    }
}

#[test]
fn a_model_reused_for_another_beam_or_more_modes_gives_the_fresh_answer() {
    let model = Model::new(&Beam::paper(), 3);
    for json in [r#"{"modes": 6, "simulation": false}"#, r#"{"beam": {"m": 0.09}, "modes": 2, "simulation": false}"#] {
        let s = scenario(json);
        let reused = model.analyze(&s).expect("analysis");
        let fresh = analyze(&s).expect("analysis");
        assert_eq!(reused.eigenvalues, fresh.eigenvalues, "{json}");
    }
}
