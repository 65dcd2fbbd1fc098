//! The .ssp file: a zip with SystemStructure.ssd at its root and the two FMUs and the
//! parameter set under resources/.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use batwing_autopilot::Design;
use zip::write::SimpleFileOptions;

use crate::error::SspError;
use crate::ssd::{parameter_set, system_structure};
use crate::system::{AUTOPILOT_SOURCE, PARAMETER_SET, PLANT_SOURCE};

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> SspError + '_ {
    move |source| SspError::Io {
        path: path.display().to_string(),
        source,
    }
}

fn read_fmu(path: &Path) -> Result<Vec<u8>, SspError> {
    if !path.is_file() {
        return Err(SspError::MissingFmu {
            path: path.display().to_string(),
        });
    }
    std::fs::read(path).map_err(io(path))
}

/// Writes the SSP of `design` with the FMUs `plant` (BatWing.fmu) and `autopilot`
/// (BatWingAutopilot.fmu) to `out` (through a temporary file, renamed at the end), its
/// default experiment `stop_time` s long. Returns `out`.
pub fn write_ssp(
    design: &Design,
    plant: &Path,
    autopilot: &Path,
    stop_time: f64,
    out: &Path,
) -> Result<PathBuf, SspError> {
    let plant_bytes = read_fmu(plant)?;
    let autopilot_bytes = read_fmu(autopilot)?;
    if let Some(dir) = out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(io(dir))?;
    }
    // Unique per call, so that two threads writing the same package do not share one.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let tmp = out.with_extension(format!("ssp.tmp{}-{call}", std::process::id()));
    {
        let file = File::create(&tmp).map_err(io(&tmp))?;
        let mut zip = zip::ZipWriter::new(file);
        let deflate =
            SimpleFileOptions::default().compression_method(zip::CompressionMethod::Deflated);
        let stored =
            SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
        zip.start_file("SystemStructure.ssd", deflate)?;
        zip.write_all(system_structure(design, stop_time).as_bytes())
            .map_err(io(&tmp))?;
        zip.add_directory("resources/", deflate)?;
        zip.start_file(PARAMETER_SET, deflate)?;
        zip.write_all(parameter_set(design).as_bytes())
            .map_err(io(&tmp))?;
        zip.start_file(PLANT_SOURCE, stored)?;
        zip.write_all(&plant_bytes).map_err(io(&tmp))?;
        zip.start_file(AUTOPILOT_SOURCE, stored)?;
        zip.write_all(&autopilot_bytes).map_err(io(&tmp))?;
        zip.finish()?;
    }
    std::fs::rename(&tmp, out).map_err(io(out))?;
    Ok(out.to_path_buf())
}
