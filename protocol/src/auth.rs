//! Signed commands: every command a rig acts on carries a trailer that proves which
//! controller sent it and that it is new.
//!
//! The scheme is MAVLink 2's message signing: a 32-byte secret key per controller, a link
//! id, a 48-bit timestamp that must rise, and a truncated HMAC-SHA256. A command's trailer
//! is
//!
//! ```text
//! [link u8][stamp u48 LE][tag 16 bytes]
//! ```
//!
//! `tag` is the first 16 bytes of HMAC-SHA256(secret, key expression ‖ 0x00 ‖ version ‖
//! message ‖ link ‖ stamp): the frame is bound to the rig and the key it was put on, so that
//! a heartbeat cannot be replayed as an arm nor a command for one rig sent to another.
//! The sender names its key in the message's `owner` field, the key's [`KeyId`] (16 bytes
//! of SHA-256 of the secret, which does not reveal it).
//!
//! A receiver ([`Verifier`]) knows a list of keys ([`Keyring`], the rig's authorized keys)
//! and, per (key, link) stream, the last stamp it took ([`ReplayGuard`]): a stamp at or
//! below it is a replay. The stamps come from the sender's wall clock in 10 µs units since
//! 2015-01-01 00:00 UTC ([`stamp_from_unix_ns`]) and rise by at least one per frame
//! ([`Signer`]), so that a restarted sender goes on above its last stamp; a receiver that
//! keeps its guard across restarts (the virtual rig writes it to a file) refuses frames
//! from before a restart too.
//!
//! Everything here is `no_std` and allocation-free: fixed-capacity tables, HMAC fed
//! piecewise.

use hmac::{Hmac, KeyInit, Mac};
use sha2::{Digest, Sha256};

use crate::OwnerId;

/// The id of a key: the [`OwnerId`] a signed command carries.
pub type KeyId = OwnerId;

/// Bytes of a secret key.
pub const SECRET_LEN: usize = 32;

/// Bytes of the truncated HMAC-SHA256 tag.
pub const TAG_LEN: usize = 16;

/// Bytes of the signature trailer: link, 48-bit stamp, tag.
pub const TRAILER_LEN: usize = 1 + 6 + TAG_LEN;

/// Largest stamp (48 bits).
pub const MAX_STAMP: u64 = (1 << 48) - 1;

/// Unix time of the stamp epoch, 2015-01-01 00:00:00 UTC (MAVLink's), s.
pub const STAMP_EPOCH_UNIX_S: u64 = 1_420_070_400;

/// Keys a [`Keyring`] holds at most.
pub const MAX_KEYS: usize = 16;

/// (key, link) streams a [`ReplayGuard`] tracks at most.
pub const MAX_STREAMS: usize = 64;

/// The stamp of Unix time `unix_ns` (ns since 1970): 10 µs units since 2015-01-01 UTC,
/// saturating at 0 and at [`MAX_STAMP`].
pub fn stamp_from_unix_ns(unix_ns: u128) -> u64 {
    let since = unix_ns.saturating_sub(STAMP_EPOCH_UNIX_S as u128 * 1_000_000_000) / 10_000;
    since.min(MAX_STAMP as u128) as u64
}

type HmacSha256 = Hmac<Sha256>;

/// A controller's secret key and its id.
#[derive(Clone, PartialEq, Eq)]
pub struct Key {
    secret: [u8; SECRET_LEN],
    id: KeyId,
}

impl core::fmt::Debug for Key {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "Key({})", self.id)
    }
}

impl Key {
    /// The key of `secret`; its id is the first 16 bytes of SHA-256("batwing key id" ‖
    /// secret).
    pub fn new(secret: [u8; SECRET_LEN]) -> Self {
        let digest = Sha256::new()
            .chain_update(b"batwing key id")
            .chain_update(secret)
            .finalize();
        let mut id = [0u8; 16];
        id.copy_from_slice(&digest[..16]);
        Self {
            secret,
            id: OwnerId(id),
        }
    }

    /// The id commands signed with this key carry as their owner.
    pub fn id(&self) -> KeyId {
        self.id
    }

    /// The secret (for writing a key file).
    pub fn secret(&self) -> &[u8; SECRET_LEN] {
        &self.secret
    }

    /// The tag of a frame: HMAC-SHA256 over the key expression, a zero byte, the version,
    /// the message bytes, the link and the stamp, truncated to [`TAG_LEN`].
    fn mac(&self, key_expr: &str, version: u8, message: &[u8], link: u8, stamp: u64) -> HmacSha256 {
        let mut mac = <HmacSha256 as KeyInit>::new_from_slice(&self.secret)
            .unwrap_or_else(|_| unreachable_len());
        mac.update(key_expr.as_bytes());
        mac.update(&[0, version]);
        mac.update(message);
        mac.update(&[link]);
        mac.update(&stamp.to_le_bytes()[..6]);
        mac
    }

    /// The [`TAG_LEN`]-byte tag of a frame.
    pub fn tag(
        &self,
        key_expr: &str,
        version: u8,
        message: &[u8],
        link: u8,
        stamp: u64,
    ) -> [u8; TAG_LEN] {
        let full = self
            .mac(key_expr, version, message, link, stamp)
            .finalize()
            .into_bytes();
        let mut tag = [0u8; TAG_LEN];
        tag.copy_from_slice(&full[..TAG_LEN]);
        tag
    }

    /// True when `tag` is this key's tag of the frame (compared in constant time).
    pub fn verify(&self, key_expr: &str, version: u8, message: &[u8], trailer: &Trailer) -> bool {
        self.mac(key_expr, version, message, trailer.link, trailer.stamp)
            .verify_truncated_left(&trailer.tag)
            .is_ok()
    }
}

/// HMAC takes keys of any length: this is never reached.
#[cold]
fn unreachable_len() -> HmacSha256 {
    panic!("HMAC-SHA256 refused a 32-byte key")
}

/// A decoded signature trailer.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Trailer {
    /// The sender's link id (one stamp sequence per key and link).
    pub link: u8,
    /// The 48-bit stamp, 10 µs units since 2015-01-01 UTC.
    pub stamp: u64,
    /// The truncated HMAC-SHA256.
    pub tag: [u8; TAG_LEN],
}

impl Trailer {
    /// Reads a trailer from exactly [`TRAILER_LEN`] bytes.
    pub fn read(bytes: &[u8]) -> Option<Self> {
        if bytes.len() != TRAILER_LEN {
            return None;
        }
        let mut stamp = [0u8; 8];
        stamp[..6].copy_from_slice(&bytes[1..7]);
        let mut tag = [0u8; TAG_LEN];
        tag.copy_from_slice(&bytes[7..]);
        Some(Self {
            link: bytes[0],
            stamp: u64::from_le_bytes(stamp),
            tag,
        })
    }

    /// Writes the trailer into `out` ([`TRAILER_LEN`] bytes).
    pub fn write(&self, out: &mut [u8; TRAILER_LEN]) {
        out[0] = self.link;
        out[1..7].copy_from_slice(&self.stamp.to_le_bytes()[..6]);
        out[7..].copy_from_slice(&self.tag);
    }
}

/// The signing side: one key, one link, stamps that rise.
#[derive(Debug, Clone)]
pub struct Signer {
    key: Key,
    link: u8,
    last: u64,
}

impl Signer {
    /// Signs with `key` on `link`; stamps start above `floor` (0, or the last stamp a
    /// previous run used).
    pub fn new(key: Key, link: u8, floor: u64) -> Self {
        Self {
            key,
            link,
            last: floor,
        }
    }

    /// The key's id, the owner every command of this signer carries.
    pub fn id(&self) -> KeyId {
        self.key.id()
    }

    /// The last stamp used.
    pub fn last_stamp(&self) -> u64 {
        self.last
    }

    /// The trailer of a frame signed now (`now_stamp` from the wall clock, see
    /// [`stamp_from_unix_ns`]): its stamp is above every earlier one.
    pub fn sign(&mut self, key_expr: &str, version: u8, message: &[u8], now_stamp: u64) -> Trailer {
        let stamp = now_stamp.max(self.last + 1).min(MAX_STAMP);
        self.last = stamp;
        Trailer {
            link: self.link,
            stamp,
            tag: self.key.tag(key_expr, version, message, self.link, stamp),
        }
    }
}

/// Why a signed frame was not accepted.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AuthError {
    /// The frame has no signature trailer.
    Unsigned,
    /// The key the frame names is not an authorized key (the id named).
    UnknownKey(KeyId),
    /// The tag does not match: forged, altered, or sent on another key or rig.
    BadSignature,
    /// The stamp is not above the last one taken on its stream: a replay.
    Replayed {
        /// The last stamp taken on the stream (or the guard's floor).
        last: u64,
    },
}

impl core::fmt::Display for AuthError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            AuthError::Unsigned => write!(f, "unsigned: no signature"),
            AuthError::UnknownKey(id) => write!(f, "unknown key {id}"),
            AuthError::BadSignature => write!(f, "bad signature (forged or altered)"),
            AuthError::Replayed { last } => {
                write!(f, "replayed: stamp not above the stream's last {last}")
            }
        }
    }
}

/// The keys a receiver accepts, at most [`MAX_KEYS`].
#[derive(Debug, Clone, Default)]
pub struct Keyring {
    keys: [Option<Key>; MAX_KEYS],
}

/// [`Keyring::add`] on a full keyring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeyringFull;

impl Keyring {
    /// Adds `key` (a key already present is not added twice).
    pub fn add(&mut self, key: Key) -> Result<(), KeyringFull> {
        if self.find(key.id()).is_some() {
            return Ok(());
        }
        let slot = self
            .keys
            .iter_mut()
            .find(|k| k.is_none())
            .ok_or(KeyringFull)?;
        *slot = Some(key);
        Ok(())
    }

    /// The key with id `id`.
    pub fn find(&self, id: KeyId) -> Option<&Key> {
        self.keys.iter().flatten().find(|k| k.id() == id)
    }

    /// Number of keys.
    pub fn len(&self) -> usize {
        self.keys.iter().flatten().count()
    }

    /// True when no key is held.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The ids of the keys held.
    pub fn ids(&self) -> impl Iterator<Item = KeyId> + '_ {
        self.keys.iter().flatten().map(Key::id)
    }
}

/// The last stamp taken on one (key, link) stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Stream {
    /// The key.
    pub key: KeyId,
    /// The link.
    pub link: u8,
    /// The last stamp taken.
    pub last: u64,
}

/// The last stamp per (key, link) stream, at most [`MAX_STREAMS`]; when full, the stream
/// with the oldest stamp is forgotten and its stamp becomes the floor every untracked
/// stream must exceed, so that forgetting never lets a replay in.
#[derive(Debug, Clone)]
pub struct ReplayGuard {
    streams: [Option<Stream>; MAX_STREAMS],
    floor: u64,
}

impl Default for ReplayGuard {
    fn default() -> Self {
        Self {
            streams: [None; MAX_STREAMS],
            floor: 0,
        }
    }
}

impl ReplayGuard {
    /// The last stamp taken on (`key`, `link`), or the floor.
    pub fn last(&self, key: KeyId, link: u8) -> u64 {
        self.streams
            .iter()
            .flatten()
            .find(|s| s.key == key && s.link == link)
            .map_or(self.floor, |s| s.last)
    }

    /// Checks `stamp` against the stream's last without taking it.
    pub fn check(&self, key: KeyId, link: u8, stamp: u64) -> Result<(), AuthError> {
        let last = self.last(key, link);
        if stamp <= last {
            return Err(AuthError::Replayed { last });
        }
        Ok(())
    }

    /// Takes `stamp` as the stream's last (callers check first; a lower stamp is ignored).
    pub fn take(&mut self, key: KeyId, link: u8, stamp: u64) {
        if let Some(s) = self
            .streams
            .iter_mut()
            .flatten()
            .find(|s| s.key == key && s.link == link)
        {
            s.last = s.last.max(stamp);
            return;
        }
        let slot = match self.streams.iter().position(Option::is_none) {
            Some(i) => i,
            None => {
                let (i, oldest) = self
                    .streams
                    .iter()
                    .flatten()
                    .enumerate()
                    .min_by_key(|(_, s)| s.last)
                    .map(|(i, s)| (i, s.last))
                    .unwrap_or((0, 0));
                self.floor = self.floor.max(oldest);
                i
            }
        };
        self.streams[slot] = Some(Stream {
            key,
            link,
            last: stamp.max(self.floor),
        });
    }

    /// The streams tracked (for saving the guard).
    pub fn streams(&self) -> impl Iterator<Item = Stream> + '_ {
        self.streams.iter().flatten().copied()
    }

    /// The floor every untracked stream's stamp must exceed.
    pub fn floor(&self) -> u64 {
        self.floor
    }

    /// Raises the floor to `floor` (when restoring a saved guard).
    pub fn raise_floor(&mut self, floor: u64) {
        self.floor = self.floor.max(floor);
    }
}

/// The receiving side: the authorized keys and the replay guard.
#[derive(Debug, Clone, Default)]
pub struct Verifier {
    /// The keys accepted.
    pub keys: Keyring,
    /// The last stamp per stream.
    pub guard: ReplayGuard,
}

impl Verifier {
    /// Accepts a frame put on `key_expr` whose message (`message`, the bytes of version
    /// `version`) names key `sender` and carries `trailer`: the key must be known, the tag
    /// right, and the stamp new. An accepted stamp is taken, so the same frame is a replay
    /// the next time.
    pub fn accept(
        &mut self,
        key_expr: &str,
        version: u8,
        message: &[u8],
        sender: KeyId,
        trailer: Option<&Trailer>,
    ) -> Result<(), AuthError> {
        let trailer = trailer.ok_or(AuthError::Unsigned)?;
        let key = self
            .keys
            .find(sender)
            .ok_or(AuthError::UnknownKey(sender))?;
        if !key.verify(key_expr, version, message, trailer) {
            return Err(AuthError::BadSignature);
        }
        self.guard.check(sender, trailer.link, trailer.stamp)?;
        self.guard.take(sender, trailer.link, trailer.stamp);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXPR: &str = "batwing/rig/rig1/heartbeat";

    fn key(b: u8) -> Key {
        Key::new([b; SECRET_LEN])
    }

    #[test]
    fn a_signed_frame_is_accepted_once() {
        let mut signer = Signer::new(key(1), 0, 0);
        let mut v = Verifier::default();
        v.keys.add(key(1)).unwrap();
        let t = signer.sign(EXPR, 4, b"message", 1000);
        assert_eq!(t.stamp, 1000);
        assert_eq!(v.accept(EXPR, 4, b"message", signer.id(), Some(&t)), Ok(()));
        assert_eq!(
            v.accept(EXPR, 4, b"message", signer.id(), Some(&t)),
            Err(AuthError::Replayed { last: 1000 })
        );
        // The clock standing still still gives a rising stamp.
        let t2 = signer.sign(EXPR, 4, b"message", 1000);
        assert_eq!(t2.stamp, 1001);
        assert_eq!(
            v.accept(EXPR, 4, b"message", signer.id(), Some(&t2)),
            Ok(())
        );
    }

    #[test]
    fn forged_altered_unknown_and_unsigned_frames_are_refused() {
        let mut v = Verifier::default();
        v.keys.add(key(1)).unwrap();
        let mut signer = Signer::new(key(1), 0, 0);
        let t = signer.sign(EXPR, 4, b"message", 5);
        let id = signer.id();
        assert_eq!(
            v.accept(EXPR, 4, b"massage", id, Some(&t)),
            Err(AuthError::BadSignature)
        );
        assert_eq!(
            v.accept("batwing/rig/rig2/heartbeat", 4, b"message", id, Some(&t)),
            Err(AuthError::BadSignature),
            "bound to the key expression"
        );
        let mut later = t;
        later.stamp += 1;
        assert_eq!(
            v.accept(EXPR, 4, b"message", id, Some(&later)),
            Err(AuthError::BadSignature)
        );
        let mut other_link = t;
        other_link.link = 1;
        assert_eq!(
            v.accept(EXPR, 4, b"message", id, Some(&other_link)),
            Err(AuthError::BadSignature)
        );
        // Another key's valid signature, claiming the authorized key's id.
        let forged = Signer::new(key(2), 0, 0).sign(EXPR, 4, b"message", 9);
        assert_eq!(
            v.accept(EXPR, 4, b"message", id, Some(&forged)),
            Err(AuthError::BadSignature)
        );
        let stranger = key(2).id();
        assert_eq!(
            v.accept(EXPR, 4, b"message", stranger, Some(&forged)),
            Err(AuthError::UnknownKey(stranger))
        );
        assert_eq!(
            v.accept(EXPR, 4, b"message", id, None),
            Err(AuthError::Unsigned)
        );
        // Nothing refused was taken: the genuine frame still goes in.
        assert_eq!(v.accept(EXPR, 4, b"message", id, Some(&t)), Ok(()));
    }

    #[test]
    fn trailer_bytes_round_trip_and_ids_are_stable() {
        let t = Trailer {
            link: 7,
            stamp: MAX_STAMP,
            tag: [0xAB; TAG_LEN],
        };
        let mut out = [0u8; TRAILER_LEN];
        t.write(&mut out);
        assert_eq!(out[0], 7);
        assert_eq!(&out[1..7], &[0xFF; 6]);
        assert_eq!(Trailer::read(&out), Some(t));
        assert_eq!(Trailer::read(&out[1..]), None);
        assert_eq!(key(1).id(), key(1).id());
        assert_ne!(key(1).id(), key(2).id());
        assert_ne!(
            &key(1).id().0[..],
            &[1u8; 16][..],
            "the id is not the secret"
        );
    }

    #[test]
    fn stamps_count_10_us_since_2015() {
        let unix_2015 = STAMP_EPOCH_UNIX_S as u128 * 1_000_000_000;
        assert_eq!(stamp_from_unix_ns(unix_2015), 0);
        assert_eq!(stamp_from_unix_ns(unix_2015 + 1_000_000_000), 100_000);
        assert_eq!(stamp_from_unix_ns(0), 0);
        assert_eq!(stamp_from_unix_ns(u128::MAX), MAX_STAMP);
    }

    #[test]
    fn a_full_guard_forgets_the_oldest_stream_without_letting_its_replays_in() {
        let mut g = ReplayGuard::default();
        for i in 0..MAX_STREAMS as u8 {
            g.take(key(1).id(), i, 100 + i as u64);
        }
        g.take(key(2).id(), 0, 500);
        assert_eq!(g.floor(), 100);
        // Link 0 of key 1 was forgotten: its old stamps are still refused by the floor.
        assert_eq!(
            g.check(key(1).id(), 0, 100),
            Err(AuthError::Replayed { last: 100 })
        );
        assert_eq!(g.check(key(1).id(), 0, 101), Ok(()));
        assert_eq!(g.last(key(2).id(), 0), 500);
    }

    #[test]
    fn the_keyring_holds_each_key_once_up_to_its_capacity() {
        let mut k = Keyring::default();
        k.add(key(1)).unwrap();
        k.add(key(1)).unwrap();
        assert_eq!(k.len(), 1);
        for b in 2..=MAX_KEYS as u8 {
            k.add(key(b)).unwrap();
        }
        assert_eq!(k.add(key(200)), Err(KeyringFull));
        assert!(k.find(key(3).id()).is_some());
        assert!(k.find(key(201).id()).is_none());
    }
}
