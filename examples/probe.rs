use beam_observer::*;
fn main() {
    let text = std::env::args().nth(1).unwrap();
    let scenario = scenario::Scenario::from_text(&text).unwrap();
    let model = Model::new(&scenario.beam, scenario.modes);
    let plant = galerkin::Galerkin::new(&model.modes, scenario.beam.l0, &scenario.sensors, &scenario.actuators);
    let o = observer::observer(&plant, &scenario.gamma).unwrap();
    for r in &o.spectrum.roots { println!("root {:?} anchor {:?} u {:?}", r.s, r.anchor, r.u); }
    let b = observer::balanced_error_matrix(&o.spectrum.omega, &o.spectrum.g);
    println!("B = {b}");
    let m = modal::Modal::new(&o.spectrum);
    println!("modal: {:?}", m.is_some());
    if let Some(m) = m {
        for t in [0.0, 0.01, 0.02, 1.0] {
            let p = m.propagator(t);
            println!("t = {t}: Phi = {p} norm2 = {}", p.clone().singular_values().max());
        }
    }
}
#[allow(dead_code)]
fn unused() {}
