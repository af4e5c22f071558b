//! Deterministic shares of the inputs, for a CI matrix: `--shard I/N` takes the files whose path
//! below their input folder hashes to share `I` of `N`.

use std::path::Path;
use std::str::FromStr;

use crate::gltf::uri;

/// `I/N`: the `I`-th of `N` deterministic shares of the inputs (`1 ≤ I ≤ N`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// Which share, from 1.
    pub index: usize,
    /// How many shares.
    pub count: usize,
}

impl FromStr for Shard {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        let bad = || format!("expected I/N with 1 ≤ I ≤ N, got {s:?}");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let (index, count) = (
            i.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if count == 0 || index == 0 || index > count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

impl Shard {
    /// Whether the file at `relative` (to its input root) is in this share: decided by a hash of
    /// the path, so adding or removing other files never moves a file between shares.
    pub fn takes(&self, relative: &Path) -> bool {
        let key = uri::slash_path(relative);
        let h = blake3::hash(key.as_bytes());
        let n = u64::from_le_bytes(h.as_bytes()[..8].try_into().expect("8 bytes"));
        (n % self.count as u64) as usize == self.index - 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    #[test]
    fn shards_split_the_inputs_between_them() {
        let files: Vec<PathBuf> = (0..200)
            .map(|i| PathBuf::from(format!("dir/file{i}.glb")))
            .collect();
        let shards: Vec<Shard> = (1..=3).map(|i| Shard { index: i, count: 3 }).collect();
        let mut total = 0;
        for s in &shards {
            let n = files.iter().filter(|f| s.takes(f)).count();
            assert!(n > 40, "a fair share: {n}");
            total += n;
        }
        assert_eq!(total, 200, "every file in exactly one shard");
        for f in &files {
            assert_eq!(shards.iter().filter(|s| s.takes(f)).count(), 1);
        }
        assert!("0/3".parse::<Shard>().is_err() && "4/3".parse::<Shard>().is_err());
        assert_eq!(
            "2/5".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 5 }
        );
    }
}
