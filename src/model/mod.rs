//! The model floor: the beam and its body (`beam`), the exact spectrum
//! (`spectrum`), the normalised modes (`modes`) and the Galerkin model with
//! its sensors and actuators (`galerkin`).

pub mod beam;
pub mod galerkin;
pub mod modes;
pub mod spectrum;
