//! Letting go of a file's bytes once most of them are replaced.
//!
//! A loaded file is one allocation: a GLB's JSON text, BIN chunk and other chunks are slices of
//! the bytes read. Once a bake has cut the replaced animation data out of the buffers, the
//! slices still in use may be a small part of that allocation, which stays alive as long as any
//! of them does. [`shed`] copies what is still used into allocations of its own when that is at
//! most half of what it holds, so the rest is freed: the contents, and so the file written, are
//! the same.

use std::collections::HashMap;

use super::Asset;
use super::buffer::Bytes;
use crate::memory;

/// Moves the slices of every allocation of `asset` that is at most half in use (by the JSON
/// text, the buffers and the extra GLB chunks) into allocations of their own, so that the
/// allocation is freed. An allocation something outside the asset also holds (a copy of the
/// asset or of its document) is left as it is: copying would only add to it. Returns the bytes
/// freed.
pub(crate) fn shed(asset: &mut Asset) -> usize {
    let mut slices: Vec<&mut Bytes> = vec![asset.doc.text_mut()];
    for buffer in asset.buffers.iter_mut().flatten() {
        slices.extend(buffer.pieces_mut());
    }
    slices.extend(asset.extra_chunks.iter_mut().map(|(_, b)| b));
    // storage → (its length, slices sharing it, slices of it here, bytes of them)
    let mut use_of: HashMap<usize, (usize, usize, usize, usize)> = HashMap::new();
    for s in &slices {
        let (id, len, sharing) = s.storage();
        let entry = use_of.entry(id).or_insert((len, sharing, 0, 0));
        entry.2 += 1;
        entry.3 += s.len();
    }
    let mut freed = 0;
    for (&id, &(len, sharing, here, used)) in &use_of {
        if sharing == here && used * 2 <= len {
            freed += len - used;
            for s in slices.iter_mut().filter(|s| s.storage().0 == id) {
                **s = s.detached();
            }
        }
    }
    // The file's bytes are most of what a bake lets go of, in one block that stays resident
    // otherwise (see `memory::return_freed`).
    if freed >= memory::WORTH_RETURNING {
        memory::return_freed();
    }
    freed
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gltf::buffer::Buffer;
    use crate::gltf::load_bytes;

    /// A GLB of `bin` bytes whose JSON has one buffer.
    fn glb(bin: usize) -> Vec<u8> {
        let json = format!(r#"{{"asset":{{"version":"2.0"}},"buffers":[{{"byteLength":{bin}}}]}}"#);
        let mut json = json.into_bytes();
        while json.len() % 4 != 0 {
            json.push(b' ');
        }
        let total = 12 + 8 + json.len() + 8 + bin;
        let mut out = Vec::new();
        out.extend_from_slice(b"glTF");
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&(total as u32).to_le_bytes());
        out.extend_from_slice(&(json.len() as u32).to_le_bytes());
        out.extend_from_slice(b"JSON");
        out.extend_from_slice(&json);
        out.extend_from_slice(&(bin as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend((0..bin).map(|i| i as u8));
        out
    }

    /// The bytes cut out of the buffer.
    const CUT: [std::ops::Range<usize>; 2] = [16..2000, 2016..4000];

    fn storages(asset: &mut Asset) -> Vec<usize> {
        let mut ids = vec![asset.doc.text_mut().storage().0];
        for b in asset.buffers.iter_mut().flatten() {
            ids.extend(b.pieces_mut().map(|p| p.storage().0));
        }
        ids
    }

    #[test]
    fn a_mostly_replaced_file_lets_go_of_its_bytes_and_keeps_its_contents() {
        let mut asset = load_bytes(glb(4096), "a.glb").unwrap();
        let mut kept = load_bytes(glb(4096), "a.glb").unwrap();
        kept.buffers[0].as_mut().unwrap().remove(&CUT);
        let ids = storages(&mut asset);
        assert!(
            ids.iter().all(|&i| i == ids[0]),
            "one allocation after loading"
        );
        // Nothing cut: the bytes are all in use, nothing moves.
        assert_eq!(shed(&mut asset), 0);
        assert_eq!(storages(&mut asset), ids);
        // Most of the buffer cut out: what is left moves, the allocation is freed.
        asset.buffers[0].as_mut().unwrap().remove(&CUT);
        let freed = shed(&mut asset);
        assert!(freed > 3900, "{freed}");
        let after = storages(&mut asset);
        assert!(after.iter().all(|i| !ids.contains(i)), "{after:?}");
        let b = asset.buffers[0].as_ref().unwrap();
        assert_eq!(b.len(), 16 + 16 + 96);
        assert_eq!(b.get(16..17).unwrap(), &[2000u32 as u8]);
        assert_eq!(b.get(32..33).unwrap(), &[4000u32 as u8]);
        assert_eq!(asset.to_glb_bytes().unwrap(), kept.to_glb_bytes().unwrap());
    }

    #[test]
    fn bytes_held_elsewhere_are_not_copied() {
        let mut asset = load_bytes(glb(4096), "a.glb").unwrap();
        asset.buffers[0].as_mut().unwrap().remove(&CUT);
        let copy: Buffer = asset.buffers[0].clone().unwrap();
        assert_eq!(shed(&mut asset), 0);
        drop(copy);
        assert!(shed(&mut asset) > 0);
    }
}
