//! The mode shapes next to degenerate configurations against a 100-digit
//! reference (tests/fixtures/modes-reference.json, made by
//! tests/fixtures/modes_reference.py from the paper's 4 x 4 system with
//! mpmath, independent of the tool's Green's-function form): l0 from 1 ulp to
//! 1e-6 off the node of mode 75 and off l/2, kappa/m from 0 to 1e-6 off
//! lambda_3^0, l0 next to either hinge, and the paper preset. W, W', W'' at
//! every point to 1e-10 of the mode's amplitude sqrt(2/(rho l)) (times mu,
//! mu^2), lambda_j to rounding, and the observed/unseen verdict of the
//! shaker's sensor as the reference's W(l0) decides it.

use beam_observer::Model;
use beam_observer::estimate::observability::MARGIN_TOLERANCE;
use beam_observer::model::beam::Beam;
use beam_observer::scenario::Scenario;
use serde_json::Value;

fn number(v: &Value) -> f64 {
    match v {
        Value::String(s) => s.parse().expect("a decimal"),
        other => other.as_f64().expect("a number"),
    }
}

#[test]
fn mode_shapes_match_the_100_digit_reference_next_to_nodes_and_coincident_poles() {
    let fixture: Value = serde_json::from_str(include_str!("fixtures/modes-reference.json")).expect("fixture JSON");
    let mut worst = 0.0f64;
    let mut checked = 0;
    for case in fixture["cases"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let b = &case["beam"];
        let beam = Beam::new(Beam {
            l: number(&b["l"]),
            l0: number(&b["l0"]),
            e: number(&b["E"]),
            i: number(&b["I"]),
            rho: number(&b["rho"]),
            m: number(&b["m"]),
            kappa: number(&b["kappa"]),
            damping: Default::default(),
        })
        .expect("a valid beam");
        let modes = case["modes"].as_array().unwrap();
        let count = modes.iter().map(|m| m["mode"].as_u64().unwrap() as usize).max().unwrap();
        let model = Model::new(&beam, count);
        let amplitude = (2.0 / (beam.rho * beam.l)).sqrt();
        for reference in modes {
            let j = reference["mode"].as_u64().unwrap() as usize;
            let mode = &model.modes[j - 1];
            let lambda = number(&reference["lambda"]);
            assert!((mode.lambda - lambda).abs() <= 1e-14 * lambda, "{name}, mode {j}: lambda {} vs {lambda}", mode.lambda);
            let mu = mode.wavenumber();
            for point in reference["points"].as_array().unwrap() {
                let x = number(&point["x"]);
                let shape = mode.shape(x);
                for (got, key, unit) in [(shape.w, "w", 1.0), (shape.dw, "dw", mu), (shape.ddw, "ddw", mu * mu)] {
                    let error = (got - number(&point[key])).abs() / (amplitude * unit);
                    worst = worst.max(error);
                    assert!(error <= 1e-10, "{name}, mode {j}, {key}({x}) = {got} vs {} (error {error:.1e} of the amplitude)", number(&point[key]));
                    checked += 1;
                }
            }
        }
        // the shaker's displacement sensor sees a mode exactly when the
        // reference's W(l0) is above the tool's own margin
        let scenario = Scenario::from_text(&format!(
            r#"{{"beam": {{"l": {}, "l0": {}, "E": {}, "I": {}, "rho": {}, "m": {}, "kappa": {}}}, "modes": {count}, "simulation": false}}"#,
            beam.l, beam.l0, beam.e, beam.i, beam.rho, beam.m, beam.kappa
        ))
        .expect("scenario");
        let analysis = model.analyze(&scenario).expect("analysis");
        for reference in modes {
            let j = reference["mode"].as_u64().unwrap() as usize;
            let seen = number(&reference["w_l0_over_amplitude"]).abs() > 10.0 * MARGIN_TOLERANCE;
            let unseen = number(&reference["w_l0_over_amplitude"]).abs() < 0.1 * MARGIN_TOLERANCE;
            let observed = analysis.modes[j - 1].observed;
            if seen || unseen {
                assert_eq!(
                    observed,
                    seen,
                    "{name}, mode {j}: W(l0)/amplitude = {}, reported margin {}",
                    number(&reference["w_l0_over_amplitude"]),
                    analysis.modes[j - 1].margin
                );
            }
        }
    }
    assert!(checked > 1000, "{checked} values checked");
    eprintln!("worst shape error: {worst:.2e} of the amplitude over {checked} values");
}
