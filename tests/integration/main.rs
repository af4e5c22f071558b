//! Integration tests: one test binary (it links once), one module per concern.
//!
//! - `cli`: the command line as scripts see it: exit codes, messages, help.
//! - `batch`: folders, output trees, in place, broken files, arcbake.toml, cache, shards, jobs.
//! - `check`: the CI gate's exit codes and the curve it compares with.
//! - `first_hour`: what a new user meets: the README's examples as written, usage errors,
//!   settings files blamed once, completions.
//! - `plots`: before/after pictures, decoded and measured.
//! - `compare`: before and after side by side: played by three.js, beads, two files, skins, the
//!   page in headless Chromium.
//! - `samples`: the shipped samples bake and match the generator that wrote them.
//! - `corpus`: every file of the shared corpus bakes, re-reads and follows S(τ).
//! - `holds`: a walker that stops and turns meanwhile, under `--holds pin`, `keep` and `drop`.
//! - `hardening`: valid files from many exporters bake; broken ones are refused cleanly.
//! - `invalid`: the validator's own negative cases never crash arcbake nor get worse.
//! - `mutation`: thousands of damaged files end in a value or a clean error, deterministically.
//! - `regressions`: one test per bug found, named after what broke.
//! - `retime`: what moves with a baked node follows its time warp: rotations, children, skins.
//! - `resources`: images and buffers embedded, copied or referenced; outputs that move anywhere.
//! - `trust_reads`: a file reads only what it may reach: URIs in its root, regular files, bounded.
//! - `trust_writes`: writing only what the user asked for: never over what the run reads, devices
//!   and FIFOs written through, modes, concurrent runs, signals, pictures and outputs agreeing.
//! - `roundtrip`: load then save without baking changes nothing.
//! - `trust_json`: the JSON read exactly: integer fields, repeated keys, number text kept.
//! - `writing`: what the writer does with shared data, filters, copies, folders and buffers.
//! - `splines`: movers bound to every kind of spline node, checked in world space; three.js.
//! - `orient`: rotation along the path, played as a viewer plays it, against frames computed here.
//! - `properties`: invariants over generated tracks (proptest).
//! - `record`: the record of a bake on its samplers, and `check`, `plot`, `inspect` reading it.
//! - `measured`: speeds measured and time warps kept only where shown or used, same bytes.
//! - `trust_limits`: bounded work and memory, collapsed outputs and messages on hostile files.

#[path = "../support/builder.rs"]
mod builder;
#[path = "../support/fleet.rs"]
mod fleet;
#[path = "../support/samples.rs"]
mod sample_scenes;

mod batch;
mod check;
mod cli;
mod compare;
mod corpus;
mod first_hour;
mod hardening;
mod holds;
mod invalid;
mod keys;
mod measured;
mod mutation;
mod orient;
mod plots;
mod properties;
mod record;
mod regressions;
mod resources;
mod retime;
mod roundtrip;
mod samples;
mod splines;
mod trust_json;
mod trust_limits;
mod trust_reads;
mod trust_writes;
mod util;
mod writing;
