//! The operations layer.

pub(crate) mod bake;
pub(crate) mod check;
pub(crate) mod estimate;
pub(crate) mod follow;
pub(crate) mod inspect;
pub(crate) mod plot;
pub(crate) mod report;
