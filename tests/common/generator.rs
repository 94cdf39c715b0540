//! Scenarios drawn from the whole documented space (docs/scenario.md) by a
//! seeded generator of our own (a PCG32 stream, the same on every
//! platform): legal values across their ranges, biased toward the edges
//! users reach (a sensor a hair off a node, l0 next to a hinge, a body tuned
//! to a beam frequency, huge and tiny gains, many modes and sensors), and a
//! share of mutated, invalid ones (wrong types, out-of-range values,
//! unknown fields). Each is JSON text for `Scenario::from_text`.
#![allow(dead_code)]

use serde_json::{Map, Value, json};

pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        let mut r = Rng(seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407));
        r.next();
        r
    }

    pub fn next(&mut self) -> u32 {
        let old = self.0;
        self.0 = old.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        let x = (((old >> 18) ^ old) >> 27) as u32;
        x.rotate_right((old >> 59) as u32)
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        ((u64::from(self.next()) << 21) ^ u64::from(self.next() >> 11)) as f64 / (1u64 << 53) as f64
    }

    pub fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// log-uniform in [lo, hi] (lo, hi > 0)
    pub fn log(&mut self, lo: f64, hi: f64) -> f64 {
        (lo.ln() + (hi.ln() - lo.ln()) * self.unit()).exp()
    }

    pub fn int(&mut self, lo: usize, hi: usize) -> usize {
        lo + (self.unit() * (hi - lo + 1) as f64) as usize
    }

    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.int(0, items.len() - 1)]
    }
}

/// `x` moved by k ulps (k may be negative).
pub fn ulps(x: f64, k: i64) -> f64 {
    f64::from_bits((x.to_bits() as i64 + k) as u64)
}

/// A position on [0, l]: uniform, or a hair (1 ulp to 1e-6) off a node k l / n.
fn position(r: &mut Rng, l: f64, interior: bool) -> f64 {
    let x = if r.chance(0.3) {
        let n = r.int(2, 80);
        let k = r.int(1, n - 1);
        let node = l * k as f64 / n as f64;
        if r.chance(0.5) { ulps(node, r.int(0, 200) as i64 - 100) } else { node * (1.0 + r.log(1e-15, 1e-6) * if r.chance(0.5) { 1.0 } else { -1.0 }) }
    } else if r.chance(0.1) {
        // next to a hinge
        if r.chance(0.5) { l * r.log(1e-16, 1e-3) } else { l * (1.0 - r.log(1e-16, 1e-3)) }
    } else {
        r.uniform(0.0, l)
    };
    if interior { x.clamp(f64::MIN_POSITIVE, ulps(l, -1)) } else { x.clamp(0.0, l) }
}

fn signal(r: &mut Rng) -> Value {
    match r.int(0, 2) {
        0 => json!({"kind": "zero"}),
        1 => {
            json!({"kind": "sine", "amplitude": r.log(1e-6, 1e6) * if r.chance(0.2) { -1.0 } else { 1.0 }, "omega": if r.chance(0.1) { 0.0 } else { r.log(1e-3, 1e5) }, "phase": r.uniform(-7.0, 7.0)})
        }
        _ => json!({"kind": "step", "amplitude": r.log(1e-6, 1e6), "at": r.uniform(0.0, 30.0)}),
    }
}

/// A legal scenario.
pub fn legal(r: &mut Rng) -> Value {
    let l = if r.chance(0.6) { 1.875 } else { r.log(1e-2, 1e2) };
    let mut beam = Map::new();
    beam.insert("l".into(), json!(l));
    beam.insert("l0".into(), json!(if r.chance(0.2) { 1.4 * l / 1.875 } else { position(r, l, true) }));
    if r.chance(0.3) {
        beam.insert("E".into(), json!(r.log(1e6, 1e12)));
        beam.insert("I".into(), json!(r.log(1e-14, 1e-6)));
        beam.insert("rho".into(), json!(r.log(1e-2, 1e2)));
    }
    let m = if r.chance(0.15) { 0.0 } else { r.log(1e-6, 1e3) };
    beam.insert("m".into(), json!(m));
    let kappa = if r.chance(0.15) {
        0.0
    } else if r.chance(0.15) && m > 0.0 {
        // the body tuned to a bare-beam frequency, exactly or nearly
        let (e, i, rho) = (
            beam.get("E").and_then(Value::as_f64).unwrap_or(7.1e10),
            beam.get("I").and_then(Value::as_f64).unwrap_or(1.6875e-10),
            beam.get("rho").and_then(Value::as_f64).unwrap_or(0.5985),
        );
        let n = r.int(1, 8) as f64;
        m * e * i / rho * (n * std::f64::consts::PI / l).powi(4) * (1.0 + if r.chance(0.5) { 0.0 } else { r.log(1e-15, 1e-6) })
    } else {
        r.log(1e-3, 1e7)
    };
    beam.insert("kappa".into(), json!(kappa));
    let modes = if r.chance(0.7) {
        r.int(1, 12)
    } else if r.chance(0.7) {
        r.int(13, 100)
    } else if r.chance(0.8) {
        r.int(101, 600)
    } else {
        r.int(601, 2000)
    };
    let mut s = Map::new();
    s.insert("beam".into(), Value::Object(beam));
    s.insert("modes".into(), json!(modes));
    let sensor_count = if r.chance(0.05) { r.int(6, 300) } else { r.int(1, 4) };
    if sensor_count > 1 || r.chance(0.5) {
        let sensors: Vec<Value> = (0..sensor_count)
            .map(|_| match r.int(0, 2) {
                0 => {
                    if r.chance(0.3) {
                        json!({"kind": "displacement"})
                    } else {
                        json!({"kind": "displacement", "at": position(r, l, false)})
                    }
                }
                1 => json!({"kind": "strain", "at": position(r, l, false)}),
                _ => {
                    let (from, to) = span(r, l);
                    json!({"kind": "strain_patch", "from": from, "to": to})
                }
            })
            .collect();
        s.insert("sensors".into(), Value::Array(sensors));
    }
    let g: Vec<f64> = (0..sensor_count).map(|_| r.log(1e-12, 1e14)).collect();
    s.insert("observer".into(), if r.chance(0.5) { json!({"gamma": g[0]}) } else { json!({"gamma": g}) });
    let actuators = r.int(0, 3);
    if actuators > 0 {
        let patches: Vec<Value> = (0..actuators)
            .map(|_| {
                let (from, to) = span(r, l);
                json!({"kind": "piezo_patch", "from": from, "to": to})
            })
            .collect();
        s.insert("actuators".into(), Value::Array(patches));
    }
    let torques: Vec<Value> = (0..r.int(0, actuators)).map(|_| signal(r)).collect();
    s.insert("input".into(), json!({"force": signal(r), "torques": torques}));
    s.insert(
        "initial".into(),
        json!({"q": r.uniform(-1.0, 1.0), "p": r.uniform(-1.0, 1.0), "q_hat": if r.chance(0.5) { 0.0 } else { r.uniform(-1.0, 1.0) }, "p_hat": 0.0}),
    );
    if modes > 400 || r.chance(0.25) {
        s.insert("simulation".into(), json!(false));
    } else {
        let samples = if r.chance(0.9) { r.int(2, 5001) } else { r.int(5002, 200_001) };
        let plant = if r.chance(0.3) { r.int(modes, (modes * 4).min(400)) } else { modes };
        let mut sim = json!({"horizon": r.log(1e-3, 1e4), "samples": samples, "plant_modes": plant});
        if r.chance(0.2) {
            sim["field"] = json!({"points": r.int(2, 101), "every": r.int(1, 50)});
        }
        s.insert("simulation".into(), sim);
    }
    let mut design = Map::new();
    if r.chance(0.1) {
        design.insert("tuning".into(), json!({"points": r.int(2, 300)}));
    }
    if r.chance(0.1) {
        design.insert("placement".into(), json!({"points": r.int(2, 300)}));
    }
    if r.chance(0.1) {
        design.insert("kalman".into(), json!({"process": r.log(1e-6, 1e12), "measurement": r.log(1e-14, 1e2)}));
    }
    if !design.is_empty() {
        s.insert("design".into(), Value::Object(design));
    }
    if r.chance(0.2) {
        s.insert("output".into(), json!({"galerkin": r.chance(0.5), "shapes": r.int(2, 200)}));
    }
    // drawn last, so that the rest of each case is what it was before control
    if modes <= 60 && r.chance(0.2) {
        let control = if r.chance(0.8) {
            let weight = if r.chance(0.5) { json!(r.log(1e-6, 1e6)) } else { json!((0..=actuators).map(|_| r.log(1e-6, 1e6)).collect::<Vec<_>>()) };
            json!({"kind": "lqr", "state_weight": r.log(1e-6, 1e6), "input_weight": weight})
        } else {
            // up to gains too large for the loop's eigenvalues (refused)
            let scale = r.log(1e-6, 1e14);
            let k: Vec<Vec<f64>> = (0..=actuators).map(|_| (0..2 * modes).map(|_| scale * r.uniform(-1.0, 1.0)).collect()).collect();
            json!({"kind": "gain", "K": k})
        };
        s.insert("control".into(), control);
    }
    // drawn after everything else: Rayleigh damping, light to overdamped,
    // then a frequency response
    if r.chance(0.2) {
        let damping = damping(r);
        s["beam"]["damping"] = damping;
    }
    if r.chance(0.15) {
        let from = r.log(1e-3, 1e4);
        s.insert("frequency".into(), json!({"from": from, "to": from * r.log(2.0, 1e5), "points": r.int(2, 300)}));
    }
    // drawn after everything else (issue 34, 5): a strain patch and a piezo
    // patch a few ulps to 1e-6 of l wide, where the coefficient is the
    // difference of two nearly equal slopes
    if r.chance(0.1) {
        let patch = narrow_patch(r, l);
        let sensors = s.entry("sensors").or_insert_with(|| json!([{"kind": "displacement"}]));
        sensors.as_array_mut().expect("sensors").push(json!({"kind": "strain_patch", "from": patch.0, "to": patch.1}));
        if let Some(gamma) = s["observer"]["gamma"].as_array_mut() {
            gamma.push(json!(r.log(1e-3, 1e6)));
        }
    }
    // drawn after everything else (issue 41, 1): l0 a hair off a node of a
    // low mode k l / n, with enough modes to hold several of its multiples
    // (each a pole of D with a tiny residue beside a near root)
    if r.chance(0.1) {
        let n = r.int(2, 6);
        let k = r.int(1, n - 1);
        let node = l * k as f64 / n as f64;
        let l0 = if r.chance(0.5) {
            ulps(node, r.int(1, 2000) as i64 * if r.chance(0.5) { 1 } else { -1 })
        } else {
            node * (1.0 + r.log(1e-14, 1e-8) * if r.chance(0.5) { 1.0 } else { -1.0 })
        };
        s["beam"]["l0"] = json!(l0);
        let modes = s["modes"].as_u64().unwrap_or(6).max(3 * n as u64 + 1);
        s.insert("modes".into(), json!(modes));
        if let Some(plant) = s["simulation"]["plant_modes"].as_u64() {
            s["simulation"]["plant_modes"] = json!(plant.max(modes));
        }
    }
    if r.chance(0.1) && s.get("control").is_none_or(|c| c["kind"] == "lqr") {
        let patch = narrow_patch(r, l);
        let actuators = s.entry("actuators").or_insert_with(|| json!([]));
        actuators.as_array_mut().expect("actuators").push(json!({"kind": "piezo_patch", "from": patch.0, "to": patch.1}));
    }
    Value::Object(s)
}

/// A patch [from, to] between two positions on [0, l] (the whole beam
/// where they coincide).
fn span(r: &mut Rng, l: f64) -> (f64, f64) {
    let (a, b) = (position(r, l, false), position(r, l, false));
    if a < b {
        (a, b)
    } else if a > b {
        (b, a)
    } else {
        (0.0, l)
    }
}

/// A patch [from, to] on [0, l] a few ulps to 1e-6 of l wide.
fn narrow_patch(r: &mut Rng, l: f64) -> (f64, f64) {
    let from = position(r, l, true).min(0.999 * l);
    let to = if r.chance(0.5) { ulps(from, r.int(1, 64) as i64) } else { from + l * r.log(1e-15, 1e-6) };
    (from, to.min(l))
}

/// Rayleigh damping (issue 21): zeta of 1e-4 to 2e-2 at the first modes,
/// and sometimes enough to overdamp them, either term alone or both.
fn damping(r: &mut Rng) -> Value {
    match r.int(0, 3) {
        0 => json!({"alpha": r.log(1e-3, 10.0)}),
        1 => json!({"beta": r.log(1e-8, 1e-3)}),
        2 => json!({"alpha": r.log(1e-3, 10.0), "beta": r.log(1e-8, 1e-4)}),
        _ => json!({"alpha": r.log(10.0, 1e4)}),
    }
}

/// A legal scenario with one thing broken: a wrong type, a value out of
/// range, an unknown field.
pub fn mutated(r: &mut Rng) -> Value {
    let mut s = legal(r);
    let object = s.as_object_mut().expect("an object");
    match r.int(0, 8) {
        8 => {
            // a number beyond the core's range, or next to it
            let value: f64 = *r.pick(&[1e308, -1e308, 1e300, 1e101, -1e150]);
            match r.int(0, 5) {
                0 => object["beam"]["m"] = json!(value.abs()),
                1 => object["beam"]["l"] = json!(value.abs()),
                2 => object.insert("initial".into(), json!({"q": value})).map_or((), |_| ()),
                3 => object.insert("initial".into(), json!({"p_hat": value})).map_or((), |_| ()),
                4 => object.insert("frequency".into(), json!({"to": value.abs()})).map_or((), |_| ()),
                _ => object.insert("observer".into(), json!({"gamma": value.abs()})).map_or((), |_| ()),
            }
        }
        0 => {
            object.insert("modes".into(), json!(*r.pick(&[0.0, -1.0, 2.5, 2001.0, 1e300])));
        }
        1 => {
            object["beam"]["l0"] = json!(*r.pick(&[0.0, -1.0, 1e9]));
        }
        2 => {
            object.insert("sensors".into(), r.pick(&[json!(5), json!([null]), json!([]), json!([{"kind": "laser"}]), json!([{"kind": "strain"}])]).clone());
        }
        3 => {
            object.insert(r.pick(&["beams", "mode", "extra"]).to_string(), json!(1));
        }
        4 => {
            object["beam"]["length"] = json!(3);
        }
        5 => {
            object.insert("observer".into(), json!({"gamma": *r.pick(&[0.0, -3.0])}));
        }
        6 => {
            object.insert("simulation".into(), r.pick(&[json!({"samples": 1}), json!({"horizon": -1}), json!({"plant_modes": 0}), json!("yes")]).clone());
        }
        _ => {
            object.insert("actuators".into(), r.pick(&[json!(5), json!([{"kind": "piezo_patch", "from": 0.5, "to": 0.5}])]).clone());
        }
    }
    s
}

/// The i-th scenario of the stream of `seed`: one in five mutated.
pub fn scenario(seed: u64, i: u64) -> String {
    let mut r = Rng::new(seed ^ i.wrapping_mul(0x9E37_79B9_7F4A_7C15));
    let value = if r.chance(0.2) { mutated(&mut r) } else { legal(&mut r) };
    value.to_string()
}

/// A scenario of the feedback at its edges (issue 18): few observer modes
/// (so that no mode may be controllable), l0 on a node of the bare beam or
/// a few ulps off it, patches symmetric about a node, plants of up to four
/// times the observer's modes coupled strongly (wide patches, large gains
/// and weights), huge and slow beams, LQR or given gains, short
/// simulations or none.
pub fn feedback(r: &mut Rng) -> Value {
    let l = if r.chance(0.7) { 1.875 } else { r.log(1e-1, 1e3) };
    let modes = r.int(1, 6);
    let node = |r: &mut Rng| {
        let n = r.int(2, 8);
        let k = r.int(1, n - 1);
        let x = l * k as f64 / n as f64;
        if r.chance(0.5) { x } else { ulps(x, r.int(0, 8) as i64 - 4) }
    };
    let l0 = if r.chance(0.5) { node(r) } else { position(r, l, true) };
    let mut beam = json!({"l": l, "l0": l0});
    if r.chance(0.2) {
        beam["I"] = json!(r.log(1e-13, 1e-8));
        beam["m"] = json!(r.log(1e-3, 50.0));
        beam["kappa"] = json!(r.log(1e-10, 1e5));
    }
    let mut s = json!({"beam": beam, "modes": modes});
    let sensors: Vec<Value> = (0..r.int(1, 2))
        .map(|_| if r.chance(0.5) { json!({"kind": "displacement"}) } else { json!({"kind": "strain", "at": position(r, l, false)}) })
        .collect();
    let count = sensors.len();
    s["sensors"] = Value::Array(sensors);
    s["observer"] = json!({"gamma": (0..count).map(|_| r.log(1e-3, 1e8)).collect::<Vec<_>>()});
    let patches = r.int(0, 2);
    if patches > 0 {
        let items: Vec<Value> = (0..patches)
            .map(|_| {
                if r.chance(0.4) {
                    // symmetric about a node: the patch's b is a rounding of 0 there
                    let centre = node(r);
                    let half = r.uniform(0.0, centre.min(l - centre));
                    json!({"kind": "piezo_patch", "from": centre - half, "to": centre + half})
                } else {
                    let (a, b) = (r.uniform(0.0, l), r.uniform(0.0, l));
                    json!({"kind": "piezo_patch", "from": a.min(b), "to": if a == b { l } else { a.max(b) }})
                }
            })
            .collect();
        s["actuators"] = Value::Array(items);
    }
    if r.chance(0.3) {
        s["input"] = json!({"force": signal(r)});
    }
    if r.chance(0.3) {
        s["simulation"] = json!(false);
    } else {
        s["simulation"] = json!({"horizon": r.log(1e-2, 30.0), "samples": r.int(2, 301), "plant_modes": r.int(modes, 4 * modes)});
    }
    if r.chance(0.3) {
        s["beam"]["damping"] = damping(r);
    }
    if r.chance(0.2) {
        s["frequency"] = json!({"from": r.log(1e-2, 1e2), "to": r.log(1e3, 1e6), "points": r.int(2, 80)});
    }
    s["control"] = if r.chance(0.85) {
        json!({"kind": "lqr", "state_weight": r.log(1e-4, 1e8), "input_weight": r.log(1e-6, 1e4)})
    } else {
        let scale = r.log(1e-4, 1e6);
        json!({"kind": "gain", "K": (0..=patches).map(|_| (0..2 * modes).map(|_| scale * r.uniform(-1.0, 1.0)).collect::<Vec<f64>>()).collect::<Vec<_>>()})
    };
    // drawn last (issue 34, 1): short stiff beams with a stiff, light body,
    // whose lambda_j reach 1e16 (the loop's response was NaN for every
    // point), and grids next to a bare-beam resonance, where the plant's
    // T(s) is huge
    if r.chance(0.25) {
        let l = r.log(1e-2, 1e-1);
        s["beam"] = json!({"l": l, "l0": position(r, l, true), "E": r.log(1e8, 1e11), "I": r.log(1e-6, 1e-5), "rho": r.log(1e-2, 1.0), "m": r.log(1e-7, 1e-4), "kappa": r.log(1e10, 1e15)});
        s["simulation"] = json!(false);
        s.as_object_mut().expect("object").remove("actuators");
        s.as_object_mut().expect("object").remove("input");
        if s["control"]["kind"] == "gain" {
            s["control"] = json!({"kind": "lqr", "input_weight": r.log(1e-2, 1e3)});
        }
        s["frequency"] = json!(true);
    }
    if r.chance(0.2) && s.get("frequency").is_some_and(|f| f != &json!(true)) {
        let beam = &s["beam"];
        let value = |key: &str, default: f64| beam[key].as_f64().unwrap_or(default);
        let (l, e, i, rho) = (value("l", 1.875), value("E", 7.1e10), value("I", 1.6875e-10), value("rho", 0.5985));
        let n = r.int(1, 2 * modes) as f64;
        let omega = (e * i / rho).sqrt() * (n * std::f64::consts::PI / l).powi(2);
        let offset = r.log(1e-12, 1e-4);
        s["frequency"] = json!({"from": omega * (1.0 - offset), "to": omega * (1.0 + offset), "points": r.int(2, 5)});
    }
    s
}

/// The i-th scenario of the feedback stream of `seed`.
pub fn feedback_scenario(seed: u64, i: u64) -> String {
    let mut r = Rng::new(seed ^ i.wrapping_mul(0xD1B5_4A32_D192_ED03));
    feedback(&mut r).to_string()
}
