//! The GLB container: a 12-byte header and 4-byte-aligned chunks (glTF 2.0 §4.4).
//!
//! ```text
//! magic "glTF" | version 2 | total length      (u32 little-endian each)
//! chunk length | chunk type "JSON" | JSON bytes (padded with spaces)
//! chunk length | chunk type "BIN\0" | binary buffer (padded with zeros)   (optional)
//! further chunks of unknown type                                       (kept as they are)
//! ```

use std::ops::Range;

/// Chunk type of the JSON chunk.
pub(crate) const JSON: u32 = 0x4E4F_534A;
/// Chunk type of the binary buffer chunk.
pub(crate) const BIN: u32 = 0x004E_4942;
const MAGIC: &[u8; 4] = b"glTF";

/// The parts of a GLB file, as byte ranges of the file.
#[derive(Debug, Default)]
pub(crate) struct Glb {
    pub json: Range<usize>,
    pub bin: Option<Range<usize>>,
    /// Chunks of other types, `(type, range)`, in file order.
    pub extra: Vec<(u32, Range<usize>)>,
}

/// Whether `bytes` starts like a GLB file.
pub(crate) fn is_glb(bytes: &[u8]) -> bool {
    bytes.len() >= 4 && &bytes[..4] == MAGIC
}

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes([bytes[at], bytes[at + 1], bytes[at + 2], bytes[at + 3]])
}

/// Parses the container. The error says what is wrong, with the numbers.
pub(crate) fn parse(bytes: &[u8]) -> Result<Glb, String> {
    if bytes.len() < 12 {
        return Err(format!(
            "GLB is shorter than its 12-byte header ({} bytes)",
            bytes.len()
        ));
    }
    if !is_glb(bytes) {
        return Err(format!(
            "not a GLB file: bad magic {:?} (expected \"glTF\")",
            String::from_utf8_lossy(&bytes[..4])
        ));
    }
    let version = u32_at(bytes, 4);
    if version != 2 {
        return Err(format!(
            "GLB version {version} is not supported (only glTF 2.0)"
        ));
    }
    let total = u32_at(bytes, 8) as usize;
    if total > bytes.len() {
        return Err(format!(
            "GLB is truncated: its header says {total} bytes, the file has {}",
            bytes.len()
        ));
    }
    if total < 20 {
        return Err(format!(
            "GLB length {total} leaves no room for the JSON chunk"
        ));
    }
    let bytes = &bytes[..total];
    let mut at = 12;
    let mut glb = Glb::default();
    let mut index = 0;
    while at < total {
        if total - at < 8 {
            return Err(format!(
                "GLB is truncated: {} stray bytes after chunk {}",
                total - at,
                index.max(1) - 1
            ));
        }
        let length = u32_at(bytes, at) as usize;
        let kind = u32_at(bytes, at + 4);
        let start = at + 8;
        if length > total - start {
            return Err(format!(
                "GLB is truncated inside chunk {index}: it claims {length} bytes but only {} remain",
                total - start
            ));
        }
        let range = start..start + length;
        match (index, kind) {
            (0, JSON) => glb.json = range,
            (0, _) => {
                return Err(format!(
                    "the first GLB chunk must be JSON, found type 0x{kind:08X}"
                ));
            }
            (1, BIN) => glb.bin = Some(range),
            (_, JSON) => return Err("GLB has a second JSON chunk".into()),
            (_, BIN) => return Err("GLB has a BIN chunk that is not the second chunk".into()),
            (_, _) => glb.extra.push((kind, range)),
        }
        // Chunks are 4-byte aligned; tolerate a last chunk without padding.
        at = (start + length).next_multiple_of(4).min(total);
        index += 1;
    }
    Ok(glb)
}

/// Total size of a GLB with chunks of these payload lengths (each padded to 4 bytes).
pub(crate) fn total_len(payloads: &[usize]) -> usize {
    12 + payloads
        .iter()
        .map(|&l| 8 + l.next_multiple_of(4))
        .sum::<usize>()
}

/// The 12-byte header.
pub(crate) fn header(total: u32) -> [u8; 12] {
    let mut h = [0u8; 12];
    h[..4].copy_from_slice(MAGIC);
    h[4..8].copy_from_slice(&2u32.to_le_bytes());
    h[8..].copy_from_slice(&total.to_le_bytes());
    h
}

/// A chunk header for a payload of `length` bytes (the padded length is written).
pub(crate) fn chunk_header(length: usize, kind: u32) -> [u8; 8] {
    let mut h = [0u8; 8];
    h[..4].copy_from_slice(&(length.next_multiple_of(4) as u32).to_le_bytes());
    h[4..].copy_from_slice(&kind.to_le_bytes());
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    fn glb(chunks: &[(u32, &[u8])]) -> Vec<u8> {
        let lens: Vec<usize> = chunks.iter().map(|c| c.1.len()).collect();
        let total = total_len(&lens);
        let mut out = header(total as u32).to_vec();
        for (kind, data) in chunks {
            out.extend(chunk_header(data.len(), *kind));
            out.extend(*data);
            let pad = if *kind == JSON { b' ' } else { 0 };
            out.resize(out.len().next_multiple_of(4), pad);
        }
        out
    }

    #[test]
    fn parses_json_bin_and_extra_chunks() {
        let bytes = glb(&[(JSON, b"{}"), (BIN, &[1, 2, 3, 4, 5]), (0x1234, b"x")]);
        let g = parse(&bytes).unwrap();
        assert_eq!(&bytes[g.json.clone()], b"{}  ");
        assert_eq!(&bytes[g.bin.clone().unwrap()], &[1, 2, 3, 4, 5, 0, 0, 0]);
        assert_eq!(g.extra.len(), 1);
    }

    #[test]
    fn refuses_broken_containers() {
        let good = glb(&[(JSON, b"{}"), (BIN, &[0; 8])]);
        let err = |b: &[u8]| parse(b).unwrap_err();
        assert!(err(&good[..7]).contains("shorter than its 12-byte header"));
        assert!(err(b"\x89PNG\r\n\x1a\n\0\0\0\0").contains("bad magic"));
        let mut v1 = good.clone();
        v1[4] = 1;
        assert!(err(&v1).contains("version 1"));
        assert!(err(&good[..good.len() - 4]).contains("truncated"));
        let mut long_chunk = good.clone();
        long_chunk[12] = 200;
        assert!(err(&long_chunk).contains("truncated inside chunk 0"));
        let bin_first = glb(&[(BIN, &[0; 4])]);
        assert!(err(&bin_first).contains("first GLB chunk must be JSON"));
    }
}
