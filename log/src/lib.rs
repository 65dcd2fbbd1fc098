#![doc = include_str!("../README.md")]
//! `batwing-log`: the MCAP logger of a bridge's local iceoryx2 streams and the tools that
//! read its files. It depends on `batwing-local` and `mcap`, not on Zenoh or the model.
//!
//! - [`record`]: `batwing log record` (subscribe, detect gaps, write chunked MCAP).
//! - [`read`]: read a file, complete or cut short; `batwing log info`.
//! - [`recover`]: `batwing log recover IN OUT` (a killed logger's file rewritten complete).
//! - [`export`]: `batwing log export --csv`; [`fmi_input`]: `batwing log export
//!   --fmi-input` (the commanded inputs as an FMPy input file for BatWing.fmu);
//!   [`plot`]: `batwing log plot`.
//! - [`schema`]: the JSON messages and their JSON Schemas, one channel per stream, and the
//!   channel encodings; [`cdr`]: the binary one (ROS 2 CDR with its message definition).

pub mod cdr;
mod chunks;
pub mod export;
pub mod fmi_input;
mod framing;
pub mod plot;
pub mod read;
pub mod record;
pub mod recover;
pub mod schema;

use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

use clap::{Args, Subcommand, ValueEnum};

/// What can go wrong while logging or reading a log.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The iceoryx2 side.
    #[error(transparent)]
    Local(#[from] batwing_local::LocalError),
    /// The MCAP library.
    #[error("mcap: {0}")]
    Mcap(#[from] mcap::McapError),
    /// A file (path, error).
    #[error("{0}: {1}")]
    Io(String, std::io::Error),
    /// Bad content or a failed encoding.
    #[error("{0}")]
    Format(String),
}

/// `batwing log ...`: record the bridge's local streams to MCAP and read the files.
#[derive(Debug, Args)]
pub struct LogArgs {
    /// What to do.
    #[command(subcommand)]
    pub command: LogCommand,
}

/// Log subcommands.
#[derive(Debug, Subcommand)]
pub enum LogCommand {
    /// Subscribe to a bridge over iceoryx2 and write MCAP until Ctrl-C or --duration.
    Record(RecordArgs),
    /// Channels, message counts, time span and gaps of a file (a truncated one too).
    Info(InfoArgs),
    /// Rewrite a file a killed logger left (no summary, no footer) as a complete MCAP file,
    /// with everything read before the damage; IN is not modified.
    Recover(RecoverArgs),
    /// One CSV per channel.
    Export(ExportArgs),
    /// Balance forces and crank rate over time as PNG.
    Plot(PlotArgs),
}

impl LogArgs {
    /// Runs the log command (`stop`, e.g. Ctrl-C, ends a recording).
    pub fn run(self, stop: &AtomicBool) -> anyhow::Result<()> {
        match self.command {
            LogCommand::Record(a) => a.run(stop),
            LogCommand::Info(a) => a.run(),
            LogCommand::Recover(a) => a.run(),
            LogCommand::Export(a) => a.run(),
            LogCommand::Plot(a) => a.run(),
        }
    }
}

/// Chunk compression.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CompressionArg {
    /// Zstandard (at --zstd-level).
    Zstd,
    /// LZ4.
    Lz4,
    /// None.
    None,
}

/// `batwing log record`.
#[derive(Debug, Args)]
pub struct RecordArgs {
    /// Output MCAP file.
    #[arg(long)]
    pub out: PathBuf,
    /// Rig id.
    #[arg(long, default_value = "rig1")]
    pub id: String,
    /// iceoryx2 service prefix (the bridge's --iox-prefix).
    #[arg(long, default_value = batwing_local::DEFAULT_PREFIX)]
    pub iox_prefix: String,
    /// Stop after this many seconds.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Close and flush a chunk at most this long after its first message, ms (a crash loses
    /// at most this much, plus what is still queued for the writer).
    #[arg(long, default_value_t = 100)]
    pub flush_ms: u64,
    /// Close a chunk at this uncompressed size, KiB.
    #[arg(long, default_value_t = 256)]
    pub chunk_kib: u64,
    /// Chunk compression.
    #[arg(long, value_enum, default_value = "zstd")]
    pub compression: CompressionArg,
    /// zstd level for --compression zstd: negative levels are zstd's fast ones, 1 to 22 the
    /// usual (slower, smaller).
    #[arg(
        long,
        default_value_t = chunks::ZSTD_LEVEL,
        allow_negative_numbers = true,
        value_parser = clap::value_parser!(i32).range(-100..=22)
    )]
    pub zstd_level: i32,
    /// Message encoding of /telemetry, /commands and /status (/gaps is always JSON): json
    /// (read by every tool here) or cdr (ROS 2 CDR: far cheaper to write, for high rates).
    #[arg(long, value_enum, default_value = "json")]
    pub encoding: schema::Encoding,
    /// Telemetry subscriber buffer, samples (at most 65536, batwing_local::TELEMETRY_BUFFER).
    #[arg(long, default_value_t = batwing_local::TELEMETRY_BUFFER)]
    pub buffer: usize,
    /// Telemetry rate the writer's queue is sized for, samples/s (the queue holds 0.25 s of
    /// it; memory is taken only while the writer is behind).
    #[arg(long, default_value_t = record::RATE)]
    pub rate: u64,
    /// Samples the receiving thread can queue for the writer thread, and then hold in its own
    /// batch as many more, before it waits for it (then the telemetry buffer fills, and what
    /// it overflows is recorded as gaps); default: sized from --rate.
    #[arg(long)]
    pub queue: Option<usize>,
    /// For tests only: the writer sleeps this many µs after every telemetry sample, to make
    /// a logger that cannot keep up (it then records gaps; the bridge is not slowed).
    #[arg(long, hide = true)]
    pub sample_delay_us: Option<u64>,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

impl RecordArgs {
    /// Records until `stop` (Ctrl-C) or the duration, then finishes the file.
    pub fn run(self, stop: &AtomicBool) -> anyhow::Result<()> {
        let mut opts = record::RecordOptions::new(self.out.clone(), &self.iox_prefix, &self.id);
        opts.duration = self.duration.map(Duration::from_secs_f64);
        opts.flush_every = Duration::from_millis(self.flush_ms.max(1));
        opts.chunk_size = self.chunk_kib.max(1) * 1024;
        opts.compression = match self.compression {
            CompressionArg::Zstd => Some(mcap::Compression::Zstd),
            CompressionArg::Lz4 => Some(mcap::Compression::Lz4),
            CompressionArg::None => None,
        };
        opts.zstd_level = self.zstd_level;
        opts.buffer = self.buffer;
        opts.encoding = self.encoding;
        opts.queue = self
            .queue
            .unwrap_or_else(|| record::queue_for_rate(self.rate))
            .max(1);
        opts.sample_delay = self.sample_delay_us.map(Duration::from_micros);
        let summary = record::record(&opts, stop)?;
        Ok(batwing_process::print_summary(self.json, &summary)?)
    }
}

/// `batwing log info`.
#[derive(Debug, Args)]
pub struct InfoArgs {
    /// The MCAP file.
    pub file: PathBuf,
    /// Print the summary as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

impl InfoArgs {
    /// Prints the file's summary.
    pub fn run(self) -> anyhow::Result<()> {
        let info = read::scan(&self.file, |_| {})?;
        if self.json {
            println!("{}", serde_json::to_string(&info)?);
        } else {
            print!("{}", info.report());
        }
        Ok(())
    }
}

/// `batwing log recover`.
#[derive(Debug, Args)]
pub struct RecoverArgs {
    /// The damaged MCAP file (read only).
    pub input: PathBuf,
    /// The complete file to write (must not exist).
    pub output: PathBuf,
    /// Print the result as JSON on stdout.
    #[arg(long)]
    pub json: bool,
}

impl RecoverArgs {
    /// Writes the complete file and reports what was recovered.
    pub fn run(self) -> anyhow::Result<()> {
        let r = recover::recover(&self.input, &self.output)?;
        if self.json {
            println!("{}", serde_json::to_string(&r)?);
        } else {
            print!("{}", r.report());
        }
        Ok(())
    }
}

/// `batwing log export`.
#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("what").required(true).multiple(true).args(["csv", "fmi_input"])))]
pub struct ExportArgs {
    /// The MCAP file.
    pub file: PathBuf,
    /// Directory for the CSV files (one per channel).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// The commanded inputs as an FMPy input file for BatWing.fmu (time, frequency,
    /// pitch_phase, pitch_offset, twist_ratio, fold_amplitude; SI units, rad). Prints the
    /// parameters to set beside it and time 0 as one JSON line.
    #[arg(long, value_name = "FILE")]
    pub fmi_input: Option<PathBuf>,
}

impl ExportArgs {
    /// Writes the CSV files and/or the FMI input file.
    pub fn run(self) -> anyhow::Result<()> {
        if let Some(dir) = &self.csv {
            let (files, info) = export::export_csv(&self.file, dir)?;
            if let Some(t) = &info.truncated {
                eprintln!("NOTE: {t}");
            }
            for (path, rows) in files {
                println!("{} ({rows} rows)", path.display());
            }
        }
        if let Some(out) = &self.fmi_input {
            let (summary, info) = fmi_input::export_fmi_input(&self.file, out)?;
            if let Some(t) = &info.truncated {
                eprintln!("NOTE: {t}");
            }
            eprintln!(
                "{}: {} rows from {} motor and {} servo commands",
                out.display(),
                summary.rows,
                summary.motor_commands,
                summary.servo_commands
            );
            println!("{}", serde_json::to_string(&summary)?);
        }
        Ok(())
    }
}

/// `batwing log plot`.
#[derive(Debug, Args)]
pub struct PlotArgs {
    /// The MCAP file.
    pub file: PathBuf,
    /// Directory for the PNG files.
    #[arg(long)]
    pub out: PathBuf,
}

impl PlotArgs {
    /// Draws the plots.
    pub fn run(self) -> anyhow::Result<()> {
        let (files, info) = plot::plot(&self.file, &self.out)?;
        if let Some(t) = &info.truncated {
            eprintln!("NOTE: {t}");
        }
        for path in files {
            println!("{}", path.display());
        }
        Ok(())
    }
}
