//! The benchmarks' deterministic pseudo-random stream (xorshift), so generated files are the
//! same bytes on every run.

/// A deterministic pseudo-random stream in [−1, 1).
pub(crate) struct Rng(pub(crate) u64);

impl Rng {
    /// The next value, in [−1, 1).
    pub(crate) fn next(&mut self) -> f32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        ((self.0 >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    }
}
