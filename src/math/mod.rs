//! The math layer: curves, their arc length, speed curves, glTF sampler semantics and the
//! resampling by arc length. Pure functions of numbers: no I/O, no glTF documents; every contract
//! is stated where it is declared.

pub(crate) mod arclen;
pub(crate) mod curve;
pub(crate) mod fit;
pub(crate) mod frame;
pub(crate) mod measure;
pub(crate) mod quadrature;
pub(crate) mod reparam;
pub(crate) mod retime;
pub(crate) mod speed;
pub(crate) mod spline;
#[cfg(test)]
pub(crate) mod test_rng;
pub(crate) mod track;
pub(crate) mod warp;
