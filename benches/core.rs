//! `cargo bench`: medians of the core's hot paths (issue targets in
//! BENCHMARKS.md). A small harness of our own: warm up, then time batches
//! until about a second has passed, and report the median per call.

use beam_observer::model::beam::Beam;
use beam_observer::scenario::Scenario;
use beam_observer::{Model, analyze};
use std::hint::black_box;
use std::time::{Duration, Instant};

fn median_time(name: &str, mut f: impl FnMut()) {
    // calibrate a batch of about 10 ms
    let start = Instant::now();
    f();
    let once = start.elapsed().max(Duration::from_nanos(50));
    let batch = ((Duration::from_millis(10).as_secs_f64() / once.as_secs_f64()) as usize).clamp(1, 100_000);
    let mut samples = Vec::new();
    let total = Instant::now();
    while total.elapsed() < Duration::from_secs(1) || samples.len() < 5 {
        let t = Instant::now();
        for _ in 0..batch {
            f();
        }
        samples.push(t.elapsed().as_secs_f64() / batch as f64);
    }
    samples.sort_by(f64::total_cmp);
    let median = samples[samples.len() / 2];
    let (value, unit) = if median < 1e-3 { (median * 1e6, "us") } else { (median * 1e3, "ms") };
    println!("{name:<58} median {value:>10.3} {unit}  ({} batches of {batch})", samples.len());
}

fn scenario(json: &str) -> Scenario {
    Scenario::from_text(json).expect("benchmark scenario is valid")
}

fn main() {
    let filter: Option<String> = std::env::args().skip(1).find(|a| !a.starts_with("--"));
    let run = |name: &str| filter.as_ref().is_none_or(|f| name.contains(f.as_str()));

    let cases: Vec<(&str, Scenario)> = vec![
        ("analysis: paper preset, no simulation", scenario(r#"{"simulation": false}"#)),
        ("analysis: paper preset, K = 2001", scenario("{}")),
        ("analysis: N = 50, K = 10^4", scenario(r#"{"modes": 50, "simulation": {"samples": 10000}}"#)),
        ("analysis: spillover N = 6, plant 30, K = 2001", scenario(r#"{"simulation": {"plant_modes": 30}}"#)),
        (
            "analysis: feedback (LQR), paper preset, K = 2001",
            scenario(r#"{"observer": {"gamma": 3e5}, "control": {"kind": "lqr", "state_weight": 100, "input_weight": 0.01}}"#),
        ),
        (
            "analysis: feedback with spillover N = 4, plant 12, K = 2001",
            scenario(
                r#"{"modes": 4, "actuators": [{"kind": "piezo_patch", "from": 0.2, "to": 0.9}], "observer": {"gamma": 3e5}, "control": {"kind": "lqr", "state_weight": 1e4, "input_weight": 1e-4}, "simulation": {"plant_modes": 12}}"#,
            ),
        ),
        ("analysis: N = 500, no simulation, no dense matrices", scenario(r#"{"modes": 500, "simulation": false, "output": {"galerkin": false}}"#)),
        ("frequency: paper preset, no simulation, 400 points + zeros", scenario(r#"{"simulation": false, "frequency": true}"#)),
        (
            "frequency: damped, strain gauge + patch (4 pairs), 400 points",
            scenario(
                r#"{"simulation": false, "beam": {"damping": {"alpha": 0.1, "beta": 2e-5}}, "sensors": [{"kind": "displacement"}, {"kind": "strain", "at": 0.6}], "actuators": [{"kind": "piezo_patch", "from": 0.3, "to": 0.9}], "frequency": true}"#,
            ),
        ),
        (
            "frequency: loop with spillover N = 4, plant 12, 400 points",
            scenario(r#"{"modes": 4, "simulation": {"plant_modes": 12, "samples": 2}, "control": {"kind": "lqr"}, "frequency": true}"#),
        ),
        (
            "frequency: the same loop, no frequency (for comparison)",
            scenario(r#"{"modes": 4, "simulation": {"plant_modes": 12, "samples": 2}, "control": {"kind": "lqr"}}"#),
        ),
    ];
    let beam = Beam::paper();
    let paper = scenario(r#"{"simulation": false}"#);
    let model6 = Model::new(&beam, 6);
    let galerkin6 = beam_observer::model::galerkin::Galerkin::new(&model6.modes, beam.l0, &paper.sensors, &[]);
    let amplitude = (2.0 / (beam.rho * beam.l)).sqrt();
    let name = "design: gain sweep, 200 points, paper preset";
    if run(name) {
        let spec = beam_observer::scenario::TuningSpec { points: 200, ..Default::default() };
        median_time(name, || {
            black_box(beam_observer::design::tune(&galerkin6, &model6.modes, &paper.sensors, &paper.gamma, amplitude, &spec).expect("tuning"));
        });
    }
    let name = "design: placement map, 200 positions x 20 modes";
    if run(name) {
        let model20 = Model::new(&beam, 20);
        let spec = beam_observer::scenario::PlacementSpec { points: 200 };
        median_time(name, || {
            black_box(beam_observer::design::placement(&model20.modes, model20.beam.l0, amplitude, &spec));
        });
    }
    let name = "design: Riccati (LQE) for N = 50 (secular equation)";
    if run(name) {
        let model50 = Model::new(&beam, 50);
        let galerkin50 = beam_observer::model::galerkin::Galerkin::new(&model50.modes, beam.l0, &paper.sensors, &[]);
        median_time(name, || {
            black_box(beam_observer::estimate::kalman::lqe(&galerkin50, 1.0, &[1e-8]).expect("lqe"));
        });
        let name = "design: Riccati for N = 50 by the sign function (fallback)";
        median_time(name, || {
            black_box(beam_observer::estimate::kalman::lqe_by_sign_function(&galerkin50, 1.0, &[1e-8]).expect("lqe"));
        });
    }
    let name = "control: LQR Riccati for N = 50, two inputs (secular equation)";
    if run(name) {
        let model50 = Model::new(&beam, 50);
        let patch = [beam_observer::scenario::Actuator::PiezoPatch { from: 0.2, to: 0.9 }];
        let galerkin50 = beam_observer::model::galerkin::Galerkin::new(&model50.modes, beam.l0, &paper.sensors, &patch);
        median_time(name, || {
            black_box(beam_observer::control::lqr::lqr(&galerkin50, 1.0, &[1.0, 1.0]).expect("lqr"));
        });
    }
    // the feedback loop's spectrum alone (feedback(): the LQR, the loop's
    // eigenvalues by its structure, the verdict), N = 20 with the shaker
    // and a patch, gamma 3e5, for plants of 100 to 2000 modes
    for plant in [21usize, 100, 200, 400, 1000, 2000] {
        let name = format!("control: loop spectrum by structure, N = 20, plant {plant} (LQR)");
        if run(&name) {
            let model = Model::new(&beam, plant);
            let patch = [beam_observer::scenario::Actuator::PiezoPatch { from: 0.2, to: 0.9 }];
            let galerkin = beam_observer::model::galerkin::Galerkin::new(&model.modes, beam.l0, &paper.sensors, &patch);
            let observer = beam_observer::estimate::observer::observer(&galerkin.truncated(20), &[3e5]).expect("observer");
            let control = beam_observer::scenario::Control::Lqr { state_weight: 1e4, input_weight: vec![1e-4; 2] };
            let f = beam_observer::control::feedback::feedback(&galerkin, 20, &observer, &control).expect("feedback");
            assert_eq!(f.report.loop_method, "structure", "{name}");
            median_time(&name, || {
                black_box(beam_observer::control::feedback::feedback(&galerkin, 20, &observer, &control).expect("feedback"));
            });
        }
    }
    for (name, s) in &cases {
        if run(name) {
            median_time(name, || {
                black_box(analyze(black_box(s)).expect("analysis"));
            });
        }
    }
    // the exact transfer function itself, per point: one pair (force to the
    // displacement at l0, with the body), 400 log-spaced points to 1e4 and to
    // 1e6 rad/s, and a strain gauge (second derivatives) with damping
    for (name, to, order, damped) in [
        ("frequency: exact H per point, 1 to 1e4 rad/s (force -> w(l0))", 1e4_f64, 0, false),
        ("frequency: exact H per point, 1 to 1e6 rad/s (force -> w(l0))", 1e6, 0, false),
        ("frequency: exact H per point, damped, force -> w''(0.6)", 1e4, 2, true),
    ] {
        if run(name) {
            let beam = Beam {
                damping: beam_observer::model::beam::Damping { alpha: if damped { 0.1 } else { 0.0 }, beta: if damped { 2e-5 } else { 0.0 } },
                ..Beam::paper()
            };
            let omega: Vec<f64> = (0..400).map(|k| to.powf(k as f64 / 399.0)).collect();
            let at = if order == 0 { beam.l0 } else { 0.6 };
            let start = Instant::now();
            let mut sum = 0.0;
            let mut rounds = 0;
            let mut samples = Vec::new();
            while start.elapsed() < Duration::from_secs(1) || samples.len() < 5 {
                let t = Instant::now();
                for &w in &omega {
                    let c = beam_observer::model::green::Continuum::new(&beam, nalgebra::Complex::new(0.0, w));
                    sum += c.with_body(black_box(at), order, beam.l0, 0).re;
                }
                samples.push(t.elapsed().as_secs_f64() / omega.len() as f64);
                rounds += 1;
            }
            black_box(sum);
            samples.sort_by(f64::total_cmp);
            println!("{name:<58} median {:>10.3} us  ({rounds} sweeps of 400 points)", samples[samples.len() / 2] * 1e6);
        }
    }
    let name = "spectrum + modes: N = 1000";
    if run(name) {
        let beam = Beam::paper();
        median_time(name, || {
            black_box(Model::new(black_box(&beam), 1000));
        });
    }
    let name = "gamma change on a kept model: paper preset, K = 2001";
    if run(name) {
        let mut s = scenario("{}");
        let model = Model::new(&s.beam, 6);
        let mut gamma = 3.0;
        median_time(name, || {
            gamma = if gamma > 100.0 { 3.0 } else { gamma * 1.1 };
            s.gamma = vec![gamma];
            black_box(model.analyze(black_box(&s)).expect("analysis"));
        });
    }
}
