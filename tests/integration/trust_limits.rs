//! Bounded work and memory, collapsed outputs and messages: one test per way a small hostile
//! file used to make a bake slow, exhaust memory, report nonsense as baked or print a
//! misleading line, named after what broke.

#[path = "../support/hostile.rs"]
mod hostile;

use std::path::Path;

use serde_json::Value;

use crate::util::{file_report, out_dir, run_ok, scratch};

/// Bakes `input` to `out` with `--report`, asserting success, and returns the file's report.
fn bake_report(input: &Path, out: &Path, extra: &[&str]) -> Value {
    let report = out.with_extension("json");
    let mut args = vec![
        "bake",
        input.to_str().unwrap(),
        "-o",
        out.to_str().unwrap(),
        "-q",
        "--report",
        report.to_str().unwrap(),
    ];
    args.extend(extra);
    run_ok(&args);
    file_report(&report)
}

/// A chain of 300,000 nodes (each the only child of the one before, 14 MB) with a rail at the
/// bottom took 110 s to bake: the cycle check walked every node's whole ancestry, and each world
/// matrix its own. The checks and world matrices now take one pass from the roots down (1.2 s
/// for 300,000 nodes in a release build; `cargo bench --bench large`). Here a chain of 30,000,
/// whose mover must land where the composed transforms put the rail.
#[test]
fn deep_node_chain_is_checked_in_linear_time() {
    let depth = 30_000;
    let dir = scratch("limits_chain");
    let input = dir.join("chain.glb");
    hostile::node_chain(depth).write_glb(&input);
    let out = out_dir("limits_chain").join("chain.glb");
    let v = bake_report(&input, &out, &[]);
    assert_eq!(v["follow"][0]["status"], "baked", "{:#}", v["follow"]);
    assert_eq!(v["follow"][0]["mover"], depth + 1);
    let baked = arcbake::load(&out).unwrap();
    let channel = baked
        .channels()
        .unwrap()
        .pop()
        .expect("the mover's channel");
    let track = baked.track(&channel).unwrap();
    // The rail is (depth − 1) × 0.001 further along x than the mover's parent, the first node.
    let x = track.values()[0].x;
    assert!(
        (f64::from(x) - (depth - 1) as f64 * 0.001).abs() < 1e-3,
        "the mover starts at x = {x}"
    );
}
