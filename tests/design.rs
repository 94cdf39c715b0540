//! Design aids: the gain sweep's maximiser, the explanation of a slow
//! observer, and the placement map against the bare beam's closed form.

mod common;
use beam_observer::analyze;
use common::*;

#[test]
fn best_gamma_is_a_local_maximum_and_beats_the_paper_gain() {
    let a = analyze(&scenario(r#"{"simulation": false, "design": {"tuning": {"points": 120}}}"#)).expect("analysis");
    let t = a.tuning.expect("tuning");
    assert!(t.best_rate > 1e4 * t.base_rate, "{} vs {}", t.best_rate, t.base_rate);
    assert!(relative(t.base_rate, a.observer.slowest_decay_rate) < 1e-15);
    for factor in [1.0 - 1e-3, 1.0 + 1e-3, 0.9, 1.1] {
        let gamma = t.best_gamma[0] * factor;
        let json = format!(r#"{{"simulation": false, "observer": {{"gamma": {gamma}}}}}"#);
        let rate = analyze(&scenario(&json)).expect("analysis").observer.slowest_decay_rate;
        assert!(rate <= t.best_rate * (1.0 + 1e-9), "gamma {gamma}: {rate} > {}", t.best_rate);
    }
    // and the sweep never beats it
    for r in t.slowest_decay_rate.iter().flatten() {
        assert!(*r <= t.best_rate * (1.0 + 1e-12));
    }
}

#[test]
fn the_slow_paper_observer_is_explained_by_mode_4_near_a_node() {
    let a = analyze(&scenario(r#"{"simulation": false, "design": {"tuning": true}}"#)).expect("analysis");
    let why = a.tuning.expect("tuning").why;
    assert_eq!(why.mode, 4);
    assert!(relative(why.rate, 1.2962520060e-7) < 1e-6);
    // weak gain: rate = gamma c^2 / (2 lambda) to first order
    assert!(relative(why.rate_estimate, why.rate) < 1e-6);
    let node = why.nearest_node[0].expect("a node of W_4");
    assert!(node < 0.01, "l0 sits {node} m from a node of W_4");
    // the node is a zero of W_4, on one side of l0 or the other
    let model = beam_observer::Model::new(&beam_observer::model::beam::Beam::paper(), 4);
    let w = |x: f64| model.modes[3].w(x);
    let (left, right) = (w(1.4 - node), w(1.4 + node));
    assert!(left.abs().min(right.abs()) < 1e-10, "W_4 at the node: {left}, {right}");
    assert!(why.text.contains("mode 4"));
}

#[test]
fn placement_margin_is_the_bare_beam_sine_and_vanishes_at_nodes() {
    let a =
        analyze(&scenario(r#"{"beam": {"m": 0, "kappa": 0}, "modes": 12, "simulation": false, "design": {"placement": {"points": 61}}}"#)).expect("analysis");
    let p = a.placement.expect("placement");
    let l = 1.875;
    for n in 1..=12 {
        for (i, &x) in p.x.iter().enumerate() {
            let s = (n as f64 * std::f64::consts::PI * x / l).sin().abs();
            assert!((p.displacement[n - 1][i] - s).abs() < 1e-12, "mode {n} at {x}");
            assert!((p.strain[n - 1][i] - s).abs() < 1e-12, "strain, mode {n} at {x}");
            // a node on the grid: n i / 60 an integer
            if (n * i) % 60 == 0 {
                assert!(p.displacement[n - 1][i] < 1e-12 && p.strain[n - 1][i] < 1e-12, "mode {n}: node at {x}");
            }
        }
    }
}

#[test]
fn design_requests_are_validated() {
    for (json, field) in [
        (r#"{"design": {"tuning": {"from": 10, "to": 1}}}"#, "design.tuning"),
        (r#"{"design": {"tuning": {"points": 1}}}"#, "design.tuning.points"),
        (r#"{"design": {"placement": {"points": 0}}}"#, "design.placement.points"),
        (r#"{"design": {"gps": true}}"#, "design.gps"),
    ] {
        let message = beam_observer::scenario::Scenario::from_text(json).map(|_| ()).expect_err(json).to_string();
        assert!(message.starts_with(field), "{message}");
    }
}

#[test]
fn a_kept_model_reuses_the_design_aids_only_where_they_are_the_same() {
    // the sweep and the map are kept across inputs, feedback and the
    // simulation, and recomputed when N, sensors, gains, damping or their
    // grids change: each answer is the fresh one's
    let model = beam_observer::Model::new(&beam_observer::model::beam::Beam::paper(), 12);
    let base = r#""design": {"tuning": {"points": 20}, "placement": {"points": 30}}, "simulation": false"#;
    for json in [
        format!("{{{base}}}"),
        format!(r#"{{{base}, "control": {{"kind": "lqr"}}}}"#),
        format!(r#"{{{base}, "observer": {{"gamma": 30}}}}"#),
        format!(r#"{{{base}, "modes": 4}}"#),
        format!(r#"{{{base}, "sensors": [{{"kind": "strain", "at": 0.5}}]}}"#),
        format!(r#"{{{base}, "beam": {{"damping": {{"beta": 1e-4}}}}}}"#),
        r#"{"design": {"tuning": {"points": 21}, "placement": {"points": 31}}, "simulation": false}"#.to_string(),
        format!("{{{base}}}"),
    ] {
        let s = beam_observer::scenario::Scenario::from_text(&json).expect("scenario");
        let kept = model.analyze(&s).expect("analysis");
        let fresh = beam_observer::analyze(&s).expect("analysis");
        assert_eq!(kept.tuning, fresh.tuning, "{json}");
        assert_eq!(kept.placement, fresh.placement, "{json}");
    }
}
