//! Whole-file bake against a plain load-and-write of the same file.
//!
//! `cargo bench --bench bake`. Generates two large files in a temporary folder, about 1,000
//! animated nodes with 2,000 translation keys each (at 30 keys per second, unevenly spaced in
//! distance) plus a rotation that shares each node's time accessor:
//!
//! - `linear.glb`: LINEAR translation keys (every key is a corner, so the bake adds one key
//!   per original key besides the 30 fps grid, and the output grows);
//! - `cubic.glb`: CUBICSPLINE translation keys on smooth paths.
//!
//! For each, runs interleaved (A B A B …, 11 each) `load + save` and `load + bake + save`
//! through the library, as `arcbake bake` does, and prints both medians and their ratio.
//! `ARCBAKE_BENCH_NODES` and `ARCBAKE_BENCH_KEYS` change the size; `ARCBAKE_BENCH_ONLY=linear`
//! (or `cubic`) runs one file; `ARCBAKE_BENCH_KEEP=DIR` keeps a copy of the generated inputs.

#[path = "../tests/support/builder.rs"]
mod builder;
#[path = "support/rng.rs"]
mod rng;
#[path = "support/uneven.rs"]
mod uneven;

use std::path::Path;
use std::time::Instant;

use arcbake::{BakeOptions, SaveOptions};

fn env(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    // `cargo test --benches` runs this with `--test`-like flags; only `cargo bench` measures.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let nodes = env("ARCBAKE_BENCH_NODES", 1000);
    let keys = env("ARCBAKE_BENCH_KEYS", 2000);
    let dir = tempfile::tempdir().expect("temporary folder");

    println!("whole-file bake, {nodes} nodes × {keys} keys, medians of 11 interleaved runs");
    println!(
        "{:<12} {:>10} {:>10} {:>14} {:>14} {:>7}",
        "file", "in MB", "out MB", "load+save ms", "load+bake+save", "ratio"
    );
    let only = std::env::var("ARCBAKE_BENCH_ONLY").unwrap_or_default();
    for (name, cubic) in [("linear.glb", false), ("cubic.glb", true)] {
        if !name.starts_with(only.as_str()) {
            continue;
        }
        let input = dir.path().join(name);
        uneven::generate(&input, nodes, keys, cubic, true);
        if let Some(keep) = std::env::var_os("ARCBAKE_BENCH_KEEP") {
            std::fs::copy(&input, Path::new(&keep).join(name)).expect("keep a copy of the input");
        }
        let plain_out = dir.path().join(format!("plain_{name}"));
        let baked_out = dir.path().join(format!("baked_{name}"));
        let (mut plain, mut baked) = (Vec::new(), Vec::new());
        for _ in 0..11 {
            let t = Instant::now();
            let asset = arcbake::load(&input).expect("loads");
            asset
                .save(&plain_out, &SaveOptions::default())
                .expect("saves");
            plain.push(t.elapsed().as_secs_f64());
            drop(asset);

            let t = Instant::now();
            let mut asset = arcbake::load(&input).expect("loads");
            let report = arcbake::bake(&mut asset, &BakeOptions::default()).expect("bakes");
            asset
                .save(&baked_out, &SaveOptions::default())
                .expect("saves");
            baked.push(t.elapsed().as_secs_f64());
            assert_eq!(report.totals.baked, nodes);
        }
        let size = |p: &Path| std::fs::metadata(p).map_or(0.0, |m| m.len() as f64 / 1e6);
        let (p, b) = (median(plain), median(baked));
        println!(
            "{:<12} {:>10.1} {:>10.1} {:>14.1} {:>14.1} {:>7.2}",
            name,
            size(&input),
            size(&baked_out),
            p * 1e3,
            b * 1e3,
            b / p
        );
    }
}
