//! The simulation wing: exact propagation and the simulated series.

pub mod propagate;
pub mod series;

pub use series::*;
