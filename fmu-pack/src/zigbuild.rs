//! The portable build of the libraries of BatWing.fmu, BatWing3.fmu, BatWingAutopilot.fmu and BatWingRig.fmu: `cargo zigbuild` for the platform's target
//! with its glibc floor (no system C toolchain needed), split by objcopy into a stripped
//! library and its debug info.

use std::path::{Path, PathBuf};
use std::process::Command;

use batwing_fmi::platform::{GLIBC_FLOOR, PORTABLE_TARGET};
use batwing_fmu::MODEL_IDENTIFIER;

use crate::error::{io, PackageError};
use crate::locate::{
    autopilot_library_file_name, library3_file_name, library_file_name, rig_library_file_name,
    target_dir, workspace_dir,
};

/// Runs `cmd`, refusing a failure to start or a non-zero exit.
fn run(cmd: &mut Command) -> Result<(), PackageError> {
    let tool = format!("{cmd:?}");
    let status = cmd.status().map_err(|e| PackageError::Tool {
        tool: tool.clone(),
        why: e.to_string(),
    })?;
    if status.success() {
        Ok(())
    } else {
        Err(PackageError::Tool {
            tool,
            why: format!("exited with {status}"),
        })
    }
}

/// The workspace's Python venv (`.venv`), with cargo-zigbuild and ziglang in it: made and
/// filled from the pins in scripts/requirements.txt when they are missing. Returns its
/// bin/ directory.
pub fn zig_toolchain() -> Result<PathBuf, PackageError> {
    let ws = workspace_dir();
    let venv = ws.join(".venv");
    let bin = venv.join("bin");
    if bin.join("cargo-zigbuild").is_file() && bin.join("python-zig").is_file() {
        return Ok(bin);
    }
    if !bin.join("python").is_file() {
        eprintln!("fmu build: making the Python venv {}", venv.display());
        run(Command::new("python3").arg("-m").arg("venv").arg(&venv))?;
    }
    let req = ws.join("scripts/requirements.txt");
    let text = std::fs::read_to_string(&req).map_err(io(&req))?;
    let pins: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("cargo-zigbuild") || l.starts_with("ziglang"))
        .collect();
    if pins.len() != 2 {
        return Err(PackageError::Tool {
            tool: req.display().to_string(),
            why: "needs one line each for cargo-zigbuild and ziglang".into(),
        });
    }
    eprintln!(
        "fmu build: installing {} into {}",
        pins.join(" "),
        venv.display()
    );
    run(Command::new(bin.join("python"))
        .args(["-m", "pip", "install", "-q"])
        .args(&pins))?;
    Ok(bin)
}

/// The stripped portable libraries of the four FMUs.
#[derive(Debug, Clone)]
pub struct PortableLibraries {
    /// BatWing.so.
    pub batwing: PathBuf,
    /// BatWingAutopilot.so.
    pub autopilot: PathBuf,
    /// BatWing3.so.
    pub batwing3: PathBuf,
    /// BatWingRig.so.
    pub rig: PathBuf,
}

/// Builds the shipped libraries: `cargo zigbuild --release --target
/// x86_64-unknown-linux-gnu.2.17 -p batwing-fmu -p batwing-autopilot-fmu --lib`, then the
/// same for `-p batwing-fmu3` alone and for `-p batwing-rig-fmu` alone (glibc
/// 2.17 floor, no system toolchain needed), then splits each into the stripped
/// `<identifier>.so` and its debug info `<identifier>.so.debug` (linked by a
/// .gnu_debuglink) in `out_dir`.
pub fn build_portable(out_dir: &Path) -> Result<PortableLibraries, PackageError> {
    let bin = zig_toolchain()?;
    let path = std::env::join_paths(std::iter::once(bin.clone()).chain(std::env::split_paths(
        &std::env::var_os("PATH").unwrap_or_default(),
    )))
    .map_err(|e| PackageError::Tool {
        tool: "PATH".into(),
        why: e.to_string(),
    })?;
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    eprintln!("fmu build: cargo zigbuild for {PORTABLE_TARGET} with glibc {GLIBC_FLOOR}");
    // BatWing3.so on its own: built with the FMI 2.0 FMU's crate in one invocation, it
    // would link that crate's FMI 2.0 exports too (features unify).
    // BatWingRig.so on its own too: it links Zenoh and iceoryx2, whose features would
    // otherwise reach the model libraries' build.
    for packages in [
        &[batwing_fmu::PACKAGE, batwing_autopilot::fmu::PACKAGE][..],
        &[batwing_fmu::arrays::PACKAGE_3][..],
        &[batwing_rig_hil::PACKAGE][..],
    ] {
        let mut cmd = Command::new(&cargo);
        cmd.current_dir(workspace_dir())
            .env("PATH", &path)
            .env("CARGO_TARGET_DIR", target_dir())
            .args(["zigbuild", "--release", "--lib", "--target"])
            .arg(format!("{PORTABLE_TARGET}.{GLIBC_FLOOR}"));
        for p in packages {
            cmd.args(["-p", p]);
        }
        run(&mut cmd)?;
    }
    let built = target_dir().join(PORTABLE_TARGET).join("release");
    std::fs::create_dir_all(out_dir).map_err(io(out_dir))?;
    Ok(PortableLibraries {
        batwing: split(&built.join(library_file_name()), out_dir, MODEL_IDENTIFIER)?,
        autopilot: split(
            &built.join(autopilot_library_file_name()),
            out_dir,
            batwing_autopilot::fmu::MODEL_IDENTIFIER,
        )?,
        batwing3: split(
            &built.join(library3_file_name()),
            out_dir,
            batwing_fmu::arrays::MODEL_IDENTIFIER_3,
        )?,
        rig: split(
            &built.join(rig_library_file_name()),
            out_dir,
            batwing_rig_hil::MODEL_IDENTIFIER,
        )?,
    })
}

/// Splits `built` into the stripped `<identifier>.so` and `<identifier>.so.debug` in
/// `out_dir`; returns the stripped one.
fn split(built: &Path, out_dir: &Path, identifier: &str) -> Result<PathBuf, PackageError> {
    let so = out_dir.join(format!("{identifier}.so"));
    let debug = out_dir.join(format!("{identifier}.so.debug"));
    run(Command::new("objcopy")
        .arg("--only-keep-debug")
        .arg(built)
        .arg(&debug))?;
    run(Command::new("objcopy")
        .arg("--strip-all")
        .arg(format!("--add-gnu-debuglink={}", debug.display()))
        .arg(built)
        .arg(&so))?;
    Ok(so)
}
