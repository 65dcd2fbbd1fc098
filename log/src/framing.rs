//! The byte layout of the MCAP records the logger writes (MCAP format version 0, the
//! `0x89 MCAP0\r\n` magic): every record is an opcode byte, a little-endian u64 body
//! length and the body; strings and byte arrays carry a u32 length, maps and arrays a u32
//! byte length. Each function appends one whole record to a buffer, so the writer and the
//! file thread build records in memory and hand the disk whole chunks.
//!
//! A message record is 31 bytes of header plus its data, written with one bounds check
//! ([`message`]): the hot path. The rest are written a few times per file.

use std::collections::BTreeMap;

/// The file's first and last 8 bytes.
pub const MAGIC: &[u8; 8] = b"\x89MCAP0\r\n";

/// Record opcodes of the MCAP format.
pub mod op {
    /// Header.
    pub const HEADER: u8 = 0x01;
    /// Footer.
    pub const FOOTER: u8 = 0x02;
    /// Schema.
    pub const SCHEMA: u8 = 0x03;
    /// Channel.
    pub const CHANNEL: u8 = 0x04;
    /// Message.
    pub const MESSAGE: u8 = 0x05;
    /// Chunk.
    pub const CHUNK: u8 = 0x06;
    /// Message index.
    pub const MESSAGE_INDEX: u8 = 0x07;
    /// Chunk index.
    pub const CHUNK_INDEX: u8 = 0x08;
    /// Statistics.
    pub const STATISTICS: u8 = 0x0B;
    /// Metadata.
    pub const METADATA: u8 = 0x0C;
    /// Metadata index.
    pub const METADATA_INDEX: u8 = 0x0D;
    /// Summary offset.
    pub const SUMMARY_OFFSET: u8 = 0x0E;
    /// Data end.
    pub const DATA_END: u8 = 0x0F;
}

/// Bytes of a message record before its data: opcode, length, channel id, sequence, log
/// time and publish time.
pub const MESSAGE_HEADER: usize = 1 + 8 + 2 + 4 + 8 + 8;

/// Appends a message record: `data` on `channel` with its `sequence`, log time and publish
/// time (ns).
pub fn message(
    out: &mut Vec<u8>,
    channel: u16,
    sequence: u32,
    log_time: u64,
    publish_time: u64,
    data: &[u8],
) {
    let mut h = [0u8; MESSAGE_HEADER];
    h[0] = op::MESSAGE;
    h[1..9].copy_from_slice(&((MESSAGE_HEADER - 9 + data.len()) as u64).to_le_bytes());
    h[9..11].copy_from_slice(&channel.to_le_bytes());
    h[11..15].copy_from_slice(&sequence.to_le_bytes());
    h[15..23].copy_from_slice(&log_time.to_le_bytes());
    h[23..31].copy_from_slice(&publish_time.to_le_bytes());
    out.reserve(MESSAGE_HEADER + data.len());
    out.extend_from_slice(&h);
    out.extend_from_slice(data);
}

/// Appends a record with opcode `op` whose body `body` appends; fills in its length.
pub fn record(out: &mut Vec<u8>, op: u8, body: impl FnOnce(&mut Vec<u8>)) {
    out.push(op);
    let at = out.len();
    out.extend_from_slice(&[0; 8]);
    body(out);
    let len = (out.len() - at - 8) as u64;
    out[at..at + 8].copy_from_slice(&len.to_le_bytes());
}

/// Appends a u16, little-endian.
pub fn u16le(out: &mut Vec<u8>, v: u16) {
    out.extend_from_slice(&v.to_le_bytes());
}

/// Appends a u32, little-endian.
pub fn u32le(out: &mut Vec<u8>, v: u32) {
    out.extend_from_slice(&v.to_le_bytes());
}

/// Appends a u64, little-endian.
pub fn u64le(out: &mut Vec<u8>, v: u64) {
    out.extend_from_slice(&v.to_le_bytes());
}

/// Appends a string: u32 length, UTF-8 bytes.
pub fn string(out: &mut Vec<u8>, s: &str) {
    bytes(out, s.as_bytes());
}

/// Appends a byte array: u32 length, bytes.
pub fn bytes(out: &mut Vec<u8>, b: &[u8]) {
    u32le(out, b.len() as u32);
    out.extend_from_slice(b);
}

/// Appends a map or array: u32 byte length, then what `items` appends.
pub fn sized(out: &mut Vec<u8>, items: impl FnOnce(&mut Vec<u8>)) {
    let at = out.len();
    out.extend_from_slice(&[0; 4]);
    items(out);
    let len = (out.len() - at - 4) as u32;
    out[at..at + 4].copy_from_slice(&len.to_le_bytes());
}

/// Appends a string → string map.
pub fn string_map(out: &mut Vec<u8>, map: &BTreeMap<String, String>) {
    sized(out, |out| {
        for (k, v) in map {
            string(out, k);
            string(out, v);
        }
    });
}

/// Appends a header record.
pub fn header(out: &mut Vec<u8>, profile: &str, library: &str) {
    record(out, op::HEADER, |out| {
        string(out, profile);
        string(out, library);
    });
}

/// Appends a schema record.
pub fn schema(out: &mut Vec<u8>, id: u16, name: &str, encoding: &str, data: &[u8]) {
    record(out, op::SCHEMA, |out| {
        u16le(out, id);
        string(out, name);
        string(out, encoding);
        bytes(out, data);
    });
}

/// A channel as the file declares it.
#[derive(Debug, Clone)]
pub struct Channel {
    /// Channel id (1, 2, …).
    pub id: u16,
    /// Its schema's id.
    pub schema_id: u16,
    /// Topic, e.g. `/telemetry`.
    pub topic: String,
    /// Message encoding, e.g. `json` or `cdr`.
    pub message_encoding: String,
    /// Channel metadata.
    pub metadata: BTreeMap<String, String>,
}

/// Appends a channel record.
pub fn channel(out: &mut Vec<u8>, c: &Channel) {
    record(out, op::CHANNEL, |out| {
        u16le(out, c.id);
        u16le(out, c.schema_id);
        string(out, &c.topic);
        string(out, &c.message_encoding);
        string_map(out, &c.metadata);
    });
}

/// Appends a metadata record.
pub fn metadata(out: &mut Vec<u8>, name: &str, map: &BTreeMap<String, String>) {
    record(out, op::METADATA, |out| {
        string(out, name);
        string_map(out, map);
    });
}

/// What a chunk record says about its content.
#[derive(Debug, Clone, Copy)]
pub struct ChunkHeader<'a> {
    /// Earliest log time in it, ns.
    pub start: u64,
    /// Latest log time in it, ns.
    pub end: u64,
    /// Bytes of its records, uncompressed.
    pub uncompressed_size: u64,
    /// CRC-32 of its records, uncompressed.
    pub uncompressed_crc: u32,
    /// `zstd`, `lz4` or empty (uncompressed).
    pub compression: &'a str,
}

/// Appends a chunk record: the header and the (compressed) records.
pub fn chunk(out: &mut Vec<u8>, h: &ChunkHeader<'_>, records: &[u8]) {
    record(out, op::CHUNK, |out| {
        u64le(out, h.start);
        u64le(out, h.end);
        u64le(out, h.uncompressed_size);
        u32le(out, h.uncompressed_crc);
        string(out, h.compression);
        u64le(out, records.len() as u64);
        out.extend_from_slice(records);
    });
}

/// Appends a message index record: (log time ns, offset in the uncompressed chunk) of
/// every message of `channel` in a chunk.
pub fn message_index(out: &mut Vec<u8>, channel: u16, entries: &[(u64, u64)]) {
    record(out, op::MESSAGE_INDEX, |out| {
        u16le(out, channel);
        sized(out, |out| {
            for &(t, o) in entries {
                u64le(out, t);
                u64le(out, o);
            }
        });
    });
}

/// Where a chunk and its message indexes are in the file, and what it holds.
#[derive(Debug, Clone)]
pub struct ChunkIndex {
    /// Earliest log time in it, ns.
    pub start: u64,
    /// Latest log time in it, ns.
    pub end: u64,
    /// File offset of the chunk record.
    pub offset: u64,
    /// Bytes of the chunk record (opcode and length included).
    pub length: u64,
    /// File offset of each channel's message index record.
    pub message_index_offsets: BTreeMap<u16, u64>,
    /// Bytes of its message index records together.
    pub message_index_length: u64,
    /// `zstd`, `lz4` or empty.
    pub compression: &'static str,
    /// Bytes of its records, compressed.
    pub compressed_size: u64,
    /// Bytes of its records, uncompressed.
    pub uncompressed_size: u64,
}

/// Appends a chunk index record.
pub fn chunk_index(out: &mut Vec<u8>, c: &ChunkIndex) {
    record(out, op::CHUNK_INDEX, |out| {
        u64le(out, c.start);
        u64le(out, c.end);
        u64le(out, c.offset);
        u64le(out, c.length);
        sized(out, |out| {
            for (&ch, &o) in &c.message_index_offsets {
                u16le(out, ch);
                u64le(out, o);
            }
        });
        u64le(out, c.message_index_length);
        string(out, c.compression);
        u64le(out, c.compressed_size);
        u64le(out, c.uncompressed_size);
    });
}

/// What the statistics record counts.
#[derive(Debug, Clone, Default)]
pub struct Statistics {
    /// Messages of every channel.
    pub message_count: u64,
    /// Schemas.
    pub schema_count: u16,
    /// Channels.
    pub channel_count: u32,
    /// Metadata records.
    pub metadata_count: u32,
    /// Chunks.
    pub chunk_count: u32,
    /// Earliest log time, ns (0 without messages).
    pub start: u64,
    /// Latest log time, ns (0 without messages).
    pub end: u64,
    /// Messages per channel id.
    pub channel_message_counts: BTreeMap<u16, u64>,
}

/// Appends a statistics record (no attachments).
pub fn statistics(out: &mut Vec<u8>, s: &Statistics) {
    record(out, op::STATISTICS, |out| {
        u64le(out, s.message_count);
        u16le(out, s.schema_count);
        u32le(out, s.channel_count);
        u32le(out, 0);
        u32le(out, s.metadata_count);
        u32le(out, s.chunk_count);
        u64le(out, s.start);
        u64le(out, s.end);
        sized(out, |out| {
            for (&ch, &n) in &s.channel_message_counts {
                u16le(out, ch);
                u64le(out, n);
            }
        });
    });
}

/// Appends a metadata index record: the metadata record `name` at `offset`, `length` bytes.
pub fn metadata_index(out: &mut Vec<u8>, offset: u64, length: u64, name: &str) {
    record(out, op::METADATA_INDEX, |out| {
        u64le(out, offset);
        u64le(out, length);
        string(out, name);
    });
}

/// Appends a summary offset record: the group of `opcode` records at `start`, `length`
/// bytes.
pub fn summary_offset(out: &mut Vec<u8>, opcode: u8, start: u64, length: u64) {
    record(out, op::SUMMARY_OFFSET, |out| {
        out.push(opcode);
        u64le(out, start);
        u64le(out, length);
    });
}

/// Appends a data end record with the data section's CRC-32.
pub fn data_end(out: &mut Vec<u8>, crc: u32) {
    record(out, op::DATA_END, |out| u32le(out, crc));
}

/// Appends the footer's opcode, length and two offsets: everything the summary CRC covers
/// of it (the CRC follows, then the magic).
pub fn footer_head(out: &mut Vec<u8>, summary_start: u64, summary_offset_start: u64) {
    out.push(op::FOOTER);
    u64le(out, 8 + 8 + 4);
    u64le(out, summary_start);
    u64le(out, summary_offset_start);
}
