#![doc = include_str!("../README.md")]
//! `batwing-process`: the start-up every BatWing binary shares, so that it is written once.
//!
//! - [`init_logging`]: tracing to stderr, filtered by `RUST_LOG` or [`DEFAULT_FILTER`], written
//!   by a writer thread so that no program thread ever waits on stderr.
//! - [`stop_flag`]: the process's one stop flag, set by Ctrl-C (SIGINT).
//! - [`print_summary`]: a run's summary at the end, as JSON.

use std::io::IsTerminal as _;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

/// Log filter when `RUST_LOG` is unset: warnings from everything, and the progress of the
/// rig, bridge and logger programs and of `batwing paper` (a line per case in a log).
pub const DEFAULT_FILTER: &str = "warn,batwing_rig_sim=info,batwing_bridge=info,batwing_log=info,batwing_local=info,batwing::commands::paper=info,batwing::commands::study=info";

/// Lines the logging queue holds for a slow stderr before it drops new ones (and counts them).
pub const LOGGING_QUEUE_LINES: usize = 16_384;

/// Keeps the logging writer thread of [`init_logging`] alive; dropping it writes out the lines
/// still queued. Hold it in `main` and drop it before printing the final error line.
#[must_use = "dropping the guard stops the logging writer"]
pub struct LoggingGuard {
    _writer: Option<tracing_appender::non_blocking::WorkerGuard>,
}

/// Initialises tracing to stderr with `RUST_LOG` or [`DEFAULT_FILTER`]. The binary calls it
/// once at the start of `main`; a second call changes nothing. Lines carry ANSI colour codes
/// only when stderr is a terminal, so a log file or pipe gets plain text.
///
/// Lines go through a queue of [`LOGGING_QUEUE_LINES`] to a writer thread (tracing-appender,
/// lossy): a full or stalled stderr pipe loses logging lines instead of stopping the thread
/// that logs, which for the rig's control loop would stop telemetry and the watchdog.
pub fn init_logging() -> LoggingGuard {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(DEFAULT_FILTER));
    let (writer, guard) = tracing_appender::non_blocking::NonBlockingBuilder::default()
        .lossy(true)
        .buffered_lines_limit(LOGGING_QUEUE_LINES)
        .thread_name("batwing-logging")
        .finish(std::io::stderr());
    let installed = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(writer)
        .with_ansi(std::io::stderr().is_terminal())
        .try_init()
        .is_ok();
    LoggingGuard {
        _writer: installed.then_some(guard),
    }
}

/// The process's stop flag: set once Ctrl-C (SIGINT) arrives. The handler is
/// installed on the first call; every call returns the same flag.
pub fn stop_flag() -> Arc<AtomicBool> {
    static FLAG: OnceLock<Arc<AtomicBool>> = OnceLock::new();
    FLAG.get_or_init(|| {
        let stop = Arc::new(AtomicBool::new(false));
        let s = stop.clone();
        if let Err(e) = ctrlc::set_handler(move || s.store(true, Ordering::Relaxed)) {
            tracing::warn!(%e, "no Ctrl-C handler: stop with the duration or SIGKILL");
        }
        stop
    })
    .clone()
}

/// Prints a run's summary: one JSON line on stdout with `json` (for scripts), else pretty
/// JSON on stderr (for people).
pub fn print_summary<T: serde::Serialize>(json: bool, summary: &T) -> serde_json::Result<()> {
    if json {
        println!("{}", serde_json::to_string(summary)?);
    } else {
        eprintln!("{}", serde_json::to_string_pretty(summary)?);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_call_returns_the_one_flag() {
        let a = stop_flag();
        let b = stop_flag();
        assert!(Arc::ptr_eq(&a, &b));
        assert!(!a.load(Ordering::Relaxed));
    }
}
