//! Shared by BatWing3.fmu's tests: this build's cdylibs packed into BatWing3.fmu and
//! BatWing.fmu (one of each per test process), FMPy's Python.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// target/<profile>: the test executable lives in target/<profile>/deps/.
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("current exe");
    exe.parent()
        .and_then(Path::parent)
        .expect("target/<profile>")
        .to_path_buf()
}

/// The newest built library `name` in target/<profile> or its deps/ (`cargo test` builds a
/// workspace cdylib into deps/ without copying it up).
fn newest(name: &str) -> PathBuf {
    let dir = profile_dir();
    [dir.join("deps").join(name), dir.join(name)]
        .into_iter()
        .filter(|p| p.is_file())
        .max_by_key(|p| p.metadata().and_then(|m| m.modified()).ok())
        .unwrap_or_else(|| panic!("{name} is not built in {}", dir.display()))
}

fn packed(
    cell: &'static OnceLock<PathBuf>,
    name: &str,
    pack: impl FnOnce(&Path) -> PathBuf,
) -> PathBuf {
    cell.get_or_init(|| {
        let out = profile_dir()
            .parent()
            .unwrap()
            .join("fmu-test")
            .join(format!("{name}-{}.fmu", std::process::id()));
        pack(&out)
    })
    .clone()
}

/// The built BatWing3 library of this build.
pub fn library3() -> PathBuf {
    newest(&batwing_fmu_pack::locate::library3_file_name())
}

/// A freshly packed BatWing3.fmu.
pub fn fmu3() -> PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    packed(&FMU, "BatWing3", |out| {
        let lib = newest(&batwing_fmu_pack::locate::library3_file_name());
        batwing_fmu_pack::pack3(&lib, out).expect("pack BatWing3.fmu")
    })
}

/// A freshly packed BatWing.fmu, from the cdylib `cargo test --workspace` builds (built here
/// with cargo when it is missing, as batwing-fmu's own tests do). A library older than the
/// variable table refuses the GUID, so a stale one fails the test rather than passing it.
pub fn fmu2() -> PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    packed(&FMU, "BatWing", |out| {
        let dir = profile_dir();
        let name = batwing_fmu_pack::locate::library_file_name();
        if !dir.join("deps").join(&name).is_file() && !dir.join(&name).is_file() {
            let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
            cmd.args(["build", "-p", "batwing-fmu", "--lib"])
                .env("CARGO_TARGET_DIR", dir.parent().expect("target dir"));
            if dir.file_name().is_some_and(|n| n == "release") {
                cmd.arg("--release");
            }
            assert!(
                cmd.status().expect("run cargo build").success(),
                "cargo build -p batwing-fmu"
            );
        }
        let lib = newest(&batwing_fmu_pack::locate::library_file_name());
        batwing_fmu_pack::pack(&lib, out).expect("pack BatWing.fmu")
    })
}

/// The Python with FMPy: $BATWING_PYTHON, else the workspace's .venv.
pub fn python() -> PathBuf {
    std::env::var_os("BATWING_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python"))
}

/// Value reference of a scalar, an array or `time` by name.
pub fn vr(name: &str) -> u32 {
    use batwing_fmi::fmi3::model::{array_by_name, array_vr};
    use batwing_fmi::fmi3::Fmi3Model;
    if let Some(v) = batwing_fmu::variables::by_name(name) {
        return v.vr;
    }
    if name == "time" {
        return batwing_fmi::fmi3::model::time_vr::<batwing_fmu::Sim>();
    }
    let a = array_by_name::<batwing_fmu::Sim>(name).unwrap_or_else(|| panic!("no variable {name}"));
    let k = <batwing_fmu::Sim as Fmi3Model>::arrays()
        .iter()
        .position(|b| std::ptr::eq(a, b))
        .unwrap();
    array_vr::<batwing_fmu::Sim>(k)
}
