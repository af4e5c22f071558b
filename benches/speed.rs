//! Wall time and peak memory of the default bake against native gltfpack on the same file.
//!
//! `cargo bench --bench speed`. Generates in a temporary folder:
//!
//! - `uneven.glb`: 500 nodes × 2,000 LINEAR translation keys unevenly spaced in distance (about
//!   16 MB; `benches/support/uneven.rs`);
//! - `crowd.glb`: 10,000 nodes × 300 LINEAR keys (about 50 MB; `benches/support/crowd.rs`).
//!
//! On `uneven.glb` it runs, interleaved (7 rounds), the release binary's default bake
//! `arcbake bake IN -o OUT` and native gltfpack's `gltfpack -i IN -o OUT -af 30` (which
//! resamples every channel on a 30 Hz grid, no arc length), each twice a round: once writing
//! over its output of the round before (as a re-run of a pipeline does) and once to a new file
//! (the old one removed first, untimed). It prints the median wall and processor times (user +
//! system, from `wait4`; `benches/support/measured.rs`), their ratios for both cases, each
//! one's largest peak resident memory, the file sizes, and arcbake's peak over (input +
//! output). Replacing a file costs whatever the file system does to free the old one's blocks:
//! on a file system mounted with `discard` and no journal, the discard of every block, in the
//! rename (arcbake) or the truncation (gltfpack), which grows with the old file's size.
//! gltfpack is looked for at `ARCBAKE_GLTFPACK`, else `../shared/tools/gltfpack`; when it is
//! missing, that comparison is skipped with a note. On `crowd.glb` it measures the peak memory
//! of the default bake and of `--keys fit` (3 runs each). `ARCBAKE_BENCH_ROUNDS` changes the
//! number of rounds;
//! `ARCBAKE_BENCH_KEEP=DIR` keeps a copy of the generated inputs.

#[path = "../tests/support/builder.rs"]
mod builder;
#[path = "support/crowd.rs"]
mod crowd;
#[path = "support/measured.rs"]
mod measured;
#[path = "support/rng.rs"]
mod rng;
#[path = "support/uneven.rs"]
mod uneven;

use std::path::{Path, PathBuf};
use std::process::Command;

use measured::{Run, measured};

fn median(runs: &[Run]) -> f64 {
    median_of(runs, |r| r.secs)
}

fn median_of(runs: &[Run], field: impl Fn(&Run) -> f64) -> f64 {
    let mut v: Vec<f64> = runs.iter().map(field).collect();
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn peak(runs: &[Run]) -> f64 {
    runs.iter().map(|r| r.peak_mb).fold(0.0, f64::max)
}

fn megabytes(p: &Path) -> f64 {
    std::fs::metadata(p).map_or(f64::NAN, |m| m.len() as f64 / 1_048_576.0)
}

fn text(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 path")
}

fn gltfpack() -> Option<PathBuf> {
    let path = std::env::var_os("ARCBAKE_GLTFPACK").map_or_else(
        || Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/tools/gltfpack"),
        PathBuf::from,
    );
    path.is_file().then_some(path)
}

fn keep(input: &Path) {
    if let Some(dir) = std::env::var_os("ARCBAKE_BENCH_KEEP") {
        let name = input.file_name().expect("a file name");
        std::fs::copy(input, Path::new(&dir).join(name)).expect("keep a copy of the input");
    }
}

fn main() {
    // `cargo test --benches` runs this with `--test`-like flags; only `cargo bench` measures.
    if !std::env::args().any(|a| a == "--bench") {
        return;
    }
    let rounds = std::env::var("ARCBAKE_BENCH_ROUNDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(7usize);
    let arcbake = Path::new(env!("CARGO_BIN_EXE_arcbake"));
    let dir = tempfile::tempdir().expect("temporary folder");

    let input = dir.path().join("uneven.glb");
    uneven::generate(&input, 500, 2000, false, false);
    keep(&input);
    let ours = dir.path().join("arcbake_uneven.glb");
    let theirs = dir.path().join("gltfpack_uneven.glb");
    let (ours_new, theirs_new) = (
        dir.path().join("arcbake_new.glb"),
        dir.path().join("gltfpack_new.glb"),
    );
    let pack = gltfpack();
    let bake = |out: &Path| measured(arcbake, &["bake", text(&input), "-o", text(out)]);
    let packed = |pack: &Path, out: &Path| {
        measured(pack, &["-i", text(&input), "-o", text(out), "-af", "30"])
    };
    // Replacing: each run writes over the output of the round before, as a re-run of a
    // pipeline does. New: the output is removed first (untimed), as on a clean checkout.
    let (mut a, mut b, mut a_new, mut b_new) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..rounds {
        a.push(bake(&ours));
        if let Some(pack) = &pack {
            b.push(packed(pack, &theirs));
        }
        for old in [&ours_new, &theirs_new] {
            let _ = std::fs::remove_file(old);
        }
        a_new.push(bake(&ours_new));
        if let Some(pack) = &pack {
            b_new.push(packed(pack, &theirs_new));
        }
    }
    let (size_in, size_out) = (megabytes(&input), megabytes(&ours));
    println!(
        "uneven.glb: 500 nodes × 2,000 LINEAR keys, {size_in:.1} MB; medians of {rounds} \
         interleaved runs (wall clock, and the kernel's accounting of the child), largest peak RSS"
    );
    println!(
        "{:<46} {:>8} {:>8} {:>9} {:>9} {:>14}",
        "command", "time ms", "cpu ms", "out MB", "peak MB", "peak/(in+out)"
    );
    let row = |name: &str, runs: &[Run], out: f64| {
        println!(
            "{:<46} {:>8.1} {:>8.1} {:>9.1} {:>9.1} {:>14.2}",
            name,
            1e3 * median(runs),
            1e3 * median_of(runs, |r| r.cpu),
            out,
            peak(runs),
            peak(runs) / (size_in + out)
        );
    };
    row("arcbake bake IN -o OUT (replacing)", &a, size_out);
    row("arcbake bake IN -o OUT (new file)", &a_new, size_out);
    if pack.is_some() {
        let size = megabytes(&theirs);
        row("gltfpack -i IN -o OUT -af 30 (replacing)", &b, size);
        row("gltfpack -i IN -o OUT -af 30 (new file)", &b_new, size);
        for (what, ours, theirs) in [("replacing", &a, &b), ("new file", &a_new, &b_new)] {
            let wall = median(ours) / median(theirs);
            println!(
                "ratio arcbake / gltfpack, {what}: wall time {wall:.2} (goal: at most 1: {}), \
                 processor time {:.2}",
                verdict(wall <= 1.0),
                median_of(ours, |r| r.cpu) / median_of(theirs, |r| r.cpu)
            );
        }
    } else {
        println!(
            "NOTE: no native gltfpack at ../shared/tools/gltfpack (or ARCBAKE_GLTFPACK): \
             the comparison is skipped"
        );
    }

    let input = dir.path().join("crowd.glb");
    crowd::crowd(&input);
    keep(&input);
    let out = dir.path().join("baked_crowd.glb");
    let size_in = megabytes(&input);
    println!();
    println!(
        "crowd.glb: 10,000 nodes × 300 LINEAR keys, {size_in:.1} MB; median of 3 runs, \
         largest peak RSS"
    );
    println!(
        "{:<34} {:>8} {:>9} {:>9} {:>14} {:>9}",
        "command", "time s", "out MB", "peak MB", "peak/(in+out)", "peak/in"
    );
    let help = Command::new(arcbake)
        .args(["bake", "--help"])
        .output()
        .expect("arcbake runs");
    let fit = String::from_utf8_lossy(&help.stdout).contains("--keys");
    let mut commands = vec![("arcbake bake IN -o OUT", vec![])];
    if fit {
        commands.push(("arcbake bake IN -o OUT --keys fit", vec!["--keys", "fit"]));
    }
    let mut goals = Vec::new();
    for (name, extra) in commands {
        let fitted = !extra.is_empty();
        let mut args = vec!["bake", text(&input), "-o", text(&out)];
        args.extend(extra);
        let runs: Vec<Run> = (0..3).map(|_| measured(arcbake, &args)).collect();
        let size_out = megabytes(&out);
        let (over_both, over_in) = (peak(&runs) / (size_in + size_out), peak(&runs) / size_in);
        println!(
            "{:<34} {:>8.3} {:>9.1} {:>9.1} {:>14.2} {:>9.2}",
            name,
            median(&runs),
            size_out,
            peak(&runs),
            over_both,
            over_in
        );
        goals.push(format!(
            "{name}: peak/(in+out) {over_both:.2} (goal: under 1.5): {}",
            verdict(over_both < 1.5)
        ));
        if fitted {
            goals.push(format!(
                "{name}: peak/in {over_in:.2} (goal: under 2): {}",
                verdict(over_in < 2.0)
            ));
        }
    }
    for goal in goals {
        println!("{goal}");
    }
    if !fit {
        println!("NOTE: this arcbake has no --keys fit yet: its row is skipped");
    }
}

fn verdict(met: bool) -> &'static str {
    if met { "met" } else { "NOT met" }
}
