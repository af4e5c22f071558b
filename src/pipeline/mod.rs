//! The pipeline layer: the operations run over many files, with settings in layers (defaults,
//! `arcbake.toml`, the command line), in parallel, with a cache, shards and one report; a file
//! that fails never stops the others.

pub(crate) mod batch;
pub(crate) mod cache;
pub(crate) mod check;
pub(crate) mod config;
pub(crate) mod copies;
pub(crate) mod discover;
pub(crate) mod one_file;
pub(crate) mod plan;
pub(crate) mod pool;
pub(crate) mod settings;
pub(crate) mod shard;
