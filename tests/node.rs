//! `wasm-pack test --node`: the wasm API on the paper preset, bad input,
//! node modes, the spectrum kept by `Analyzer`, and parity with the native
//! build (tests/fixtures/parity-analysis.json is the native CLI's output for
//! parity-scenario.json; tests/parity.rs checks that it is current).
#![cfg(target_arch = "wasm32")]

use beam_observer::wasm::{Analyzer, analyze, validate};
use js_sys::{Array, Float64Array, JSON, Reflect};
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::wasm_bindgen_test;

/// The paper preset's eigenvalues (model.md), from the fixture every suite reads.
fn paper_eigenvalues() -> Vec<f64> {
    let fixture: serde_json::Value = serde_json::from_str(include_str!("fixtures/paper.json")).expect("tests/fixtures/paper.json");
    serde_json::from_value(fixture["eigenvalues"].clone()).expect("six eigenvalues")
}

fn js(text: &str) -> JsValue {
    JSON::parse(text).expect("test JSON parses")
}

fn get(value: &JsValue, path: &str) -> JsValue {
    path.split('.').fold(value.clone(), |v, key| Reflect::get(&v, &JsValue::from_str(key)).expect("field"))
}

fn numbers(value: &JsValue) -> Vec<f64> {
    if let Some(typed) = value.dyn_ref::<Float64Array>() {
        return typed.to_vec();
    }
    Array::from(value).iter().map(|v| v.as_f64().expect("number")).collect()
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

#[wasm_bindgen_test]
fn paper_preset_eigenvalues() {
    let analysis = analyze(js("{}")).map_err(JsValue::from).expect("analysis");
    let eigenvalues = numbers(&get(&analysis, "eigenvalues"));
    assert_eq!(eigenvalues.len(), 6);
    for (e, r) in eigenvalues.iter().zip(paper_eigenvalues()) {
        assert!(relative(*e, r) < 1e-12, "{e} vs {r}");
    }
    let error_norm2 = get(&analysis, "simulation.error_norm2");
    assert!(error_norm2.is_instance_of::<Float64Array>(), "series are Float64Array");
    assert_eq!(numbers(&error_norm2).len(), 2001);
    assert_eq!(get(&analysis, "observability.rank").as_f64(), Some(12.0));
}

#[wasm_bindgen_test]
fn bad_input_throws_an_error_naming_the_field() {
    for (scenario, field) in [
        (r#"{"beam": {"l0": 2.1}}"#, "beam.l0"),
        (r#"{"observer": {"gamma": -1}}"#, "observer.gamma"),
        (r#"{"sensors": [{"kind": "laser"}]}"#, "sensors[0].kind"),
        (r#"{"simulation": {"samples": 1}}"#, "simulation.samples"),
    ] {
        let error = analyze(js(scenario)).map(|_| ()).map_err(JsValue::from).expect_err("refused");
        let error: js_sys::Error = error.dyn_into().expect("a JS Error");
        let message = String::from(error.message());
        assert!(message.starts_with(field), "{message}");
        assert_eq!(validate(js(scenario)).as_deref(), Some(message.as_str()));
    }
    // NaN reaches the core from JS (JSON cannot carry it) and is refused too
    let scenario = js(r#"{"beam": {"l0": 1}}"#);
    Reflect::set(&get(&scenario, "beam"), &"l0".into(), &JsValue::from_f64(f64::NAN)).expect("set");
    assert!(validate(scenario).expect("refused").starts_with("beam.l0"));
    assert_eq!(validate(js("{}")), None);
}

#[wasm_bindgen_test]
fn node_modes_at_half_length_are_unobservable() {
    let analysis = analyze(js(r#"{"beam": {"l0": 0.9375}, "modes": 10, "simulation": false}"#)).map_err(JsValue::from).expect("analysis");
    let unobservable = numbers(&get(&analysis, "observability.unobservable_modes"));
    assert_eq!(unobservable.len(), 5);
    let modes = Array::from(&get(&analysis, "modes"));
    for index in unobservable {
        let mode = modes.get(index as u32 - 1);
        assert_eq!(get(&mode, "kind").as_string().as_deref(), Some("node"));
        assert_eq!(get(&mode, "w_l0").as_f64(), Some(0.0));
    }
    assert_eq!(get(&analysis, "observability.observable").as_bool(), Some(false));
}

#[wasm_bindgen_test]
fn analyzer_keeps_the_spectrum_while_only_gains_change() {
    let mut analyzer = Analyzer::new();
    for gamma in [3.0, 10.0, 100.0] {
        let scenario = js(&format!(r#"{{"observer": {{"gamma": {gamma}}}}}"#));
        let analysis = analyzer.analyze(scenario, None, None).map_err(JsValue::from).expect("analysis");
        let f = Array::from(&Array::from(&get(&analysis, "observer.F")).get(0)).get(0).as_f64().expect("F");
        let c = numbers(&get(&Array::from(&get(&analysis, "modes")).get(0), "c"))[0];
        assert!(relative(f, gamma * c / paper_eigenvalues()[0]) < 1e-12);
    }
    assert_eq!(analyzer.solves(), 1);
    analyzer.analyze(js(r#"{"beam": {"m": 0.05}}"#), None, None).map_err(JsValue::from).expect("analysis");
    assert_eq!(analyzer.solves(), 2);
    // a bad scenario leaves the analyser usable
    assert!(analyzer.analyze(js(r#"{"modes": 0}"#), None, None).is_err());
    analyzer.analyze(js(r#"{"beam": {"m": 0.05}, "modes": 4}"#), None, None).map_err(JsValue::from).expect("analysis");
    assert_eq!(analyzer.solves(), 2);
}

/// A loop with spillover hands its analysis without the simulation to the
/// `early` callback, once, with the loop's spectrum the final analysis
/// reports; a loop without spillover hands nothing.
#[wasm_bindgen_test]
fn a_loop_with_spillover_is_heard_first_in_wasm() {
    let mut analyzer = Analyzer::new();
    let heard = Array::new();
    let push = js_sys::Function::new_with_args("a", "this.push(a)").bind0(&heard);
    let spillover = r#"{"modes": 4, "actuators": [{"kind": "piezo_patch", "from": 0.2, "to": 0.9}], "observer": {"gamma": 3e5},
        "control": {"kind": "lqr", "state_weight": 1e4, "input_weight": 1e-4}, "simulation": {"plant_modes": 10, "samples": 101, "horizon": 0.1}}"#;
    let analysis = analyzer.analyze(js(spillover), None, Some(push.clone())).map_err(JsValue::from).expect("analysis");
    assert_eq!(heard.length(), 1);
    let early = heard.get(0);
    assert!(get(&early, "simulation").is_undefined() && !get(&analysis, "simulation").is_undefined());
    let spectrum = |a: &JsValue| -> Vec<f64> { Array::from(&get(a, "control.closed_loop_eigenvalues")).iter().flat_map(|z| numbers(&z)).collect() };
    assert_eq!(spectrum(&early), spectrum(&analysis));
    assert_eq!(spectrum(&analysis).len(), 2 * (2 * 10 + 2 * 4));
    analyzer.analyze(js(r#"{"control": {"kind": "lqr"}}"#), None, Some(push)).map_err(JsValue::from).expect("analysis");
    assert_eq!(heard.length(), 1, "no spillover: nothing heard early");
}

/// Every number of the wasm analysis equals the native one to 1e-12 of its
/// scale: the number itself, or for a series its largest entry; for the
/// simulation, the largest plant state |q|, |p| (libm's sin and cos differ in
/// the last bit between the two targets, and q_hat = q - e cancels digits).
/// The parity scenario has 101 samples, so that the wasm build's own block
/// product (blocks of 32 samples, `kernel::block_product`) is exercised.
fn compare(path: &str, wasm: &JsValue, native: &JsValue) {
    compare_scaled(path, wasm, native, 0.0)
}

fn compare_scaled(path: &str, wasm: &JsValue, native: &JsValue, scale: f64) {
    if let Some(x) = native.as_f64() {
        let y = wasm.as_f64().unwrap_or_else(|| panic!("{path}: not a number"));
        assert!((x - y).abs() <= 1e-12 * x.abs().max(scale).max(1e-12), "{path}: wasm {y} vs native {x}");
    } else if Array::is_array(native) {
        let series_scale = Array::from(native).iter().filter_map(|v| v.as_f64()).fold(scale, |m, v| m.max(v.abs()));
        let wasm_items: Vec<JsValue> = if let Some(t) = wasm.dyn_ref::<Float64Array>() {
            t.to_vec().into_iter().map(JsValue::from_f64).collect()
        } else {
            Array::from(wasm).iter().collect()
        };
        let native_items: Vec<JsValue> = Array::from(native).iter().collect();
        assert_eq!(wasm_items.len(), native_items.len(), "{path}: lengths");
        for (i, (w, n)) in wasm_items.iter().zip(&native_items).enumerate() {
            compare_scaled(&format!("{path}[{i}]"), w, n, series_scale);
        }
    } else if native.is_object() {
        let keys = js_sys::Object::keys(native.unchecked_ref::<js_sys::Object>());
        for key in keys.iter() {
            let key = key.as_string().expect("key");
            let n = Reflect::get(native, &key.clone().into()).expect("native field");
            let w = Reflect::get(wasm, &key.clone().into()).expect("wasm field");
            compare_scaled(&format!("{path}.{key}"), &w, &n, scale);
        }
    } else {
        assert_eq!(wasm.as_string(), native.as_string(), "{path}");
        assert_eq!(wasm.as_bool(), native.as_bool(), "{path}");
    }
}

#[wasm_bindgen_test]
fn parity_with_the_native_build() {
    let scenario = js(include_str!("fixtures/parity-scenario.json"));
    let native = js(include_str!("fixtures/parity-analysis.json"));
    let wasm = analyze(scenario).map_err(JsValue::from).expect("analysis");
    let native_simulation = get(&native, "simulation");
    let plant_scale = ["q", "p"]
        .iter()
        .flat_map(|key| Array::from(&get(&native_simulation, key)).iter().flat_map(|row| numbers(&row)).collect::<Vec<_>>())
        .fold(0.0, |m: f64, v| m.max(v.abs()));
    assert!(plant_scale > 0.1);
    compare_scaled("analysis.simulation", &get(&wasm, "simulation"), &native_simulation, plant_scale);
    // the rows of a per-mode or per-frame series are views of one buffer
    for key in ["q", "q_hat", "mode_error_energy", "y", "field.w", "field.w_hat"] {
        let rows: Vec<Float64Array> = Array::from(&get(&wasm, &format!("simulation.{key}"))).iter().map(|r| r.unchecked_into()).collect();
        assert!(rows.len() > 1, "{key}");
        assert!(rows.iter().all(|r| r.buffer() == rows[0].buffer()), "{key}: one buffer");
        let offsets: Vec<u32> = rows.iter().map(|r| r.byte_offset()).collect();
        assert!(offsets.windows(2).all(|w| w[1] == w[0] + rows[0].byte_length()), "{key}: consecutive rows");
    }
    Reflect::delete_property(native.unchecked_ref::<js_sys::Object>(), &"simulation".into()).expect("delete");
    compare("analysis", &wasm, &native);
}

/// Runs a JS snippet that builds a value (`return ...`).
fn build(body: &str) -> JsValue {
    js_sys::Function::new_no_args(body).call0(&JsValue::NULL).expect("the snippet runs")
}

fn refusal(value: JsValue) -> String {
    let error = analyze(value).map(|_| ()).map_err(JsValue::from).expect_err("refused");
    String::from(error.dyn_into::<js_sys::Error>().expect("a JS Error").message())
}

#[wasm_bindgen_test]
fn deep_circular_and_exotic_values_are_refused_by_name_and_leave_the_module_working() {
    let deep = build("let v = {}; let o = v; for (let i = 0; i < 10000; i++) { o.beam = {}; o = o.beam; } return v;");
    assert!(refusal(deep).contains("nested deeper than"), "deep");
    let circular = build("const s = {beam: {}}; s.beam.self = s; return s;");
    assert!(refusal(circular).starts_with("beam.self"), "circular");
    // twice more: the module is as it was (a valid call still works)
    for _ in 0..2 {
        refusal(build("let v = {}; let o = v; for (let i = 0; i < 10000; i++) { o.design = {}; o = o.design; } return v;"));
    }
    for (body, start, words) in [
        ("return {modes: 8n};", "modes", "BigInt"),
        ("return {beam: new Map([['l', 2]])};", "beam", "Map"),
        ("class B { constructor() { this.l = 2; } } return {beam: new B()};", "beam", "B"),
        ("return {sensors: [{kind: 'strain', at: () => 1}]};", "sensors[0].at", "function"),
        ("return {beam: {get l() { throw new Error('boom'); }}};", "beam", "boom"),
        // issue 41, 5: a revoked Proxy named no path; a typed array of 5e7
        // values was read in full (52 s, 1.75 GB) before its length was refused
        ("const p = Proxy.revocable({}, {}); p.revoke(); return {beam: p.proxy};", "beam: cannot be read", "revoked"),
        ("return {initial: {q: new Float64Array(5e7)}};", "initial.q: has 50000000 items", "at most 10000"),
        ("return {sensors: new Array(20000).fill({kind: 'displacement'})};", "sensors: has 20000 items", "at most 10000"),
    ] {
        let message = refusal(build(body));
        assert!(message.starts_with(start) && message.contains(words), "{body}: {message}");
    }
    let analysis = analyze(js("{}")).map_err(JsValue::from).expect("the module still works");
    assert_eq!(numbers(&get(&analysis, "eigenvalues")).len(), 6);
}

#[wasm_bindgen_test]
fn null_undefined_proxies_and_typed_arrays_read_as_documented() {
    // null and undefined both mean the default, as in the CLI's JSON
    let with_null = analyze(build("return {modes: null, beam: {l0: undefined}, simulation: false};")).map_err(JsValue::from).expect("analysis");
    assert_eq!(numbers(&get(&with_null, "eigenvalues")).len(), 6);
    // a Proxy is read through its traps, like the object it presents
    let proxied = analyze(build("return new Proxy({modes: 3, simulation: false}, {});")).map_err(JsValue::from).expect("analysis");
    assert_eq!(numbers(&get(&proxied, "eigenvalues")).len(), 3);
    // a typed array is an array of numbers
    let typed =
        analyze(build("return {modes: 2, initial: {q: new Float64Array([0.1, 0.2])}, simulation: {samples: 11}};")).map_err(JsValue::from).expect("analysis");
    assert_eq!(numbers(&get(&typed, "eigenvalues")).len(), 2);
}

#[wasm_bindgen_test]
fn degenerate_beams_are_refused_or_computed_never_a_trap() {
    for body in ["return {beam: {l: 1e40}};", "return {beam: {l0: 1.874999999999997}, modes: 2};", "return {beam: {m: 1e-300, kappa: 1e300}};"] {
        match analyze(build(body)) {
            Ok(a) => assert!(numbers(&get(&a, "eigenvalues")).iter().all(|x| *x > 0.0), "{body}"),
            Err(e) => {
                let message = String::from(JsValue::from(e).dyn_into::<js_sys::Error>().expect("a JS Error").message());
                assert!(message.starts_with("beam") || message.starts_with("observer"), "{body}: {message}");
            }
        }
    }
}

#[wasm_bindgen_test]
fn generated_scenarios_give_the_native_outcomes() {
    // tests/fixtures/generated-parity.json: generated scenarios with the
    // native build's outcome (tests/parity.rs keeps it current): the same
    // refusal message, or the same numbers to rounding
    let cases = js(include_str!("fixtures/generated-parity.json"));
    let (mut compared, mut controlled) = (0, 0);
    for case in Array::from(&cases).iter() {
        let text = get(&case, "scenario").as_string().expect("scenario text");
        let native = get(&case, "native");
        match analyze(js(&text)) {
            Err(e) => {
                let message = String::from(JsValue::from(e).dyn_into::<js_sys::Error>().expect("a JS Error").message());
                assert_eq!(Some(message), get(&native, "error").as_string(), "{text}");
            }
            Ok(a) => {
                assert!(get(&native, "error").is_undefined(), "{text}: native refused it");
                let eigenvalues = numbers(&get(&a, "eigenvalues"));
                for (w, n) in eigenvalues.iter().zip(numbers(&get(&native, "eigenvalues"))) {
                    assert!(relative(*w, n) < 1e-12, "{text}: eigenvalue {w} vs {n}");
                }
                let error = |v: &JsValue| Array::from(v).iter().map(|p| numbers(&p)).collect::<Vec<_>>();
                let (we, ne) = (error(&get(&a, "observer.error_eigenvalues")), error(&get(&native, "error_eigenvalues")));
                let scale = ne.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
                for (w, n) in we.iter().zip(&ne) {
                    assert!((w[0] - n[0]).abs() <= 1e-9 * scale && (w[1] - n[1]).abs() <= 1e-9 * scale, "{text}: {w:?} vs {n:?}");
                }
                assert_eq!(get(&a, "observability.rank").as_f64(), get(&native, "rank").as_f64(), "{text}");
                let native_loop = get(&native, "closed_loop");
                if !native_loop.is_null() {
                    let (wl, nl) = (error(&get(&a, "control.closed_loop_eigenvalues")), error(&native_loop));
                    let scale = nl.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
                    assert_eq!(wl.len(), nl.len(), "{text}");
                    // matched by nearness: a Schur decomposition may order them apart
                    for w in &wl {
                        let near = nl.iter().map(|n| (w[0] - n[0]).abs().max((w[1] - n[1]).abs())).fold(f64::INFINITY, f64::min);
                        assert!(near <= 1e-9 * scale, "{text}: loop eigenvalue {w:?} is {near:e} from the native ones");
                    }
                    // one verdict on every platform, by one method (issue 40, 1)
                    assert_eq!(get(&a, "control.loop_method").as_string(), get(&native, "loop_method").as_string(), "{text}");
                    assert_eq!(get(&a, "control.stable").as_bool(), get(&native, "stable").as_bool(), "{text}");
                    controlled += 1;
                }
                compared += 1;
            }
        }
    }
    assert!(compared >= 30 && controlled >= 15, "{compared} accepted scenarios compared, {controlled} with feedback");
}
