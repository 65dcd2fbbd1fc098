//! Where the FMUs run and how their binaries are named: the Rust target and glibc floor of
//! the shipped build, the FMI 2.0 binaries folder, the shared-library file names. The
//! documentation writer and the packer read these, so the page says what the packer builds.

/// The Rust target of the shipped binary.
pub const PORTABLE_TARGET: &str = "x86_64-unknown-linux-gnu";

/// The oldest glibc the shipped binary loads with (manylinux2014): no symbol of it needs a
/// newer version.
pub const GLIBC_FLOOR: &str = "2.17";

/// The FMI 2.0 platform folder under `binaries/` for this build (`linux64` on Linux x86-64).
pub fn binaries_folder() -> &'static str {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("windows", "x86_64") => "win64",
        ("macos", _) => "darwin64",
        _ => "linux64",
    }
}

/// File name of the shared library cargo builds for the crate whose library is `lib_name`
/// (`libbatwing_fmu.so` on Linux for `batwing_fmu`).
pub fn cargo_library_file(lib_name: &str) -> String {
    format!(
        "{}{lib_name}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

/// Path of the shared library inside the FMU for `model_identifier`
/// (`binaries/linux64/BatWing.so`).
pub fn fmu_library_path(model_identifier: &str) -> String {
    format!(
        "binaries/{}/{model_identifier}{}",
        binaries_folder(),
        std::env::consts::DLL_SUFFIX
    )
}

/// Where the FMUs run, one sentence (HTML-free), for the documentation page.
pub fn summary() -> String {
    format!(
        "Linux x86-64 with glibc {GLIBC_FLOOR} or newer (the manylinux2014 floor: Debian 8+, Ubuntu 14.04+, RHEL/CentOS/Rocky/Alma 7, 8 and 9 and current distributions); the FMU has binaries/linux64 only (no Windows, macOS, musl or other CPUs)."
    )
}
