//! The design wing, aids beyond the paper: the slowest error decay of
//! Theorem 1's observer as a function of a common gain scale (`tuning`),
//! the observability margin of a sensor as a function of its position
//! (`placement`), and the Kalman-Bucy filter beside the observer on the same
//! noisy measurement (`comparison`).

pub mod comparison;
pub mod placement;
pub mod tuning;

pub use comparison::{Kalman, kalman};
pub use placement::{Placement, placement};
pub use tuning::{Tuning, tune};
