//! Packs BatWing.fmu: modelDescription.xml, binaries/linux64/BatWing.so and
//! documentation/index.html, from the built cdylib.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use thiserror::Error;
use zip::write::SimpleFileOptions;

use crate::xml::{model_description, MODEL_IDENTIFIER};

/// What can go wrong while packing.
#[derive(Debug, Error)]
pub enum PackageError {
    /// The shared library was not found in any of the places searched.
    #[error("the FMU library {name} was not found; build it with `cargo build --release -p batwing-fmu` (searched: {searched})")]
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
