//! The estimation wing: observability (Lemma 3), Theorem 1's observer and
//! its error's closed-form propagator, and the Kalman-Bucy filter.

pub mod kalman;
pub mod modal;
pub mod observability;
pub mod observer;
