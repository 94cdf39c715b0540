//! The core's C ABI, for hosts that are not JavaScript: the Python package
//! runs it in the kernel through wasmtime, compiled for wasm32 with
//! `--features ffi` (scripts/build.sh), the same source and target as the
//! page's core, so both compute the same bits. Conversion only, no
//! mathematics here (as in `wasm`).
//!
//! A call puts the scenario's JSON text into memory the host allocated
//! ([`bo_alloc`]) and calls [`bo_analyze`], which returns 0 with the
//! analysis, or 2 with the refusal message (`field: message`, the CLI's).
//! The analysis comes as JSON text in which every array of real numbers
//! (nested arrays of one length: a matrix; `null` entries: NaN) is replaced
//! by `{"__array__": [offset, length]}` or `{"__array__": [offset, rows,
//! columns]}` into one buffer of doubles ([`bo_data_ptr`]), so that a host
//! reads the long series without parsing their digits; arrays of integers
//! (1-based mode numbers) stay in the text. A non-finite number, which JSON
//! cannot hold, may be sent as the string "\u{0}nan", "\u{0}inf" or
//! "\u{0}-inf": the scenario's reader then refuses it by name as it does
//! JavaScript's NaN. The model solved last is kept between calls, as the
//! wasm API's `Analyzer` keeps it, so that a sweep over gains or inputs does
//! not solve the spectrum again. The host hears the progress of a long
//! analysis through its import `beam_observer.progress(fraction)`; after a
//! panic (a trap) [`bo_panic_ptr`] holds its message.

use crate::Model;
use crate::scenario::Scenario;
use crate::scenario::json::Json;
use serde_json::{Map, Value};
use std::cell::RefCell;

#[link(wasm_import_module = "beam_observer")]
unsafe extern "C" {
    /// How far the running analysis is (0 to 1, at most once per percent).
    #[link_name = "progress"]
    fn host_progress(fraction: f64);
}

#[derive(Default)]
struct State {
    model: Option<Model>,
    text: Vec<u8>,
    data: Vec<f64>,
    solves: u32,
}

thread_local! {
    static STATE: RefCell<State> = RefCell::new(State::default());
    static PANIC: RefCell<String> = const { RefCell::new(String::new()) };
}

/// `len` bytes the host may write into (freed by [`bo_free`]).
#[unsafe(no_mangle)]
pub extern "C" fn bo_alloc(len: usize) -> *mut u8 {
    install_panic_hook();
    let mut buffer = Vec::<u8>::with_capacity(len.max(1));
    let pointer = buffer.as_mut_ptr();
    std::mem::forget(buffer);
    pointer
}

/// Frees what [`bo_alloc`] gave.
///
/// # Safety
/// `pointer` and `len` are those of one earlier [`bo_alloc`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bo_free(pointer: *mut u8, len: usize) {
    // SAFETY: the host returns what bo_alloc allocated, once
    drop(unsafe { Vec::from_raw_parts(pointer, 0, len.max(1)) });
}

/// Analyses the scenario in `len` bytes of JSON text at `pointer`: 0 and
/// the analysis (text and data), or 2 and the refusal message (text).
/// With `progress` nonzero the host's `progress` import hears how far it is.
///
/// # Safety
/// `pointer` holds `len` bytes written by the host.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bo_analyze(pointer: *const u8, len: usize, progress: i32) -> i32 {
    install_panic_hook();
    // SAFETY: the host wrote len bytes there
    let bytes = unsafe { std::slice::from_raw_parts(pointer, len) };
    let outcome = match read(bytes) {
        Ok(scenario) if progress != 0 => {
            // SAFETY: the host defines the import; it only reads the number
            crate::progress::with_hook(|x| unsafe { host_progress(x) }, || analyze(&scenario))
        }
        Ok(scenario) => analyze(&scenario),
        Err(message) => Err(message),
    };
    STATE.with(|state| {
        let mut state = state.borrow_mut();
        match outcome {
            Ok((text, data)) => {
                state.text = text;
                state.data = data;
                0
            }
            Err(message) => {
                state.text = message.into_bytes();
                state.data.clear();
                2
            }
        }
    })
}

/// Validates a scenario without computing: 0 when valid, 2 with the
/// refusal message in the text.
///
/// # Safety
/// `pointer` holds `len` bytes written by the host.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bo_validate(pointer: *const u8, len: usize) -> i32 {
    install_panic_hook();
    // SAFETY: the host wrote len bytes there
    let bytes = unsafe { std::slice::from_raw_parts(pointer, len) };
    match read(bytes) {
        Ok(_) => 0,
        Err(message) => {
            STATE.with(|state| state.borrow_mut().text = message.into_bytes());
            2
        }
    }
}

#[unsafe(no_mangle)]
pub extern "C" fn bo_text_ptr() -> *const u8 {
    STATE.with(|state| state.borrow().text.as_ptr())
}

#[unsafe(no_mangle)]
pub extern "C" fn bo_text_len() -> usize {
    STATE.with(|state| state.borrow().text.len())
}

#[unsafe(no_mangle)]
pub extern "C" fn bo_data_ptr() -> *const f64 {
    STATE.with(|state| state.borrow().data.as_ptr())
}

#[unsafe(no_mangle)]
pub extern "C" fn bo_data_len() -> usize {
    STATE.with(|state| state.borrow().data.len())
}

/// How many times the kept model was solved afresh (a sweep over gains
/// solves once).
#[unsafe(no_mangle)]
pub extern "C" fn bo_solves() -> u32 {
    STATE.with(|state| state.borrow().solves)
}

/// The message of the last panic (empty when there was none).
#[unsafe(no_mangle)]
pub extern "C" fn bo_panic_ptr() -> *const u8 {
    PANIC.with(|p| p.borrow().as_ptr())
}

#[unsafe(no_mangle)]
pub extern "C" fn bo_panic_len() -> usize {
    PANIC.with(|p| p.borrow().len())
}

fn install_panic_hook() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        std::panic::set_hook(Box::new(|info| {
            let message = format!("beam-observer: internal error (please report): {info}");
            PANIC.with(|p| *p.borrow_mut() = message);
        }));
    });
}

/// The scenario of JSON text, non-finite numbers restored from their
/// strings (module doc); the refusal's message names the field.
fn read(bytes: &[u8]) -> Result<Scenario, String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("scenario: not valid UTF-8 ({e})"))?;
    let json = restore_non_finite(Json::parse(text).map_err(|e| e.to_string())?);
    Scenario::from_json(&json).map_err(|e| e.to_string())
}

fn restore_non_finite(value: Json) -> Json {
    match value {
        Json::String(s) => match s.as_str() {
            "\u{0}nan" => Json::Number(f64::NAN),
            "\u{0}inf" => Json::Number(f64::INFINITY),
            "\u{0}-inf" => Json::Number(f64::NEG_INFINITY),
            _ => Json::String(s),
        },
        Json::Array(items) => Json::Array(items.into_iter().map(restore_non_finite).collect()),
        Json::Object(entries) => Json::Object(entries.into_iter().map(|(k, v)| (k, restore_non_finite(v))).collect()),
        other => other,
    }
}

/// The analysis on the kept model (solved afresh where it does not cover
/// the scenario), as text and data.
fn analyze(scenario: &Scenario) -> Result<(Vec<u8>, Vec<f64>), String> {
    let model = STATE.with(|state| {
        let mut state = state.borrow_mut();
        match state.model.take() {
            Some(model) if model.covers(scenario) => model,
            _ => {
                state.solves += 1;
                Model::new(&scenario.beam, Model::modes_needed(scenario))
            }
        }
    });
    let result = model.analyze(scenario);
    STATE.with(|state| state.borrow_mut().model = Some(model));
    let analysis = result.map_err(|e| e.to_string())?;
    let value = serde_json::to_value(&analysis).map_err(|e| format!("cannot convert the analysis: {e}"))?;
    let mut data = Vec::new();
    let value = extract(value, &mut data);
    let text = serde_json::to_vec(&value).map_err(|e| format!("cannot write the analysis: {e}"))?;
    Ok((text, data))
}

/// `value` with every array of real numbers moved into `data` (module doc).
fn extract(value: Value, data: &mut Vec<f64>) -> Value {
    match value {
        Value::Array(items) => match shape(&items) {
            Some(shape) => {
                let offset = data.len();
                for item in &items {
                    match item {
                        Value::Array(row) => data.extend(row.iter().map(real)),
                        other => data.push(real(other)),
                    }
                }
                let mut reference = vec![Value::from(offset)];
                reference.extend(shape.into_iter().map(Value::from));
                let mut marker = Map::new();
                marker.insert("__array__".into(), Value::Array(reference));
                Value::Object(marker)
            }
            None => Value::Array(items.into_iter().map(|v| extract(v, data)).collect()),
        },
        Value::Object(entries) => Value::Object(entries.into_iter().map(|(k, v)| (k, extract(v, data))).collect()),
        other => other,
    }
}

/// A real number of the analysis (serde writes NaN and infinities, which
/// the analysis never holds where it is not documented, as null).
fn real(value: &Value) -> f64 {
    value.as_f64().filter(|_| value.is_f64()).unwrap_or(f64::NAN)
}

/// [length] of an array of reals (nulls allowed, one real at least), or
/// [rows, columns] of equally long such arrays; None otherwise.
fn shape(items: &[Value]) -> Option<Vec<usize>> {
    let reals = |row: &[Value]| row.iter().all(|v| v.is_f64() || v.is_null()) && row.iter().any(Value::is_f64);
    if items.is_empty() {
        return None;
    }
    if reals(items) {
        return Some(vec![items.len()]);
    }
    let columns = items[0].as_array()?.len();
    let matrix = items.iter().all(|row| row.as_array().is_some_and(|r| r.len() == columns && reals(r)));
    matrix.then(|| vec![items.len(), columns])
}
