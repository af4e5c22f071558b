//! Curve geometry: cubic segments and the paths made of them. Pure math, no I/O.

pub(crate) mod cubic;
pub(crate) mod path;
