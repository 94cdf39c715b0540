//! Errors. Bad input is an [`InputError`] that names the offending field,
//! e.g. `beam.l0: must lie strictly between 0 and l (got 2.1; l = 1.875)`.

use std::fmt;

/// A refused scenario: the field's path and what is wrong with it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputError {
    /// dotted path of the field, e.g. `sensors[1].at`
    pub field: String,
    /// what is wrong, including the value received
    pub message: String,
}

impl InputError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> InputError {
        InputError { field: field.into(), message: message.into() }
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.field, self.message)
    }
}

impl std::error::Error for InputError {}

/// A number as a message prints it: the shortest decimal that reads back
/// as the same double, in exponent form outside [1e-5, 1e16) (so that
/// 1e-300 and 1e308 are not 300 digits long).
pub fn short(x: f64) -> String {
    let size = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&size) { format!("{x}") } else { format!("{x:e}") }
}
