//! The controller's own signature stamps on disk, so that a restarted `bridge run` (or
//! `bridge estop`) signs above every stamp an earlier run of the same key and link used,
//! even when the wall clock has stepped back since (an NTP correction, a wrong clock set
//! right, a host whose clock ran ahead). Without it the rig, which keeps the last stamp it
//! took per key and link, would drop every command as a replay until the clock caught up.
//!
//! The file holds one line, a stamp (10 µs units since 2015, see
//! `batwing_protocol::auth::stamp_from_unix_ns`): a reservation, at or above every stamp
//! signed so far. A stamp beyond the reservation first moves it [`RESERVE`] ahead, written
//! to a temporary file and renamed over the old one, so that the file is rewritten about
//! once a second of signing, not per command, and a crash at any moment leaves a file at or
//! above every stamp that went out. A restarted run starts its stamps above the file's.

use std::path::{Path, PathBuf};

use batwing_protocol::auth::KeyId;
use batwing_session::signing::default_key_path;

use crate::error::BridgeError;

/// How far ahead of the stamp being signed a reservation reaches: 1 s, in 10 µs units.
pub const RESERVE: u64 = 100_000;

/// The reserved stamps of one (key, link) stream, and the file that keeps them.
#[derive(Debug)]
pub struct StampReserve {
    path: PathBuf,
    reserved: u64,
}

impl StampReserve {
    /// The default file of key `key` on link `link`:
    /// `<config dir>/batwing/stamps/<key id>.<link>`.
    /// (The folder of the default key, `batwing_session::signing::default_key_path`.)
    pub fn default_path(key: KeyId, link: u8) -> Result<PathBuf, BridgeError> {
        let key_file = default_key_path().map_err(|e| BridgeError::Stamps {
            path: PathBuf::from("<config dir>/batwing/stamps"),
            message: e.to_string(),
        })?;
        let dir = key_file.parent().unwrap_or(Path::new("."));
        Ok(dir.join("stamps").join(format!("{key}.{link}")))
    }

    /// The reserve of key `key` on `link`: at `path`, else at the default path.
    pub fn for_key(path: Option<&Path>, key: KeyId, link: u8) -> Result<Self, BridgeError> {
        match path {
            Some(p) => Self::open(p),
            None => Self::open(&Self::default_path(key, link)?),
        }
    }

    /// Reads the reservation at `path` (none yet: 0) and creates its folder.
    pub fn open(path: &Path) -> Result<Self, BridgeError> {
        let err = |message: String| BridgeError::Stamps {
            path: path.to_path_buf(),
            message,
        };
        let reserved = match std::fs::read_to_string(path) {
            Ok(text) => text
                .trim()
                .parse()
                .map_err(|_| err(format!("{:?} is not a stamp", text.trim())))?,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => 0,
            Err(e) => return Err(err(e.to_string())),
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| err(e.to_string()))?;
        }
        Ok(Self {
            path: path.to_path_buf(),
            reserved,
        })
    }

    /// The stamp every new signature must exceed: the reservation of the earlier runs.
    pub fn floor(&self) -> u64 {
        self.reserved
    }

    /// Makes sure that stamps up to `stamp` plus half of [`RESERVE`] are reserved (the
    /// half covers the time between this call and the signature); when they are not,
    /// reserves up to `stamp + RESERVE` and writes it before returning.
    pub fn cover(&mut self, stamp: u64) -> std::io::Result<()> {
        if stamp.saturating_add(RESERVE / 2) <= self.reserved {
            return Ok(());
        }
        let next = stamp.saturating_add(RESERVE);
        let tmp = self.path.with_extension("tmp");
        std::fs::write(&tmp, format!("{next}\n"))?;
        std::fs::rename(&tmp, &self.path)?;
        self.reserved = next;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reopened_reserve_starts_above_every_stamp_covered() {
        let dir = std::env::temp_dir().join(format!("batwing-stamps-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let path = dir.join("sub").join("k.0");
        let mut r = StampReserve::open(&path).unwrap();
        assert_eq!(r.floor(), 0);
        r.cover(1_000).unwrap();
        assert_eq!(r.floor(), 1_000 + RESERVE);
        let written = std::fs::read_to_string(&path).unwrap();
        // Within the reservation: no new write.
        r.cover(1_000 + RESERVE / 2).unwrap();
        assert_eq!(r.floor(), 1_000 + RESERVE);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), written);
        r.cover(1_000 + RESERVE / 2 + 1).unwrap();
        assert_eq!(r.floor(), 1_001 + RESERVE / 2 + RESERVE);
        let again = StampReserve::open(&path).unwrap();
        assert_eq!(again.floor(), r.floor());
        std::fs::write(&path, "soon\n").unwrap();
        let e = StampReserve::open(&path).unwrap_err().to_string();
        assert!(e.contains("\"soon\" is not a stamp"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
