//! The `spectral` problem: eigenvalues against closed forms and the paper's
//! reference values, interlacing with the poles of D, special configurations,
//! and the eigenfunctions against Lemma 1 by quadrature.

mod common;
use beam_observer::Model;
use beam_observer::model::beam::Beam;
use beam_observer::model::spectrum::{ModeKind, eigenvalues};
use common::*;
use std::f64::consts::PI;

fn paper_with(f: impl FnOnce(&mut Beam)) -> Beam {
    let mut b = Beam::paper();
    f(&mut b);
    Beam::new(b).expect("valid beam")
}

fn pinned(beam: &Beam, n: usize) -> f64 {
    beam.e * beam.i / beam.rho * (n as f64 * PI / beam.l).powi(4)
}

#[test]
fn bare_beam_eigenvalues_are_the_pinned_ones() {
    let beam = paper_with(|b| {
        b.m = 0.0;
        b.kappa = 0.0;
    });
    let ev = eigenvalues(&beam, 200);
    assert_eq!(ev.len(), 200);
    for (k, e) in ev.iter().enumerate() {
        let exact = pinned(&beam, k + 1);
        assert!(relative(e.lambda, exact) < 1e-12, "n = {}: {} vs {}", k + 1, e.lambda, exact);
    }
}

#[test]
fn paper_preset_matches_the_50_digit_reference() {
    let ev = eigenvalues(&Beam::paper(), 6);
    for (e, r) in ev.iter().zip(*PAPER_EIGENVALUES) {
        assert!(relative(e.lambda, r) < 1e-12, "{} vs {}", e.lambda, r);
    }
}

/// The poles of D (model.md), computed here from the closed form: kappa/m and
/// every lambda_n^0 whose mode does not vanish at l0.
fn poles_of_d(beam: &Beam, up_to: f64) -> Vec<f64> {
    let mut poles: Vec<f64> = (1..)
        .map(|n| (n, pinned(beam, n)))
        .take_while(|&(_, l)| l <= up_to)
        .filter(|&(n, _)| (n as f64 * PI * beam.l0 / beam.l).sin().abs() > 1e-9)
        .map(|(_, l)| l)
        .collect();
    if beam.m > 0.0 {
        poles.push(beam.kappa / beam.m);
    }
    poles.sort_by(f64::total_cmp);
    // a body tuned to lambda_n^0: the two poles count as one
    poles.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
    poles
}

fn check_interlacing(beam: &Beam, count: usize) {
    let ev = eigenvalues(beam, count);
    assert_eq!(ev.len(), count);
    for pair in ev.windows(2) {
        assert!(pair[0].lambda < pair[1].lambda, "not ascending: {} {}", pair[0].lambda, pair[1].lambda);
    }
    let top = ev[count - 1].lambda;
    let poles = poles_of_d(beam, top * 1.5);
    // exactly one eigenvalue between consecutive distinct poles, none below
    // the first (with kappa = 0 the first pole is kappa/m = 0)
    let coupled: Vec<f64> = ev.iter().filter(|e| matches!(e.kind, ModeKind::Coupled)).map(|e| e.lambda).collect();
    for (i, &lambda) in coupled.iter().enumerate() {
        let below = poles.iter().filter(|&&p| p < lambda).count();
        let expected = i + 1;
        assert_eq!(below, expected, "coupled eigenvalue {lambda} has {below} poles below it, expected {expected}");
    }
    // the others sit exactly on lambda_n^0
    for e in &ev {
        if let ModeKind::Node(n) | ModeKind::Coincident(n) | ModeKind::Bare(n) = e.kind {
            assert!(relative(e.lambda, pinned(beam, n)) < 1e-13);
        }
    }
}

#[test]
fn two_thousand_modes_interlace_with_the_poles() {
    check_interlacing(&Beam::paper(), 2000);
}

#[test]
fn special_configurations_interlace() {
    let l = Beam::paper().l;
    let n3 = pinned(&Beam::paper(), 3);
    let configs = [
        paper_with(|b| b.l0 = l / 2.0),
        paper_with(|b| b.l0 = l / 3.0),
        paper_with(|b| b.kappa = b.m * n3),
        paper_with(|b| b.m = 0.0),
        paper_with(|b| b.kappa = 0.0),
        paper_with(|b| b.m = 1000.0),
        paper_with(|b| b.l0 = 1e-3),
        paper_with(|b| b.l0 = l - 1e-3),
    ];
    for beam in &configs {
        check_interlacing(beam, 300);
    }
}

#[test]
fn node_modes_at_half_length() {
    let beam = paper_with(|b| b.l0 = b.l / 2.0);
    let model = Model::new(&beam, 40);
    let mut even = 0;
    for mode in &model.modes {
        if let ModeKind::Node(n) = mode.kind {
            assert_eq!(n % 2, 0);
            assert_eq!(mode.w(beam.l0), 0.0);
            assert!(relative(mode.lambda, pinned(&beam, n)) < 1e-14);
            even += 1;
        }
    }
    assert_eq!(even, 20, "every even bare mode is an eigenvalue");
}

#[test]
fn tuned_body_gives_a_coincident_eigenvalue() {
    let n3 = pinned(&Beam::paper(), 3);
    let beam = paper_with(|b| b.kappa = b.m * n3);
    let ev = eigenvalues(&beam, 10);
    let coincident: Vec<_> = ev.iter().filter(|e| matches!(e.kind, ModeKind::Coincident(3))).collect();
    assert_eq!(coincident.len(), 1);
    assert!(relative(coincident[0].lambda, n3) < 1e-14);
}

#[test]
fn heavy_body_pulls_the_first_eigenvalue_below_the_bare_beam() {
    let beam = paper_with(|b| b.m = 100.0);
    let ev = eigenvalues(&beam, 5);
    assert!(ev[0].lambda < pinned(&beam, 1));
    assert!(ev[0].lambda > 0.0);
}

#[test]
fn lemma_2_eigenvalues_are_positive() {
    let l = Beam::paper().l;
    for beam in [Beam::paper(), paper_with(|b| b.m = 1e4), paper_with(|b| b.kappa = 1e-6), paper_with(|b| b.l0 = l / 2.0)] {
        for e in eigenvalues(&beam, 500) {
            assert!(e.lambda > 0.0 && e.lambda.is_finite());
        }
    }
}

/// <W_i, W_j>_H of `bilinearform` by composite Simpson on [0, l0] and [l0, l].
fn h_inner(model: &Model, i: usize, j: usize) -> f64 {
    let beam = &model.beam;
    let (wi, wj) = (&model.modes[i], &model.modes[j]);
    let f = |x: f64| beam.rho * wi.w(x) * wj.w(x);
    simpson(f, 0.0, beam.l0, 20000) + simpson(f, beam.l0, beam.l, 20000) + beam.m * wi.w(beam.l0) * wj.w(beam.l0)
}

#[test]
fn lemma_1_orthonormal_by_quadrature() {
    let l = Beam::paper().l;
    for beam in [Beam::paper(), paper_with(|b| b.l0 = l / 2.0), paper_with(|b| b.m = 2.0)] {
        let model = Model::new(&beam, 30);
        for i in 0..30 {
            assert!((h_inner(&model, i, i) - 1.0).abs() < 1e-10, "||W_{}||_H^2 = {}", i + 1, h_inner(&model, i, i));
            for j in 0..i {
                let ip = h_inner(&model, i, j);
                assert!(ip.abs() < 1e-10, "<W_{}, W_{}> = {ip}", i + 1, j + 1);
            }
        }
    }
}

#[test]
fn derivatives_match_finite_differences_and_the_sign_convention() {
    let model = Model::new(&Beam::paper(), 20);
    for mode in &model.modes {
        assert!(mode.shape(0.0).dw > 0.0, "W_{}'(0) > 0", mode.index);
        let h = 1e-6;
        for &x in &[0.3, 0.9, 1.39, 1.41, 1.8] {
            let s = mode.shape(x);
            let dw = (mode.w(x + h) - mode.w(x - h)) / (2.0 * h);
            let ddw = (mode.shape(x + h).dw - mode.shape(x - h).dw) / (2.0 * h);
            assert!((s.dw - dw).abs() < 1e-5 * (1.0 + s.dw.abs()), "W' at {x}");
            assert!((s.ddw - ddw).abs() < 1e-4 * (1.0 + s.ddw.abs()), "W'' at {x}");
        }
        // the hinged ends
        assert!(mode.w(0.0).abs() < 1e-12 && mode.w(model.beam.l).abs() < 1e-12);
        assert!(mode.shape(0.0).ddw.abs() < 1e-9 * mode.wavenumber().powi(2));
    }
}

#[test]
fn mode_two_thousand_is_finite_and_bounded() {
    let model = Model::new(&Beam::paper(), 2000);
    let amplitude = (2.0 / (model.beam.rho * model.beam.l)).sqrt();
    for mode in model.modes.iter().rev().take(5) {
        for i in 0..=200 {
            let x = model.beam.l * i as f64 / 200.0;
            let s = mode.shape(x);
            let mu = mode.wavenumber();
            assert!(s.w.is_finite() && s.dw.is_finite() && s.ddw.is_finite());
            assert!(s.w.abs() < 2.0 * amplitude && s.ddw.abs() < 2.0 * amplitude * mu * mu);
        }
    }
}
