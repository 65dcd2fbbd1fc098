//! `batwing log record`: subscribes to a bridge's iceoryx2 streams and writes MCAP — one
//! channel per stream, CDR with a ROS 2 message definition or JSON with a JSON Schema
//! ([`Encoding`]), log time (the logger's wall clock at
//! receipt) and publish time (the bridge's), chunked and compressed, with every lost sample
//! recorded on `/gaps`.
//!
//! Three threads. The receiving thread (the caller's) sleeps on the bridge's wake event,
//! takes each sample out of shared memory, stamps it with the wall clock at receipt and
//! copies it (a fixed-size value) into a batch; a batch goes to a bounded queue when it is
//! full ([`BATCH`] samples) or when the subscribers are empty, so a busy stream costs one
//! hand-off per [`BATCH`] samples and a quiet one is handed over at once. The queue is
//! bounded in samples, not batches: while the writer holds a whole queue's worth, the
//! receiving thread keeps filling its batch past [`BATCH`] instead of waiting. Emptied batches
//! come back for reuse, so nothing allocates once the pool is warm. The writer thread
//! checks sequence numbers (and writes `/gaps`), encodes each sample and appends its record
//! to the open MCAP chunk in memory; the file thread (`chunks.rs`) compresses and
//! writes each closed chunk. The receiving path therefore never waits for the encoder, the
//! compressor or the disk — only, when the writer has fallen a whole queue behind and the
//! held batch is a whole queue long too, for room (counted in
//! [`RecordSummary::queue_waits`]); the samples that arrive
//! meanwhile wait in the iceoryx2 buffer, and what that overflows is counted and written as
//! `/gaps`.
//!
//! Crash safety: the writer closes a chunk at most `flush_every` (default 100 ms) after it
//! put the first message in it, and whenever it reaches `chunk_size`; the file thread writes
//! a closed chunk as soon as it has compressed it. A killed logger loses at most the
//! messages the writer accepted in the last `flush_every` (and the chunk being compressed)
//! and what was still queued for the writer (a batch or two, while the writer keeps up).
//! The summary section is written only on a clean stop; `batwing log info` reads a file
//! without one.

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::Arc;
use std::time::{Duration, Instant};

use batwing_local::{
    leaf, now_ns, open_wake, subscriber, Header, IpcSingleThread, LocalCommand, LocalStatus,
    LocalTelemetry, Names, EVENT_BUFFER, TELEMETRY_BUFFER, WAKE_TIMEOUT,
};
use iceoryx2::node::Node;
use iceoryx2::port::listener::Listener;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::ZeroCopySend;
use mcap::Compression;
use serde::Serialize;

use crate::chunks::{Chunks, FileWriter};

pub use crate::schema::Encoding;
use crate::schema::{
    command_schema, gap_schema, status_schema, telemetry_schema, CommandJson, GapJson, StatusJson,
    TelemetryJson, COMMANDS_TOPIC, GAPS_TOPIC, STATUS_TOPIC, TELEMETRY_TOPIC,
};
use crate::LogError;

/// Samples per hand-off from the receiving thread to the writer, at most (≈ 1 ms at
/// 1 M samples/s). A batch goes earlier whenever the subscribers are empty.
pub const BATCH: usize = 1024;

/// Default telemetry rate the queue is sized for, samples/s.
pub const RATE: u64 = 1_000_000;

/// How long the writer may stall (on the disk, or descheduled) before the receiving thread
/// waits for it, at the rate the queue is sized for, s; on top of the iceoryx2 buffer.
pub const QUEUE_S: f64 = 0.25;

/// The queue length for a telemetry rate, samples: [`QUEUE_S`] of it, at least one batch
/// (250 000 at 1 M/s). The memory is taken only while the writer is behind.
pub fn queue_for_rate(rate: u64) -> usize {
    ((rate as f64 * QUEUE_S) as usize).max(BATCH)
}

/// Options of a recording.
#[derive(Debug, Clone)]
pub struct RecordOptions {
    /// Output file.
    pub out: PathBuf,
    /// Service prefix.
    pub prefix: String,
    /// Rig id.
    pub id: String,
    /// Stop after this long (None: until `stop`).
    pub duration: Option<Duration>,
    /// Close and flush a chunk at most this long after its first message.
    pub flush_every: Duration,
    /// Close a chunk when its uncompressed size reaches this many bytes.
    pub chunk_size: u64,
    /// Chunk compression (None: uncompressed).
    pub compression: Option<Compression>,
    /// zstd level, when `compression` is zstd (negative: zstd's fast levels).
    pub zstd_level: i32,
    /// Message encoding of the telemetry, command and status channels.
    pub encoding: Encoding,
    /// Subscriber buffer of the telemetry stream, samples (1…[`TELEMETRY_BUFFER`]).
    pub buffer: usize,
    /// Samples handed to the writer thread and not yet written, at most; the receiving
    /// thread holds as many more in its batch before it waits (default [`queue_for_rate`]
    /// of [`RATE`]).
    pub queue: usize,
    /// Test only: the writer sleeps this long after every telemetry sample, to simulate a
    /// logger that cannot keep up.
    pub sample_delay: Option<Duration>,
}

impl RecordOptions {
    /// Defaults for `out`, rig `id` under `prefix`.
    pub fn new(out: PathBuf, prefix: &str, id: &str) -> Self {
        Self {
            out,
            prefix: prefix.into(),
            id: id.into(),
            duration: None,
            flush_every: Duration::from_millis(100),
            chunk_size: 256 * 1024,
            compression: Some(Compression::Zstd),
            zstd_level: crate::chunks::ZSTD_LEVEL,
            encoding: Encoding::default(),
            buffer: TELEMETRY_BUFFER,
            queue: queue_for_rate(RATE),
            sample_delay: None,
        }
    }
}

/// Counters of one stream.
#[derive(Debug, Clone, Copy, Default, Serialize, PartialEq, Eq)]
pub struct StreamSummary {
    /// Samples written.
    pub received: u64,
    /// Gaps seen (each one `/gaps` message).
    pub gaps: u64,
    /// Samples lost in the gaps.
    pub missing: u64,
    /// First local sequence number recorded (where the logger joined).
    pub first_seq: Option<u64>,
    /// Last local sequence number recorded.
    pub last_seq: Option<u64>,
    /// Publisher sessions seen (a bridge restart starts a new one).
    pub sessions: u64,
    /// Samples that came out of order or twice (not written).
    pub stale: u64,
    #[serde(skip)]
    session: u64,
}

impl StreamSummary {
    /// Takes the header of a received sample; returns the gap it closes (last, next) if any,
    /// or `Err(())` for a stale sample that should not be written.
    fn observe(&mut self, h: &Header) -> Result<Option<(u64, u64)>, ()> {
        if self.sessions == 0 || h.session != self.session {
            if self.sessions > 0 {
                tracing::info!(old = self.session, new = h.session, "publisher restarted");
            }
            self.sessions += 1;
            self.session = h.session;
            self.first_seq.get_or_insert(h.seq);
            self.last_seq = Some(h.seq);
            self.received += 1;
            return Ok(None);
        }
        let last = self.last_seq.unwrap_or(0);
        if h.seq <= last {
            self.stale += 1;
            return Err(());
        }
        self.received += 1;
        self.last_seq = Some(h.seq);
        if h.seq > last + 1 {
            self.gaps += 1;
            self.missing += h.seq - last - 1;
            return Ok(Some((last, h.seq)));
        }
        Ok(None)
    }
}

/// Delivery latency publish → logger, ns: the percentiles to 3 significant digits (from a
/// fixed-size histogram of every telemetry sample), the largest exact.
#[derive(Debug, Clone, Copy, Default, Serialize, PartialEq, Eq)]
pub struct Latency {
    /// Samples measured.
    pub count: u64,
    /// Median, ns.
    pub p50_ns: u64,
    /// 99th percentile, ns.
    pub p99_ns: u64,
    /// Largest, ns.
    pub max_ns: u64,
}

/// What a recording wrote.
#[derive(Debug, Clone, Serialize)]
pub struct RecordSummary {
    /// Output file.
    pub file: String,
    /// Telemetry stream.
    pub telemetry: StreamSummary,
    /// Command stream.
    pub commands: StreamSummary,
    /// Status stream.
    pub status: StreamSummary,
    /// Telemetry delivery latency: the bridge's publish time to the logger's receipt (the
    /// wall clock when the receiving thread took the sample, before it is queued, encoded or
    /// written).
    pub latency: Latency,
    /// Recording time, s.
    pub duration_s: f64,
    /// Messages written per second of recording (all channels).
    pub rate_per_s: f64,
    /// Chunks closed by time (the rest closed by size).
    pub timed_flushes: u64,
    /// Longest single step of the writer thread, µs: one batch (with the hand-off of the
    /// chunks it fills; the file thread compresses and writes them) or one timed close. The
    /// receiving thread goes on meanwhile.
    pub max_write_us: u64,
    /// Times the receiving thread found the writer's queue full (a whole queue of samples not
    /// yet written) and kept filling its batch instead of handing it over (0 while the writer
    /// keeps up).
    pub queue_full: u64,
    /// Times the receiving thread waited for the writer because its held batch had grown to
    /// a whole queue as well (0 unless the writer falls two queues behind).
    pub queue_waits: u64,
    /// Batches handed to the writer (samples / batches: the mean batch).
    pub batches: u64,
}

/// A sample as the receiving thread took it out of shared memory. A status (232 B, a few
/// a second) is boxed, so that every receipt is not its size: a receipt is then 128 B (a
/// command's size) rather than 248 B, in the batches and in every copy.
#[derive(Debug, Clone)]
enum Sample {
    Telemetry(LocalTelemetry),
    Command(LocalCommand),
    Status(Box<LocalStatus>),
}

/// A sample and the logger's wall clock when it was received, ns.
#[derive(Debug, Clone)]
struct Receipt {
    log_time: u64,
    sample: Sample,
}

struct Channels {
    telemetry: u16,
    commands: u16,
    status: u16,
    gaps: u16,
}

struct Out {
    chunks: Chunks,
    ch: Channels,
    encoding: Encoding,
    buf: Vec<u8>,
    gap_seq: u32,
    gap_log: GapLog,
}

/// How often the writer logs gaps, at most: a logger that falls behind sees a gap per
/// buffer overflow, and formatting a log line for each (≈ 20 000 instructions) would only
/// put it further behind. Every gap is still written to `/gaps` and counted.
const GAP_LOG_EVERY: Duration = Duration::from_secs(1);

/// The gaps not yet logged (and the latest of them: stream, last and next sequence
/// number), and when the last log line was written.
#[derive(Default)]
struct GapLog {
    last: Option<Instant>,
    gaps: u64,
    missing: u64,
    latest: (&'static str, u64, u64),
}

impl GapLog {
    /// Counts a gap of `missing` samples on `stream` and logs what it has counted if
    /// [`GAP_LOG_EVERY`] has passed since the last line (the first gap at once).
    fn note(&mut self, stream: &'static str, last: u64, next: u64, missing: u64) {
        self.gaps += 1;
        self.missing += missing;
        self.latest = (stream, last, next);
        if self.last.is_none_or(|t| t.elapsed() >= GAP_LOG_EVERY) {
            self.flush();
        }
    }

    /// Logs the gaps counted since the last line, if any.
    fn flush(&mut self) {
        let (stream, last, next) = self.latest;
        if self.gaps > 0 {
            tracing::warn!(
                stream,
                last,
                next,
                gaps = self.gaps,
                missing = self.missing,
                "samples lost (logger behind); gaps and missing since the last such line"
            );
        }
        (self.gaps, self.missing) = (0, 0);
        self.last = Some(Instant::now());
    }
}

impl Out {
    /// Checks a sample's sequence number against its stream's `stats` (a gap goes to
    /// `/gaps` first) and writes `json()` on `channel`; a stale sample is counted, not
    /// written (returns false).
    fn record<T: Serialize>(
        &mut self,
        stats: &mut StreamSummary,
        stream: &'static str,
        channel: u16,
        h: &Header,
        log_time: u64,
        json: impl FnOnce() -> T,
    ) -> Result<bool, LogError> {
        match stats.observe(h) {
            Err(()) => return Ok(false),
            Ok(Some((last, next))) => self.gap(stream, last, next, log_time)?,
            Ok(None) => {}
        }
        let encoding = self.encoding;
        self.write(
            channel,
            encoding,
            h.seq,
            log_time,
            h.publish_time_ns,
            &json(),
        )?;
        Ok(true)
    }

    fn write<T: Serialize>(
        &mut self,
        channel: u16,
        encoding: Encoding,
        seq: u64,
        log_time: u64,
        publish_time: u64,
        v: &T,
    ) -> Result<(), LogError> {
        encoding.encode(v, &mut self.buf)?;
        self.chunks
            .message(channel, seq as u32, log_time, publish_time, &self.buf)
    }

    fn gap(
        &mut self,
        stream: &'static str,
        last: u64,
        next: u64,
        log_time: u64,
    ) -> Result<(), LogError> {
        self.gap_log.note(stream, last, next, next - last - 1);
        self.gap_seq += 1;
        let g = GapJson {
            stream: stream.into(),
            last_seq: last,
            next_seq: next,
            missing: next - last - 1,
        };
        let s = self.gap_seq as u64;
        self.write(self.ch.gaps, Encoding::Json, s, log_time, log_time, &g)
    }
}

/// Adds a channel on `topic` in `encoding`, its schema derived from its JSON form (the
/// JSON Schema `schema`, or the message definition of `sample`'s type).
fn add<T: Serialize>(
    w: &mut FileWriter,
    topic: &str,
    encoding: Encoding,
    schema: (&'static str, serde_json::Value),
    sample: &T,
    names: &Names,
) -> Result<u16, LogError> {
    let (name, data) = encoding.schema(schema, sample)?;
    let sid = w.schema(&name, encoding.schema_encoding(), &data)?;
    let mut meta = BTreeMap::new();
    meta.insert(
        "iceoryx2_service".to_string(),
        names.name(topic.trim_start_matches('/')),
    );
    w.channel(sid, topic, encoding.message_encoding(), meta)
}

/// The largest latency the histogram holds to 3 significant digits, ns (1 h); a longer one
/// counts as 1 h in the percentiles (the largest stays exact).
const LATENCY_MAX_NS: u64 = 3_600_000_000_000;

/// Telemetry delivery latencies: a histogram of fixed size (≈ 200 KiB, whatever the
/// recording's length) and the exact largest.
struct Latencies {
    hist: hdrhistogram::Histogram<u64>,
    max: u64,
}

impl Latencies {
    fn new() -> Result<Self, LogError> {
        let hist = hdrhistogram::Histogram::new_with_bounds(1, LATENCY_MAX_NS, 3)
            .map_err(|e| LogError::Format(format!("latency histogram: {e}")))?;
        Ok(Self { hist, max: 0 })
    }

    /// Counts one latency, ns.
    fn record(&mut self, ns: u64) {
        self.hist.saturating_record(ns.max(1));
        self.max = self.max.max(ns);
    }

    fn summary(&self) -> Latency {
        let q = |p| match self.hist.len() {
            0 => 0,
            _ => self.hist.value_at_quantile(p),
        };
        Latency {
            count: self.hist.len(),
            p50_ns: q(0.5),
            p99_ns: q(0.99),
            max_ns: self.max,
        }
    }
}

/// What the writer thread hands back once the queue is closed and the file finished.
struct Written {
    telemetry: StreamSummary,
    commands: StreamSummary,
    status: StreamSummary,
    latency: Latency,
    timed_flushes: u64,
    max_write_us: u64,
}

/// Opens the file and writes the header, schemas, channels and start metadata, flushed, so
/// that they are on disk before the first sample.
fn create(opts: &RecordOptions, names: &Names, buffer: usize) -> Result<Out, LogError> {
    let library = concat!("batwing-log ", env!("CARGO_PKG_VERSION"));
    let mut writer = FileWriter::create(&opts.out, opts.compression, opts.zstd_level, library)?;
    let e = opts.encoding;
    let telemetry = TelemetryJson::from(&LocalTelemetry::default());
    let command = CommandJson::from(&LocalCommand::default());
    let status = StatusJson::from(&LocalStatus::default());
    let gap = GapJson {
        stream: String::new(),
        last_seq: 0,
        next_seq: 0,
        missing: 0,
    };
    let w = &mut writer;
    let ch = Channels {
        telemetry: add(w, TELEMETRY_TOPIC, e, telemetry_schema(), &telemetry, names)?,
        commands: add(w, COMMANDS_TOPIC, e, command_schema(), &command, names)?,
        status: add(w, STATUS_TOPIC, e, status_schema(), &status, names)?,
        gaps: add(w, GAPS_TOPIC, Encoding::Json, gap_schema(), &gap, names)?,
    };
    let mut meta = BTreeMap::new();
    meta.insert("rig_id".to_string(), opts.id.clone());
    meta.insert("iceoryx2_prefix".to_string(), opts.prefix.clone());
    meta.insert("started_ns".to_string(), now_ns().to_string());
    meta.insert(
        "local_types".to_string(),
        batwing_local::type_names().join(","),
    );
    meta.insert("telemetry_buffer".to_string(), buffer.to_string());
    writer.metadata("batwing", &meta)?;
    Ok(Out {
        chunks: Chunks::start(writer, opts.chunk_size)?,
        ch,
        encoding: opts.encoding,
        buf: Vec::with_capacity(1024),
        gap_seq: 0,
        gap_log: GapLog::default(),
    })
}

/// The writer thread's state: the file and the counters.
struct WriterState {
    out: Out,
    telemetry: StreamSummary,
    commands: StreamSummary,
    status: StreamSummary,
    latencies: Latencies,
    sample_delay: Option<Duration>,
}

impl WriterState {
    /// Checks the sample's sequence number (a gap goes to `/gaps` first) and writes it; a
    /// stale sample is counted, not written.
    fn take(&mut self, Receipt { log_time, sample }: Receipt) -> Result<(), LogError> {
        let out = &mut self.out;
        match sample {
            Sample::Telemetry(v) => {
                let h = v.header;
                self.latencies
                    .record(log_time.saturating_sub(h.publish_time_ns));
                let channel = out.ch.telemetry;
                let json = || TelemetryJson::from(&v);
                let stats = &mut self.telemetry;
                if out.record(stats, "telemetry", channel, &h, log_time, json)? {
                    if let Some(d) = self.sample_delay {
                        std::thread::sleep(d);
                    }
                }
            }
            Sample::Command(v) => {
                let channel = out.ch.commands;
                let json = || CommandJson::from(&v);
                out.record(
                    &mut self.commands,
                    "commands",
                    channel,
                    &v.header,
                    log_time,
                    json,
                )?;
            }
            Sample::Status(v) => {
                let channel = out.ch.status;
                let json = || StatusJson::from(&*v);
                out.record(
                    &mut self.status,
                    "status",
                    channel,
                    &v.header,
                    log_time,
                    json,
                )?;
            }
        }
        Ok(())
    }

    /// Says (at debug level) that the writer has handed the file thread a chunk holding
    /// every telemetry sample it accepted so far: what a crash can no longer lose once
    /// that chunk is written (tests/local_logging.rs checks it at 1 M/s).
    fn closed(&self) {
        if let Some(seq) = self.telemetry.last_seq {
            tracing::debug!("chunk closed: telemetry up to seq {seq} at {} ns", now_ns());
        }
    }

    /// Writes the summary metadata and the summary section.
    fn finish(
        mut self,
    ) -> Result<(StreamSummary, StreamSummary, StreamSummary, Latency), LogError> {
        let latency = self.latencies.summary();
        let (ts, cs, ss) = (self.telemetry, self.commands, self.status);
        self.out.gap_log.flush();
        let mut meta = BTreeMap::new();
        for (name, s) in [("telemetry", &ts), ("commands", &cs), ("status", &ss)] {
            meta.insert(format!("{name}.received"), s.received.to_string());
            meta.insert(format!("{name}.gaps"), s.gaps.to_string());
            meta.insert(format!("{name}.missing"), s.missing.to_string());
            meta.insert(
                format!("{name}.first_seq"),
                s.first_seq.map_or(String::new(), |v| v.to_string()),
            );
            meta.insert(
                format!("{name}.last_seq"),
                s.last_seq.map_or(String::new(), |v| v.to_string()),
            );
        }
        meta.insert("stopped_ns".to_string(), now_ns().to_string());
        meta.insert("latency_p50_ns".to_string(), latency.p50_ns.to_string());
        meta.insert("latency_p99_ns".to_string(), latency.p99_ns.to_string());
        let mut chunks = self.out.chunks;
        chunks.metadata("batwing.summary", meta)?;
        chunks.finish()?;
        Ok((ts, cs, ss, latency))
    }
}

/// A batch of receipts, in receipt order.
type Batch = Vec<Receipt>;

/// The writer thread: takes batches in order until the queue closes and writes them,
/// closing a chunk at most `flush_every` after its first message; takes each written
/// batch's length off `queued` and returns the emptied batch on `spare`; then finishes the
/// file.
fn write_all(
    out: Out,
    queue: Receiver<Batch>,
    spare: Sender<Batch>,
    queued: Arc<AtomicUsize>,
    flush_every: Duration,
    sample_delay: Option<Duration>,
) -> Result<Written, LogError> {
    let mut w = WriterState {
        out,
        telemetry: StreamSummary::default(),
        commands: StreamSummary::default(),
        status: StreamSummary::default(),
        latencies: Latencies::new()?,
        sample_delay,
    };
    let (mut timed_flushes, mut max_write_us) = (0u64, 0u64);
    let mut timed = |t: Instant| max_write_us = max_write_us.max(t.elapsed().as_micros() as u64);
    loop {
        // The open chunk closes `flush_every` after its first message (None: it is empty).
        let next = match w.out.chunks.since() {
            None => queue.recv().map_err(|_| RecvTimeoutError::Disconnected),
            Some(t) => {
                queue.recv_timeout((t + flush_every).saturating_duration_since(Instant::now()))
            }
        };
        match next {
            Ok(mut batch) => {
                let t = Instant::now();
                let n = batch.len();
                for r in batch.drain(..) {
                    let closed = w.out.chunks.closed();
                    w.take(r)?;
                    if w.out.chunks.closed() != closed {
                        w.closed();
                    }
                }
                timed(t);
                queued.fetch_sub(n, Ordering::Release);
                // The receiving side may have stopped; then the batch is simply dropped.
                let _ = spare.send(batch);
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => break,
        }
        if w.out
            .chunks
            .since()
            .is_some_and(|t| t.elapsed() >= flush_every)
        {
            let t = Instant::now();
            w.out.chunks.close()?;
            w.closed();
            timed(t);
            timed_flushes += 1;
        }
    }
    let (telemetry, commands, status, latency) = w.finish()?;
    Ok(Written {
        telemetry,
        commands,
        status,
        latency,
        timed_flushes,
        max_write_us,
    })
}

/// The receiving side's hand-off to the writer: fills a batch and sends it when it reaches a
/// multiple of [`BATCH`] or when asked, as long as fewer than `limit` samples are queued and
/// not yet written; otherwise it keeps the batch and fills it further, and waits only once
/// the batch itself holds `limit`. `false` once the writer has gone (it failed; its error is
/// reported when it is joined).
struct Handoff {
    queue: Sender<Batch>,
    spare: Receiver<Batch>,
    queued: Arc<AtomicUsize>,
    limit: usize,
    batch: Batch,
    full: u64,
    waits: u64,
    batches: u64,
}

impl Handoff {
    fn new(
        queue: Sender<Batch>,
        spare: Receiver<Batch>,
        queued: Arc<AtomicUsize>,
        limit: usize,
    ) -> Self {
        Self {
            queue,
            spare,
            queued,
            limit: limit.max(1),
            batch: Vec::with_capacity(BATCH),
            full: 0,
            waits: 0,
            batches: 0,
        }
    }

    /// Adds a receipt; tries to send the batch at every [`BATCH`] samples.
    fn push(&mut self, r: Receipt) -> bool {
        self.batch.push(r);
        !self.batch.len().is_multiple_of(BATCH) || self.send()
    }

    /// Sends the batch (if any) when the writer has room for it, and starts the next one in
    /// a returned batch; keeps it otherwise, unless it holds `limit` already: then waits for
    /// the writer.
    fn send(&mut self) -> bool {
        if self.batch.is_empty() {
            return true;
        }
        let n = self.batch.len();
        if self.queued.load(Ordering::Acquire) + n > self.limit {
            self.full += 1;
            if n < self.limit {
                return true;
            }
            self.waits += 1;
            while self.queued.load(Ordering::Acquire) > 0 {
                if self.writer_gone() {
                    return false;
                }
                std::thread::sleep(Duration::from_micros(200));
            }
        }
        let next = self
            .spare
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(BATCH));
        let batch = std::mem::replace(&mut self.batch, next);
        self.queued.fetch_add(n, Ordering::Release);
        self.batches += 1;
        // The channel is unbounded: `queued` is its bound.
        self.queue.send(batch).is_ok()
    }

    /// Hands over the batch it holds, whether or not the writer has room: the last one, so
    /// that nothing received is dropped at the stop.
    fn finish(&mut self) -> bool {
        if self.batch.is_empty() {
            return true;
        }
        let batch = std::mem::take(&mut self.batch);
        self.queued.fetch_add(batch.len(), Ordering::Release);
        self.batches += 1;
        self.queue.send(batch).is_ok()
    }

    /// True when the writer thread has stopped (its end of the spare channel is closed).
    fn writer_gone(&self) -> bool {
        matches!(self.spare.try_recv(), Err(mpsc::TryRecvError::Disconnected))
    }
}

/// Moves every sample waiting on `sub` into the hand-off's batches, each stamped at its
/// receipt and wrapped by `wrap`; false once the writer has gone. Allocates nothing unless
/// iceoryx2 reports an error (`what` names the stream then) or the batch pool grows.
fn drain<T: std::fmt::Debug + ZeroCopySend + Copy>(
    sub: &Subscriber<IpcSingleThread, T, ()>,
    wrap: fn(T) -> Sample,
    what: &'static str,
    handoff: &mut Handoff,
) -> Result<bool, LogError> {
    let error = |e: iceoryx2::port::ReceiveError| {
        LogError::Local(batwing_local::LocalError::Iox {
            what: what.into(),
            error: format!("{e:?}"),
        })
    };
    while let Some(s) = sub.receive().map_err(error)? {
        let log_time = now_ns();
        let sample = wrap(*s.payload());
        drop(s);
        if !handoff.push(Receipt { log_time, sample }) {
            return Ok(false);
        }
    }
    Ok(true)
}

/// The logger's iceoryx2 ports: a subscriber per stream and the wake listener.
struct Ports {
    telemetry: Subscriber<IpcSingleThread, LocalTelemetry, ()>,
    commands: Subscriber<IpcSingleThread, LocalCommand, ()>,
    status: Subscriber<IpcSingleThread, LocalStatus, ()>,
    wake: Listener<IpcSingleThread>,
}

impl Ports {
    /// Subscribes to the three streams (telemetry with a `buffer`-sample buffer) and opens
    /// the wake listener.
    fn open(node: &Node<IpcSingleThread>, names: &Names, buffer: usize) -> Result<Self, LogError> {
        let iox = |what: &str, e: &dyn std::fmt::Debug| {
            LogError::Local(batwing_local::LocalError::Iox {
                what: what.into(),
                error: format!("{e:?}"),
            })
        };
        let telemetry = batwing_local::open_stream::<IpcSingleThread, LocalTelemetry>(
            node,
            names,
            leaf::TELEMETRY,
            TELEMETRY_BUFFER,
        )?
        .subscriber_builder()
        .buffer_size(buffer)
        .create()
        .map_err(|e| iox("subscribing to telemetry", &e))?;
        Ok(Self {
            telemetry,
            commands: subscriber::<IpcSingleThread, LocalCommand>(
                node,
                names,
                leaf::COMMANDS,
                EVENT_BUFFER,
            )?,
            status: subscriber::<IpcSingleThread, LocalStatus>(
                node,
                names,
                leaf::STATUS,
                EVENT_BUFFER,
            )?,
            wake: open_wake(node, names)?
                .listener_builder()
                .create()
                .map_err(|e| iox("creating the wake listener", &e))?,
        })
    }

    /// The receiving loop, until `stop`, `duration` after `t0`, or a closed queue: sleep on
    /// the wake event, hand every sample to the writer, the last batch as soon as the
    /// subscribers are empty. Nothing here formats or writes.
    fn receive(
        &self,
        stop: &AtomicBool,
        duration: Option<Duration>,
        t0: Instant,
        handoff: &mut Handoff,
    ) -> Result<(), LogError> {
        let mut finishing = false;
        loop {
            if !finishing
                && (stop.load(Ordering::Relaxed) || duration.is_some_and(|d| t0.elapsed() >= d))
            {
                // One last drain of what is already in the buffers, then stop.
                finishing = true;
            } else if !finishing {
                let _ = self.wake.timed_wait(|_| {}, WAKE_TIMEOUT);
            }
            let open = drain(
                &self.telemetry,
                Sample::Telemetry,
                "receiving telemetry",
                handoff,
            )? && drain(
                &self.commands,
                Sample::Command,
                "receiving commands",
                handoff,
            )? && drain(
                &self.status,
                |s| Sample::Status(Box::new(s)),
                "receiving status",
                handoff,
            )? && if finishing {
                handoff.finish()
            } else {
                handoff.send()
            };
            if !open || finishing {
                return Ok(());
            }
        }
    }
}

/// Records until `stop`, the duration, or an error; writes the summary section and returns
/// the counters.
pub fn record(opts: &RecordOptions, stop: &AtomicBool) -> Result<RecordSummary, LogError> {
    let names = Names::new(&opts.prefix, &opts.id);
    // The ports stay on this thread (the receiving thread), so they need no locks.
    let node =
        batwing_local::node::<IpcSingleThread>(&format!("batwing-log-{}", std::process::id()))?;
    let buffer = opts.buffer.clamp(1, TELEMETRY_BUFFER);
    let ports = Ports::open(&node, &names, buffer)?;

    let out = create(opts, &names, buffer)?;
    let limit = opts.queue.max(1);
    let (tx, rx) = mpsc::channel::<Batch>();
    let (spare_tx, spare_rx) = mpsc::channel::<Batch>();
    let queued = Arc::new(AtomicUsize::new(0));
    let (flush_every, sample_delay) = (opts.flush_every, opts.sample_delay);
    let in_writer = Arc::clone(&queued);
    let writer = std::thread::Builder::new()
        .name("batwing-log-writer".into())
        .spawn(move || write_all(out, rx, spare_tx, in_writer, flush_every, sample_delay))
        .map_err(|e| LogError::Io("starting the writer thread".into(), e))?;
    let mut handoff = Handoff::new(tx, spare_rx, queued, limit);

    let t0 = Instant::now();
    tracing::info!(file = %opts.out.display(), prefix = %opts.prefix, id = %opts.id, "recording");
    let received = ports.receive(stop, opts.duration, t0, &mut handoff);
    let elapsed = t0.elapsed().as_secs_f64();
    let (queue_full, queue_waits, batches) = (handoff.full, handoff.waits, handoff.batches);
    // Closing the queue lets the writer write what is left, the summary and the end.
    drop(handoff);
    let written = writer
        .join()
        .map_err(|_| LogError::Format("the writer thread panicked".into()))??;
    received?;
    let total = written.telemetry.received + written.commands.received + written.status.received;
    let summary = RecordSummary {
        file: opts.out.display().to_string(),
        telemetry: written.telemetry,
        commands: written.commands,
        status: written.status,
        latency: written.latency,
        duration_s: elapsed,
        rate_per_s: total as f64 / elapsed.max(1e-9),
        timed_flushes: written.timed_flushes,
        max_write_us: written.max_write_us,
        queue_full,
        queue_waits,
        batches,
    };
    tracing::info!(?summary.telemetry, "recording finished");
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::read::scan;

    fn telemetry(session: u64, seq: u64) -> Receipt {
        let header = Header {
            seq,
            publish_time_ns: 1_000 + seq,
            session,
        };
        Receipt {
            log_time: 2_000 + seq,
            sample: Sample::Telemetry(LocalTelemetry {
                header,
                seq: 100 + seq,
                ..LocalTelemetry::default()
            }),
        }
    }

    /// A receipt is the size of a command receipt, not of a status: the rare, large status
    /// is boxed.
    #[test]
    fn a_receipt_is_not_the_size_of_a_status() {
        let receipt = std::mem::size_of::<Receipt>();
        assert!(
            receipt <= std::mem::size_of::<LocalCommand>() + 16,
            "{receipt} B"
        );
        assert!(receipt < std::mem::size_of::<LocalStatus>(), "{receipt} B");
    }

    /// The percentiles from the histogram agree with those of the sorted list to 3
    /// significant digits, and the largest is exact.
    #[test]
    fn latency_percentiles_come_from_the_histogram_to_three_digits() {
        let mut l = Latencies::new().unwrap();
        assert_eq!(l.summary(), Latency::default(), "nothing recorded");
        // 1 µs … 100 ms in 100 000 steps of 1 µs, and one outlier of 2 h.
        for us in 1..=100_000u64 {
            l.record(us * 1_000);
        }
        l.record(7_200_000_000_000);
        let s = l.summary();
        assert_eq!(s.count, 100_001);
        assert_eq!(s.max_ns, 7_200_000_000_000, "the largest is exact");
        let near = |got: u64, want: f64| (got as f64 - want).abs() <= want * 1e-3;
        assert!(near(s.p50_ns, 50_001_000.0), "p50 {}", s.p50_ns);
        assert!(near(s.p99_ns, 99_000_000.0), "p99 {}", s.p99_ns);
    }

    /// The writer thread on its own: receipts in, a complete file out, with the gaps, the
    /// stale samples skipped, a publisher restart, and the summary metadata.
    #[test]
    fn the_writer_records_gaps_skips_stale_samples_and_finishes_the_file() {
        let dir = std::env::temp_dir().join(format!("batwing-writer-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("w.mcap");
        let opts = RecordOptions::new(file.clone(), "unit", "w");
        let out = create(&opts, &Names::new("unit", "w"), 64).unwrap();
        // A queue of one: the sender below waits for the writer, as the receiving thread does
        // when the writer falls behind.
        let (tx, rx) = mpsc::sync_channel(1);
        let (spare, _returned) = mpsc::channel();
        let ms100 = Duration::from_millis(100);
        let queued = Arc::new(AtomicUsize::new(usize::MAX / 2));
        let writer = std::thread::spawn(move || write_all(out, rx, spare, queued, ms100, None));
        tx.send([0, 1, 2, 5].map(|seq| telemetry(7, seq)).to_vec())
            .unwrap();
        tx.send(vec![telemetry(7, 4), telemetry(7, 6)]).unwrap();
        // The bridge restarted: a new session starts again at 0; not a gap.
        tx.send(vec![telemetry(8, 0)]).unwrap();
        tx.send(vec![Receipt {
            log_time: 3_000,
            sample: Sample::Command(LocalCommand {
                header: Header {
                    seq: 3,
                    publish_time_ns: 2_999,
                    session: 7,
                },
                ..LocalCommand::default()
            }),
        }])
        .unwrap();
        drop(tx);
        let w = writer.join().unwrap().unwrap();
        assert_eq!(w.telemetry.received, 6, "0 1 2 5 6 and the new session's 0");
        assert_eq!((w.telemetry.gaps, w.telemetry.missing), (1, 2));
        assert_eq!(w.telemetry.stale, 1, "4 came after 5");
        assert_eq!(w.telemetry.sessions, 2);
        assert_eq!(w.commands.received, 1);
        assert_eq!(w.commands.first_seq, Some(3), "joined late: not a gap");
        assert_eq!(w.latency.count, 7, "every telemetry receipt is measured");
        assert_eq!(w.latency.max_ns, 1_000, "log time minus publish time");

        let mut seqs = Vec::new();
        let info = scan(&file, |m| {
            if m.channel.topic == TELEMETRY_TOPIC {
                let t: TelemetryJson = serde_json::from_slice(m.data).unwrap();
                assert_eq!(m.log_time, 2_000 + t.local_seq, "log time is the receipt");
                seqs.push(t.local_seq);
            }
        })
        .unwrap();
        assert!(info.complete, "{info:?}");
        assert_eq!(seqs, [0, 1, 2, 5, 6, 0]);
        assert_eq!(info.gaps.get("telemetry"), Some(&(1, 2)));
        let summary = &info.metadata["batwing.summary"];
        assert_eq!(summary["telemetry.received"], "6");
        assert_eq!(summary["telemetry.missing"], "2");
        assert_eq!(info.metadata["batwing"]["telemetry_buffer"], "64");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
