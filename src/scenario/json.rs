//! A JSON-like value that any serde format deserializes into (serde_json for
//! the command line, serde-wasm-bindgen for JS objects), keeping NaN and
//! infinities that JS can send, so that the scenario reader can refuse them
//! by name, and a cursor that knows the dotted path of every value it reads.

use crate::error::{InputError, short};
use crate::scenario::limits::{MAX_ITEMS, MAX_MAGNITUDE};
use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use std::fmt;

/// A parsed value. Objects keep their key order.
#[derive(Clone, Debug, PartialEq)]
pub enum Json {
    Null,
    Bool(bool),
    Number(f64),
    String(String),
    Array(Vec<Json>),
    Object(Vec<(String, Json)>),
}

impl Json {
    /// The first number (in the text's order) larger in size than the
    /// core's range, or array longer than any field takes, refused naming
    /// its path before anything else is read: the field at fault, whatever
    /// a reader checks first (issue 41, 4 and 5).
    pub fn within_range(&self, path: &str) -> Result<(), InputError> {
        match self {
            Json::Number(v) if v.is_finite() && v.abs() > MAX_MAGNITUDE => Err(InputError::new(path, beyond_range(*v))),
            Json::Array(items) if items.len() > MAX_ITEMS => Err(InputError::new(path, too_many_items(items.len() as f64))),
            Json::Array(items) => items.iter().enumerate().try_for_each(|(i, item)| item.within_range(&index(path, i))),
            Json::Object(entries) => entries.iter().try_for_each(|(key, value)| value.within_range(&join(path, key))),
            _ => Ok(()),
        }
    }

    /// Parses JSON text.
    pub fn parse(text: &str) -> Result<Json, InputError> {
        serde_json::from_str(text).map_err(|e| InputError::new("scenario", format!("not valid JSON: {e}")))
    }

    /// A short description of the value's type, for error messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            Json::Null => "null",
            Json::Bool(_) => "a boolean",
            Json::Number(_) => "a number",
            Json::String(_) => "a string",
            Json::Array(_) => "an array",
            Json::Object(_) => "an object",
        }
    }
}

impl<'de> Deserialize<'de> for Json {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Json, D::Error> {
        deserializer.deserialize_any(JsonVisitor)
    }
}

struct JsonVisitor;

impl<'de> Visitor<'de> for JsonVisitor {
    type Value = Json;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Json, E> {
        Ok(Json::Bool(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Json, E> {
        Ok(Json::Number(v as f64))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Json, E> {
        Ok(Json::Number(v as f64))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Json, E> {
        Ok(Json::Number(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Json, E> {
        Ok(Json::String(v.to_owned()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Json, E> {
        Ok(Json::String(v))
    }
    fn visit_unit<E: de::Error>(self) -> Result<Json, E> {
        Ok(Json::Null)
    }
    fn visit_none<E: de::Error>(self) -> Result<Json, E> {
        Ok(Json::Null)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Json, D::Error> {
        Json::deserialize(d)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Json, A::Error> {
        let mut items = Vec::new();
        while let Some(item) = seq.next_element::<Json>()? {
            items.push(item);
        }
        Ok(Json::Array(items))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Json, A::Error> {
        let mut entries: Vec<(String, Json)> = Vec::new();
        while let Some((key, value)) = map.next_entry::<String, Json>()? {
            entries.push((key, value));
        }
        Ok(Json::Object(entries))
    }
}

/// A value with its dotted path, for reading a scenario field by field.
#[derive(Clone, Copy)]
pub struct Field<'a> {
    pub path: &'a str,
    pub value: &'a Json,
}

impl<'a> Field<'a> {
    pub fn error(&self, message: impl Into<String>) -> InputError {
        InputError::new(self.path, message)
    }

    fn wrong_type(&self, expected: &str) -> InputError {
        self.error(format!("must be {expected} (got {})", self.value.type_name()))
    }

    /// A finite number (its size was bounded before anything was read:
    /// [`Json::within_range`]).
    pub fn number(&self) -> Result<f64, InputError> {
        match self.value {
            Json::Number(v) if v.is_finite() => Ok(*v),
            Json::Number(v) => Err(self.error(format!("must be a finite number (got {})", short(*v)))),
            _ => Err(self.wrong_type("a number")),
        }
    }

    /// An integer in `lo..=hi`.
    pub fn integer(&self, lo: usize, hi: usize) -> Result<usize, InputError> {
        let v = match self.value {
            Json::Number(v) => *v,
            _ => return Err(self.wrong_type("an integer")),
        };
        if !(v.is_finite() && v.fract() == 0.0) {
            return Err(self.error(format!("must be an integer (got {})", short(v))));
        }
        if v < lo as f64 || v > hi as f64 {
            return Err(self.error(format!("must be between {lo} and {hi} (got {})", short(v))));
        }
        Ok(v as usize)
    }

    pub fn string(&self) -> Result<&'a str, InputError> {
        match self.value {
            Json::String(s) => Ok(s),
            _ => Err(self.wrong_type("a string")),
        }
    }

    pub fn array(&self) -> Result<&'a [Json], InputError> {
        match self.value {
            Json::Array(items) => Ok(items),
            _ => Err(self.wrong_type("an array")),
        }
    }

    /// An object whose keys are all among `known`; unknown keys are refused.
    pub fn object(&self, known: &[&str]) -> Result<&'a [(String, Json)], InputError> {
        let entries = match self.value {
            Json::Object(entries) => entries,
            _ => return Err(self.wrong_type("an object")),
        };
        for (key, _) in entries {
            if !known.contains(&key.as_str()) {
                let path = join(self.path, key);
                return Err(InputError::new(path, format!("unknown field (expected one of: {})", known.join(", "))));
            }
        }
        let mut seen: Vec<&str> = Vec::new();
        for (key, _) in entries {
            if seen.contains(&key.as_str()) {
                return Err(InputError::new(join(self.path, key), "given twice"));
            }
            seen.push(key);
        }
        Ok(entries)
    }
}

/// The refusal of an array of `length` items beyond [`MAX_ITEMS`] (the wasm
/// layer says it before it reads one).
pub fn too_many_items(length: f64) -> String {
    format!("has {length} items, more than any field takes (at most {MAX_ITEMS})")
}

fn beyond_range(v: f64) -> String {
    format!("must be at most {} in size (got {}): beyond the range the core computes with", short(MAX_MAGNITUDE), short(v))
}

/// `parent.key`, or `key` at the top level.
pub fn join(parent: &str, key: &str) -> String {
    let key = printable(key);
    if parent.is_empty() { key } else { format!("{parent}.{key}") }
}

/// A key or a kind as a message may echo it: control characters (a NUL
/// byte, a newline) escaped as \u{..}, and no longer than 80 characters.
pub fn printable(text: &str) -> String {
    let mut out: String = text.chars().take(80).flat_map(|c| if c.is_control() { c.escape_unicode().collect::<Vec<_>>() } else { vec![c] }).collect();
    if text.chars().count() > 80 {
        out.push_str("...");
    }
    out
}

/// `parent[index]`.
pub fn index(parent: &str, i: usize) -> String {
    format!("{parent}[{i}]")
}

/// The value of `key` in an object's entries; `null` counts as absent (JS
/// `undefined` arrives as null).
pub fn get<'a>(entries: &'a [(String, Json)], key: &str) -> Option<&'a Json> {
    entries.iter().find(|(k, _)| k == key).map(|(_, v)| v).filter(|v| !matches!(v, Json::Null))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_nested_values_in_order() {
        let v = Json::parse(r#"{"b": [1, 2.5, true, null], "a": {"x": "s"}}"#).unwrap();
        let Json::Object(entries) = v else { panic!("not an object") };
        assert_eq!(entries[0].0, "b");
        assert_eq!(entries[0].1, Json::Array(vec![Json::Number(1.0), Json::Number(2.5), Json::Bool(true), Json::Null]));
        assert_eq!(entries[1].1, Json::Object(vec![("x".into(), Json::String("s".into()))]));
    }

    #[test]
    fn refuses_unknown_and_repeated_keys_by_path() {
        let v = Json::parse(r#"{"l": 1, "q": 2}"#).unwrap();
        let f = Field { path: "beam", value: &v };
        let e = f.object(&["l"]).unwrap_err();
        assert_eq!(e.field, "beam.q");
        let v = Json::parse(r#"{"l": 1, "l": 2}"#).unwrap();
        let f = Field { path: "beam", value: &v };
        assert_eq!(f.object(&["l"]).unwrap_err().field, "beam.l");
    }

    #[test]
    fn integers_must_be_whole_and_in_range() {
        let v = Json::Number(2.5);
        let f = Field { path: "modes", value: &v };
        assert!(f.integer(1, 10).unwrap_err().message.contains("integer"));
        let v = Json::Number(11.0);
        let f = Field { path: "modes", value: &v };
        assert!(f.integer(1, 10).unwrap_err().message.contains("between"));
        let v = Json::Number(f64::NAN);
        let f = Field { path: "beam.l", value: &v };
        assert!(f.number().unwrap_err().message.contains("finite"));
    }
}
