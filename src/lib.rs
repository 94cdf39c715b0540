pub mod beam;
pub mod error;
pub mod json;
pub mod modes;
pub mod scenario;
pub mod spectrum;
