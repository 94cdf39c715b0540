//! The frequency response (issue 21) against independent computations: the
//! continuum's transfer function against a 50-digit direct solution of the
//! boundary value problem at complex s (damped, with the body, up to 1e6
//! rad/s), the modal sums of the undamped modes converging to it (fast for
//! force to displacement, slowly for patch to strain), the collocated
//! zeros against the beam pinned at l0 (a two-span continuous beam's
//! equation, 50 digits), the N-mode model's against a dense solve of
//! C (i omega I - A)^-1 B, the loop's against a dense solve of the whole
//! loop, and the refusals.

mod common;
use beam_observer::analyze_text;
use beam_observer::frequency::Frequency;
use beam_observer::model::beam::Beam;
use beam_observer::model::green::Continuum;
use beam_observer::report::Analysis;
use common::*;
use nalgebra::{Complex, DMatrix};
use serde_json::Value;

type C64 = Complex<f64>;

fn run(json: &str) -> Analysis {
    analyze_text(json).unwrap_or_else(|e| panic!("{json}: {e}"))
}

fn value(f: &Frequency, family: &str, s: usize, i: usize, k: usize) -> C64 {
    let r = match family {
        "exact" => &f.exact[s][i],
        "galerkin" => &f.galerkin[s][i],
        _ => &f.closed_loop.as_ref().expect("closed loop")[s][i],
    };
    C64::new(r.re[k], r.im[k])
}

#[test]
fn the_continuum_agrees_with_a_direct_solution_of_the_boundary_value_problem() {
    let fixture: Value = serde_json::from_str(include_str!("fixtures/frequency-reference.json")).expect("fixture");
    let mut checked = 0;
    for case in fixture["cases"].as_array().expect("cases") {
        let (alpha, beta) = (case["damping"]["alpha"].as_f64().unwrap(), case["damping"]["beta"].as_f64().unwrap());
        let omega = case["omega"].as_f64().unwrap();
        let beam = Beam { damping: beam_observer::model::beam::Damping { alpha, beta }, ..Beam::paper() };
        let c = Continuum::new(&beam, C64::new(0.0, omega));
        for (point, want) in case["points"].as_array().unwrap().iter().zip(case["response"].as_array().unwrap()) {
            let (x, order) = (point[0].as_f64().unwrap(), point[1].as_u64().unwrap() as usize);
            let want = C64::new(want[0].as_f64().unwrap(), want[1].as_f64().unwrap());
            let got = c.with_body(x, order, 1.4, 0);
            let error = (got - want).norm() / want.norm();
            assert!(error < 1e-10, "alpha {alpha}, beta {beta}, omega {omega}, x {x}, order {order}: {got} vs {want} ({error:e})");
            checked += 1;
        }
    }
    assert_eq!(checked, 96, "three dampings, eight frequencies (the lowest below |mu l| = 0.05, where the series form serves), four readings");
}

#[test]
fn the_modal_sums_converge_to_the_continuum_fast_for_force_to_displacement_slowly_for_patch_to_strain() {
    // undamped, between the resonances: the N-mode model's error against the exact
    let scenario = |n: usize| {
        format!(
            r#"{{"modes": {n}, "sensors": [{{"kind": "displacement"}}, {{"kind": "strain", "at": 0.6}}], "actuators": [{{"kind": "piezo_patch", "from": 0.3, "to": 0.9}}], "frequency": {{"from": 10, "to": 1000, "points": 41}}, "simulation": false, "output": {{"galerkin": false}}}}"#
        )
    };
    let error = |a: &Analysis, s: usize, i: usize| -> f64 {
        let f = a.frequency.as_ref().expect("frequency");
        (0..f.omega.len()).map(|k| (value(f, "exact", s, i, k) - value(f, "galerkin", s, i, k)).norm() / value(f, "exact", s, i, k).norm()).fold(0.0, f64::max)
    };
    let (coarse, fine, finest) = (run(&scenario(50)), run(&scenario(200)), run(&scenario(800)));
    // force to displacement: at least like 1/N^3 (4 times the modes, 64 times closer)
    let (e1, e2, e3) = (error(&coarse, 0, 0), error(&fine, 0, 0), error(&finest, 0, 0));
    assert!(e1 < 1e-3 && e2 < e1 / 60.0 && e3 < e2 / 60.0, "force to displacement: {e1:e}, {e2:e}, {e3:e}");
    // patch to strain: like 1/N
    let (p1, p2, p3) = (error(&coarse, 1, 1), error(&fine, 1, 1), error(&finest, 1, 1));
    assert!(p2 < p1 && p3 < p2 && p3 > e3 * 100.0, "patch to strain: {p1:e}, {p2:e}, {p3:e}");
    assert!(p1 / p3 < 64.0, "and no faster than 1/N^(3/2): {p1:e} -> {p3:e}");
}

#[test]
fn the_collocated_pairs_zeros_are_the_frequencies_of_the_beam_pinned_at_l0() {
    let fixture: Value = serde_json::from_str(include_str!("fixtures/frequency-reference.json")).expect("fixture");
    let pinned: Vec<f64> = serde_json::from_value(fixture["pinned_at_l0"].clone()).expect("pinned");
    let a = run(r#"{"frequency": {"from": 1, "to": 2000, "points": 50}, "simulation": false}"#);
    let f = a.frequency.as_ref().expect("frequency");
    let zeros = &f.zeros[0][0];
    assert_eq!(zeros.len(), pinned.len(), "{zeros:?}");
    for (z, p) in zeros.iter().zip(&pinned) {
        assert!(relative(*z, *p) < 1e-12, "{z} vs {p}");
    }
    // they interlace the poles (the beam's eigen-frequencies)
    let poles: Vec<f64> = run(r#"{"modes": 13, "simulation": false}"#).modes.iter().map(|m| m.omega).collect();
    for (k, z) in zeros.iter().enumerate() {
        assert!(poles[k] < *z && *z < poles[k + 1], "zero {z} between poles {} and {}", poles[k], poles[k + 1]);
    }
    // the poles it reports are the beam's eigen-frequencies in the range,
    // and the continuum's H blows up at each (1e-9 away: a million times
    // the size it has halfway to the next one)
    let inside: Vec<f64> = poles.iter().copied().filter(|&w| w > 1.0 && w < 2000.0).collect();
    assert_eq!(f.poles.len(), inside.len(), "{:?}", f.poles);
    let beam = Beam::paper();
    let h = |w: f64| Continuum::new(&beam, C64::new(0.0, w)).with_body(1.4, 0, 1.4, 0).norm();
    for (k, (&p, &want)) in f.poles.iter().zip(&inside).enumerate() {
        assert!(relative(p, want) < 1e-14, "{p} vs {want}");
        let next = f.poles.get(k + 1).copied().unwrap_or(2.0 * p);
        assert!(h(p * (1.0 + 1e-9)) > 1e6 * h(0.5 * (p + next)), "pole {p}: {:e} vs {:e}", h(p * (1.0 + 1e-9)), h(0.5 * (p + next)));
    }
}

#[test]
fn the_models_response_is_its_dense_transfer_function() {
    let a = run(
        r#"{"modes": 8, "beam": {"damping": {"alpha": 0.5, "beta": 2e-5}}, "sensors": [{"kind": "displacement"}, {"kind": "strain_patch", "from": 0.2, "to": 0.4}], "actuators": [{"kind": "piezo_patch", "from": 0.3, "to": 0.9}], "frequency": {"from": 1, "to": 1e4, "points": 30}, "simulation": false}"#,
    );
    let g = a.galerkin.as_ref().expect("dense model");
    let (am, b, c) = (
        DMatrix::from_fn(16, 16, |i, j| C64::new(g.A[i][j], 0.0)),
        DMatrix::from_fn(16, 2, |i, j| C64::new(g.B[i][j], 0.0)),
        DMatrix::from_fn(2, 16, |i, j| C64::new(g.C[i][j], 0.0)),
    );
    let f = a.frequency.as_ref().expect("frequency");
    for (k, &w) in f.omega.iter().enumerate() {
        let mut m = -&am;
        for i in 0..16 {
            m[(i, i)] += C64::new(0.0, w);
        }
        let t = &c * m.lu().solve(&b).expect("regular");
        for s in 0..2 {
            for i in 0..2 {
                let got = value(f, "galerkin", s, i, k);
                assert!((got - t[(s, i)]).norm() <= 1e-10 * t[(s, i)].norm(), "omega {w}, pair ({s}, {i}): {got} vs {}", t[(s, i)]);
            }
        }
    }
    assert_eq!((f.omega[0], f.omega[29]), (1.0, 1e4), "both ends included");
}

#[test]
fn the_loops_response_is_that_of_the_whole_loop_solved_densely() {
    let json = r#"{"modes": 3, "beam": {"damping": {"alpha": 0.2}}, "actuators": [{"kind": "piezo_patch", "from": 0.2, "to": 0.9}], "observer": {"gamma": 3e5}, "control": {"kind": "lqr", "state_weight": 1e4, "input_weight": 1e-4}, "simulation": {"samples": 11, "plant_modes": 8}, "frequency": {"from": 5, "to": 2000, "points": 25}, "output": {"galerkin": true}}"#;
    let a = run(json);
    let s = scenario(json);
    let model = beam_observer::Model::new(&s.beam, 8);
    let plant = beam_observer::model::galerkin::Galerkin::new(&model.modes, s.beam.l0, &s.sensors, &s.actuators).damped(&s.beam.damping);
    let (total, n) = (8, 3);
    let (np, nn) = (2 * total, 2 * n);
    let k = DMatrix::from_fn(2, nn, |i, j| a.control.as_ref().unwrap().K[i][j]);
    let f = DMatrix::from_fn(nn, 1, |i, j| a.observer.F[i][j]);
    let abc = |modes: usize| {
        let am = DMatrix::from_fn(2 * modes, 2 * modes, |i, j| {
            if i % 2 == 0 && j == i + 1 {
                1.0
            } else if i % 2 == 1 && j + 1 == i {
                -plant.lambda[i / 2]
            } else if i % 2 == 1 && j == i {
                -plant.damping[i / 2]
            } else {
                0.0
            }
        });
        let b = DMatrix::from_fn(2 * modes, 2, |i, u| if i % 2 == 1 { plant.b[(i / 2, u)] } else { 0.0 });
        let c = DMatrix::from_fn(1, 2 * modes, |_, j| if j % 2 == 0 { plant.c[(j / 2, 0)] } else { 0.0 });
        (am, b, c)
    };
    let (ap, bp, cp) = abc(total);
    let (an, bn, cn) = abc(n);
    let mut m = DMatrix::zeros(np + nn, np + nn);
    m.view_mut((0, 0), (np, np)).copy_from(&ap);
    m.view_mut((0, np), (np, nn)).copy_from(&(-&bp * &k));
    m.view_mut((np, 0), (nn, np)).copy_from(&(&f * &cp));
    m.view_mut((np, np), (nn, nn)).copy_from(&(&an - &bn * &k - &f * &cn));
    let mut b = DMatrix::zeros(np + nn, 2);
    b.view_mut((0, 0), (np, 2)).copy_from(&bp);
    b.view_mut((np, 0), (nn, 2)).copy_from(&bn);
    let mut c = DMatrix::zeros(1, np + nn);
    c.view_mut((0, 0), (1, np)).copy_from(&cp);
    let fr = a.frequency.as_ref().expect("frequency");
    for (kk, &w) in fr.omega.iter().enumerate() {
        let mut lhs = m.map(|x| C64::new(-x, 0.0));
        for i in 0..np + nn {
            lhs[(i, i)] += C64::new(0.0, w);
        }
        let t = c.map(|x| C64::new(x, 0.0)) * lhs.lu().solve(&b.map(|x| C64::new(x, 0.0))).expect("regular");
        for i in 0..2 {
            let got = value(fr, "closed", 0, i, kk);
            assert!((got - t[(0, i)]).norm() <= 1e-8 * t[(0, i)].norm(), "omega {w}, input {i}: {got} vs {}", t[(0, i)]);
        }
    }
}

#[test]
fn far_up_the_spectrum_nothing_overflows_and_bad_grids_are_refused_by_name() {
    let a = run(r#"{"frequency": {"from": 1e3, "to": 1e8, "points": 20}, "beam": {"damping": {"alpha": 1, "beta": 1e-6}}, "simulation": false}"#);
    let f = a.frequency.expect("frequency");
    assert!(f.exact.iter().flatten().all(|r| r.re.iter().chain(&r.im).all(|v| v.is_finite())));
    for (json, field) in [
        (r#"{"frequency": {"from": 0}}"#, "frequency.from"),
        (r#"{"frequency": {"from": 10, "to": 5}}"#, "frequency.to"),
        (r#"{"frequency": {"points": 1}}"#, "frequency.points"),
        (r#"{"frequency": {"points": 2001}}"#, "frequency.points"),
        (r#"{"frequency": {"step": 1}}"#, "frequency.step"),
        (r#"{"frequency": "yes"}"#, "frequency"),
    ] {
        let e = analyze_text(json).expect_err(json);
        assert_eq!(e.field, field, "{json}: {e}");
    }
}

#[test]
fn a_kept_model_reuses_the_continuums_response_only_where_it_is_the_same() {
    // the continuum's part is kept across gains, N and feedback, and
    // recomputed when sensors, inputs, damping or the grid change: each
    // answer is the fresh one's
    let model = beam_observer::Model::new(&Beam::paper(), 12);
    let base = r#""frequency": {"from": 2, "to": 3000, "points": 60}, "simulation": false"#;
    for json in [
        format!("{{{base}}}"),
        format!(r#"{{{base}, "observer": {{"gamma": 30}}}}"#),
        format!(r#"{{{base}, "modes": 4}}"#),
        format!(r#"{{{base}, "control": {{"kind": "lqr"}}}}"#),
        format!(r#"{{{base}, "sensors": [{{"kind": "strain", "at": 0.5}}]}}"#),
        format!(r#"{{{base}, "actuators": [{{"kind": "piezo_patch", "from": 0.1, "to": 0.4}}]}}"#),
        format!(r#"{{{base}, "beam": {{"damping": {{"alpha": 0.3}}}}}}"#),
        r#"{"frequency": {"from": 2, "to": 3000, "points": 61}, "simulation": false}"#.to_string(),
        format!("{{{base}}}"),
    ] {
        let s = beam_observer::scenario::Scenario::from_text(&json).expect("scenario");
        let kept = model.analyze(&s).expect("analysis").frequency.expect("frequency");
        let fresh = run(&json).frequency.expect("frequency");
        assert_eq!(kept, fresh, "{json}");
    }
}

#[test]
fn a_pair_whose_reading_cancels_to_rounding_reports_no_zeros() {
    // a strain patch 2.8e-13 m wide at the hinge: its H is the difference
    // of two slopes that agree to rounding, noise whose signs would give
    // hundreds of "zeros" (and other ones on another platform); a patch
    // 0.03 m wide at the same place has its few real ones
    let zeros = |from: f64, to: f64| -> Vec<f64> {
        let json = format!(
            r#"{{"sensors": [{{"kind": "strain_patch", "from": {from}, "to": {to}}}], "frequency": {{"from": 2, "to": 1e4, "points": 5}}, "simulation": false}}"#
        );
        run(&json).frequency.expect("frequency").zeros[0][0].clone()
    };
    let l: f64 = 1.875;
    assert_eq!(zeros(l - 3.8e-13, l - 1.0e-13), Vec::<f64>::new());
    let wide = zeros(l - 0.03, l);
    assert!(!wide.is_empty() && wide.len() < 40, "{wide:?}");
}

#[test]
fn above_the_2000th_mode_no_pole_or_zero_is_claimed_and_a_note_says_where_they_end() {
    // a 160 m beam has its 2000th mode near 7000 rad/s: up to there the
    // poles are the spectrum's and interlace the collocated zeros, above it
    // nothing is listed (a partial search would depend on rounding)
    // (l0 a little off 5l/6, where every sixth mode has a node: their zeros lie a hair from their poles)
    let a = run(
        r#"{"beam": {"l": 159.68920275374632, "l0": 133.0}, "actuators": [{"kind": "piezo_patch", "from": 52.5, "to": 97.6}], "frequency": {"from": 1000, "to": 12000, "points": 20}, "simulation": false}"#,
    );
    let f = a.frequency.as_ref().expect("frequency");
    let note = a.notes.iter().find(|n| n.starts_with("frequency: poles and zeros are listed up to ")).expect("a note");
    let known: f64 = note["frequency: poles and zeros are listed up to ".len()..].split(' ').next().unwrap().parse().unwrap();
    assert!(known > 6000.0 && known < 8000.0, "{note}");
    assert!(f.poles.iter().chain(f.zeros.iter().flatten().flatten()).all(|&w| w < known));
    // the collocated zeros interlace the poles all the way up: one between
    // each two (and possibly one below the first, one above the last)
    let zeros = &f.zeros[0][0];
    for pair in f.poles.windows(2) {
        assert_eq!(zeros.iter().filter(|&&z| pair[0] < z && z < pair[1]).count(), 1, "between {} and {}", pair[0], pair[1]);
    }
    assert!(zeros.len() <= f.poles.len() + 1);
    // the response itself goes on to 12000 rad/s
    assert_eq!(f.omega.last().copied(), Some(12000.0));
    assert!(f.exact[0][1].re.iter().all(|v| v.is_finite()));
}

#[test]
fn a_zero_next_to_a_frequency_of_the_bare_beam_is_found_once() {
    // the patch to the displacement at l0 of a 9.6 m beam vanishes at
    // 1253.7517 rad/s, a hair from the bare beam's 51st frequency, where H
    // is G minus the body's correction, both large: the rounding's signs
    // gave the one zero four times
    let json = r#"{"beam": {"l": 9.571362590771521, "l0": 6.2384605832659945}, "actuators": [{"kind": "piezo_patch", "from": 5.893641953554109, "to": 6.868174834141252}], "frequency": {"from": 1253.7, "to": 1253.8, "points": 9}, "simulation": false}"#;
    let a = run(json);
    let f = a.frequency.as_ref().expect("frequency");
    assert_eq!(f.zeros[0][1].len(), 1, "{:?}", f.zeros[0][1]);
    let z = f.zeros[0][1][0];
    assert!((z - 1253.7517366311).abs() < 1e-6, "{z}");
    // H changes sign there on the grid's own samples
    let k = f.omega.iter().position(|&w| w > z).expect("a sample above");
    assert!(f.exact[0][1].re[k - 1] * f.exact[0][1].re[k] < 0.0);
    let pinned = Beam { l: 9.571362590771521, l0: 6.2384605832659945, ..Beam::paper() }.pinned_eigenvalue(51).sqrt();
    assert!((pinned - z).abs() < 0.5, "the bare beam's 51st frequency {pinned} is next to it");
}

/// The loop's response from u_ext to y (docs/scenario.md: C_l (i omega I -
/// M)^-1 B_l of the dense loop over plant_modes) against mpmath's 60-digit
/// solve of that loop (tests/fixtures/closed_loop_reference.py) on and next
/// to the plant's resonances, where T(s) is infinite or huge, and next to
/// the paper observer's slow poles (issue 34, 1: NaN for whole pairs;
/// issue 40, 2: off near resonances): each value within 1e-9 of the
/// largest of its sensor's row at that frequency (the rounding of the
/// model's numbers, moved by the loop's conditioning), never NaN.
#[test]
fn the_closed_loop_response_agrees_with_a_high_precision_solve_next_to_resonances() {
    let fixture: Value = serde_json::from_str(include_str!("fixtures/closed-loop-reference.json")).expect("fixture");
    let mut worst = 0.0f64;
    for case in fixture["cases"].as_array().expect("cases") {
        let text = case["scenario"].to_string();
        let f = run(&text).frequency.expect("frequency");
        for (k, point) in case["response"].as_array().expect("response").iter().enumerate() {
            for (s, row) in point.as_array().expect("sensors").iter().enumerate() {
                let reference: Vec<C64> = row.as_array().expect("inputs").iter().map(|z| C64::new(z[0].as_f64().unwrap(), z[1].as_f64().unwrap())).collect();
                let largest = reference.iter().map(|z| z.norm()).fold(0.0, f64::max);
                for (i, want) in reference.iter().enumerate() {
                    let got = value(&f, "closed_loop", s, i, k);
                    let error = (got - want).norm() / largest.max(f64::MIN_POSITIVE);
                    worst = worst.max(error);
                    assert!(error <= 1e-9, "{text}\n  omega {}: y[{s}][{i}] = {got}, the 60-digit solve's {want} ({error:e} of {largest:e})", f.omega[k]);
                }
            }
        }
    }
    eprintln!("closed loop: worst error {worst:e} of the row's largest");
}
