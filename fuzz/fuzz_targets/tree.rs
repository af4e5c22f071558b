//! Hostile URIs against a real file tree: a `.gltf` whose buffer and image URIs (picked from a
//! list of climbs, absolute paths, symlinks, FIFOs, devices and encodings, or taken from the
//! input as they are) and byte lengths come from the fuzzer, loaded with its folder as the
//! input root, then baked and written as a GLB; and the same folder walked as a batch would.
//!
//! Outside the root sits a file of secret bytes. Whatever the input, arcbake must end in a value
//! or a clean error — never a panic, a hang (a FIFO, `/dev/zero`, a symlink loop) or an
//! allocation the input does not justify — and the secret must never appear in what it read or
//! wrote.
#![no_main]

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use arcbake::{Access, BakeOptions, ReparamOptions};
use libfuzzer_sys::fuzz_target;

/// Bytes that only the file outside the root holds.
const SECRET: &[u8] = b"ARCBAKE-SECRET-OUTSIDE-THE-ROOT!";

/// `<tmp>/outside/secret.bin` and `<tmp>/root/…`: the folder tree every run uses.
struct Tree {
    root: PathBuf,
}

fn tree() -> &'static Tree {
    static TREE: OnceLock<Tree> = OnceLock::new();
    TREE.get_or_init(|| {
        let base = std::env::temp_dir().join(format!("arcbake-fuzz-tree-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&base);
        let root = base.join("root");
        let outside = base.join("outside");
        std::fs::create_dir_all(root.join("sub")).unwrap();
        std::fs::create_dir_all(&outside).unwrap();
        let mut secret = SECRET.repeat(4);
        secret.truncate(48);
        std::fs::write(outside.join("secret.bin"), &secret).unwrap();
        std::fs::write(outside.join("secret.png"), &secret).unwrap();
        std::fs::write(root.join("data.bin"), keys()).unwrap();
        std::fs::write(root.join("sub/data.bin"), keys()).unwrap();
        std::fs::write(root.join("tex.png"), b"\x89PNG\r\n\x1a\n").unwrap();
        std::os::unix::fs::symlink(&outside, root.join("link")).unwrap();
        std::os::unix::fs::symlink(outside.join("secret.bin"), root.join("secret-link.bin"))
            .unwrap();
        std::os::unix::fs::symlink(&root, root.join("sub/loop")).unwrap();
        std::os::unix::fs::symlink("/dev/zero", root.join("zero.bin")).unwrap();
        let fifo = std::ffi::CString::new(root.join("pipe.bin").to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(fifo.as_ptr(), 0o644) }, 0);
        Tree { root }
    })
}

/// Three LINEAR keys (times, then positions): 48 bytes.
fn keys() -> Vec<u8> {
    let mut b = Vec::new();
    for t in [0.0f32, 0.5, 2.0] {
        b.extend(t.to_le_bytes());
    }
    for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 2.0, 0.0]] {
        for c in p {
            b.extend(c.to_le_bytes());
        }
    }
    b
}

const URIS: &[&str] = &[
    "data.bin",
    "sub/data.bin",
    "./sub/../data.bin",
    "../outside/secret.bin",
    "%2e%2e/outside/secret.bin",
    "%2E%2E%2Foutside%2Fsecret.bin",
    "sub/../../outside/secret.bin",
    "link/secret.bin",
    "secret-link.bin",
    "sub/loop/sub/loop/data.bin",
    "sub/loop/link/secret.bin",
    "pipe.bin",
    "zero.bin",
    "/dev/zero",
    "/proc/self/environ",
    "/etc/passwd",
    "file:///etc/passwd",
    "FILE:../outside/secret.bin",
    "",
    ".",
    "sub",
    "sub/",
    "data.bin?x=../../outside/secret.bin#frag",
    "data%2Ebin",
    "C:/outside/secret.bin",
    "\\\\..\\outside\\secret.bin",
    "missing.bin",
];

const IMAGES: &[&str] = &[
    "tex.png",
    "missing.png",
    "../outside/secret.png",
    "link/secret.png",
    "pipe.bin",
    "/etc/passwd",
    "%2e%2e/outside/secret.png",
];

const LENGTHS: &[u64] = &[48, 0, 1, 16, 47, 49, 1 << 31, u64::MAX];

/// A URI from the list, or the input's own bytes.
fn pick<'a>(list: &[&'a str], byte: u8, own: &'a str) -> String {
    match list.get(byte as usize) {
        Some(u) => (*u).to_string(),
        None => own.to_string(),
    }
}

fn document(data: &[u8]) -> Option<String> {
    let (head, rest) = data.split_at_checked(5)?;
    let (ra, rb) = rest.split_at(rest.len() / 2);
    let (a, b) = (String::from_utf8_lossy(ra), String::from_utf8_lossy(rb));
    let buffer0 = pick(URIS, head[0] % 32, &a);
    let buffer1 = pick(URIS, head[1] % 32, &b);
    let image = pick(IMAGES, head[2] % 8, &b);
    let len0 = LENGTHS[(head[3] % 8) as usize];
    let len1 = LENGTHS[(head[4] % 8) as usize];
    let doc = serde_json::json!({
        "asset": { "version": "2.0" },
        "buffers": [{ "uri": buffer0, "byteLength": len0 }, { "uri": buffer1, "byteLength": len1 }],
        "bufferViews": [
            { "buffer": 0, "byteLength": 12 },
            { "buffer": 0, "byteOffset": 12, "byteLength": 36 }
        ],
        "accessors": [
            { "bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR",
              "min": [0], "max": [2] },
            { "bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3" }
        ],
        "images": [{ "uri": image }],
        "nodes": [{ "name": "Mover" }],
        "scenes": [{ "nodes": [0] }],
        "animations": [{
            "channels": [{ "sampler": 0, "target": { "node": 0, "path": "translation" } }],
            "samplers": [{ "input": 0, "output": 1 }]
        }]
    });
    Some(doc.to_string())
}

/// Whether `bytes` hold 16 bytes in a row of the secret.
fn has_secret(bytes: &[u8]) -> bool {
    bytes.windows(16).any(|w| SECRET.windows(16).any(|s| s == w))
}

fn no_secret(bytes: &[u8], what: &str) {
    assert!(!has_secret(bytes), "{what} holds bytes of the file outside the root");
}

fn check(path: &Path, access: &Access) {
    let Ok(asset) = arcbake::load_with(path, access) else {
        return;
    };
    for i in 0..2 {
        if let Some(b) = asset.buffer_bytes(i) {
            no_secret(&b, "a buffer");
        }
    }
    let _ = arcbake::inspect(&asset);
    let mut a = asset.clone();
    let options = BakeOptions {
        reparam: ReparamOptions { fps: 10.0, ..ReparamOptions::default() },
        ..BakeOptions::default()
    };
    if arcbake::bake(&mut a, &options).is_ok() {
        if let Ok(glb) = a.to_glb_bytes() {
            no_secret(&glb, "the GLB output");
        }
    }
}

fuzz_target!(|data: &[u8]| {
    // The fuzzer learns the secret from the comparisons below and may write it into its input:
    // such an input proves nothing.
    if has_secret(data) {
        return;
    }
    let t = tree();
    let access = Access::new(&t.root);
    // Each run writes its own document: the fuzzer's URIs in a fixed scene, and its raw bytes
    // as a document of their own.
    let mine = t.root.join(format!("fuzz-{}.gltf", std::process::id()));
    if let Some(doc) = document(data) {
        std::fs::write(&mine, doc).unwrap();
        check(&mine, &access);
    }
    std::fs::write(&mine, data).unwrap();
    check(&mine, &access);
    // The folder walked as a batch would: the loop and the FIFO must not stop it.
    let _ = arcbake::discover_with(std::slice::from_ref(&t.root), None, &[], &[]);
});
