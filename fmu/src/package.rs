//! Builds and packs BatWing.fmu: modelDescription.xml, binaries/linux64/BatWing.so and
//! documentation/index.html. The shipped library is built with `cargo zigbuild` for
//! x86_64-unknown-linux-gnu with a glibc 2.17 floor and stripped, its debug info kept
//! beside the FMU ([`build_portable`]); [`pack`] takes any built cdylib.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use thiserror::Error;
use zip::write::SimpleFileOptions;

use crate::xml::{model_description, MODEL_IDENTIFIER};

/// What can go wrong while packing.
#[derive(Debug, Error)]
pub enum PackageError {
    /// The shared library was not found in any of the places searched.
    #[error("the FMU library {name} was not found; build it with `cargo build --release -p batwing-fmu`, or run `batwing fmu build` without --native (searched: {searched})")]
    LibraryNotFound {
        /// File name looked for.
        name: String,
        /// Directories searched.
        searched: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The error.
        #[source]
        source: std::io::Error,
    },
    /// The zip writer failed.
    #[error("zip: {0}")]
    Zip(#[from] zip::result::ZipError),
    /// A build tool (cargo zigbuild, pip, objcopy) could not be run or failed.
    #[error("{tool}: {why}")]
    Tool {
        /// The command.
        tool: String,
        /// What went wrong.
        why: String,
    },
}

/// The Rust target of the shipped binary.
pub const PORTABLE_TARGET: &str = "x86_64-unknown-linux-gnu";
/// The oldest glibc the shipped binary loads with (manylinux2014): no symbol of it needs a
/// newer version.
pub const GLIBC_FLOOR: &str = "2.17";

/// The workspace this crate was built from (its Cargo.toml and scripts/).
pub fn workspace_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap_or(Path::new("."))
        .to_path_buf()
}

/// The target directory: `$CARGO_TARGET_DIR`, else `target/` in the workspace.
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_dir().join("target"))
}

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

/// Builds the shipped library: `cargo zigbuild --release --target
/// x86_64-unknown-linux-gnu.2.17 -p batwing-fmu --lib` (glibc 2.17 floor, no system
/// toolchain needed), then splits it into the stripped `BatWing.so` and its debug info
/// `BatWing.so.debug` (linked by a .gnu_debuglink) in `out_dir`. Returns the stripped one.
pub fn build_portable(out_dir: &Path) -> Result<PathBuf, PackageError> {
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
    run(Command::new(cargo)
        .current_dir(workspace_dir())
        .env("PATH", &path)
        .env("CARGO_TARGET_DIR", target_dir())
        .args([
            "zigbuild",
            "--release",
            "-p",
            "batwing-fmu",
            "--lib",
            "--target",
        ])
        .arg(format!("{PORTABLE_TARGET}.{GLIBC_FLOOR}")))?;
    let built = target_dir()
        .join(PORTABLE_TARGET)
        .join("release")
        .join(library_file_name());
    std::fs::create_dir_all(out_dir).map_err(io(out_dir))?;
    let so = out_dir.join(format!("{MODEL_IDENTIFIER}.so"));
    let debug = out_dir.join(format!("{MODEL_IDENTIFIER}.so.debug"));
    run(Command::new("objcopy")
        .arg("--only-keep-debug")
        .arg(&built)
        .arg(&debug))?;
    run(Command::new("objcopy")
        .arg("--strip-all")
        .arg(format!("--add-gnu-debuglink={}", debug.display()))
        .arg(&built)
        .arg(&so))?;
    Ok(so)
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> PackageError + '_ {
    move |source| PackageError::Io {
        path: path.display().to_string(),
        source,
    }
}

/// File name of the cdylib cargo builds (`libbatwing_fmu.so` on Linux).
pub fn library_file_name() -> String {
    format!(
        "{}batwing_fmu{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

/// Where to look for the cdylib, in order: `$BATWING_FMU_LIB`; the directory of the running
/// executable and its parent (target/<profile>/ and target/<profile>/deps/);
/// `$CARGO_TARGET_DIR/release`; `target/release` beside this crate's workspace.
pub fn library_candidates() -> Vec<PathBuf> {
    let name = library_file_name();
    let mut dirs: Vec<PathBuf> = Vec::new();
    if let Ok(exe) = std::env::current_exe() {
        if let Some(d) = exe.parent() {
            dirs.push(d.to_path_buf());
            if let Some(p) = d.parent() {
                dirs.push(p.to_path_buf());
            }
        }
    }
    if let Some(t) = std::env::var_os("CARGO_TARGET_DIR") {
        dirs.push(PathBuf::from(t).join("release"));
    }
    dirs.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/release"));
    let mut out: Vec<PathBuf> = std::env::var_os("BATWING_FMU_LIB")
        .map(PathBuf::from)
        .into_iter()
        .collect();
    out.extend(dirs.into_iter().map(|d| d.join(&name)));
    out
}

/// The built cdylib: the first of [`library_candidates`] that exists.
pub fn find_library() -> Result<PathBuf, PackageError> {
    let c = library_candidates();
    c.iter()
        .find(|p| p.is_file())
        .cloned()
        .ok_or_else(|| PackageError::LibraryNotFound {
            name: library_file_name(),
            searched: c
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// The default output, `target/fmu/BatWing.fmu`, next to the target directory that holds
/// `library` (target/<profile>/libbatwing_fmu.so).
pub fn default_output(library: &Path) -> PathBuf {
    let mut dir = library.parent().unwrap_or(Path::new("."));
    if dir.file_name().is_some_and(|n| n == "deps") {
        dir = dir.parent().unwrap_or(dir);
    }
    let target = dir.parent().unwrap_or(dir);
    target.join("fmu").join(format!("{MODEL_IDENTIFIER}.fmu"))
}

/// The platform folder of FMI 2.0 for this build.
pub fn platform_folder() -> &'static str {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("windows", "x86_64") => "win64",
        ("macos", _) => "darwin64",
        _ => "linux64",
    }
}

/// Packs the FMU from `library` into `out` (written to a temporary file and renamed, so
/// that a reader never sees a half-written archive). Returns `out`.
pub fn pack(library: &Path, out: &Path) -> Result<PathBuf, PackageError> {
    let lib = std::fs::read(library).map_err(io(library))?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
    }
    let tmp = out.with_extension(format!("fmu.tmp{}", std::process::id()));
    {
        let file = File::create(&tmp).map_err(io(&tmp))?;
        let mut zip = zip::ZipWriter::new(file);
        let opts =
            SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("modelDescription.xml", opts)?;
        zip.write_all(model_description().as_bytes())
            .map_err(io(&tmp))?;
        zip.add_directory("binaries/", opts)?;
        zip.add_directory(format!("binaries/{}/", platform_folder()), opts)?;
        zip.start_file(
            format!(
                "binaries/{}/{MODEL_IDENTIFIER}{}",
                platform_folder(),
                std::env::consts::DLL_SUFFIX
            ),
            opts,
        )?;
        zip.write_all(&lib).map_err(io(&tmp))?;
        zip.add_directory("documentation/", opts)?;
        zip.start_file("documentation/index.html", opts)?;
        zip.write_all(crate::doc::index_html().as_bytes())
            .map_err(io(&tmp))?;
        zip.finish()?;
    }
    std::fs::rename(&tmp, out).map_err(io(out))?;
    Ok(out.to_path_buf())
}

/// Finds the built cdylib and packs `out` (or `target/fmu/BatWing.fmu` when `None`).
pub fn build_fmu(out: Option<&Path>) -> Result<PathBuf, PackageError> {
    let lib = find_library()?;
    let out = out
        .map(Path::to_path_buf)
        .unwrap_or_else(|| default_output(&lib));
    pack(&lib, &out)
}
