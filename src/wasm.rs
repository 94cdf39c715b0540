//! The WebAssembly API: converts JS values to and from the core's types and
//! delegates; no mathematics here.
//!
//! - `analyze(scenario)`: the analysis of contract.md as a plain JS object,
//!   simulation series as Float64Array; a refused scenario throws an Error
//!   whose message names the field.
//! - `Analyzer`: the same, keeping the solved spectrum between calls so that a
//!   change of gains, inputs, initial state or horizon does not solve the
//!   eigenproblem again.

use crate::analysis::Analysis;
use crate::error::InputError;
use crate::json::Json;
use crate::scenario::Scenario;
use crate::simulate::Simulation;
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

/// The scenario of a JS value, or the message naming the bad field.
fn parse_scenario(value: JsValue) -> Result<Scenario, String> {
    let json: Json = if value.is_undefined() || value.is_null() {
        Json::Object(Vec::new())
    } else {
        serde_wasm_bindgen::from_value(value)
            .map_err(|e| format!("scenario: must be a plain object of numbers, strings, arrays and objects ({e})"))?
    };
    Scenario::from_json(&json).map_err(|e| e.to_string())
}

fn read_scenario(value: JsValue) -> Result<Scenario, JsError> {
    parse_scenario(value).map_err(|message| JsError::new(&message))
}

fn series(values: &[f64]) -> JsValue {
    Float64Array::from(values).into()
}

/// Per-mode, per-sensor or per-frame series as an Array of Float64Array
/// views of one ArrayBuffer: one allocation and copy out of wasm memory
/// for all rows (the animation's field has hundreds of short rows).
fn series_list(rows: &[Vec<f64>]) -> JsValue {
    let mut values = Vec::with_capacity(rows.iter().map(Vec::len).sum());
    for row in rows {
        values.extend_from_slice(row);
    }
    let buffer = Float64Array::from(values.as_slice());
    let mut start = 0u32;
    rows.iter()
        .map(|row| {
            let end = start + row.len() as u32;
            let view = buffer.subarray(start, end);
            start = end;
            view
        })
        .collect::<Array>()
        .into()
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
    for (key, rows) in [
        ("mode_error_energy", &s.mode_error_energy),
        ("q", &s.q),
        ("p", &s.p),
        ("q_hat", &s.q_hat),
        ("p_hat", &s.p_hat),
        ("y", &s.y),
        ("y_hat", &s.y_hat),
    ] {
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
    Ok(o.into())
}

/// The analysis as a plain object, the long series as Float64Array.
fn to_js(mut analysis: Analysis) -> Result<JsValue, JsError> {
    let simulation = analysis.simulation.take();
    let serializer = serde_wasm_bindgen::Serializer::json_compatible();
    let value = analysis.serialize(&serializer).map_err(|e| JsError::new(&format!("cannot convert the analysis: {e}")))?;
    if let Some(s) = &simulation {
        set(value.unchecked_ref(), "simulation", &simulation_object(s)?)?;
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
    /// or the number of modes needs it.
    #[wasm_bindgen(unchecked_return_type = "Analysis")]
    pub fn analyze(&mut self, #[wasm_bindgen(unchecked_param_type = "Scenario")] scenario: JsValue) -> Result<JsValue, JsError> {
        let scenario = read_scenario(scenario)?;
        let model = match self.model.take() {
            Some(model) if model.covers(&scenario) => model,
            _ => {
                self.solves += 1;
                Model::new(&scenario.beam, Model::modes_needed(&scenario))
            }
        };
        let result = model.analyze(&scenario);
        self.model = Some(model);
        to_js(result.map_err(input_error)?)
    }

    /// How many times this analyser has solved the spectral problem.
    #[wasm_bindgen(getter)]
    pub fn solves(&self) -> u32 {
        self.solves
    }
}
