//! Binary buffer contents as a list of shared byte slices, so that loading, compacting and
//! appending never copy the bulk of a large file.

use std::io::Write;
use std::ops::{Deref, Range};
use std::sync::Arc;

/// A shared, immutable byte slice.
#[derive(Clone, Debug)]
pub(crate) struct Bytes {
    data: Arc<Vec<u8>>,
    range: Range<usize>,
}

impl Bytes {
    pub(crate) fn new(data: Vec<u8>) -> Self {
        let range = 0..data.len();
        Bytes {
            data: Arc::new(data),
            range,
        }
    }

    /// The storage this slice shares: an identity (equal for slices of one storage), its
    /// length in bytes, and how many slices share it.
    pub(crate) fn storage(&self) -> (usize, usize, usize) {
        (
            Arc::as_ptr(&self.data) as usize,
            self.data.len(),
            Arc::strong_count(&self.data),
        )
    }

    /// The same bytes in storage of their own.
    pub(crate) fn detached(&self) -> Bytes {
        Bytes::new(self.to_vec())
    }

    /// A sub-slice sharing the same storage.
    pub(crate) fn slice(&self, range: Range<usize>) -> Bytes {
        debug_assert!(range.end <= self.range.len());
        Bytes {
            data: Arc::clone(&self.data),
            range: self.range.start + range.start..self.range.start + range.end,
        }
    }
}

impl Deref for Bytes {
    type Target = [u8];
    fn deref(&self) -> &[u8] {
        &self.data[self.range.clone()]
    }
}

/// The contents of one glTF buffer: consecutive pieces.
///
/// # Invariants
///
/// No piece is empty. Every buffer view of a valid file lies inside one piece: pieces are only
/// split where bytes are removed, and only bytes that no live view covers are removed.
#[derive(Clone, Debug, Default)]
pub(crate) struct Buffer {
    pieces: Vec<Bytes>,
    /// Start offset of each piece.
    starts: Vec<usize>,
    len: usize,
}

impl Buffer {
    pub(crate) fn from_bytes(bytes: Bytes) -> Self {
        let mut b = Buffer::default();
        b.push(bytes);
        b
    }

    fn push(&mut self, bytes: Bytes) {
        if bytes.is_empty() {
            return;
        }
        self.starts.push(self.len);
        self.len += bytes.len();
        self.pieces.push(bytes);
    }

    /// Length in bytes.
    pub(crate) fn len(&self) -> usize {
        self.len
    }

    /// The bytes of `range`, if it lies inside the buffer and inside one piece.
    pub(crate) fn get(&self, range: Range<usize>) -> Option<&[u8]> {
        if range.start > range.end || range.end > self.len {
            return None;
        }
        if range.is_empty() {
            return Some(&[]);
        }
        let i = self.starts.partition_point(|&s| s <= range.start) - 1;
        let start = range.start - self.starts[i];
        let end = range.end - self.starts[i];
        let piece = &self.pieces[i];
        (end <= piece.len()).then(|| &piece[start..end])
    }

    /// The pieces, to move into storage of their own (the contents stay the same).
    pub(crate) fn pieces_mut(&mut self) -> impl Iterator<Item = &mut Bytes> {
        self.pieces.iter_mut()
    }

    /// Appends `data` after `padding` zero bytes, returning the offset `data` starts at.
    pub(crate) fn append(&mut self, padding: usize, data: Vec<u8>) -> usize {
        if padding > 0 {
            self.push(Bytes::new(vec![0; padding]));
        }
        let at = self.len;
        self.push(Bytes::new(data));
        at
    }

    /// Appends another buffer's contents after `padding` zero bytes, returning where they start.
    pub(crate) fn append_buffer(&mut self, padding: usize, other: &Buffer) -> usize {
        if padding > 0 {
            self.push(Bytes::new(vec![0; padding]));
        }
        let at = self.len;
        for p in &other.pieces {
            self.push(p.clone());
        }
        at
    }

    /// Removes the given sorted, disjoint byte ranges.
    pub(crate) fn remove(&mut self, ranges: &[Range<usize>]) {
        if ranges.is_empty() {
            return;
        }
        let old = std::mem::take(self);
        let mut cursor = 0;
        let mut keep = Vec::with_capacity(ranges.len() + 1);
        for r in ranges {
            keep.push(cursor..r.start);
            cursor = r.end;
        }
        keep.push(cursor..old.len);
        for k in keep {
            for (piece, &start) in old.pieces.iter().zip(&old.starts) {
                let (a, b) = (start.max(k.start), (start + piece.len()).min(k.end));
                if a < b {
                    self.push(piece.slice(a - start..b - start));
                }
            }
        }
    }

    /// Writes the contents.
    pub(crate) fn write_to(&self, out: &mut impl Write) -> std::io::Result<()> {
        for p in &self.pieces {
            out.write_all(p)?;
        }
        Ok(())
    }

    /// The contents as one vector (for `data:` URIs).
    pub(crate) fn to_vec(&self) -> Vec<u8> {
        let mut v = Vec::with_capacity(self.len);
        for p in &self.pieces {
            v.extend_from_slice(p);
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn remove_and_append_keep_views_contiguous() {
        let mut b = Buffer::from_bytes(Bytes::new((0u8..40).collect()));
        b.remove(&[4..8, 16..32]);
        assert_eq!(b.len(), 20);
        assert_eq!(
            b.to_vec(),
            [
                0, 1, 2, 3, 8, 9, 10, 11, 12, 13, 14, 15, 32, 33, 34, 35, 36, 37, 38, 39
            ]
        );
        assert_eq!(b.get(4..12).unwrap(), &[8, 9, 10, 11, 12, 13, 14, 15]);
        assert!(b.get(10..14).is_none(), "spans two pieces");
        let at = b.append(4, vec![7, 7]);
        assert_eq!(at, 24);
        assert_eq!(b.get(24..26).unwrap(), &[7, 7]);
        assert!(b.get(25..27).is_none());
    }
}
