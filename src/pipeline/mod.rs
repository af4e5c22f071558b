//! The pipeline layer.

pub(crate) mod batch;
pub(crate) mod check;
pub(crate) mod config;
pub(crate) mod settings;
