//! Very large files: wall time and peak memory of `arcbake bake`, measured on the real binary.
//!
//! `cargo bench --bench large`. Generates in a temporary folder:
//!
//! - `big.glb`: about 500 MB, nearly all of it one mesh's vertex data, with 4 animated nodes;
//! - `crowd.glb`: 10,000 animated nodes with 300 LINEAR translation keys each;
//! - `rigs.glb`: 1,000 characters of 52 joints, each root walking along 60 LINEAR keys and each
//!   joint turning along 60 (52,000 channels re-timed by the bake), baked as it is and again
//!   under `--speed ease-in-out` with `--report` (`rigs eased`);
//!
//! and small files that ask for a lot (`tests/support/hostile.rs`), each baked and inspected:
//!
//! - `chain.glb`: a chain of 300,000 nodes with a mover at the bottom (hierarchy checks);
//! - `shared.glb`: 201 samplers over one 1,000,000-key time accessor and one output accessor;
//! - `still.glb`: 2,000 still channels over accessors without buffer views (100 keys each);
//! - `zeros.glb`: 2,000 channels over accessors without buffer views of 300,000 keys (refused);
//! - `movers.glb`: 200 movers along a spline for 33,000 s each (refused by `--max-output`).
//!
//! Each is run by the release binary under `/usr/bin/time`, which reports the child's peak
//! resident memory; the goal is a peak below twice the file size plus a small constant, and
//! (printed as met or not for the three large files) under 1.5 × the input and output together.
//! `ARCBAKE_BENCH_BIG_MB` changes the size of the first file; `ARCBAKE_BENCH_KEEP=DIR` keeps a
//! copy of the generated inputs.

#[path = "../tests/support/builder.rs"]
mod builder;
#[path = "support/crowd.rs"]
mod crowd;
#[path = "../tests/support/hostile.rs"]
mod hostile;
#[path = "support/rigs.rs"]
mod rigs;

use std::path::Path;
use std::process::Command;

use builder::Builder;
use serde_json::json;

fn big(path: &Path, megabytes: usize) {
    let mut b = Builder::new("arcbake bench");
    let vertices = megabytes * 1_000_000 / 12;
    let mut bytes = Vec::with_capacity(vertices * 12);
    for i in 0..vertices {
        let x = (i % 1000) as f32;
        let y = ((i / 1000) % 1000) as f32;
        let z = (i / 1_000_000) as f32;
        for c in [x, y, z] {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    let view = b.view(&bytes, Some(34962));
    drop(bytes);
    let top = (vertices / 1_000_000) as f32;
    let acc = b.push(
        "accessors",
        json!({ "bufferView": view, "componentType": 5126, "count": vertices,
        "type": "VEC3", "min": [0, 0, 0], "max": [999, 999, top] }),
    );
    let mesh = b.push(
        "meshes",
        json!({ "primitives": [{ "attributes": { "POSITION": acc }, "mode": 0 }] }),
    );
    let cloud = b.node(json!({ "name": "Cloud", "mesh": mesh }));
    let mut roots = crowd::animate(&mut b, 4, 900);
    roots.push(cloud);
    b.scene(&roots);
    b.write_glb(path);
}

/// `(seconds, peak resident MB)` of one bake, with `extra` flags.
fn measure(input: &Path, output: &Path, extra: &[&str]) -> (f64, f64) {
    let output = output.to_str().expect("a UTF-8 path");
    let mut args = vec![
        "bake",
        input.to_str().expect("a UTF-8 path"),
        "-o",
        output,
        "-q",
    ];
    args.extend_from_slice(extra);
    run(&args, true)
}

/// `(seconds, peak resident MB)` of `arcbake ARGS`, which must succeed (or fail, with
/// `ok: false`: a refusal, with an `error:` line).
fn run(args: &[&str], ok: bool) -> (f64, f64) {
    let out = Command::new("/usr/bin/time")
        .args(["-f", "%e %M"])
        .arg(env!("CARGO_BIN_EXE_arcbake"))
        .args(args)
        .output()
        .expect("/usr/bin/time runs arcbake");
    let text = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success() == ok && (ok || text.contains("error: ")),
        "arcbake {}: {text}",
        args.join(" ")
    );
    let last = text.lines().last().unwrap_or("");
    let mut parts = last.split_whitespace();
    let secs: f64 = parts
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(f64::NAN);
    let kb: f64 = parts
        .next()
        .and_then(|s| s.parse().ok())
        .unwrap_or(f64::NAN);
    (secs, kb / 1024.0)
}

fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let megabytes = std::env::var("ARCBAKE_BENCH_BIG_MB")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(500);
    let dir = tempfile::tempdir().expect("temporary folder");
    println!(
        "large files: `arcbake bake` (release), median of 3 runs, peak RSS from /usr/bin/time"
    );
    println!(
        "{:<12} {:>10} {:>10} {:>12} {:>12} {:>16}",
        "file", "size MB", "time s", "peak MB", "peak / size", "peak / (in+out)"
    );
    let mut goals = Vec::new();
    for (name, make) in [
        (
            "big.glb",
            Box::new(move |p: &Path| big(p, megabytes)) as Box<dyn Fn(&Path)>,
        ),
        ("crowd.glb", Box::new(|p: &Path| crowd::crowd(p))),
        ("rigs.glb", Box::new(|p: &Path| rigs::rigs(p, 1000, 52, 60))),
    ] {
        let input = dir.path().join(name);
        make(&input);
        if let Some(keep) = std::env::var_os("ARCBAKE_BENCH_KEEP") {
            std::fs::copy(&input, Path::new(&keep).join(name)).expect("keep a copy of the input");
        }
        let size = std::fs::metadata(&input).map_or(0.0, |m| m.len() as f64 / 1_048_576.0);
        let report = dir.path().join("report.json");
        let report = report.to_str().expect("a UTF-8 path");
        // The rigs again under an eased curve (measured everywhere between keys, not only at
        // them) with the report of their 53,000 channels, streamed into its file.
        let eased = ["--speed", "ease-in-out", "--report", report];
        let variants: &[(&str, &[&str])] = if name == "rigs.glb" {
            &[(name, &[]), ("rigs eased", &eased)]
        } else {
            &[(name, &[])]
        };
        for &(label, extra) in variants {
            let output = dir.path().join(format!("baked_{name}"));
            let mut runs: Vec<(f64, f64)> =
                (0..3).map(|_| measure(&input, &output, extra)).collect();
            runs.sort_by(|a, b| a.0.total_cmp(&b.0));
            let secs = runs[1].0;
            let peak_max = runs.iter().map(|r| r.1).fold(0.0, f64::max);
            let out = std::fs::metadata(&output).map_or(0.0, |m| m.len() as f64 / 1_048_576.0);
            let both = peak_max / (size + out);
            println!(
                "{:<12} {:>10.1} {:>10.2} {:>12.1} {:>12.2} {:>16.2}",
                label,
                size,
                secs,
                peak_max,
                peak_max / size,
                both
            );
            goals.push((label, both));
        }
    }
    for (name, both) in goals {
        let met = if both < 1.5 { "met" } else { "not met" };
        println!("{name}: peak/(in+out) {both:.2} (goal: under 1.5): {met}");
    }
    hostile_files(dir.path());
}

/// The small hostile files: bake and inspect each, median time of 3 runs and the largest peak.
fn hostile_files(dir: &Path) {
    println!();
    println!("hostile files: `arcbake bake` and `arcbake inspect` (release), median of 3 runs");
    println!(
        "{:<12} {:>10} {:>10} {:>12} {:>12} {:>12}  outcome",
        "file", "size MB", "bake s", "bake MB", "inspect s", "inspect MB"
    );
    type Make = Box<dyn Fn() -> builder::Builder>;
    let files: [(&str, Make, bool); 5] = [
        ("chain.glb", Box::new(|| hostile::node_chain(300_000)), true),
        (
            "shared.glb",
            Box::new(|| hostile::shared_accessors(1_000_000, 201)),
            true,
        ),
        (
            "still.glb",
            Box::new(|| hostile::viewless_channels(2000, 100)),
            true,
        ),
        (
            "zeros.glb",
            Box::new(|| hostile::viewless_channels(2000, 300_000)),
            false,
        ),
        (
            "movers.glb",
            Box::new(|| hostile::long_movers(200, 33_000.0)),
            false,
        ),
    ];
    for (name, make, ok) in files {
        let input = dir.join(name);
        make().write_glb(&input);
        let size = std::fs::metadata(&input).map_or(0.0, |m| m.len() as f64 / 1_048_576.0);
        let output = dir.join(format!("baked_{name}"));
        let (i, o) = (
            input.to_str().expect("a UTF-8 path"),
            output.to_str().expect("a UTF-8 path"),
        );
        let median = |args: &[&str], ok: bool| {
            let mut runs: Vec<(f64, f64)> = (0..3).map(|_| run(args, ok)).collect();
            runs.sort_by(|a, b| a.0.total_cmp(&b.0));
            (runs[1].0, runs.iter().map(|r| r.1).fold(0.0, f64::max))
        };
        let bake = median(&["bake", i, "-o", o, "-q"], ok);
        // Inspect reads what bake reads; a file bake refuses for its data, inspect refuses too.
        let inspect_ok = ok || name != "zeros.glb";
        let inspect = median(&["inspect", i], inspect_ok);
        println!(
            "{:<12} {:>10.1} {:>10.2} {:>12.1} {:>12.2} {:>12.1}  {}",
            name,
            size,
            bake.0,
            bake.1,
            inspect.0,
            inspect.1,
            if ok { "baked" } else { "refused" }
        );
    }
}
