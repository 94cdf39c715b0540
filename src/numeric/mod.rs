//! The numerical tools, one per file, none of which knows the beam: the
//! dense kernels of the propagation, the matrix exponential, dense
//! eigenvalues (Francis's iteration with exceptional shifts beside nalgebra's Schur), Aberth's simultaneous iteration, the secular equation of a
//! skew matrix minus a low-rank update (the observer's error spectrum), the
//! Riccati equations of undamped modal systems, dense inverses, shifted Hessenberg solves
//! (the loop's frequency response), and transfer functions as sums over
//! their poles; the nearest of many points; a fixed pseudo-random stream
//! for iterations' starts.

pub mod aberth;
pub mod bordered;
pub mod eigen;
pub mod expm;
pub mod francis;
pub mod hessenberg;
pub mod inverse;
pub mod kernel;
pub mod nearest;
pub mod oscillator;
pub mod poles;
pub mod riccati;
pub mod secular;
pub mod stream;
