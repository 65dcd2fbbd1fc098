//! The rig's replay guard on disk: the last signature stamp taken per (key, link) stream,
//! so that a restarted rig refuses frames from before its restart.
//!
//! The file has one line `floor <stamp>` and one line `<key id hex> <link> <stamp>` per
//! stream. The control loop never writes it: after each accepted signed command it hands
//! the guard's streams to [`ReplayStore`], whose thread writes the latest to a temporary
//! file and renames it over the old one (a crash leaves the old file or the new one, never
//! half of one). A crash loses at most the stamps taken since the last write, which is at
//! most a few ms behind.

use std::path::Path;
use std::sync::{Arc, Condvar, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use batwing_protocol::auth::{ReplayGuard, Stream};
use batwing_protocol::OwnerId;

use crate::error::RigError;

/// What the writer thread is to write next.
#[derive(Default)]
struct Pending {
    latest: Option<(u64, Vec<Stream>)>,
    closed: bool,
}

/// The replay state file and its writer thread.
pub struct ReplayStore {
    shared: Arc<(Mutex<Pending>, Condvar)>,
    writer: Option<JoinHandle<()>>,
}

impl ReplayStore {
    /// Reads the guard saved at `path` (an empty guard when the file does not exist yet)
    /// and starts the writer.
    pub fn open(path: &Path) -> Result<(Self, ReplayGuard), RigError> {
        let guard = match std::fs::read_to_string(path) {
            Ok(text) => parse(&text).map_err(|line| RigError::ReplayState {
                path: path.to_path_buf(),
                message: format!("line {line} is not `floor <stamp>` or `<id> <link> <stamp>`"),
            })?,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => ReplayGuard::default(),
            Err(e) => {
                return Err(RigError::ReplayState {
                    path: path.to_path_buf(),
                    message: e.to_string(),
                })
            }
        };
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| RigError::ReplayState {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
        }
        let shared = Arc::new((Mutex::new(Pending::default()), Condvar::new()));
        let writer = {
            let shared = shared.clone();
            let file = path.to_path_buf();
            std::thread::Builder::new()
                .name("batwing-replay-state".into())
                .spawn(move || write_loop(&file, &shared))
                .map_err(|e| RigError::ReplayState {
                    path: path.to_path_buf(),
                    message: e.to_string(),
                })?
        };
        Ok((
            Self {
                shared,
                writer: Some(writer),
            },
            guard,
        ))
    }

    /// Hands the guard's state to the writer (never waits for the disk).
    pub fn save(&self, guard: &ReplayGuard) {
        let (m, cv) = &*self.shared;
        if let Ok(mut p) = m.lock() {
            p.latest = Some((guard.floor(), guard.streams().collect()));
            cv.notify_one();
        }
    }

    /// Writes what is pending and stops the writer.
    pub fn close(mut self) {
        self.stop();
    }

    fn stop(&mut self) {
        {
            let (m, cv) = &*self.shared;
            if let Ok(mut p) = m.lock() {
                p.closed = true;
                cv.notify_one();
            }
        }
        if let Some(w) = self.writer.take() {
            let _ = w.join();
        }
    }
}

impl Drop for ReplayStore {
    fn drop(&mut self) {
        self.stop();
    }
}

fn write_loop(path: &Path, shared: &(Mutex<Pending>, Condvar)) {
    let (m, cv) = shared;
    loop {
        let (next, closed) = {
            let Ok(mut p) = m.lock() else { return };
            while p.latest.is_none() && !p.closed {
                p = match cv.wait_timeout(p, Duration::from_secs(1)) {
                    Ok((p, _)) => p,
                    Err(_) => return,
                };
            }
            (p.latest.take(), p.closed)
        };
        if let Some((floor, streams)) = next {
            if let Err(e) = write(path, floor, &streams) {
                tracing::warn!(path = %path.display(), error = %e, "replay state not written");
            }
        }
        if closed {
            return;
        }
    }
}

fn write(path: &Path, floor: u64, streams: &[Stream]) -> std::io::Result<()> {
    let mut text = format!("floor {floor}\n");
    for s in streams {
        text.push_str(&format!("{} {} {}\n", hex(&s.key.0), s.link, s.last));
    }
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, text)?;
    std::fs::rename(&tmp, path)
}

fn hex(b: &[u8; 16]) -> String {
    b.iter().map(|x| format!("{x:02x}")).collect()
}

/// The guard of a saved file; `Err(line)` names the first bad line (from 1).
fn parse(text: &str) -> Result<ReplayGuard, usize> {
    let mut g = ReplayGuard::default();
    for (i, line) in text.lines().enumerate() {
        let f: Vec<&str> = line.split_whitespace().collect();
        match f.as_slice() {
            [] => {}
            ["floor", n] => g.raise_floor(n.parse().map_err(|_| i + 1)?),
            [id, link, stamp] => {
                let mut key = [0u8; 16];
                if id.len() != 32 || !id.is_ascii() {
                    return Err(i + 1);
                }
                for (j, k) in key.iter_mut().enumerate() {
                    *k = u8::from_str_radix(&id[2 * j..2 * j + 2], 16).map_err(|_| i + 1)?;
                }
                let link = link.parse().map_err(|_| i + 1)?;
                let stamp = stamp.parse().map_err(|_| i + 1)?;
                g.take(OwnerId(key), link, stamp);
            }
            _ => return Err(i + 1),
        }
    }
    Ok(g)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_guard_survives_a_restart() {
        let dir = std::env::temp_dir().join(format!("batwing-replay-{}", std::process::id()));
        let path = dir.join("rig1.stamps");
        let _ = std::fs::remove_dir_all(&dir);
        let (store, mut g) = ReplayStore::open(&path).unwrap();
        assert_eq!(g.streams().count(), 0);
        g.take(OwnerId([0xA5; 16]), 2, 123_456_789);
        g.raise_floor(7);
        store.save(&g);
        store.close();
        let (store, g) = ReplayStore::open(&path).unwrap();
        assert_eq!(g.last(OwnerId([0xA5; 16]), 2), 123_456_789);
        assert_eq!(g.last(OwnerId([0xA5; 16]), 3), 7, "the floor");
        store.close();
        std::fs::write(&path, "floor x\n").unwrap();
        assert!(matches!(
            ReplayStore::open(&path),
            Err(RigError::ReplayState { .. })
        ));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
