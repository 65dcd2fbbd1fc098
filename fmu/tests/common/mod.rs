//! Shared by the FMU tests: finds (or builds) the cdylib of this very build and packs a
//! BatWing.fmu from it, so that a clean CI run needs no earlier step.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{mpsc, OnceLock};
use std::time::Duration;

/// target/<profile>: the test executable lives in target/<profile>/deps/.
pub fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("current exe");
    exe.parent()
        .and_then(Path::parent)
        .expect("target/<profile>")
        .to_path_buf()
}

/// The built shared library, built with cargo into the same target dir if missing.
pub fn library() -> PathBuf {
    let dir = profile_dir();
    let name = batwing_fmu_pack::locate::library_file_name();
    // `cargo test` builds the cdylib into deps/ without copying it up; `cargo build` copies
    // it up. Take the newer of the two, so that the test loads this build's code.
    let newest = |dir: &Path| {
        [dir.join("deps").join(&name), dir.join(&name)]
            .into_iter()
            .filter(|p| p.is_file())
            .max_by_key(|p| p.metadata().and_then(|m| m.modified()).ok())
    };
    if newest(&dir).is_none() {
        let target = dir.parent().expect("target dir");
        let mut cmd = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
        cmd.args(["build", "-p", "batwing-fmu", "--lib"])
            .env("CARGO_TARGET_DIR", target);
        if dir.file_name().is_some_and(|n| n == "release") {
            cmd.arg("--release");
        }
        let status = cmd.status().expect("run cargo build");
        assert!(status.success(), "cargo build -p batwing-fmu failed");
    }
    newest(&dir).expect("the built FMU library")
}

/// A freshly packed BatWing.fmu (one per test process).
pub fn fmu() -> PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let out = profile_dir()
            .parent()
            .unwrap()
            .join("fmu-test")
            .join(format!("BatWing-{}.fmu", std::process::id()));
        batwing_fmu_pack::pack(&library(), &out).expect("pack the FMU")
    })
    .clone()
}

/// Value reference by name, from the variable table.
pub fn vr(name: &str) -> u32 {
    batwing_fmu::variables::by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

/// The Python with FMPy: $BATWING_PYTHON, else the workspace's .venv.
pub fn python() -> PathBuf {
    std::env::var_os("BATWING_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("../.venv/bin/python"))
}

/// Runs `f` on its own thread and returns its result, or fails when it takes longer than
/// `seconds` (the thread is left behind; the test process ends with the run).
pub fn within<T: Send + 'static>(
    seconds: u64,
    what: &str,
    f: impl FnOnce() -> T + Send + 'static,
) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    match rx.recv_timeout(Duration::from_secs(seconds)) {
        Ok(v) => v,
        Err(mpsc::RecvTimeoutError::Timeout) => {
            panic!("{what}: no return within {seconds} s (a hang)")
        }
        Err(mpsc::RecvTimeoutError::Disconnected) => panic!("{what}: the call panicked"),
    }
}

/// A Model Exchange instance named `name` (with debug logging when `logging`), initialised
/// and in continuous-time mode, and its continuous states [X, Z, θ_b, Ẋ, Ż, θ̇_b, ψ, ∫P⁺dt].
pub fn started_me(
    imp: &fmi::fmi2::import::Fmi2Import,
    name: &str,
    logging: bool,
) -> (fmi::fmi2::instance::InstanceME, [f64; 8]) {
    use fmi::fmi2::instance::ModelExchange;
    use fmi::traits::FmiInstance;
    let mut inst = imp.instantiate_me(name, false, logging).unwrap();
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).unwrap();
    FmiInstance::exit_initialization_mode(&mut inst).unwrap();
    let mut flags = fmi::EventFlags::default();
    ModelExchange::new_discrete_states(&mut inst, &mut flags).unwrap();
    ModelExchange::enter_continuous_time_mode(&mut inst).unwrap();
    let mut x = [0.0; 8];
    ModelExchange::get_continuous_states(&mut inst, &mut x).unwrap();
    (inst, x)
}
