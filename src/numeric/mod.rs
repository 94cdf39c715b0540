//! The numerical tools, one per file, none of which knows the beam: the
//! dense kernels of the propagation, the matrix exponential, Aberth's
//! simultaneous iteration, and the Riccati equations of undamped modal
//! systems.

pub mod aberth;
pub mod expm;
pub mod kernel;
pub mod riccati;
