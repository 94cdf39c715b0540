//! A fixed pseudo-random stream, the same on every platform (a 64-bit
//! linear congruential generator, Knuth's MMIX constants): the starts of
//! inverse iterations, which must share no structure with the matrix, and
//! the unit tests' matrices.

/// Uniform values in [-0.5, 0.5) from `seed`, 53 bits each.
pub fn centred(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    }
}
