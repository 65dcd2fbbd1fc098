//! Reading a recorded MCAP file, complete or cut short: every record up to the first
//! damaged one is read (chunks decompressed), and a file without its summary and end
//! magic — a killed logger, a full disk — is reported as truncated rather than refused.

use std::collections::BTreeMap;
use std::path::Path;

use mcap::read::{ChunkFlattener, Options};
use mcap::records::Record;
use serde::Serialize;

use crate::schema::{GapJson, GAPS_TOPIC};
use crate::LogError;

/// One channel of a file.
#[derive(Debug, Clone, Default, Serialize, PartialEq)]
pub struct ChannelInfo {
    /// Channel id.
    pub id: u16,
    /// Topic, e.g. `/telemetry`.
    pub topic: String,
    /// Message encoding (`json`).
    pub encoding: String,
    /// Schema name.
    pub schema: String,
    /// Schema encoding (`jsonschema`).
    pub schema_encoding: String,
    /// Schema id in the file (0: none).
    #[serde(skip)]
    pub schema_id: u16,
    /// The schema itself (a JSON Schema), as stored.
    #[serde(skip)]
    pub schema_data: Vec<u8>,
    /// The channel's metadata (e.g. its iceoryx2 service).
    #[serde(skip)]
    pub metadata: BTreeMap<String, String>,
    /// Messages read.
    pub messages: u64,
    /// First log time, ns since the Unix epoch.
    pub first_log_time_ns: Option<u64>,
    /// Last log time, ns.
    pub last_log_time_ns: Option<u64>,
}

/// What a message visitor gets.
pub struct Msg<'a> {
    /// Its channel.
    pub channel: &'a ChannelInfo,
    /// Log time, ns.
    pub log_time: u64,
    /// Publish time, ns.
    pub publish_time: u64,
    /// Sequence number of the record.
    pub sequence: u32,
    /// The payload (JSON).
    pub data: &'a [u8],
}

/// A file's contents in summary.
#[derive(Debug, Clone, Default, Serialize)]
pub struct FileInfo {
    /// Path.
    pub file: String,
    /// Size, bytes.
    pub bytes: u64,
    /// Channels by topic.
    pub channels: Vec<ChannelInfo>,
    /// All messages.
    pub messages: u64,
    /// First log time of any message, ns.
    pub start_ns: Option<u64>,
    /// Last log time, ns.
    pub end_ns: Option<u64>,
    /// Time span, s.
    pub duration_s: f64,
    /// Gaps recorded on `/gaps`, by stream: (gaps, samples lost).
    pub gaps: BTreeMap<String, (u64, u64)>,
    /// Metadata records, by name.
    pub metadata: BTreeMap<String, BTreeMap<String, String>>,
    /// True when the file ends properly (summary and end magic).
    pub complete: bool,
    /// Why reading stopped early, when it did.
    pub truncated: Option<String>,
}

/// Turns messages of either encoding into JSON values: `json` as it is, `cdr` through its
/// channel's `ros2msg` definition (parsed once per channel).
#[derive(Debug, Default)]
pub struct Decoder {
    definitions: BTreeMap<u16, crate::cdr::Definition>,
}

impl Decoder {
    /// The JSON value of message `m`.
    pub fn value(&mut self, m: &Msg<'_>) -> Result<serde_json::Value, LogError> {
        let format =
            |e: &dyn std::fmt::Display| LogError::Format(format!("{}: {e}", m.channel.topic));
        match m.channel.encoding.as_str() {
            "json" => serde_json::from_slice(m.data).map_err(|e| format(&e)),
            "cdr" => {
                let d = match self.definitions.entry(m.channel.id) {
                    std::collections::btree_map::Entry::Occupied(d) => d.into_mut(),
                    std::collections::btree_map::Entry::Vacant(e) => {
                        let text = String::from_utf8_lossy(&m.channel.schema_data);
                        e.insert(crate::cdr::Definition::parse(&text).map_err(|e| format(&e))?)
                    }
                };
                d.decode(m.data).map_err(|e| format(&e))
            }
            other => Err(format(&format!(
                "message encoding {other} is not read here"
            ))),
        }
    }
}

/// Reads `path`, calling `visit` for every message in file order; returns the summary.
pub fn scan(path: &Path, mut visit: impl FnMut(&Msg<'_>)) -> Result<FileInfo, LogError> {
    let buf = std::fs::read(path).map_err(|e| LogError::Io(path.display().to_string(), e))?;
    let mut info = FileInfo {
        file: path.display().to_string(),
        bytes: buf.len() as u64,
        ..FileInfo::default()
    };
    if buf.len() < 8 || &buf[..8] != mcap::MAGIC {
        return Err(LogError::Format(format!(
            "{} is not an MCAP file (no magic)",
            path.display()
        )));
    }
    let mut scanner = Scanner::default();
    let reader = ChunkFlattener::new_with_options(&buf, Options::IgnoreEndMagic.into())?;
    for rec in reader {
        match rec {
            Ok(rec) => {
                if let Err(why) = scanner.take(rec, &mut info, &mut visit) {
                    info.truncated = Some(why);
                    break;
                }
            }
            Err(e) => {
                info.truncated = Some(format!(
                    "the file is cut short ({e}); every complete chunk before the damage was read — \
                     the logger was probably killed or the disk filled up"
                ));
                break;
            }
        }
    }
    info.complete = scanner.saw_footer && info.truncated.is_none() && buf.ends_with(mcap::MAGIC);
    if !info.complete && info.truncated.is_none() {
        info.truncated = Some(
            "the file has no summary or end magic (the logger did not finish it); \
             every complete chunk was read"
                .into(),
        );
    }
    info.finish(scanner.channels);
    Ok(info)
}

/// What [`scan`] has read so far: schemas and channels by id, and where it is in the file.
struct Scanner {
    schemas: BTreeMap<u16, (String, String, Vec<u8>)>,
    channels: BTreeMap<u16, ChannelInfo>,
    saw_footer: bool,
    in_data: bool,
}

impl Default for Scanner {
    fn default() -> Self {
        Self {
            schemas: BTreeMap::new(),
            channels: BTreeMap::new(),
            saw_footer: false,
            in_data: true,
        }
    }
}

impl Scanner {
    /// Takes one record: schemas, channels and metadata are kept, messages counted and
    /// visited. `Err` says why reading must stop.
    fn take(
        &mut self,
        rec: Record<'_>,
        info: &mut FileInfo,
        visit: &mut impl FnMut(&Msg<'_>),
    ) -> Result<(), String> {
        match rec {
            Record::Schema { header, data } => {
                self.schemas.insert(
                    header.id,
                    (
                        header.name.clone(),
                        header.encoding.clone(),
                        data.into_owned(),
                    ),
                );
            }
            Record::Channel(c) => {
                let (schema, schema_encoding, schema_data) =
                    self.schemas.get(&c.schema_id).cloned().unwrap_or_default();
                self.channels.entry(c.id).or_insert(ChannelInfo {
                    id: c.id,
                    topic: c.topic.clone(),
                    encoding: c.message_encoding.clone(),
                    schema,
                    schema_encoding,
                    schema_id: c.schema_id,
                    schema_data,
                    metadata: c.metadata.clone(),
                    ..ChannelInfo::default()
                });
            }
            Record::Message { header, data } if self.in_data => {
                self.message(&header, &data, info, visit)?;
            }
            Record::Metadata(m) => {
                info.metadata.insert(m.name.clone(), m.metadata.clone());
            }
            Record::DataEnd(_) => self.in_data = false,
            Record::Footer(_) => self.saw_footer = true,
            _ => {}
        }
        Ok(())
    }

    /// Counts a message on its channel, tallies a `/gaps` record, and visits it.
    fn message(
        &mut self,
        header: &mcap::records::MessageHeader,
        data: &[u8],
        info: &mut FileInfo,
        visit: &mut impl FnMut(&Msg<'_>),
    ) -> Result<(), String> {
        let Some(ch) = self.channels.get_mut(&header.channel_id) else {
            return Err(format!("message on unknown channel {}", header.channel_id));
        };
        ch.messages += 1;
        ch.first_log_time_ns = Some(
            ch.first_log_time_ns
                .map_or(header.log_time, |t| t.min(header.log_time)),
        );
        ch.last_log_time_ns = Some(
            ch.last_log_time_ns
                .map_or(header.log_time, |t| t.max(header.log_time)),
        );
        if ch.topic == GAPS_TOPIC {
            if let Ok(g) = serde_json::from_slice::<GapJson>(data) {
                let e = info.gaps.entry(g.stream).or_default();
                e.0 += 1;
                e.1 += g.missing;
            }
        }
        visit(&Msg {
            channel: &self.channels[&header.channel_id],
            log_time: header.log_time,
            publish_time: header.publish_time,
            sequence: header.sequence,
            data,
        });
        Ok(())
    }
}

impl FileInfo {
    /// Fills the totals and the time span from the channels read.
    fn finish(&mut self, channels: BTreeMap<u16, ChannelInfo>) {
        self.channels = channels.into_values().collect();
        self.messages = self.channels.iter().map(|c| c.messages).sum();
        self.start_ns = self
            .channels
            .iter()
            .filter_map(|c| c.first_log_time_ns)
            .min();
        self.end_ns = self
            .channels
            .iter()
            .filter_map(|c| c.last_log_time_ns)
            .max();
        self.duration_s = match (self.start_ns, self.end_ns) {
            (Some(a), Some(b)) => (b - a) as f64 * 1e-9,
            _ => 0.0,
        };
    }
}

impl FileInfo {
    /// Human-readable report.
    pub fn report(&self) -> String {
        use std::fmt::Write;
        let mut s = String::new();
        let _ = writeln!(s, "{} ({} bytes)", self.file, self.bytes);
        if let Some(t) = &self.truncated {
            let _ = writeln!(s, "NOTE: {t}");
        }
        let _ = writeln!(
            s,
            "{} messages over {:.3} s{}",
            self.messages,
            self.duration_s,
            if self.complete {
                ""
            } else {
                " (incomplete file)"
            }
        );
        let _ = writeln!(
            s,
            "{:<12} {:>10} {:>10}  {:<20} encoding",
            "topic", "messages", "span s", "schema"
        );
        for c in &self.channels {
            let span = match (c.first_log_time_ns, c.last_log_time_ns) {
                (Some(a), Some(b)) => (b - a) as f64 * 1e-9,
                _ => 0.0,
            };
            let _ = writeln!(
                s,
                "{:<12} {:>10} {:>10.3}  {:<20} {}",
                c.topic, c.messages, span, c.schema, c.encoding
            );
        }
        if self.gaps.is_empty() {
            let _ = writeln!(s, "gaps: none");
        } else {
            for (stream, (n, missing)) in &self.gaps {
                let _ = writeln!(s, "gaps: {stream}: {n} gaps, {missing} samples lost");
            }
        }
        for (name, m) in &self.metadata {
            let _ = writeln!(
                s,
                "metadata {name}: {}",
                m.iter()
                    .map(|(k, v)| format!("{k}={v}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
        }
        s
    }
}
