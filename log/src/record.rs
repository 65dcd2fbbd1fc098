//! `batwing log record`: subscribes to a bridge's iceoryx2 streams and writes MCAP — one
//! channel per stream, JSON with a JSON Schema, log time (the logger's wall clock at
//! receipt) and publish time (the bridge's), chunked and compressed, with every lost sample
//! recorded on `/gaps`.
//!
//! Two threads. The receiving thread (the caller's) sleeps on the bridge's wake event,
//! takes each sample out of shared memory, stamps it with the wall clock at receipt and
//! hands a copy (a fixed-size value, no allocation) to a bounded queue. The writer thread
//! does everything else: sequence checks and `/gaps`, JSON, MCAP framing, compression and
//! file I/O. The receiving path therefore never waits for the encoder, the compressor or
//! the disk — only, when the writer has fallen a whole queue behind, for room in the queue
//! (counted in [`RecordSummary::queue_full`]); the samples that arrive meanwhile wait in
//! the iceoryx2 buffer, and what that overflows is counted and written as `/gaps`.
//!
//! Crash safety: the writer closes a chunk at most `flush_every` (default 100 ms) after it
//! put the first message in it, and whenever it reaches `chunk_size`, and flushes it to the
//! file; a killed logger loses the chunk it was filling and what was still queued for the
//! writer (nothing, while the writer keeps up). The summary section is written only on a
//! clean stop; `batwing log info` reads a file without one.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, SyncSender, TrySendError};
use std::time::{Duration, Instant};

use batwing_local::{
    leaf, now_ns, open_wake, subscriber, Header, Ipc, LocalCommand, LocalStatus, LocalTelemetry,
    Names, EVENT_BUFFER, TELEMETRY_BUFFER, WAKE_TIMEOUT,
};
use iceoryx2::node::Node;
use iceoryx2::port::listener::Listener;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::ZeroCopySend;
use mcap::records::{MessageHeader, Metadata};
use mcap::{Compression, WriteOptions, Writer};
use serde::Serialize;

use crate::schema::{
    command_schema, gap_schema, status_schema, telemetry_schema, CommandJson, GapJson, StatusJson,
    TelemetryJson, COMMANDS_TOPIC, GAPS_TOPIC, STATUS_TOPIC, TELEMETRY_TOPIC,
};
use crate::LogError;

/// Default length of the queue from the receiving thread to the writer, samples (≈ 8 MB;
/// 0.65 s at 100 000 samples/s, 65 s at 1 kHz): how long the writer may stall on the disk
/// before the receiving thread waits, on top of the iceoryx2 buffer.
pub const QUEUE: usize = 65536;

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
    /// Subscriber buffer of the telemetry stream, samples (1…[`TELEMETRY_BUFFER`]).
    pub buffer: usize,
    /// Samples the receiving thread can hand to the writer thread before it waits for it
    /// (at least 1; default [`QUEUE`]).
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
            buffer: TELEMETRY_BUFFER,
            queue: QUEUE,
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

/// Delivery latency publish → logger, ns.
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
    /// Chunks flushed by time (the rest closed by size).
    pub timed_flushes: u64,
    /// Longest single step of the writer thread, µs: one message (with the chunk it closes
    /// when full: compression and I/O) or one timed flush. The receiving thread goes on
    /// meanwhile.
    pub max_write_us: u64,
    /// Times the receiving thread found the writer's queue full and waited for room (0 while
    /// the writer keeps up).
    pub queue_full: u64,
}

/// A sample as the receiving thread took it out of shared memory.
#[derive(Debug, Clone, Copy)]
enum Sample {
    Telemetry(LocalTelemetry),
    Command(LocalCommand),
    Status(LocalStatus),
}

/// A sample and the logger's wall clock when it was received, ns.
#[derive(Debug, Clone, Copy)]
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
    writer: Writer<BufWriter<File>>,
    ch: Channels,
    buf: Vec<u8>,
    gap_seq: u32,
}

impl Out {
    /// Checks a sample's sequence number against its stream's `stats` (a gap goes to
    /// `/gaps` first) and writes `json()` on `channel`; a stale sample is counted, not
    /// written (returns false).
    fn record<T: Serialize>(
        &mut self,
        stats: &mut StreamSummary,
        stream: &str,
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
        self.write(channel, h.seq, log_time, h.publish_time_ns, &json())?;
        Ok(true)
    }

    fn write<T: Serialize>(
        &mut self,
        channel: u16,
        seq: u64,
        log_time: u64,
        publish_time: u64,
        v: &T,
    ) -> Result<(), LogError> {
        self.buf.clear();
        serde_json::to_writer(&mut self.buf, v).map_err(|e| LogError::Format(e.to_string()))?;
        self.writer.write_to_known_channel(
            &MessageHeader {
                channel_id: channel,
                sequence: seq as u32,
                log_time,
                publish_time,
            },
            &self.buf,
        )?;
        Ok(())
    }

    fn gap(&mut self, stream: &str, last: u64, next: u64, log_time: u64) -> Result<(), LogError> {
        tracing::warn!(
            stream,
            last,
            next,
            missing = next - last - 1,
            "samples lost (logger behind)"
        );
        self.gap_seq += 1;
        let g = GapJson {
            stream: stream.into(),
            last_seq: last,
            next_seq: next,
            missing: next - last - 1,
        };
        let s = self.gap_seq as u64;
        self.write(self.ch.gaps, s, log_time, log_time, &g)
    }
}

fn add(
    w: &mut Writer<BufWriter<File>>,
    topic: &str,
    (name, schema): (&str, serde_json::Value),
    names: &Names,
) -> Result<u16, LogError> {
    let sid = w.add_schema(name, "jsonschema", schema.to_string().as_bytes())?;
    let mut meta = BTreeMap::new();
    meta.insert(
        "iceoryx2_service".to_string(),
        names.name(topic.trim_start_matches('/')),
    );
    Ok(w.add_channel(sid, topic, "json", &meta)?)
}

fn percentile(sorted: &[u64], p: f64) -> u64 {
    if sorted.is_empty() {
        return 0;
    }
    let i = ((sorted.len() - 1) as f64 * p).round() as usize;
    sorted[i]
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
    let file =
        File::create(&opts.out).map_err(|e| LogError::Io(opts.out.display().to_string(), e))?;
    let mut writer = WriteOptions::new()
        .compression(opts.compression)
        .compression_level(1)
        // Compress on the writer thread itself: zstd's own worker pool (one per core by
        // default) would only add threads that compete with the receiving one.
        .compression_threads(0)
        .chunk_size(Some(opts.chunk_size))
        .profile("")
        .library(concat!("batwing-log ", env!("CARGO_PKG_VERSION")))
        .create(BufWriter::with_capacity(1 << 20, file))?;
    let ch = Channels {
        telemetry: add(&mut writer, TELEMETRY_TOPIC, telemetry_schema(), names)?,
        commands: add(&mut writer, COMMANDS_TOPIC, command_schema(), names)?,
        status: add(&mut writer, STATUS_TOPIC, status_schema(), names)?,
        gaps: add(&mut writer, GAPS_TOPIC, gap_schema(), names)?,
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
    writer.write_metadata(&Metadata {
        name: "batwing".into(),
        metadata: meta,
    })?;
    writer.flush()?;
    Ok(Out {
        writer,
        ch,
        buf: Vec::with_capacity(1024),
        gap_seq: 0,
    })
}

/// The writer thread's state: the file and the counters.
struct WriterState {
    out: Out,
    telemetry: StreamSummary,
    commands: StreamSummary,
    status: StreamSummary,
    latencies: Vec<u64>,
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
                    .push(log_time.saturating_sub(h.publish_time_ns));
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
                let json = || StatusJson::from(&v);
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

    /// Writes the summary metadata and the summary section.
    fn finish(
        mut self,
        path: &str,
    ) -> Result<(StreamSummary, StreamSummary, StreamSummary, Latency), LogError> {
        let latencies = &mut self.latencies;
        latencies.sort_unstable();
        let latency = Latency {
            count: latencies.len() as u64,
            p50_ns: percentile(latencies, 0.5),
            p99_ns: percentile(latencies, 0.99),
            max_ns: latencies.last().copied().unwrap_or(0),
        };
        let (ts, cs, ss) = (self.telemetry, self.commands, self.status);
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
        let w = &mut self.out.writer;
        w.write_metadata(&Metadata {
            name: "batwing.summary".into(),
            metadata: meta,
        })?;
        w.finish()?;
        std::io::Write::flush(&mut self.out.writer.into_inner())
            .map_err(|e| LogError::Io(path.to_string(), e))?;
        Ok((ts, cs, ss, latency))
    }
}

/// The writer thread: takes receipts in order until the queue closes and writes them,
/// closing a chunk at most `flush_every` after its first message; then finishes the file.
fn write_all(
    out: Out,
    queue: Receiver<Receipt>,
    flush_every: Duration,
    sample_delay: Option<Duration>,
    path: String,
) -> Result<Written, LogError> {
    let mut w = WriterState {
        out,
        telemetry: StreamSummary::default(),
        commands: StreamSummary::default(),
        status: StreamSummary::default(),
        latencies: Vec::with_capacity(1 << 16),
        sample_delay,
    };
    let (mut timed_flushes, mut max_write_us) = (0u64, 0u64);
    let mut timed = |t: Instant| max_write_us = max_write_us.max(t.elapsed().as_micros() as u64);
    // When the open chunk got its first message (None: no open chunk, nothing to flush).
    let mut chunk_since: Option<Instant> = None;
    loop {
        let next = match chunk_since {
            None => queue.recv().map_err(|_| RecvTimeoutError::Disconnected),
            Some(t) => {
                queue.recv_timeout((t + flush_every).saturating_duration_since(Instant::now()))
            }
        };
        match next {
            Ok(r) => {
                let t = Instant::now();
                w.take(r)?;
                timed(t);
                chunk_since.get_or_insert(t);
            }
            Err(RecvTimeoutError::Timeout) => {}
            Err(RecvTimeoutError::Disconnected) => break,
        }
        if chunk_since.is_some_and(|t| t.elapsed() >= flush_every) {
            let t = Instant::now();
            w.out.writer.flush()?;
            timed(t);
            timed_flushes += 1;
            chunk_since = None;
        }
    }
    let (telemetry, commands, status, latency) = w.finish(&path)?;
    Ok(Written {
        telemetry,
        commands,
        status,
        latency,
        timed_flushes,
        max_write_us,
    })
}

/// The receiving side's hand-off to the writer: `false` once the writer has gone (it failed;
/// its error is reported when it is joined).
struct Handoff {
    queue: SyncSender<Receipt>,
    full: u64,
}

impl Handoff {
    fn send(&mut self, r: Receipt) -> bool {
        match self.queue.try_send(r) {
            Ok(()) => true,
            Err(TrySendError::Full(r)) => {
                self.full += 1;
                self.queue.send(r).is_ok()
            }
            Err(TrySendError::Disconnected(_)) => false,
        }
    }
}

/// Moves every sample waiting on `sub` onto the writer's queue, each stamped at its
/// receipt and wrapped by `wrap`; false once the writer has gone. Allocates nothing unless
/// iceoryx2 reports an error (`what` names the stream then).
fn drain<T: std::fmt::Debug + ZeroCopySend + Copy>(
    sub: &Subscriber<Ipc, T, ()>,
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
        if !handoff.send(Receipt { log_time, sample }) {
            return Ok(false);
        }
    }
    Ok(true)
}

/// The logger's iceoryx2 ports: a subscriber per stream and the wake listener.
struct Ports {
    telemetry: Subscriber<Ipc, LocalTelemetry, ()>,
    commands: Subscriber<Ipc, LocalCommand, ()>,
    status: Subscriber<Ipc, LocalStatus, ()>,
    wake: Listener<Ipc>,
}

impl Ports {
    /// Subscribes to the three streams (telemetry with a `buffer`-sample buffer) and opens
    /// the wake listener.
    fn open(node: &Node<Ipc>, names: &Names, buffer: usize) -> Result<Self, LogError> {
        let iox = |what: &str, e: &dyn std::fmt::Debug| {
            LogError::Local(batwing_local::LocalError::Iox {
                what: what.into(),
                error: format!("{e:?}"),
            })
        };
        let telemetry = batwing_local::open_stream::<LocalTelemetry>(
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
            commands: subscriber::<LocalCommand>(node, names, leaf::COMMANDS, EVENT_BUFFER)?,
            status: subscriber::<LocalStatus>(node, names, leaf::STATUS, EVENT_BUFFER)?,
            wake: open_wake(node, names)?
                .listener_builder()
                .create()
                .map_err(|e| iox("creating the wake listener", &e))?,
        })
    }

    /// The receiving loop, until `stop`, `duration` after `t0`, or a closed queue: sleep on
    /// the wake event, hand every sample to the writer. Nothing here allocates, formats or
    /// writes.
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
            )? && drain(&self.status, Sample::Status, "receiving status", handoff)?;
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
    let node = batwing_local::node(&format!("batwing-log-{}", std::process::id()))?;
    let buffer = opts.buffer.clamp(1, TELEMETRY_BUFFER);
    let ports = Ports::open(&node, &names, buffer)?;

    let out = create(opts, &names, buffer)?;
    let (tx, rx) = mpsc::sync_channel::<Receipt>(opts.queue.max(1));
    let (flush_every, sample_delay) = (opts.flush_every, opts.sample_delay);
    let path = opts.out.display().to_string();
    let writer = std::thread::Builder::new()
        .name("batwing-log-writer".into())
        .spawn(move || write_all(out, rx, flush_every, sample_delay, path))
        .map_err(|e| LogError::Io("starting the writer thread".into(), e))?;
    let mut handoff = Handoff { queue: tx, full: 0 };

    let t0 = Instant::now();
    tracing::info!(file = %opts.out.display(), prefix = %opts.prefix, id = %opts.id, "recording");
    let received = ports.receive(stop, opts.duration, t0, &mut handoff);
    let elapsed = t0.elapsed().as_secs_f64();
    let queue_full = handoff.full;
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
        let path = file.display().to_string();
        let writer =
            std::thread::spawn(move || write_all(out, rx, Duration::from_millis(100), None, path));
        for seq in [0, 1, 2, 5, 4, 6] {
            tx.send(telemetry(7, seq)).unwrap();
        }
        // The bridge restarted: a new session starts again at 0; not a gap.
        tx.send(telemetry(8, 0)).unwrap();
        tx.send(Receipt {
            log_time: 3_000,
            sample: Sample::Command(LocalCommand {
                header: Header {
                    seq: 3,
                    publish_time_ns: 2_999,
                    session: 7,
                },
                ..LocalCommand::default()
            }),
        })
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
