//! Peak memory of `arcbake inspect` and `arcbake bake` on a file whose JSON is about 4 MB.
//!
//! `cargo bench --bench memory`. Generates `scene.gltf` + `scene.bin`: a set dressed with
//! 12,000 prop nodes (names, meshes, transforms, extras), 2,000 materials, and 100 nodes moving
//! along 300 LINEAR keys each, so that nearly all of the file is JSON arcbake does not edit.
//! Each command runs as the release binary under `/usr/bin/time`, which reports the child's
//! peak resident memory (the median of 3 runs is printed). The goal is a peak below 3 times
//! the file (JSON and buffer); the process's own baseline, measured on a tiny file, is printed
//! beside it. `ARCBAKE_BENCH_KEEP=DIR` keeps a copy of the generated input.

#[path = "../tests/support/builder.rs"]
mod builder;

use std::path::Path;
use std::process::Command;

use builder::Builder;
use serde_json::json;

fn scene(dir: &Path) {
    let mut b = Builder::new("arcbake bench");
    let material_count = 2_000;
    for m in 0..material_count {
        let f = (m % 97) as f32 / 97.0;
        b.material(&format!("material_{m}"), [f, 1.0 - f, 0.5, 1.0]);
    }
    let meshes: Vec<usize> = (0..material_count)
        .step_by(10)
        .map(|m| b.box_mesh(&format!("prop_{m}"), [0.5, 0.5, 0.5], m))
        .collect();
    let mut roots = Vec::new();
    for n in 0..12_000 {
        let (x, z) = ((n % 200) as f32 * 1.5, (n / 200) as f32 * 1.5);
        roots.push(b.node(json!({
            "name": format!("prop_{n:05}"),
            "mesh": meshes[n % meshes.len()],
            "translation": [builder::num(x), 0, builder::num(z)],
            "rotation": [0, builder::num(((n % 7) as f32 * 0.1).sin()), 0,
                         builder::num(((n % 7) as f32 * 0.1).cos())],
            "extras": { "tag": "set dressing", "lod": n % 3 }
        })));
    }
    let mut channels = Vec::new();
    let mut samplers = Vec::new();
    for n in 0..100 {
        let node = b.node(json!({ "name": format!("mover_{n}") }));
        roots.push(node);
        let times: Vec<f32> = (0..300).map(|i| (i as f32 / 30.0).powf(1.1)).collect();
        let points: Vec<[f32; 3]> = times
            .iter()
            .map(|&t| [(0.4 * t).sin() * 3.0, 0.1 * n as f32, (0.3 * t).cos() * 2.0])
            .collect();
        let input = b.times(&times);
        let output = b.vec3s(&points);
        samplers.push(Builder::sampler(input, output, "LINEAR"));
        channels.push(json!({ "sampler": n, "target": { "node": node, "path": "translation" } }));
    }
    b.push(
        "animations",
        json!({ "name": "Move", "channels": channels, "samplers": samplers }),
    );
    b.scene(&roots);
    b.write_gltf(dir, "scene");
}

/// Peak resident MB of one run of `arcbake args…`.
fn peak(args: &[&std::ffi::OsStr]) -> f64 {
    let out = Command::new("/usr/bin/time")
        .args(["-f", "%M"])
        .arg(env!("CARGO_BIN_EXE_arcbake"))
        .args(args)
        .output()
        .expect("/usr/bin/time runs arcbake");
    let text = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{text}");
    let kb: f64 = text
        .lines()
        .last()
        .and_then(|l| l.trim().parse().ok())
        .unwrap_or(f64::NAN);
    kb / 1024.0
}

fn median3(f: impl Fn() -> f64) -> f64 {
    let mut runs = [f(), f(), f()];
    runs.sort_by(f64::total_cmp);
    runs[1]
}

fn main() {
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let dir = tempfile::tempdir().expect("temporary folder");
    scene(dir.path());
    if let Some(keep) = std::env::var_os("ARCBAKE_BENCH_KEEP") {
        for f in ["scene.gltf", "scene.bin"] {
            std::fs::copy(dir.path().join(f), Path::new(&keep).join(f)).expect("keep a copy");
        }
    }
    let input = dir.path().join("scene.gltf");
    let size = |f: &str| std::fs::metadata(dir.path().join(f)).map_or(0, |m| m.len()) as f64;
    let (json_mb, bin_mb) = (
        size("scene.gltf") / 1_048_576.0,
        size("scene.bin") / 1_048_576.0,
    );
    let file_mb = json_mb + bin_mb;

    let tiny = dir.path().join("tiny");
    std::fs::create_dir(&tiny).expect("folder");
    let mut b = Builder::new("arcbake bench");
    let n = b.node(json!({ "name": "n" }));
    b.scene(&[n]);
    b.write_gltf(&tiny, "tiny");
    let baseline = median3(|| peak(&["inspect".as_ref(), tiny.join("tiny.gltf").as_os_str()]));

    let out = dir.path().join("out");
    std::fs::create_dir(&out).expect("folder");
    let inspect = median3(|| peak(&["inspect".as_ref(), input.as_os_str()]));
    let bake = median3(|| {
        peak(&[
            "bake".as_ref(),
            input.as_os_str(),
            "-o".as_ref(),
            out.join("scene.gltf").as_os_str(),
            "-q".as_ref(),
        ])
    });
    println!(
        "memory: scene.gltf, JSON {json_mb:.2} MB + buffer {bin_mb:.2} MB = {file_mb:.2} MB; \
         peak RSS from /usr/bin/time, median of 3 runs; baseline (a one-node file) {baseline:.1} MB"
    );
    println!(
        "{:<10} {:>10} {:>12} {:>18}",
        "command", "peak MB", "peak / file", "(peak - base) / file"
    );
    for (name, p) in [("inspect", inspect), ("bake", bake)] {
        println!(
            "{:<10} {:>10.1} {:>12.2} {:>18.2}",
            name,
            p,
            p / file_mb,
            (p - baseline) / file_mb
        );
    }
}
