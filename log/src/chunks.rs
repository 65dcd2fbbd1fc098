//! The MCAP file as the logger writes it, on two threads: the writer thread appends each
//! message record to the open chunk in memory ([`Chunks::message`]: one copy, an index
//! entry, no compression, no I/O), and a chunk that is full or old enough goes whole to the
//! file thread, which compresses it in one call, writes it and its message indexes to the
//! file in one write, and at the end writes the summary section and the footer. So no
//! message ever waits for the compressor or the disk unless the file thread has fallen
//! [`CHUNKS_QUEUED`] chunks behind.
//!
//! The records are laid out by [`crate::framing`]; readers (ours through the `mcap` crate,
//! Python `mcap`, Foxglove) see a standard chunked, indexed MCAP file with a summary
//! section, statistics and summary offsets, and CRCs of every chunk, the data section and
//! the summary.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::Write;
use std::sync::mpsc::{self, Receiver, Sender, SyncSender};
use std::thread::JoinHandle;
use std::time::Instant;

use mcap::Compression;

use crate::framing::{self, op, Channel, ChunkHeader, ChunkIndex, Statistics};
use crate::LogError;

/// Closed chunks the writer thread may hand the file thread before it waits for it (at the
/// default 256 KiB, 2 MiB uncompressed: ≈ 16 ms of telemetry at 1 M samples/s).
pub const CHUNKS_QUEUED: usize = 8;

/// The chunk being filled: its records uncompressed, each channel's (log time, offset)
/// index, its log time bounds and when it got its first message.
#[derive(Debug, Default)]
pub struct OpenChunk {
    records: Vec<u8>,
    /// Message index entries by channel id.
    indexes: Vec<Vec<(u64, u64)>>,
    start: u64,
    end: u64,
    since: Option<Instant>,
}

impl OpenChunk {
    fn push(&mut self, channel: u16, seq: u32, log_time: u64, publish_time: u64, data: &[u8]) {
        let c = channel as usize;
        if self.since.is_none() {
            self.since = Some(Instant::now());
            (self.start, self.end) = (log_time, log_time);
        }
        if self.indexes.len() <= c {
            self.indexes.resize_with(c + 1, Vec::new);
        }
        self.indexes[c].push((log_time, self.records.len() as u64));
        self.start = self.start.min(log_time);
        self.end = self.end.max(log_time);
        framing::message(
            &mut self.records,
            channel,
            seq,
            log_time,
            publish_time,
            data,
        );
    }

    fn clear(&mut self) {
        self.records.clear();
        self.indexes.iter_mut().for_each(Vec::clear);
        self.since = None;
    }
}

/// What the writer thread hands the file thread.
enum Job {
    /// A closed chunk (returned empty for reuse once written).
    Chunk(OpenChunk),
    /// A metadata record (name, entries), written between chunks.
    Metadata(String, BTreeMap<String, String>),
}

/// The writer thread's side: the open chunk and the queue to the file thread.
pub struct Chunks {
    open: OpenChunk,
    chunk_size: usize,
    jobs: Option<SyncSender<Job>>,
    spare: Receiver<OpenChunk>,
    thread: Option<JoinHandle<Result<(), LogError>>>,
    closed: u64,
}

impl Chunks {
    /// Starts the file thread on `file`; chunks close at `chunk_size` bytes uncompressed.
    pub fn start(file: FileWriter, chunk_size: u64) -> Result<Self, LogError> {
        let (jobs, rx) = mpsc::sync_channel(CHUNKS_QUEUED);
        let (spare_tx, spare) = mpsc::channel();
        let thread = std::thread::Builder::new()
            .name("batwing-log-file".into())
            .spawn(move || file.run(rx, spare_tx))
            .map_err(|e| LogError::Io("starting the file thread".into(), e))?;
        let chunk_size = chunk_size.clamp(1024, 1 << 30) as usize;
        let open = OpenChunk {
            records: Vec::with_capacity(chunk_size + 4096),
            ..OpenChunk::default()
        };
        Ok(Self {
            open,
            chunk_size,
            jobs: Some(jobs),
            spare,
            thread: Some(thread),
            closed: 0,
        })
    }

    /// Appends a message record to the open chunk (log and publish time ns); closes the
    /// chunk once it holds `chunk_size` bytes.
    pub fn message(
        &mut self,
        channel: u16,
        seq: u32,
        log_time: u64,
        publish_time: u64,
        data: &[u8],
    ) -> Result<(), LogError> {
        self.open.push(channel, seq, log_time, publish_time, data);
        if self.open.records.len() >= self.chunk_size {
            self.close()?;
        }
        Ok(())
    }

    /// Chunks handed to the file thread so far.
    pub fn closed(&self) -> u64 {
        self.closed
    }

    /// When the open chunk got its first message (None: it is empty).
    pub fn since(&self) -> Option<Instant> {
        self.open.since
    }

    /// Hands the open chunk (if it holds anything) to the file thread.
    pub fn close(&mut self) -> Result<(), LogError> {
        if self.open.since.is_none() {
            return Ok(());
        }
        let next = self.spare.try_recv().unwrap_or_else(|_| OpenChunk {
            records: Vec::with_capacity(self.chunk_size + 4096),
            ..OpenChunk::default()
        });
        let full = std::mem::replace(&mut self.open, next);
        self.closed += 1;
        self.send(Job::Chunk(full))
    }

    /// Closes the open chunk and writes a metadata record after it.
    pub fn metadata(&mut self, name: &str, map: BTreeMap<String, String>) -> Result<(), LogError> {
        self.close()?;
        self.send(Job::Metadata(name.into(), map))
    }

    fn send(&mut self, job: Job) -> Result<(), LogError> {
        let sent = self.jobs.as_ref().is_some_and(|j| j.send(job).is_ok());
        if sent {
            return Ok(());
        }
        // The file thread has stopped: its error says why.
        self.join()?;
        Err(LogError::Format("the file thread stopped".into()))
    }

    fn join(&mut self) -> Result<(), LogError> {
        self.jobs = None;
        match self.thread.take().map(JoinHandle::join) {
            Some(Ok(r)) => r,
            Some(Err(_)) => Err(LogError::Format("the file thread panicked".into())),
            None => Ok(()),
        }
    }

    /// Closes the open chunk and lets the file thread write the summary section and the
    /// footer; returns once the file is complete.
    pub fn finish(mut self) -> Result<(), LogError> {
        self.close()?;
        self.join()
    }
}

/// Default zstd level of the chunks: -1, zstd's first fast level. On the logger's CDR
/// telemetry it compresses about as well as level 1 and costs less per message
/// (docs/logging.md has the figures); readers decompress every level alike.
pub const ZSTD_LEVEL: i32 = -1;

/// The file thread's side: the file, the compressor and what the summary will say.
pub struct FileWriter {
    file: File,
    path: String,
    /// Bytes written so far (the next record's offset).
    pos: u64,
    /// CRC-32 of the data section so far.
    crc: crc32fast::Hasher,
    compression: Option<Compression>,
    zstd: Option<zstd::bulk::Compressor<'static>>,
    schemas: Vec<u8>,
    channels: Vec<u8>,
    stats: Statistics,
    chunk_indexes: Vec<ChunkIndex>,
    /// (offset, length, name) of every metadata record.
    metadata_indexes: Vec<(u64, u64, String)>,
    out: Vec<u8>,
    compressed: Vec<u8>,
}

impl FileWriter {
    /// Creates `path` and writes the magic and the header record (`library` names the
    /// writer); zstd chunks are compressed at `zstd_level` (see [`ZSTD_LEVEL`]).
    pub fn create(
        path: &std::path::Path,
        compression: Option<Compression>,
        zstd_level: i32,
        library: &str,
    ) -> Result<Self, LogError> {
        let name = path.display().to_string();
        let file = File::create(path).map_err(|e| LogError::Io(name.clone(), e))?;
        let zstd = match compression {
            Some(Compression::Zstd) => Some(
                zstd::bulk::Compressor::new(zstd_level)
                    .map_err(|e| LogError::Io(format!("zstd level {zstd_level}"), e))?,
            ),
            _ => None,
        };
        let mut w = Self {
            file,
            path: name,
            pos: 0,
            crc: crc32fast::Hasher::new(),
            compression,
            zstd,
            schemas: Vec::new(),
            channels: Vec::new(),
            stats: Statistics::default(),
            chunk_indexes: Vec::new(),
            metadata_indexes: Vec::new(),
            out: Vec::with_capacity(1 << 20),
            compressed: Vec::new(),
        };
        w.out.extend_from_slice(framing::MAGIC);
        framing::header(&mut w.out, "", library);
        w.write_out()?;
        Ok(w)
    }

    /// Writes a schema record (its id is the next one, from 1).
    pub fn schema(&mut self, name: &str, encoding: &str, data: &[u8]) -> Result<u16, LogError> {
        self.stats.schema_count += 1;
        let id = self.stats.schema_count;
        framing::schema(&mut self.schemas, id, name, encoding, data);
        framing::schema(&mut self.out, id, name, encoding, data);
        self.write_out()?;
        Ok(id)
    }

    /// Writes a channel record (its id is the next one, from 1) on `schema_id`.
    pub fn channel(
        &mut self,
        schema_id: u16,
        topic: &str,
        message_encoding: &str,
        metadata: BTreeMap<String, String>,
    ) -> Result<u16, LogError> {
        self.stats.channel_count += 1;
        let c = Channel {
            id: self.stats.channel_count as u16,
            schema_id,
            topic: topic.into(),
            message_encoding: message_encoding.into(),
            metadata,
        };
        framing::channel(&mut self.channels, &c);
        framing::channel(&mut self.out, &c);
        self.write_out()?;
        Ok(c.id)
    }

    /// Writes a metadata record.
    pub fn metadata(&mut self, name: &str, map: &BTreeMap<String, String>) -> Result<(), LogError> {
        let at = self.pos;
        framing::metadata(&mut self.out, name, map);
        let len = self.out.len() as u64;
        self.write_out()?;
        self.metadata_indexes.push((at, len, name.into()));
        self.stats.metadata_count += 1;
        Ok(())
    }

    /// Writes `out` to the file (the data section's CRC and offset follow) and empties it.
    fn write_out(&mut self) -> Result<(), LogError> {
        self.crc.update(&self.out);
        self.file
            .write_all(&self.out)
            .map_err(|e| LogError::Io(self.path.clone(), e))?;
        self.pos += self.out.len() as u64;
        self.out.clear();
        Ok(())
    }

    /// The thread: writes every job in order until the writer side closes the queue, then
    /// the summary section and the footer.
    fn run(mut self, jobs: Receiver<Job>, spare: Sender<OpenChunk>) -> Result<(), LogError> {
        for job in jobs {
            match job {
                Job::Chunk(mut c) => {
                    self.chunk(&c)?;
                    c.clear();
                    // The writer side may have stopped; the buffer is then dropped.
                    let _ = spare.send(c);
                }
                Job::Metadata(name, map) => self.metadata(&name, &map)?,
            }
        }
        self.finish()
    }

    /// Compresses a chunk and writes it and its message indexes in one write.
    fn chunk(&mut self, c: &OpenChunk) -> Result<(), LogError> {
        let raw = &c.records;
        let io = |e| LogError::Io("compressing a chunk".into(), e);
        let (name, data): (&'static str, &[u8]) = match self.compression {
            None => ("", raw),
            Some(Compression::Zstd) => {
                let Some(z) = self.zstd.as_mut() else {
                    return Err(LogError::Format("no zstd compressor".into()));
                };
                self.compressed.clear();
                self.compressed
                    .reserve(zstd::zstd_safe::compress_bound(raw.len()));
                z.compress_to_buffer(raw, &mut self.compressed)
                    .map_err(io)?;
                ("zstd", &self.compressed)
            }
            Some(Compression::Lz4) => {
                self.compressed.clear();
                // The chunk's CRC covers the data, so the frame carries no checksum of its
                // own, and its blocks are independent (no dictionary carried between them).
                let mut e = lz4::EncoderBuilder::new()
                    .level(1)
                    .block_checksum(lz4::liblz4::BlockChecksum::NoBlockChecksum)
                    .checksum(lz4::liblz4::ContentChecksum::NoChecksum)
                    .block_mode(lz4::liblz4::BlockMode::Independent)
                    .build(std::mem::take(&mut self.compressed))
                    .map_err(io)?;
                e.write_all(raw).map_err(io)?;
                let (v, r) = e.finish();
                r.map_err(io)?;
                self.compressed = v;
                ("lz4", &self.compressed)
            }
        };
        let header = ChunkHeader {
            start: c.start,
            end: c.end,
            uncompressed_size: raw.len() as u64,
            uncompressed_crc: crc32fast::hash(raw),
            compression: name,
        };
        let offset = self.pos;
        framing::chunk(&mut self.out, &header, data);
        let length = self.out.len() as u64;
        let mut message_index_offsets = BTreeMap::new();
        for (ch, entries) in c.indexes.iter().enumerate() {
            if !entries.is_empty() {
                message_index_offsets.insert(ch as u16, offset + self.out.len() as u64);
                framing::message_index(&mut self.out, ch as u16, entries);
                let n = self.stats.channel_message_counts.entry(ch as u16);
                *n.or_default() += entries.len() as u64;
                self.stats.message_count += entries.len() as u64;
            }
        }
        let s = &mut self.stats;
        if s.chunk_count == 0 {
            (s.start, s.end) = (c.start, c.end);
        }
        (s.start, s.end) = (s.start.min(c.start), s.end.max(c.end));
        s.chunk_count += 1;
        self.chunk_indexes.push(ChunkIndex {
            start: c.start,
            end: c.end,
            offset,
            length,
            message_index_length: self.out.len() as u64 - length,
            message_index_offsets,
            compression: name,
            compressed_size: data.len() as u64,
            uncompressed_size: raw.len() as u64,
        });
        self.write_out()
    }

    /// Writes the data end, the summary section (schemas, channels, statistics, chunk and
    /// metadata indexes), the summary offsets and the footer.
    fn finish(mut self) -> Result<(), LogError> {
        let crc = self.crc.clone().finalize();
        framing::data_end(&mut self.out, crc);
        self.write_out()?;
        let start = self.pos;
        let mut s = Vec::new();
        let mut groups = Vec::new();
        let mut group = |s: &mut Vec<u8>, opcode: u8, body: &dyn Fn(&mut Vec<u8>)| {
            let at = s.len();
            body(s);
            if s.len() > at {
                groups.push((opcode, start + at as u64, (s.len() - at) as u64));
            }
        };
        group(&mut s, op::SCHEMA, &|s| s.extend_from_slice(&self.schemas));
        group(&mut s, op::CHANNEL, &|s| {
            s.extend_from_slice(&self.channels)
        });
        group(&mut s, op::STATISTICS, &|s| {
            framing::statistics(s, &self.stats)
        });
        group(&mut s, op::CHUNK_INDEX, &|s| {
            self.chunk_indexes
                .iter()
                .for_each(|c| framing::chunk_index(s, c));
        });
        group(&mut s, op::METADATA_INDEX, &|s| {
            for (at, len, name) in &self.metadata_indexes {
                framing::metadata_index(s, *at, *len, name);
            }
        });
        let offsets = start + s.len() as u64;
        for (opcode, at, len) in groups {
            framing::summary_offset(&mut s, opcode, at, len);
        }
        framing::footer_head(&mut s, start, offsets);
        let summary_crc = crc32fast::hash(&s);
        framing::u32le(&mut s, summary_crc);
        s.extend_from_slice(framing::MAGIC);
        self.out = s;
        self.write_out()?;
        self.file
            .flush()
            .map_err(|e| LogError::Io(self.path.clone(), e))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Writes `n` messages on two channels in chunks of about 4 KiB, with a metadata record
    /// between them, in `compression`; returns the file's bytes.
    fn write(compression: Option<Compression>, n: u64) -> Vec<u8> {
        let dir = std::env::temp_dir().join(format!("batwing-chunks-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let name = compression.map_or("none".into(), |c| format!("{c:?}"));
        let path = dir.join(format!("{name}.mcap"));
        let mut f = FileWriter::create(&path, compression, ZSTD_LEVEL, "test").unwrap();
        let s = f.schema("S", "jsonschema", b"{}").unwrap();
        let a = f.channel(s, "/a", "json", BTreeMap::new()).unwrap();
        let meta = BTreeMap::from([("k".to_string(), "v".to_string())]);
        let b = f.channel(s, "/b", "json", meta.clone()).unwrap();
        f.metadata("start", &meta).unwrap();
        let mut c = Chunks::start(f, 4096).unwrap();
        for i in 0..n {
            let data = format!("{{\"i\":{i}}}");
            let ch = if i.is_multiple_of(3) { b } else { a };
            c.message(ch, i as u32, 1_000 + i, 500 + i, data.as_bytes())
                .unwrap();
            if i == n / 2 {
                c.metadata("middle", meta.clone()).unwrap();
            }
        }
        c.finish().unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        bytes
    }

    /// Every reading path of the `mcap` crate agrees with what was written: the linear
    /// stream (which checks every chunk's CRC), the summary (the statistics, the chunk and
    /// metadata indexes), each chunk's message indexes, and a seek to every message through
    /// them; the summary's and the data section's CRCs are those of their bytes.
    #[test]
    fn the_file_reads_back_through_the_mcap_crate_linear_summary_and_indexes() {
        let n = 2_000;
        for compression in [Some(Compression::Zstd), Some(Compression::Lz4), None] {
            let bytes = write(compression, n);
            let messages: Vec<_> = mcap::MessageStream::new(&bytes)
                .unwrap()
                .map(Result::unwrap)
                .collect();
            assert_eq!(messages.len() as u64, n);
            for (i, m) in messages.iter().enumerate() {
                let i = i as u64;
                assert_eq!(m.data.as_ref(), format!("{{\"i\":{i}}}").as_bytes());
                assert_eq!((m.log_time, m.publish_time), (1_000 + i, 500 + i));
                assert_eq!(m.sequence, i as u32);
                let topic = if i.is_multiple_of(3) { "/b" } else { "/a" };
                assert_eq!(m.channel.topic, topic);
            }
            assert_eq!(messages[0].channel.metadata.get("k"), Some(&"v".into()));

            // The summary CRC covers the summary up to the footer's CRC field; the data end
            // record (13 bytes before the summary) the data section before it.
            let footer = mcap::read::footer(&bytes).unwrap();
            let start = footer.summary_start as usize;
            let summary_bytes = &bytes[start..bytes.len() - 12];
            assert_eq!(crc32fast::hash(summary_bytes), footer.summary_crc);
            let data_end = &bytes[start - 13..start];
            assert_eq!(data_end[0], op::DATA_END);
            let data_crc = u32::from_le_bytes(data_end[9..13].try_into().unwrap());
            assert_eq!(crc32fast::hash(&bytes[..start - 13]), data_crc);
            let summary = mcap::Summary::read(&bytes).unwrap().expect("a summary");
            let stats = summary.stats.as_ref().unwrap();
            assert_eq!(stats.message_count, n);
            assert_eq!(
                (stats.message_start_time, stats.message_end_time),
                (1_000, 1_000 + n - 1)
            );
            assert_eq!(stats.channel_message_counts[&2], n.div_ceil(3));
            assert_eq!((stats.schema_count, stats.channel_count), (1, 2));
            assert_eq!(stats.metadata_count, 2);
            assert!(stats.chunk_count > 10, "{stats:?}");
            assert_eq!(summary.chunk_indexes.len() as u32, stats.chunk_count);
            let names: Vec<_> = summary
                .metadata_indexes
                .iter()
                .map(|m| &m.name[..])
                .collect();
            assert_eq!(names, ["start", "middle"]);
            let middle = mcap::read::metadata(&bytes, &summary.metadata_indexes[1]).unwrap();
            assert_eq!(middle.metadata, BTreeMap::from([("k".into(), "v".into())]));

            let mut seen = 0;
            for ci in &summary.chunk_indexes {
                let by_channel = summary.read_message_indexes(&bytes, ci).unwrap();
                let in_chunk: Vec<_> = summary.stream_chunk(&bytes, ci).unwrap().collect();
                assert_eq!(
                    by_channel.values().map(Vec::len).sum::<usize>(),
                    in_chunk.len()
                );
                for (channel, entries) in &by_channel {
                    for e in entries {
                        let m = summary.seek_message(&bytes, ci, e).unwrap();
                        assert_eq!((m.log_time, &m.channel.topic), (e.log_time, &channel.topic));
                        assert!(ci.message_start_time <= e.log_time);
                        assert!(e.log_time <= ci.message_end_time);
                        seen += 1;
                    }
                }
            }
            assert_eq!(seen, n, "{compression:?}");
        }
    }
}
