//! The control wing: the LQR of the observer's model and the
//! observer-based feedback loop with its spillover.

mod blocks;
mod dense;
pub mod feedback;
pub mod lqr;
pub mod structured;
