//! Packs an FMU (BatWing.fmu, BatWing3.fmu, BatWingAutopilot.fmu or BatWingRig.fmu): modelDescription.xml, the library under `binaries/<platform>/` and
//! documentation/index.html, in a zip.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use batwing_fmi::platform::fmu_library_path;
use zip::write::SimpleFileOptions;

use crate::error::{io, PackageError};

/// The files of an FMU besides its library.
#[derive(Debug, Clone)]
pub struct FmuFiles {
    /// Model identifier: the library's name inside the FMU.
    pub identifier: &'static str,
    /// modelDescription.xml.
    pub model_description: String,
    /// documentation/index.html.
    pub index_html: String,
}

impl FmuFiles {
    /// BatWing.fmu's files.
    pub fn batwing() -> Self {
        Self {
            identifier: batwing_fmu::MODEL_IDENTIFIER,
            model_description: batwing_fmu::model_description(),
            index_html: batwing_fmu::index_html(),
        }
    }

    /// BatWing3.fmu's files (FMI 3.0).
    pub fn batwing3() -> Self {
        Self {
            identifier: batwing_fmu::arrays::MODEL_IDENTIFIER_3,
            model_description: batwing_fmu::model_description_3(),
            index_html: batwing_fmu::index_html_3(),
        }
    }

    /// BatWingRig.fmu's files.
    pub fn rig() -> Self {
        Self {
            identifier: batwing_rig_hil::MODEL_IDENTIFIER,
            model_description: batwing_rig_hil::model_description(),
            index_html: batwing_rig_hil::index_html(),
        }
    }

    /// The library's path inside the FMU: `binaries/x86_64-linux/` for an FMI 3.0 model
    /// description, `binaries/linux64/` for FMI 2.0.
    pub fn library_path(&self) -> String {
        if self.model_description.contains("fmiVersion=\"3.0\"") {
            batwing_fmi::fmi3::fmu_library_path(self.identifier)
        } else {
            fmu_library_path(self.identifier)
        }
    }

    /// BatWingAutopilot.fmu's files.
    pub fn autopilot() -> Self {
        Self {
            identifier: batwing_autopilot::fmu::MODEL_IDENTIFIER,
            model_description: batwing_autopilot::fmu::model_description(),
            index_html: batwing_autopilot::fmu::index_html(),
        }
    }
}

/// Packs the FMU of `files` with `library` into `out` (written to a temporary file and renamed, so
/// that a reader never sees a half-written archive). Returns `out`.
pub fn pack_files(files: &FmuFiles, library: &Path, out: &Path) -> Result<PathBuf, PackageError> {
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
        zip.write_all(files.model_description.as_bytes())
            .map_err(io(&tmp))?;
        let lib_path = files.library_path();
        let folder = lib_path.rsplit_once('/').map_or("binaries", |(d, _)| d);
        zip.add_directory("binaries/", opts)?;
        zip.add_directory(format!("{folder}/"), opts)?;
        zip.start_file(lib_path.as_str(), opts)?;
        zip.write_all(&lib).map_err(io(&tmp))?;
        zip.add_directory("documentation/", opts)?;
        zip.start_file("documentation/index.html", opts)?;
        zip.write_all(files.index_html.as_bytes())
            .map_err(io(&tmp))?;
        zip.finish()?;
    }
    std::fs::rename(&tmp, out).map_err(io(out))?;
    Ok(out.to_path_buf())
}

/// Packs BatWing.fmu with `library` into `out`. Returns `out`.
pub fn pack(library: &Path, out: &Path) -> Result<PathBuf, PackageError> {
    pack_files(&FmuFiles::batwing(), library, out)
}

/// Packs BatWing3.fmu with `library` into `out`. Returns `out`.
pub fn pack3(library: &Path, out: &Path) -> Result<PathBuf, PackageError> {
    pack_files(&FmuFiles::batwing3(), library, out)
}

/// Packs BatWingAutopilot.fmu with `library` into `out`. Returns `out`.
pub fn pack_autopilot(library: &Path, out: &Path) -> Result<PathBuf, PackageError> {
    pack_files(&FmuFiles::autopilot(), library, out)
}

/// Packs BatWingRig.fmu with `library` into `out`. Returns `out`.
pub fn pack_rig(library: &Path, out: &Path) -> Result<PathBuf, PackageError> {
    pack_files(&FmuFiles::rig(), library, out)
}
