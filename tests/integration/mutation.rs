//! A bounded, deterministic mutation test: a few thousand damaged versions of valid files go
//! through load, inspect, bake (LINEAR and CUBICSPLINE) and GLB writing. Each must end in a value
//! or a clean error: no panic, no hang (a watchdog aborts the run if one case takes over 60 s),
//! and the same seed always gives the same inputs.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use arcbake::{BakeOptions, OutputInterpolation, ReparamOptions, SpeedCurve};

use crate::builder::Builder;
use crate::sample_scenes;
use crate::util::{corpus, samples};

/// xorshift64*: deterministic and good enough to pick mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

const EXTREMES: &[&str] = &[
    "0",
    "-1",
    "1e308",
    "-1e308",
    "4294967296",
    "18446744073709551615",
    "3.4e38",
    "1e-45",
    "65535",
    "5126",
    "5123",
    "2",
    "\"LINEAR\"",
    "\"CUBICSPLINE\"",
    "\"STEP\"",
    "\"pointer\"",
    "null",
    "[]",
    "{}",
    "true",
];

/// One mutation of `input`.
fn mutate(input: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut v = input.to_vec();
    let n = v.len().max(1);
    match rng.below(8) {
        0 => {
            for _ in 0..1 + rng.below(8) {
                let i = rng.below(v.len());
                if let Some(b) = v.get_mut(i) {
                    *b ^= 1 << rng.below(8);
                }
            }
        }
        1 => {
            let i = rng.below(v.len());
            if let Some(b) = v.get_mut(i) {
                *b = [0x00, 0xFF, 0x7F, 0x80, b'9', b'-'][rng.below(6)];
            }
        }
        2 => v.truncate(rng.below(n)),
        3 => {
            let a = rng.below(n);
            let len = rng.below(64.min(n - a.min(n)) + 1);
            let chunk: Vec<u8> = v.get(a..(a + len).min(v.len())).unwrap_or(&[]).to_vec();
            let at = rng.below(v.len() + 1);
            v.splice(at..at, chunk);
        }
        4 => {
            let a = rng.below(n);
            let len = rng.below(256) + 1;
            let end = (a + len).min(v.len());
            if a < end {
                v.drain(a..end);
            }
        }
        5 | 6 => {
            // Replace a number or a string in the JSON text with an extreme.
            let text = String::from_utf8_lossy(&v).into_owned();
            let starts: Vec<usize> = text
                .char_indices()
                .filter(|&(i, c)| {
                    (c.is_ascii_digit() || c == '"')
                        && i > 0
                        && matches!(text.as_bytes()[i - 1], b':' | b' ' | b'[' | b',')
                })
                .map(|(i, _)| i)
                .collect();
            if !starts.is_empty() {
                let s = starts[rng.below(starts.len())];
                let bytes = text.as_bytes();
                let mut e = s + 1;
                if bytes[s] == b'"' {
                    while e < bytes.len() && bytes[e] != b'"' {
                        e += 1;
                    }
                    e = (e + 1).min(bytes.len());
                } else {
                    while e < bytes.len()
                        && (bytes[e].is_ascii_digit() || b".eE+-".contains(&bytes[e]))
                    {
                        e += 1;
                    }
                }
                let mut out = text.as_bytes()[..s].to_vec();
                out.extend(EXTREMES[rng.below(EXTREMES.len())].as_bytes());
                out.extend(&text.as_bytes()[e..]);
                v = out;
            }
        }
        _ => {
            // Overwrite a 4-byte word with an extreme integer (GLB headers and chunk lengths).
            if v.len() >= 4 {
                let i = rng.below(v.len() - 3) & !3;
                let w: u32 = [0, 1, 2, 12, 20, u32::MAX, 0x7FFF_FFFF, v.len() as u32][rng.below(8)];
                v[i..i + 4].copy_from_slice(&w.to_le_bytes());
            }
        }
    }
    // For a GLB, keep the header's length true half the time, so that parsing gets deeper.
    if v.len() >= 12 && &v[..4] == b"glTF" && rng.below(2) == 0 {
        let len = v.len() as u32;
        v[8..12].copy_from_slice(&len.to_le_bytes());
    }
    v
}

/// Load, inspect, bake twice and write: any outcome but a panic is fine.
fn exercise(bytes: Vec<u8>, name: &str) {
    let Ok(asset) = arcbake::load_bytes(bytes, name) else {
        return;
    };
    let _ = arcbake::inspect(&asset);
    for (speed, interpolation) in [
        (SpeedCurve::Constant, OutputInterpolation::Linear),
        (SpeedCurve::EaseInOut, OutputInterpolation::Cubic),
    ] {
        let mut a = asset.clone();
        let options = BakeOptions {
            reparam: ReparamOptions {
                speed,
                interpolation,
                fps: 10.0,
                ..ReparamOptions::default()
            },
            ..BakeOptions::default()
        };
        if arcbake::bake(&mut a, &options).is_ok() {
            let _ = a.to_glb_bytes();
        }
    }
}

fn seeds() -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    for f in [
        "uneven_linear.gltf",
        "cubic_orbit.glb",
        "extras_extensions.gltf",
    ] {
        out.push((f.to_string(), std::fs::read(samples().join(f)).unwrap()));
    }
    // The linear sample with its buffer embedded, so mutations reach the binary data too.
    out.push((
        "embedded.gltf".into(),
        serde_json::to_vec(&sample_scenes::uneven_linear().embedded()).unwrap(),
    ));
    let mut b = Builder::new("arcbake tests");
    let n = b.node(serde_json::json!({ "name": "N" }));
    let t = b.times(&[0.0, 0.5, 0.5, 2.0]);
    let p = b.vec3s(&[[0.0; 3], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 1.0, 0.0]]);
    b.push("animations", serde_json::json!({ "channels": [{ "sampler": 0, "target": { "node": n, "path": "translation" } }],
        "samplers": [Builder::sampler(t, p, "LINEAR")] }));
    out.push(("holds.glb".into(), b.glb_bytes()));
    if let Some(dir) = corpus() {
        for f in CORPUS_SEEDS {
            let bytes = std::fs::read(dir.join(f))
                .unwrap_or_else(|e| panic!("{f} of the corpus at {}: {e}", dir.display()));
            out.push((f.to_string(), bytes));
        }
    }
    out
}

/// The corpus files that seed mutations too, when the corpus is there.
const CORPUS_SEEDS: [&str; 4] = [
    "AnimatedTriangle.gltf",
    "BoxAnimated.glb",
    "InterpolationTest.glb",
    "SimpleSkin.gltf",
];

/// Seeds from the project itself: the three samples, the embedded one, and the holds.
const OWN_SEEDS: usize = 5;

const CASES_PER_SEED: usize = 800;

/// The mutated inputs of one seed, in order: the generator depends on the seed's name and
/// bytes alone.
fn inputs_of(name: &str, bytes: &[u8]) -> impl Iterator<Item = Vec<u8>> {
    let mut rng = Rng(0x5EED ^ (name.len() as u64) << 32 ^ bytes.len() as u64);
    let bytes = bytes.to_vec();
    (0..CASES_PER_SEED).map(move |_| mutate(&bytes, &mut rng))
}

/// FNV-1a over every input (each prefixed by its length): a fingerprint of what is tested.
fn fingerprint(inputs: impl Iterator<Item = Vec<u8>>) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for input in inputs {
        for b in (input.len() as u64).to_le_bytes().iter().chain(&input) {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    }
    h
}

/// The same seed gives the same inputs, run after run: twice in one run, and the same as the
/// inputs this test was written against (the fingerprint of those of `uneven_linear.gltf`,
/// which is in the repository). A generator that drew on time or addresses, or a change to the
/// mutations, fails here.
#[test]
fn a_seed_gives_the_same_inputs() {
    for (name, bytes) in seeds() {
        let once = fingerprint(inputs_of(&name, &bytes));
        let again = fingerprint(inputs_of(&name, &bytes));
        assert_eq!(once, again, "{name}");
        let first: Vec<Vec<u8>> = inputs_of(&name, &bytes).take(50).collect();
        assert!(
            first.iter().filter(|i| **i != bytes).count() > 40,
            "{name}: the inputs are mutated"
        );
    }
    let sample = std::fs::read(samples().join("uneven_linear.gltf")).unwrap();
    assert_eq!(
        fingerprint(inputs_of("uneven_linear.gltf", &sample)),
        PINNED,
        "the inputs of uneven_linear.gltf changed"
    );
}

/// `fingerprint` of the 800 inputs made from `samples/uneven_linear.gltf`.
const PINNED: u64 = 7_187_463_275_490_173_281;

#[test]
fn thousands_of_damaged_files_fail_cleanly() {
    // The watchdog: the start time (ms) of the running case and its number.
    let current = Arc::new((AtomicU64::new(0), AtomicU64::new(0)));
    let epoch = Instant::now();
    let watch = Arc::clone(&current);
    std::thread::spawn(move || {
        loop {
            std::thread::sleep(Duration::from_secs(1));
            let started = watch.0.load(Ordering::SeqCst);
            if started > 0 && epoch.elapsed().as_millis() as u64 - started > 60_000 {
                eprintln!(
                    "mutation case {} has run for a minute: a hang",
                    watch.1.load(Ordering::SeqCst)
                );
                std::process::abort();
            }
        }
    });
    let mut panics = Vec::new();
    let mut slowest = (Duration::ZERO, 0u64);
    let mut case = 0u64;
    let prev_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let seeds = seeds();
    let expected_seeds = OWN_SEEDS
        + if corpus().is_some() {
            CORPUS_SEEDS.len()
        } else {
            0
        };
    assert_eq!(seeds.len(), expected_seeds);
    for (name, bytes) in seeds {
        for input in inputs_of(&name, &bytes) {
            case += 1;
            current.1.store(case, Ordering::SeqCst);
            current
                .0
                .store(epoch.elapsed().as_millis().max(1) as u64, Ordering::SeqCst);
            let t = Instant::now();
            let path = format!("/nonexistent/{name}");
            if catch_unwind(AssertUnwindSafe(|| exercise(input.clone(), &path))).is_err() {
                panics.push((case, name.clone(), input));
            }
            current.0.store(0, Ordering::SeqCst);
            if t.elapsed() > slowest.0 {
                slowest = (t.elapsed(), case);
            }
        }
    }
    std::panic::set_hook(prev_hook);
    eprintln!(
        "mutation: {case} cases, slowest #{} in {:?}",
        slowest.1, slowest.0
    );
    if let Some((c, name, input)) = panics.first() {
        let keep = std::path::Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("mutation-panic-{c}.bin"));
        std::fs::write(&keep, input).unwrap();
        // Re-run the first one with the hook restored to show the panic.
        let _ = catch_unwind(AssertUnwindSafe(|| exercise(input.clone(), name)));
        panic!(
            "{} of {case} mutated inputs panicked; the first (case {c}, from {name}) is saved in {}",
            panics.len(),
            keep.display()
        );
    }
    assert_eq!(
        case,
        (expected_seeds * CASES_PER_SEED) as u64,
        "every case ran"
    );
}
