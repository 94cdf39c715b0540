use beam_observer::*;
fn main() {
    let text = std::env::args().nth(1).unwrap();
    let s: f64 = std::env::args().nth(2).map_or(1.0, |x| x.parse().unwrap());
    let scenario = scenario::Scenario::from_text(&text).unwrap();
    let model = Model::new(&scenario.beam, scenario.modes);
    let g = galerkin::Galerkin::new(&model.modes, scenario.beam.l0, &scenario.sensors, &scenario.actuators);
    let r = vec![1.0; g.inputs()];
    let t = std::time::Instant::now();
    let reg = lqr::lqr(&g, s, &r);
    println!("{:?}", t.elapsed());
    match reg {
        Ok(reg) => println!("method {} residual {:e} eig {:?}\nK row0 {:?}", reg.method, reg.residual, &reg.eigenvalues[..4.min(reg.eigenvalues.len())], reg.gain.row(0).iter().take(6).collect::<Vec<_>>()),
        Err(e) => println!("{e}"),
    }
}
