//! A deterministic stream of pseudo-random numbers for the tests (xorshift64).

/// Uniform numbers in `[0, 1)` from `seed` (not zero): the same stream for the same seed.
pub(crate) fn uniform(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}
