//! Where things are: the workspace, its target directory, the built cdylibs of BatWing.fmu,
//! BatWingAutopilot.fmu and BatWingRig.fmu, and the default place of the packed FMU.

use std::path::{Path, PathBuf};

use batwing_fmi::platform::cargo_library_file;

use crate::error::PackageError;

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

/// File name of the cdylib cargo builds (`libbatwing_fmu.so` on Linux).
pub fn library_file_name() -> String {
    cargo_library_file(batwing_fmu::LIB_NAME)
}

/// File name of BatWing3.fmu's cdylib (`libbatwing_fmu3.so` on Linux).
pub fn library3_file_name() -> String {
    cargo_library_file(batwing_fmu::arrays::LIB_NAME_3)
}

/// [`library_candidates`] for BatWing3.fmu's cdylib (`$BATWING_FMU3_LIB` first).
pub fn library3_candidates() -> Vec<PathBuf> {
    candidates(&library3_file_name(), "BATWING_FMU3_LIB")
}

/// BatWing3.fmu's built cdylib: the first of [`library3_candidates`] that exists.
pub fn find_library3() -> Result<PathBuf, PackageError> {
    first_file(library3_candidates(), library3_file_name())
}

/// File name of the autopilot's cdylib (`libbatwing_autopilot_fmu.so` on Linux).
pub fn autopilot_library_file_name() -> String {
    cargo_library_file(batwing_autopilot::fmu::LIB_NAME)
}

/// File name of the rig FMU's cdylib (`libbatwing_rig_fmu.so` on Linux).
pub fn rig_library_file_name() -> String {
    cargo_library_file(batwing_rig_hil::LIB_NAME)
}

/// Where to look for the cdylib, in order: `$BATWING_FMU_LIB`; the directory of the running
/// executable and its parent (`target/<profile>/` and `target/<profile>/deps/`);
/// `$CARGO_TARGET_DIR/release`; `target/release` beside this crate's workspace.
pub fn library_candidates() -> Vec<PathBuf> {
    candidates(&library_file_name(), "BATWING_FMU_LIB")
}

/// [`library_candidates`] for the autopilot's cdylib (`$BATWING_AUTOPILOT_FMU_LIB` first).
pub fn autopilot_library_candidates() -> Vec<PathBuf> {
    candidates(&autopilot_library_file_name(), "BATWING_AUTOPILOT_FMU_LIB")
}

/// [`library_candidates`] for the rig FMU's cdylib (`$BATWING_RIG_FMU_LIB` first).
pub fn rig_library_candidates() -> Vec<PathBuf> {
    candidates(&rig_library_file_name(), "BATWING_RIG_FMU_LIB")
}

/// Where to look for the cdylib `name`, the variable `env` first.
fn candidates(name: &str, env: &str) -> Vec<PathBuf> {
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
    let mut out: Vec<PathBuf> = std::env::var_os(env)
        .map(PathBuf::from)
        .into_iter()
        .collect();
    out.extend(dirs.into_iter().map(|d| d.join(name)));
    out
}

/// The built cdylib: the first of [`library_candidates`] that exists.
pub fn find_library() -> Result<PathBuf, PackageError> {
    first_file(library_candidates(), library_file_name())
}

/// The autopilot's built cdylib: the first of [`autopilot_library_candidates`] that exists.
pub fn find_autopilot_library() -> Result<PathBuf, PackageError> {
    first_file(
        autopilot_library_candidates(),
        autopilot_library_file_name(),
    )
}

/// The rig FMU's built cdylib: the first of [`rig_library_candidates`] that exists.
pub fn find_rig_library() -> Result<PathBuf, PackageError> {
    first_file(rig_library_candidates(), rig_library_file_name())
}

/// The first of `c` that is a file, else the error naming `name` and the places searched.
fn first_file(c: Vec<PathBuf>, name: String) -> Result<PathBuf, PackageError> {
    c.iter()
        .find(|p| p.is_file())
        .cloned()
        .ok_or_else(|| PackageError::LibraryNotFound {
            name,
            searched: c
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// The default output, `target/fmu/BatWing.fmu`, next to the target directory that holds
/// `library` (`target/<profile>/libbatwing_fmu.so`).
pub fn default_output(library: &Path) -> PathBuf {
    let mut dir = library.parent().unwrap_or(Path::new("."));
    if dir.file_name().is_some_and(|n| n == "deps") {
        dir = dir.parent().unwrap_or(dir);
    }
    let target = dir.parent().unwrap_or(dir);
    target
        .join("fmu")
        .join(format!("{}.fmu", batwing_fmu::MODEL_IDENTIFIER))
}
