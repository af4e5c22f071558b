//! The operations layer: what can be done to one asset, each operation with its options and
//! its report.

pub(crate) mod bake;
pub(crate) mod check;
pub(crate) mod compare;
pub(crate) mod estimate;
pub(crate) mod follow;
pub(crate) mod inspect;
pub(crate) mod orient;
#[cfg(feature = "plot")]
pub(crate) mod plot;
pub(crate) mod record;
pub(crate) mod report;
pub(crate) mod series;
