//! Key files of the signed commands (`batwing_protocol::auth`): the controller's own key
//! (`--key`), the keys a rig accepts (`--authorized-keys`), and the default key that makes
//! a one-machine run need no flags.
//!
//! A key file holds lines `<64 hex digits of the secret> [name]`; blank lines and lines
//! starting with `#` are skipped. A controller's key file has one key; an authorized-keys
//! file any number (up to `batwing_protocol::auth::MAX_KEYS`). The secrets are HMAC keys,
//! so both files are secret: they are written with mode 0600, and a file that others may
//! read is refused.
//!
//! The default key is `<config dir>/batwing/key` (`$XDG_CONFIG_HOME` or `~/.config` on
//! Linux, from the `dirs` crate), created on first use. Without flags the bridge signs with
//! it and the rig accepts it, so that a bridge and a rig of one user on one machine agree.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::{SystemTime, UNIX_EPOCH};

use batwing_protocol::auth::{stamp_from_unix_ns, Key, Keyring, SECRET_LEN};
use clap::Args;

/// What can go wrong with a key file.
#[derive(Debug, thiserror::Error)]
pub enum KeyError {
    /// The file could not be read or written.
    #[error("key file {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A line is not a key.
    #[error("key file {path}, line {line}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// Line number, from 1.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// The file is readable or writable by others.
    #[error("key file {path} is accessible by others (mode {mode:o}); chmod 600 it")]
    Permissions {
        /// The file.
        path: PathBuf,
        /// Its permission bits.
        mode: u32,
    },
    /// No key in a file that must have one, or more than a keyring holds.
    #[error("key file {path}: {message}")]
    Count {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The user's configuration directory is unknown (no `$HOME`).
    #[error("no configuration directory for the default key; pass --key")]
    NoConfigDir,
    /// The OS random generator failed.
    #[error("random generator: {0}")]
    Random(String),
}

/// The controller's key option, of the rig and the bridge.
#[derive(Debug, Clone, Args, Default)]
pub struct KeyArgs {
    /// This controller's key file (one key; `batwing keys new` writes one). Default: the
    /// user's default key, `<config dir>/batwing/key`, created on first use.
    #[arg(long, value_name = "FILE")]
    pub key: Option<PathBuf>,
}

impl KeyArgs {
    /// The key to sign with: `--key`, or the default key (created on first use).
    pub fn signing_key(&self) -> Result<Key, KeyError> {
        match &self.key {
            Some(path) => read_one(path),
            None => default_key(),
        }
    }

    /// The keys a rig accepts: those of `authorized` (an authorized-keys file), plus this
    /// key when `--key` is given or no authorized-keys file is (then the default key).
    pub fn keyring(&self, authorized: Option<&Path>) -> Result<Keyring, KeyError> {
        let mut ring = Keyring::default();
        let mut keys = Vec::new();
        if let Some(path) = authorized {
            keys.extend(
                read_keys(path)?
                    .into_iter()
                    .map(|(k, _)| (path.to_path_buf(), k)),
            );
        }
        if self.key.is_some() || authorized.is_none() {
            let path = self.key.clone().map_or_else(default_key_path, Ok)?;
            keys.push((path, self.signing_key()?));
        }
        for (path, k) in keys {
            ring.add(k).map_err(|_| KeyError::Count {
                path,
                message: format!("more than {} keys", batwing_protocol::auth::MAX_KEYS),
            })?;
        }
        Ok(ring)
    }
}

/// The default key file, `<config dir>/batwing/key`.
pub fn default_key_path() -> Result<PathBuf, KeyError> {
    Ok(dirs::config_dir()
        .ok_or(KeyError::NoConfigDir)?
        .join("batwing")
        .join("key"))
}

/// The default key, created (mode 0600) when the file does not exist.
pub fn default_key() -> Result<Key, KeyError> {
    let path = default_key_path()?;
    if !path.exists() {
        match write_new(&path, "default") {
            Ok(key) => return Ok(key),
            // Another process created it first: read theirs.
            Err(KeyError::Io { source, .. })
                if source.kind() == std::io::ErrorKind::AlreadyExists => {}
            Err(e) => return Err(e),
        }
    }
    read_one(&path)
}

/// A new random key written to `path` (which must not exist) with mode 0600, its
/// directory created; `name` is written after it.
pub fn write_new(path: &Path, name: &str) -> Result<Key, KeyError> {
    let io = |source| KeyError::Io {
        path: path.to_path_buf(),
        source,
    };
    let mut secret = [0u8; SECRET_LEN];
    getrandom::fill(&mut secret).map_err(|e| KeyError::Random(e.to_string()))?;
    let key = Key::new(secret);
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let mut opts = std::fs::OpenOptions::new();
    opts.write(true).create_new(true);
    #[cfg(unix)]
    std::os::unix::fs::OpenOptionsExt::mode(&mut opts, 0o600);
    let mut f = opts.open(path).map_err(io)?;
    writeln!(f, "{} {name}", hex(key.secret())).map_err(io)?;
    Ok(key)
}

/// The single key of a controller's key file.
pub fn read_one(path: &Path) -> Result<Key, KeyError> {
    let mut keys = read_keys(path)?;
    if keys.len() != 1 {
        return Err(KeyError::Count {
            path: path.to_path_buf(),
            message: format!("holds {} keys, a controller's key file one", keys.len()),
        });
    }
    Ok(keys.remove(0).0)
}

/// Every key of a key file, with its name (empty when none).
pub fn read_keys(path: &Path) -> Result<Vec<(Key, String)>, KeyError> {
    let io = |source| KeyError::Io {
        path: path.to_path_buf(),
        source,
    };
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(path).map_err(io)?.permissions().mode() & 0o777;
        if mode & 0o077 != 0 {
            return Err(KeyError::Permissions {
                path: path.to_path_buf(),
                mode,
            });
        }
    }
    let text = std::fs::read_to_string(path).map_err(io)?;
    parse_keys(&text).map_err(|(line, message)| KeyError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    })
}

/// Parses key lines: `(line number, what is wrong)` for the first bad one.
pub fn parse_keys(text: &str) -> Result<Vec<(Key, String)>, (usize, String)> {
    let mut keys = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let (secret, name) = line.split_once(char::is_whitespace).unwrap_or((line, ""));
        let bytes = unhex(secret).ok_or_else(|| {
            (
                i + 1,
                format!(
                    "expected {} hex digits, then an optional name",
                    2 * SECRET_LEN
                ),
            )
        })?;
        keys.push((Key::new(bytes), name.trim().to_string()));
    }
    Ok(keys)
}

/// Lowercase hex of `bytes`.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().fold(String::new(), |mut s, b| {
        let _ = write!(s, "{b:02x}");
        s
    })
}

fn unhex(s: &str) -> Option<[u8; SECRET_LEN]> {
    if s.len() != 2 * SECRET_LEN || !s.is_ascii() {
        return None;
    }
    let mut out = [0u8; SECRET_LEN];
    for (i, o) in out.iter_mut().enumerate() {
        *o = u8::from_str_radix(&s[2 * i..2 * i + 2], 16).ok()?;
    }
    Some(out)
}

/// The wall clock now as a signature stamp (10 µs since 2015-01-01 UTC).
pub fn stamp_now() -> u64 {
    let ns = SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    stamp_from_unix_ns(ns)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp_dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("batwing-keys-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn a_new_key_file_is_private_and_reads_back() {
        let dir = temp_dir("new");
        let path = dir.join("sub").join("k");
        let key = write_new(&path, "lab bridge").unwrap();
        assert_eq!(read_one(&path).unwrap(), key);
        assert_eq!(read_keys(&path).unwrap()[0].1, "lab bridge");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
            assert_eq!(mode, 0o600);
            std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o644)).unwrap();
            assert!(matches!(
                read_one(&path),
                Err(KeyError::Permissions { mode: 0o644, .. })
            ));
        }
        assert!(
            matches!(write_new(&path, ""), Err(KeyError::Io { .. })),
            "an existing key is never overwritten"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bad_lines_are_named() {
        let good = "ab".repeat(32);
        let text = format!("# keys\n\n{good} one\n{good}\nnot-a-key\n");
        assert_eq!(parse_keys(&text).unwrap_err().0, 5);
        let keys = parse_keys(&format!("{good} one\n {good}  \n")).unwrap();
        assert_eq!(keys.len(), 2);
        assert_eq!(keys[0].1, "one");
        assert_eq!(keys[0].0, keys[1].0);
        assert!(parse_keys(&"g".repeat(64)).is_err());
        assert!(parse_keys(&"ab".repeat(31)).is_err());
        assert_eq!(hex(&[0, 0xAB, 0x10]), "00ab10");
    }

    #[test]
    fn stamps_come_from_the_wall_clock() {
        let a = stamp_now();
        // 2025-01-01 is 10 years after the epoch: 3.156e13 units of 10 µs.
        assert!(a > 31_500_000_000_000, "{a}");
        assert!(stamp_now() >= a);
    }
}
