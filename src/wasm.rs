//! The WebAssembly API: converts JS values to and from the core's types and
//! delegates; no mathematics here.
//!
//! - `analyze(scenario)`: the analysis of contract.md as a plain JS object,
//!   simulation series as Float64Array; a refused scenario throws an Error
//!   whose message names the field.
//! - `Analyzer`: the same, keeping the solved spectrum between calls so that a
//!   change of gains, inputs, initial state or horizon does not solve the
//!   eigenproblem again.

use crate::error::InputError;
use crate::report::Analysis;
use crate::scenario::Scenario;
use crate::scenario::json::{Json, too_many_items};
use crate::scenario::limits::MAX_ITEMS;
use crate::simulate::{Rows, Simulation};
use crate::{Model, analyze as analyze_scenario};
use js_sys::{Array, Float64Array, Object, Reflect};
use serde::Serialize;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TYPES: &'static str = include_str!("../www/types.d.ts");

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(js_namespace = console, js_name = error)]
    fn console_error(message: &str);
}

/// Installs a panic hook that reports a panic on the console (and as the
/// message of the RuntimeError the page catches) instead of an opaque trap.
#[wasm_bindgen(start)]
pub fn start() {
    std::panic::set_hook(Box::new(|info| {
        console_error(&format!("beam-observer: internal error (please report): {info}"));
    }));
}

fn input_error(e: InputError) -> JsError {
    JsError::new(&e.to_string())
}

/// Deepest nesting a scenario value may have (a scenario itself is four
/// levels deep): deeper, or circular, values are refused by name instead of
/// exhausting the stack (which left the module unusable).
const MAX_DEPTH: usize = 32;

/// The scenario of a JS value, or the message naming the bad field.
fn parse_scenario(value: JsValue) -> Result<Scenario, String> {
    let json = if value.is_undefined() || value.is_null() { Json::Object(Vec::new()) } else { json_of(&value, "scenario", 0)? };
    Scenario::from_json(&json).map_err(|e| e.to_string())
}

/// A JS value as [`Json`], iteratively bounded ([`MAX_DEPTH`]): numbers
/// (NaN and infinities kept, for the scenario reader to refuse by name),
/// strings, booleans, null and undefined (both mean "absent": the
/// default), arrays and typed arrays (as arrays of numbers), plain objects
/// (a Proxy is read through its traps, like the object it presents). A
/// BigInt, a Map, a Set, a function, a symbol or a class instance is
/// refused, naming the path.
fn json_of(value: &JsValue, path: &str, depth: usize) -> Result<Json, String> {
    if depth > MAX_DEPTH {
        return Err(format!("{path}: is nested deeper than {MAX_DEPTH} levels (a circular or runaway value?)"));
    }
    if value.is_undefined() || value.is_null() {
        return Ok(Json::Null);
    }
    if let Some(b) = value.as_bool() {
        return Ok(Json::Bool(b));
    }
    if let Some(x) = value.as_f64() {
        return Ok(Json::Number(x));
    }
    if let Some(text) = value.as_string() {
        return Ok(Json::String(text));
    }
    if value.is_bigint() {
        return Err(format!("{path}: must be a number, not a BigInt (write 8, not 8n)"));
    }
    if value.is_function() || value.is_symbol() {
        return Err(format!("{path}: must be a number, string, boolean, array or object (got a {})", if value.is_function() { "function" } else { "symbol" }));
    }
    // every read goes through Reflect (it reports a throwing getter or Proxy
    // trap as an error instead of unwinding through the wasm frames)
    let read = |key: &JsValue| Reflect::get(value, key).map_err(|e| format!("{path}: cannot be read ({})", describe(&e)));
    // Array.isArray throws on a revoked Proxy: caught, and named
    let is_array = checked_is_array(value).map_err(|e| format!("{path}: cannot be read ({})", describe(&e)))?;
    if is_array || js_sys::ArrayBuffer::is_view(value) {
        let length = read(&JsValue::from_str("length"))?.as_f64().unwrap_or(0.0);
        // refused by its length before a value of it is read
        if length > MAX_ITEMS as f64 {
            return Err(format!("{path}: {}", too_many_items(length)));
        }
        let length = length as u32;
        let mut out = Vec::with_capacity(length as usize);
        for i in 0..length {
            let item = read(&JsValue::from(i))?;
            out.push(json_of(&item, &format!("{path}[{i}]"), depth + 1)?);
        }
        return Ok(Json::Array(out));
    }
    let object: &Object = value.unchecked_ref();
    let prototype = Reflect::get_prototype_of(value).map_err(|e| format!("{path}: cannot be read ({})", describe(&e)))?;
    if !(prototype.is_null() || prototype == Object::get_prototype_of(&Object::new())) {
        let name = Reflect::get(&prototype, &JsValue::from_str("constructor"))
            .and_then(|c| Reflect::get(&c, &JsValue::from_str("name")))
            .ok()
            .and_then(|n| n.as_string())
            .unwrap_or_else(|| "object".into());
        return Err(format!("{path}: must be a plain object (got a {name}: write an object literal {{...}})"));
    }
    let keys = Reflect::own_keys(object).map_err(|e| format!("{path}: cannot be read ({})", describe(&e)))?;
    let mut entries = Vec::with_capacity(keys.length() as usize);
    for key in keys.iter() {
        // symbol keys are not fields
        let Some(name) = key.as_string() else { continue };
        let child = if path == "scenario" { name.clone() } else { format!("{path}.{name}") };
        let item = read(&key)?;
        // undefined members count as absent, as JSON.stringify drops them
        if item.is_undefined() {
            continue;
        }
        entries.push((name, json_of(&item, &child, depth + 1)?));
    }
    Ok(Json::Object(entries))
}

#[wasm_bindgen]
extern "C" {
    /// Array.isArray, its exception caught (a revoked Proxy throws).
    #[wasm_bindgen(js_namespace = Array, js_name = isArray, catch)]
    fn checked_is_array(value: &JsValue) -> Result<bool, JsValue>;
}

/// A thrown JS value's message.
fn describe(e: &JsValue) -> String {
    e.dyn_ref::<js_sys::Error>().map(|e| String::from(e.message())).or_else(|| e.as_string()).unwrap_or_else(|| "an exception".into())
}

fn read_scenario(value: JsValue) -> Result<Scenario, JsError> {
    parse_scenario(value).map_err(|message| JsError::new(&message))
}

fn series(values: &[f64]) -> JsValue {
    Float64Array::from(values).into()
}

/// Per-mode, per-sensor or per-frame series as an Array of Float64Array
/// views of one ArrayBuffer: all the rows copied out of wasm memory at once,
/// into a buffer the engine need not zero first (`new Float64Array(view)`;
/// a zeroed buffer filled row by row took 1.4x as long for the 2.1 M values
/// of N = 20 over 20001 samples), and one allocation for the animation
/// field's hundreds of short rows.
fn series_list(rows: &Rows) -> JsValue {
    let buffer = Float64Array::from(rows.as_slice());
    let width = rows.width() as u32;
    (0..rows.len() as u32).map(|i| buffer.subarray(i * width, (i + 1) * width)).collect::<Array>().into()
}

fn set(object: &Object, key: &str, value: &JsValue) -> Result<(), JsError> {
    Reflect::set(object, &JsValue::from_str(key), value).map(|_| ()).map_err(|_| JsError::new("cannot build the result object"))
}

fn simulation_object(s: &Simulation) -> Result<JsValue, JsError> {
    let o = Object::new();
    set(&o, "t", &series(&s.t))?;
    set(&o, "error_norm2", &series(&s.error_norm2))?;
    set(&o, "lyapunov", &series(&s.lyapunov))?;
    set(&o, "deflection_error2", &series(&s.deflection_error2))?;
    for (key, rows) in
        [("mode_error_energy", &s.mode_error_energy), ("q", &s.q), ("p", &s.p), ("q_hat", &s.q_hat), ("p_hat", &s.p_hat), ("y", &s.y), ("y_hat", &s.y_hat)]
    {
        set(&o, key, &series_list(rows))?;
    }
    if let Some(field) = &s.field {
        let f = Object::new();
        set(&f, "x", &series(&field.x))?;
        set(&f, "t", &series(&field.t))?;
        set(&f, "w", &series_list(&field.w))?;
        set(&f, "w_hat", &series_list(&field.w_hat))?;
        set(&o, "field", &f.into())?;
    }
    if let Some(c) = &s.control {
        set(&o, "u", &series_list(&c.u))?;
        set(&o, "energy", &series(&c.energy))?;
        set(&o, "open_loop_energy", &series(&c.open_loop_energy))?;
        set(&o, "propagation", &JsValue::from_str(c.propagation))?;
    }
    Ok(o.into())
}

/// The frequency response with its series as Float64Array.
fn frequency_object(f: &crate::frequency::Frequency) -> Result<JsValue, JsError> {
    let o = Object::new();
    set(&o, "omega", &series(&f.omega))?;
    let responses = |rows: &[Vec<crate::frequency::Response>]| -> Result<JsValue, JsError> {
        let outer = Array::new();
        for row in rows {
            let inner = Array::new();
            for r in row {
                let pair = Object::new();
                set(&pair, "re", &series(&r.re))?;
                set(&pair, "im", &series(&r.im))?;
                inner.push(&pair);
            }
            outer.push(&inner);
        }
        Ok(outer.into())
    };
    set(&o, "exact", &responses(&f.exact)?)?;
    set(&o, "galerkin", &responses(&f.galerkin)?)?;
    if let Some(c) = &f.closed_loop {
        set(&o, "closed_loop", &responses(c)?)?;
    }
    let serializer = serde_wasm_bindgen::Serializer::json_compatible();
    let zeros = f.zeros.serialize(&serializer).map_err(|e| JsError::new(&format!("cannot convert the analysis: {e}")))?;
    set(&o, "zeros", &zeros)?;
    let poles = f.poles.serialize(&serializer).map_err(|e| JsError::new(&format!("cannot convert the analysis: {e}")))?;
    set(&o, "poles", &poles)?;
    Ok(o.into())
}

/// The analysis as a plain object, the long series (the simulation's, the
/// mode shapes, the frequency response) as Float64Array.
fn to_js(mut analysis: Analysis) -> Result<JsValue, JsError> {
    let simulation = analysis.simulation.take();
    let shapes = analysis.shapes.take();
    let frequency = analysis.frequency.take();
    let serializer = serde_wasm_bindgen::Serializer::json_compatible();
    let value = analysis.serialize(&serializer).map_err(|e| JsError::new(&format!("cannot convert the analysis: {e}")))?;
    if let Some(s) = &simulation {
        set(value.unchecked_ref(), "simulation", &simulation_object(s)?)?;
    }
    if let Some(shapes) = &shapes {
        let o = Object::new();
        set(&o, "x", &series(&shapes.x))?;
        set(&o, "w", &series_list(&shapes.w))?;
        set(&o, "ddw", &series_list(&shapes.ddw))?;
        set(value.unchecked_ref(), "shapes", &o.into())?;
    }
    if let Some(f) = &frequency {
        set(value.unchecked_ref(), "frequency", &frequency_object(f)?)?;
    }
    Ok(value)
}

/// The analysis of a scenario (contract.md). Throws an Error naming the
/// field of a refused scenario.
#[wasm_bindgen(unchecked_return_type = "Analysis")]
pub fn analyze(#[wasm_bindgen(unchecked_param_type = "Scenario")] scenario: JsValue) -> Result<JsValue, JsError> {
    let scenario = read_scenario(scenario)?;
    to_js(analyze_scenario(&scenario).map_err(input_error)?)
}

/// Validates a scenario without computing anything: the error message, or
/// undefined when the scenario is valid.
#[wasm_bindgen(js_name = validate)]
pub fn validate(#[wasm_bindgen(unchecked_param_type = "Scenario")] scenario: JsValue) -> Option<String> {
    parse_scenario(scenario).err()
}

/// An analyser that keeps the spectrum of the last beam.
#[wasm_bindgen]
#[derive(Default)]
pub struct Analyzer {
    model: Option<Model>,
    solves: u32,
}

#[wasm_bindgen]
impl Analyzer {
    #[wasm_bindgen(constructor)]
    pub fn new() -> Analyzer {
        Analyzer::default()
    }

    /// The analysis of `scenario`, re-solving the spectrum only when the beam
    /// or the number of modes needs it; `progress`, when given, hears how far
    /// it is (a number from 0 to 1, at most once per percent); `early`, when
    /// given, hears the analysis without its simulation before a loop with
    /// spillover is simulated (`Model::analyze_with`).
    #[wasm_bindgen(unchecked_return_type = "Analysis")]
    pub fn analyze(
        &mut self,
        #[wasm_bindgen(unchecked_param_type = "Scenario")] scenario: JsValue,
        progress: Option<js_sys::Function>,
        early: Option<js_sys::Function>,
    ) -> Result<JsValue, JsError> {
        match progress {
            Some(callback) => {
                crate::progress::with_hook(move |x| drop(callback.call1(&JsValue::NULL, &JsValue::from_f64(x))), || self.analyze_now(scenario, early))
            }
            None => self.analyze_now(scenario, early),
        }
    }

    /// How many times this analyser has solved the spectral problem.
    #[wasm_bindgen(getter)]
    pub fn solves(&self) -> u32 {
        self.solves
    }
}

impl Analyzer {
    fn analyze_now(&mut self, scenario: JsValue, early: Option<js_sys::Function>) -> Result<JsValue, JsError> {
        let scenario = read_scenario(scenario)?;
        let model = match self.model.take() {
            Some(model) if model.covers(&scenario) => model,
            _ => {
                self.solves += 1;
                Model::new(&scenario.beam, Model::modes_needed(&scenario))
            }
        };
        // the early analysis goes to JS as it comes (a conversion that
        // fails is not the analysis's failure: it is dropped)
        let mut hear = |analysis| {
            if let (Some(callback), Ok(value)) = (&early, to_js(analysis)) {
                drop(callback.call1(&JsValue::NULL, &value));
            }
        };
        let result = model.analyze_with(&scenario, if early.is_some() { Some(&mut hear) } else { None });
        self.model = Some(model);
        to_js(result.map_err(input_error)?)
    }
}
