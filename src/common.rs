//! What the commands share besides their arguments: the exit-code contract, the output
//! folder check, the flyability verdict of a case and a sweep with a progress bar.

use std::fmt;
use std::path::Path;

use anyhow::{bail, Context, Result};
use batwing_bridge::BridgeError;
use batwing_model::orbit::FLYABLE_BODY_PITCH_LIMIT;
use batwing_model::sweep::{sweep, CaseResult, SweepGrid};
use batwing_model::trim::TrimOptions;
use batwing_model::WingBody;
use batwing_paper::records::degrees;
use batwing_paper::study::{case_status, CaseStatus};
use indicatif::{ProgressBar, ProgressStyle};

/// Exit code: the command did what it was asked.
pub const EXIT_SUCCESS: u8 = 0;
/// Exit code: a value was refused (a speed out of range, a bad parameter file) or an I/O
/// error (an output folder that cannot be written).
pub const EXIT_FAILURE: u8 = 1;
/// Exit code: the command line did not parse (clap's convention: unknown or missing flag,
/// a value of the wrong type).
pub const EXIT_USAGE: u8 = 2;
/// Exit code: the trim found no periodic orbit, or none that is flyable.
pub const EXIT_NO_ORBIT: u8 = 3;
/// Exit code: `bridge run` ended because the rig did something the bridge did not command
/// (a disarm, an e-stop, a watchdog trip, a command from someone else) or was lost.
pub const EXIT_RIG_EVENT: u8 = 4;

/// The exit-code contract as `batwing --help` prints it (also in docs/cli.md).
pub const EXIT_CODES_HELP: &str = "\
Exit codes (the same for every command):
  0  success
  1  a value was refused (out of range, bad parameter file) or an I/O error
     (an output folder that cannot be created or written)
  2  usage error: the command line did not parse (clap's convention)
  3  no (flyable) periodic orbit: the trim did not converge, or its orbit turns the
     body over (|θ_b| ≥ 90°); `trim` and `wingbeat` still print and write what they found,
     `sweep` writes every case and exits 3 if any case has no flyable orbit, `paper`
     exits 0 once its report (which lists such cases) is written
  4  `bridge run` stopped the flight because the rig did something the bridge did not
     command (a disarm, an e-stop, a watchdog trip, a command from someone else) or was
     lost (its liveliness token gone, or no telemetry and no status for 0.5 s)";

/// The error of a command that found no (flyable) periodic orbit; `main` exits with
/// [`EXIT_NO_ORBIT`] for it and with [`EXIT_FAILURE`] for every other error.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NoOrbit(pub String);

impl fmt::Display for NoOrbit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NoOrbit {}

/// The exit code for a command's error: [`EXIT_NO_ORBIT`] when it is (or wraps) a
/// [`NoOrbit`], [`EXIT_RIG_EVENT`] for a rig event that ended a flight, else
/// [`EXIT_FAILURE`].
pub fn exit_code(e: &anyhow::Error) -> u8 {
    if e.chain().any(|c| c.downcast_ref::<NoOrbit>().is_some()) {
        EXIT_NO_ORBIT
    } else if e.chain().any(|c| {
        matches!(
            c.downcast_ref::<BridgeError>(),
            Some(BridgeError::Rig(_) | BridgeError::RigLost(_))
        )
    }) {
        EXIT_RIG_EVENT
    } else {
        EXIT_FAILURE
    }
}

/// Makes sure `out` is a folder this process can write into, before any computation:
/// creates it (and its parents) when missing, and names what is in the way otherwise
/// (a file at `out` or at one of its parents, a read-only folder).
pub fn prepare_out_dir(out: &Path) -> Result<()> {
    // A file at the path itself or at one of its ancestors.
    for a in out.ancestors().filter(|a| !a.as_os_str().is_empty()) {
        if a.exists() && !a.is_dir() {
            if a == out {
                bail!(
                    "--out {}: a file is in the way (the output must be a folder)",
                    out.display()
                );
            }
            bail!(
                "--out {}: {} is a file, not a folder",
                out.display(),
                a.display()
            );
        }
    }
    std::fs::create_dir_all(out)
        .with_context(|| format!("--out {}: cannot create the folder", out.display()))?;
    let probe = out.join(format!(".batwing-write-check-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .with_context(|| format!("--out {}: the folder is not writable", out.display()))?;
    std::fs::remove_file(&probe)
        .with_context(|| format!("--out {}: cannot remove {}", out.display(), probe.display()))?;
    Ok(())
}

/// Ok when the case has a flyable periodic orbit; else a [`NoOrbit`] error saying why
/// (the trim's stop reason, or how far the body pitch goes).
pub fn require_flyable(model: &WingBody, r: &CaseResult) -> Result<()> {
    let c = &r.trim.case;
    let what = format!(
        "{} m/s, ξ = {}, Σ = {}°",
        c.speed,
        c.twist_ratio,
        degrees(c.fold_amplitude)
    );
    match case_status(model, r) {
        CaseStatus::Flyable => Ok(()),
        CaseStatus::NotConverged => Err(NoOrbit(format!(
            "no periodic orbit at {what}: the trim did not converge ({})",
            r.trim.stop_reason.describe()
        ))
        .into()),
        CaseStatus::Unflyable { max_body_pitch } => Err(NoOrbit(format!(
            "no flyable orbit at {what}: the trimmed orbit's body pitch reaches {:.0}° (flyable: |θ_b| < {:.0}°)",
            max_body_pitch.to_degrees(),
            FLYABLE_BODY_PITCH_LIMIT.to_degrees()
        ))
        .into()),
    }
}

/// Runs a sweep with trim options `opts` and a progress bar.
pub fn run_sweep_with(
    model: &WingBody,
    grid: &SweepGrid,
    opts: &TrimOptions,
) -> Result<Vec<CaseResult>> {
    let bar = ProgressBar::new(grid.len() as u64);
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix} [{bar:40}] {pos}/{len} cases, {elapsed} (eta {eta})",
        )
        .expect("valid template")
        .progress_chars("=> "),
    );
    bar.set_prefix("trim");
    let results = sweep(model, grid, opts, &|_| bar.inc(1))?;
    bar.finish();
    Ok(results)
}
