//! The math layer.

pub(crate) mod arclen;
pub(crate) mod curve;
pub(crate) mod measure;
pub(crate) mod quadrature;
pub(crate) mod reparam;
pub(crate) mod speed;
pub(crate) mod spline;
pub(crate) mod track;
