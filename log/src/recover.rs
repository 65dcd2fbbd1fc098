//! `batwing log recover IN OUT`: rewrites a file a killed logger left (no summary, no footer)
//! as a complete MCAP file that every reader opens. IN is read up to the damage by
//! [`crate::read::scan`]; OUT gets the same schemas, channels (with their ids and metadata),
//! metadata and messages (with their log and publish times and sequence numbers), then a
//! summary section and footer. IN is never modified; an existing OUT is refused.

use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use mcap::records::{MessageHeader, Metadata};
use mcap::{WriteOptions, Writer};
use serde::Serialize;

use crate::read::{scan, ChannelInfo, FileInfo};
use crate::LogError;

/// Name of the metadata record that OUT carries about its recovery.
pub const RECOVERY_METADATA: &str = "batwing_recovery";

/// What a recovery did.
#[derive(Debug, Clone, Serialize)]
pub struct Recovery {
    /// The damaged file.
    pub input: String,
    /// Its size, bytes.
    pub input_bytes: u64,
    /// The complete file written.
    pub output: String,
    /// Its size, bytes.
    pub output_bytes: u64,
    /// Messages copied (every message IN held before the damage).
    pub messages: u64,
    /// Channels copied.
    pub channels: usize,
    /// True when IN was already complete (OUT is then a plain copy of its contents).
    pub input_complete: bool,
    /// Where and why reading IN stopped, when it did.
    pub damage: Option<String>,
    /// Log time of the last message recovered, s after the first.
    pub last_message_s: f64,
}

type Out = Writer<BufWriter<File>>;

/// Reads `input` up to its damage and writes everything read to `output` as a complete file.
/// Refuses `output` when it exists or is `input`; removes a partial `output` on error.
pub fn recover(input: &Path, output: &Path) -> Result<Recovery, LogError> {
    if same_file(input, output) {
        return Err(LogError::Format(format!(
            "the output {} is the input: recover writes a new file and never modifies the damaged one",
            output.display()
        )));
    }
    // Read IN before creating OUT: a bad IN leaves no empty OUT behind.
    std::fs::metadata(input).map_err(|e| LogError::Io(input.display().to_string(), e))?;
    let file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(output)
        .map_err(|e| {
            let msg = if e.kind() == std::io::ErrorKind::AlreadyExists {
                "exists already; recover does not overwrite files (choose another name)".to_string()
            } else {
                e.to_string()
            };
            LogError::Io(
                output.display().to_string(),
                std::io::Error::new(e.kind(), msg),
            )
        })?;
    match copy(input, output, file) {
        Ok(r) => Ok(r),
        Err(e) => {
            let _ = std::fs::remove_file(output);
            Err(e)
        }
    }
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::canonicalize(a), canonical_new(b)) {
        (Ok(a), Some(b)) => a == b,
        _ => false,
    }
}

/// The canonical form of a path that may not exist yet (its directory's, plus its name).
fn canonical_new(p: &Path) -> Option<PathBuf> {
    if let Ok(c) = std::fs::canonicalize(p) {
        return Some(c);
    }
    let dir = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Some(std::fs::canonicalize(dir).ok()?.join(p.file_name()?))
}

fn copy(input: &Path, output: &Path, file: File) -> Result<Recovery, LogError> {
    let mut w = WriteOptions::new()
        .profile("")
        .library(concat!("batwing-log recover ", env!("CARGO_PKG_VERSION")))
        .create(BufWriter::with_capacity(1 << 20, file))?;
    let mut added: BTreeMap<u16, ()> = BTreeMap::new();
    let mut failed: Option<LogError> = None;
    let info = scan(input, |m| {
        if failed.is_some() {
            return;
        }
        let r = add_channel(&mut w, &mut added, m.channel).and_then(|()| {
            w.write_to_known_channel(
                &MessageHeader {
                    channel_id: m.channel.id,
                    sequence: m.sequence,
                    log_time: m.log_time,
                    publish_time: m.publish_time,
                },
                m.data,
            )
            .map_err(LogError::from)
        });
        if let Err(e) = r {
            failed = Some(e);
        }
    })?;
    if let Some(e) = failed {
        return Err(e);
    }
    // Channels that had no message before the damage.
    for c in &info.channels {
        add_channel(&mut w, &mut added, c)?;
    }
    for (name, metadata) in &info.metadata {
        w.write_metadata(&Metadata {
            name: name.clone(),
            metadata: metadata.clone(),
        })?;
    }
    w.write_metadata(&Metadata {
        name: RECOVERY_METADATA.into(),
        metadata: recovery_metadata(input, &info),
    })?;
    w.finish()?;
    drop(w);
    let output_bytes = std::fs::metadata(output)
        .map_err(|e| LogError::Io(output.display().to_string(), e))?
        .len();
    Ok(Recovery {
        input: input.display().to_string(),
        input_bytes: info.bytes,
        output: output.display().to_string(),
        output_bytes,
        messages: info.messages,
        channels: info.channels.len(),
        input_complete: info.complete,
        damage: info.truncated.clone(),
        last_message_s: info.duration_s,
    })
}

fn recovery_metadata(input: &Path, info: &FileInfo) -> BTreeMap<String, String> {
    let mut m = BTreeMap::new();
    m.insert("source".into(), input.display().to_string());
    m.insert("source_bytes".into(), info.bytes.to_string());
    m.insert("messages".into(), info.messages.to_string());
    if let Some(d) = &info.truncated {
        m.insert("damage".into(), d.clone());
    }
    m
}

/// Adds a channel (and its schema) under its id in IN, once.
fn add_channel(
    w: &mut Out,
    added: &mut BTreeMap<u16, ()>,
    c: &ChannelInfo,
) -> Result<(), LogError> {
    if added.contains_key(&c.id) {
        return Ok(());
    }
    if c.schema_id != 0 {
        w.add_schema_with_id(c.schema_id, &c.schema, &c.schema_encoding, &c.schema_data)?;
    }
    w.add_channel_with_id(c.id, c.schema_id, &c.topic, &c.encoding, &c.metadata)?;
    added.insert(c.id, ());
    Ok(())
}

impl Recovery {
    /// Human-readable report.
    pub fn report(&self) -> String {
        let mut s = format!(
            "recovered {} messages on {} channels ({:.3} s) from {} ({} bytes) into {} ({} bytes, complete)\n",
            self.messages,
            self.channels,
            self.last_message_s,
            self.input,
            self.input_bytes,
            self.output,
            self.output_bytes
        );
        match &self.damage {
            Some(d) => s += &format!("damage: {d}\n"),
            None => s += "the input was complete already; nothing was lost\n",
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small complete file: two channels with schemas, one without messages, metadata,
    /// small uncompressed chunks so that cuts fall between and inside chunks.
    fn write_sample(path: &Path, messages: u32) {
        let mut w = WriteOptions::new()
            .compression(None)
            .chunk_size(Some(2048))
            .create(BufWriter::new(File::create(path).unwrap()))
            .unwrap();
        let s1 = w
            .add_schema("t.A", "jsonschema", br#"{"type":"object"}"#)
            .unwrap();
        let s2 = w
            .add_schema("t.B", "jsonschema", br#"{"type":"array"}"#)
            .unwrap();
        let mut meta = BTreeMap::new();
        meta.insert("k".to_string(), "v".to_string());
        let a = w.add_channel(s1, "/a", "json", &meta).unwrap();
        let _empty = w.add_channel(s2, "/b", "json", &BTreeMap::new()).unwrap();
        w.write_metadata(&Metadata {
            name: "batwing".into(),
            metadata: meta.clone(),
        })
        .unwrap();
        for i in 0..messages {
            let data = format!("{{\"i\":{i}}}");
            w.write_to_known_channel(
                &MessageHeader {
                    channel_id: a,
                    sequence: i,
                    log_time: 1_000_000 + u64::from(i) * 1000,
                    publish_time: 999_000 + u64::from(i) * 1000,
                },
                data.as_bytes(),
            )
            .unwrap();
        }
        w.finish().unwrap();
    }

    #[test]
    fn recover_writes_a_complete_file_with_every_message_before_the_cut() {
        let dir = std::env::temp_dir().join(format!("batwing-recover-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let full = dir.join("full.mcap");
        write_sample(&full, 2000);
        let bytes = std::fs::read(&full).unwrap();
        let mut recovered_counts = Vec::new();
        for frac in [0.2, 0.5, 0.77, 0.93] {
            let cut = (bytes.len() as f64 * frac) as usize;
            let input = dir.join(format!("cut{cut}.mcap"));
            std::fs::write(&input, &bytes[..cut]).unwrap();
            let before = scan(&input, |_| {}).unwrap();
            assert!(!before.complete);
            let output = dir.join(format!("rec{cut}.mcap"));
            let r = recover(&input, &output).unwrap();
            assert_eq!(
                std::fs::read(&input).unwrap(),
                &bytes[..cut],
                "IN untouched"
            );
            assert_eq!(r.messages, before.messages);
            assert!(r.damage.is_some());

            // OUT is complete: the mcap crate's summary-based reader opens it.
            let out = std::fs::read(&output).unwrap();
            let summary = mcap::Summary::read(&out).unwrap().expect("a summary");
            let stats = summary.stats.expect("statistics");
            assert_eq!(stats.message_count, before.messages);
            let mut topics: Vec<_> = summary.channels.values().map(|c| c.topic.clone()).collect();
            topics.sort();
            assert_eq!(topics, ["/a", "/b"], "the empty channel too");
            let a = summary.channels.values().find(|c| c.topic == "/a").unwrap();
            let schema = a.schema.as_ref().unwrap();
            assert_eq!(
                (schema.name.as_str(), &schema.data[..]),
                ("t.A", &br#"{"type":"object"}"#[..])
            );
            assert_eq!(a.metadata.get("k").map(String::as_str), Some("v"));
            // The messages, their times and order, through the strict reader.
            let mut n = 0u64;
            for m in mcap::MessageStream::new(&out).unwrap() {
                let m = m.unwrap();
                assert_eq!(m.sequence as u64, n);
                assert_eq!(m.log_time, 1_000_000 + n * 1000);
                assert_eq!(m.publish_time, 999_000 + n * 1000);
                assert_eq!(m.data.as_ref(), format!("{{\"i\":{n}}}").as_bytes());
                n += 1;
            }
            assert_eq!(n, before.messages);
            let after = scan(&output, |_| {}).unwrap();
            assert!(after.complete, "{after:?}");
            assert_eq!(after.metadata["batwing"]["k"], "v");
            assert_eq!(after.metadata[RECOVERY_METADATA]["messages"], n.to_string());
            recovered_counts.push(n);
        }
        assert!(
            recovered_counts.windows(2).all(|w| w[0] < w[1]) && recovered_counts[0] > 0,
            "later cuts keep more: {recovered_counts:?}"
        );

        // OUT existing, or OUT = IN: refused, nothing touched.
        let input = dir.join("cut_again.mcap");
        std::fs::write(&input, &bytes[..bytes.len() / 2]).unwrap();
        let existing = dir.join("existing.mcap");
        std::fs::write(&existing, b"keep").unwrap();
        let e = recover(&input, &existing).unwrap_err().to_string();
        assert!(e.contains("exists already"), "{e}");
        assert_eq!(std::fs::read(&existing).unwrap(), b"keep");
        let e = recover(&input, &input).unwrap_err().to_string();
        assert!(e.contains("is the input"), "{e}");
        assert_eq!(std::fs::read(&input).unwrap(), &bytes[..bytes.len() / 2]);
        // Not an MCAP file: an error and no OUT.
        let junk = dir.join("junk.mcap");
        std::fs::write(&junk, b"not mcap at all").unwrap();
        let out = dir.join("junk_out.mcap");
        assert!(recover(&junk, &out).is_err());
        assert!(!out.exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
