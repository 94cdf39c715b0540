//! The model floor: the beam and its body (`beam`), the exact spectrum
//! (`spectrum`), the normalised modes (`modes`), the Galerkin model with
//! its sensors and actuators (`galerkin`) and its balanced coordinates
//! (`balanced`).

pub mod balanced;
pub mod beam;
pub mod galerkin;
pub mod modes;
pub mod spectrum;
