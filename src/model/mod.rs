//! The model floor: the beam and its body (`beam`), the exact spectrum
//! (`spectrum`), the normalised modes (`modes`), the Galerkin model with
//! its sensors and actuators (`galerkin`), its balanced coordinates
//! (`balanced`), and the continuum's own transfer function, every mode
//! included (`green`).

pub mod balanced;
pub mod beam;
pub mod galerkin;
pub mod green;
pub mod modes;
pub mod spectrum;
