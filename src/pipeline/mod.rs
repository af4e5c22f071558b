//! The pipeline layer: operations run over many files, with layered settings.

pub(crate) mod batch;
pub(crate) mod cache;
pub(crate) mod check;
pub(crate) mod config;
pub(crate) mod discover;
pub(crate) mod one_file;
pub(crate) mod plan;
pub(crate) mod pool;
pub(crate) mod settings;
pub(crate) mod shard;
